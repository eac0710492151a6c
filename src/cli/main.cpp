// anthesis-render: the headless front end. Same model options as the app, plus outputs.
#include "anthesis/anthesis.hpp"
#include "cli/offscreen.hpp"
#include "io/atomic_file.hpp"
#include "io/command_line.hpp"
#include "io/exporters.hpp"
#include "io/frame_pattern.hpp"
#include "io/gif_writer.hpp"
#include "io/gltf_writer.hpp"
#include "io/scene.hpp"
#include "render/gltf_export.hpp"
#include "render/view_setup.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace {

struct Size {
    int width = 960;
    int height = 720;
};

// "WxH" with both sides in 1..kMaxImageSide; returns an error message or "".
std::string parse_size(const std::string& text, Size& size) {
    static const std::regex pattern(R"(^([0-9]{1,5})[xX]([0-9]{1,5})$)");
    std::smatch m;
    const std::string expected = "expected WxH with each side in 1.." +
                                 std::to_string(anthesis::render::kMaxImageSide) +
                                 ", e.g. 1280x800";
    if (!std::regex_match(text, m, pattern)) {
        return "--size '" + text + "': " + expected;
    }
    const int w = std::stoi(m[1].str()), h = std::stoi(m[2].str());
    if (w < 1 || h < 1 || w > anthesis::render::kMaxImageSide ||
        h > anthesis::render::kMaxImageSide) {
        return "--size '" + text + "': " + expected;
    }
    size.width = w;
    size.height = h;
    return "";
}

// "A:B" or a single frame; "" when valid, else a message.
std::string parse_frames(const std::string& text, int& first, int& last) {
    static const std::regex range(R"(^([0-9]{1,6}):([0-9]{1,6})$)");
    std::smatch m;
    if (!std::regex_match(text, m, range)) {
        return "--frames '" + text + "': expected A:B, e.g. 0:239";
    }
    first = std::stoi(m[1].str());
    last = std::stoi(m[2].str());
    if (first > last) {
        return "--frames '" + text + "': the first frame is after the last";
    }
    return "";
}

// The scene file with the command line's --set and --seed, or nullopt after printing one
// line naming what is wrong. --seed seeds the garden, so a scene without one refuses it.
std::optional<anthesis::SceneParams> load_scene(const std::string& path,
                                                const anthesis::io::ModelOptions& model) {
    std::vector<std::string> overrides = model.overrides;
    if (model.seed) {
        bool garden = true;  // a file that cannot be read or parsed: load_scene says why
        try {
            const nlohmann::json doc =
                anthesis::io::parse_json(anthesis::io::read_file(path), path);
            garden = !doc.is_object() || doc.contains("garden");
        } catch (const std::exception&) {
        }
        if (!garden) {
            std::fprintf(stderr,
                         "anthesis-render: --seed: %s has no \"garden\" to seed (give each of "
                         "its flowers a \"seed\" in the file instead)\n",
                         path.c_str());
            return std::nullopt;
        }
        overrides.push_back("garden.seed=" + std::to_string(*model.seed));
    }
    try {
        return anthesis::io::load_scene(path, overrides);
    } catch (const anthesis::io::PresetError& e) {
        std::fprintf(stderr, "anthesis-render: %s\n", e.what());
        return std::nullopt;
    }
}

bool is_terminal() {
    return ::isatty(2) == 1;
}

// Ctrl+C during a long export: the loop stops between frames, so the file being written
// (a GIF) is dropped whole instead of being left half-written.
volatile std::sig_atomic_t g_interrupted = 0;

void on_interrupt(int) {
    g_interrupted = 1;
}

}  // namespace

int main(int argc, char** argv) {
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    CLI::App app{"anthesis-render: renders and exports an Anthesis flower without a display"};
    anthesis::io::ModelOptions model;
    model.add_to(app);
    std::string scene_path;
    app.add_option("--scene", scene_path,
                   "scene JSON file: several flowers and obstacles (instead of --preset; --set "
                   "then sets keys of the scene, --seed the garden's seed)")
        ->excludes(app.get_option("--preset"));
    std::string png_path, obj_path, state_path, gif_path, pov_path, size_text, frames_text;
    std::string single_frame;
    app.add_option("--png", png_path,
                   "write rendered frames as PNG (PATTERN, e.g. out/f_%04d.png)");
    app.add_option("--size", size_text, "image size WxH (default 960x720)");
    int antialiasing = anthesis::render::kDefaultAntialiasing;
    app.add_option("--aa", antialiasing,
                   "antialiasing of --png and --gif, samples a pixel: 1 none, 4 4x multisampling "
                   "(the default), 16 4x multisampling at twice the size averaged down (thin "
                   "petal tips and florets stay whole; some 3x the time)");
    app.add_option("--obj", obj_path, "write the tessellated petals as Wavefront OBJ (PATTERN)");
    bool obj_seeds = false;
    app.add_flag("--obj-seeds", obj_seeds, "also write the seeds into the OBJ, as small spheres");
    app.add_option("--state", state_path, "write each frame's state file, JSON (PATTERN)");
    app.add_option("--gif", gif_path, "write the frames as one animated GIF (FILE)");
    app.add_option("--pov", pov_path,
                   "write a POV-Ray 3.7 scene per frame (PATTERN), framed for --size");
    std::string gltf_path;
    app.add_option("--gltf", gltf_path,
                   "write the growth as one animated binary glTF 2.0 file (FILE.glb): every organ, "
                   "its materials and the camera; the whole animation unless --frames says");
    int gltf_step = 1;
    auto* gltf_step_opt = app.add_option(
        "--gltf-step", gltf_step,
        "with --gltf, keep every Nth frame as a keyframe (and the last; default 1, every frame)");
    std::string view_text;
    app.add_option("--view", view_text,
                   "camera direction YAW,PITCH in degrees (default 55,32; 0,0 looks along -x "
                   "from the side, 0,90 from above)");
    auto* frames_opt = app.add_option("--frames", frames_text, "frame range A:B (inclusive)");
    app.add_option("--frame", single_frame, "one frame: a number, or 'last' (default 0, the bud)")
        ->excludes(frames_opt);
    bool print_hash = false;
    app.add_flag("--hash", print_hash,
                 "print each frame's state hash (anthesis/state_hash.hpp) on stdout, one line "
                 "'state hash frame K: 16 hex digits' per frame");
    if (auto status = anthesis::io::parse_command_line(app, argc, argv, "anthesis-render")) {
        return *status;
    }
    auto fail = [](const std::string& message) {
        std::fprintf(stderr, "anthesis-render: %s\n", message.c_str());
        return 2;
    };

    Size size;
    if (!size_text.empty()) {
        const std::string error = parse_size(size_text, size);
        if (!error.empty()) {
            return fail(error);
        }
    }
    if (png_path.empty() && obj_path.empty() && state_path.empty() && gif_path.empty() &&
        pov_path.empty() && gltf_path.empty() && !print_hash) {
        return fail(
            "nothing to write: give --png, --gif, --gltf, --pov, --obj, --state or --hash "
            "(see --help)");
    }
    if (gltf_step_opt->count() > 0 && gltf_path.empty()) {
        return fail("--gltf-step: needs --gltf FILE.glb");
    }
    if (gltf_step < 1) {
        return fail("--gltf-step " + std::to_string(gltf_step) +
                    ": expected a whole number of frames, 1 or more");
    }
    if (!anthesis::render::valid_antialiasing(antialiasing)) {
        return fail("--aa " + std::to_string(antialiasing) +
                    ": expected 1 (none), 4 (4x multisampling, the default) or 16 (4x "
                    "multisampling at twice the size, averaged down)");
    }
    float yaw = 0.0f, pitch = 0.0f;
    if (!view_text.empty()) {
        char rest = 0;
        if (std::sscanf(view_text.c_str(), "%f,%f%c", &yaw, &pitch, &rest) != 2 ||
            !std::isfinite(yaw) || !(pitch >= -89.0f && pitch <= 89.0f)) {
            return fail("--view '" + view_text +
                        "': expected YAW,PITCH in degrees, pitch in -89..89 (e.g. 0,10)");
        }
    }
    // One flower from a preset, or a scene of several and its obstacles.
    std::optional<anthesis::Parameters> params;
    std::optional<anthesis::SceneParams> scene;
    if (scene_path.empty()) {
        params = model.load("anthesis-render");
        if (!params) {
            return 2;
        }
    } else {
        scene = load_scene(scene_path, model);
        if (!scene) {
            return 2;
        }
    }
    const int frame_count = scene ? scene->frames : params->animation.frames;
    const double interval = scene ? scene->interval : params->animation.interval;
    // A scene draws with its first flower's display settings, at the finest tessellation
    // any of its flowers asks for.
    const anthesis::RenderParams render_params =
        scene ? scene->flowers.front().params.render : params->render;
    int tessellation = render_params.tessellation;
    bool collisions = scene ? scene->collision : params->collision.enabled;
    if (scene) {
        for (const anthesis::SceneFlower& f : scene->flowers) {
            tessellation = std::max(tessellation, f.params.render.tessellation);
            collisions = collisions || f.params.collision.enabled;
        }
    }

    int first = 0, last = 0;
    std::string frames_option = "--frame";
    if (!frames_text.empty()) {
        frames_option = "--frames " + frames_text;
        const std::string error = parse_frames(frames_text, first, last);
        if (!error.empty()) {
            return fail(error);
        }
    } else if (!single_frame.empty()) {
        frames_option = "--frame " + single_frame;
        std::string error;
        first = last = anthesis::io::parse_frame(single_frame, frame_count, error);
        if (!error.empty()) {
            return fail(error);
        }
    } else if (!gltf_path.empty()) {  // the growth: the whole animation
        last = frame_count - 1;
        frames_option = "--gltf";
    }
    if (last >= frame_count) {
        return fail(frames_option + ": frame " + std::to_string(last) +
                    " is past the animation's last frame " + std::to_string(frame_count - 1) +
                    " (set animation.frames to have more)");
    }
    const bool several = last > first;
    for (const auto& [option, pattern] :
         {std::pair{"--png", png_path}, std::pair{"--obj", obj_path},
          std::pair{"--state", state_path}, std::pair{"--pov", pov_path}}) {
        if (!pattern.empty()) {
            const std::string error = anthesis::io::check_frame_pattern(option, pattern, several);
            if (!error.empty()) {
                return fail(error);
            }
        }
    }

    std::unique_ptr<anthesis::Simulation> sim;
    std::unique_ptr<anthesis::SceneSimulation> scene_sim;
    anthesis::render::Camera camera;
    if (scene) {
        scene_sim = std::make_unique<anthesis::SceneSimulation>(*scene);
        camera = anthesis::render::default_camera(*scene);  // every flower and obstacle
    } else {
        sim = std::make_unique<anthesis::Simulation>(*params);
        camera = anthesis::render::default_camera(*sim);
    }
    if (!view_text.empty()) {
        camera.yaw_deg = yaw;
        camera.pitch_deg = pitch;
    }
    anthesis::render::RenderOptions options =
        anthesis::render::options_from(scene ? scene->flowers.front().params : *params);
    anthesis::render::apply_look_option(options, model.look);
    options.collisions = collisions;  // colliding control points in red
    anthesis::io::PovColours colours = anthesis::render::pov_colours(options);
    colours.obstacle = anthesis::Vec3(options.obstacle_colour.r, options.obstacle_colour.g,
                                      options.obstacle_colour.b);
    const std::vector<anthesis::Obstacle> no_obstacles;
    const std::vector<anthesis::Obstacle>& obstacles = scene ? scene->obstacles : no_obstacles;
    // The petals' vein and spot maps for POV-Ray's scenes (grown once; the OpenGL picture grows its
    // own in the context).
    const anthesis::render::PetalMarks pov_marks =
        pov_path.empty()
            ? anthesis::render::PetalMarks{}
            : anthesis::render::petal_marks(scene ? scene->flowers.front().params : *params);
    if (!gltf_path.empty() &&
        (gltf_path.size() < 5 || gltf_path.substr(gltf_path.size() - 4) != ".glb")) {
        return fail("--gltf '" + gltf_path + "': expected a binary glTF file name ending in .glb");
    }
    try {
        // The glTF file is opened first (an unwritable path fails before any frame is
        // computed) under a temporary name, and renamed only once it is whole.
        std::unique_ptr<anthesis::io::AtomicFile> gltf_file;
        std::unique_ptr<anthesis::render::GltfRecorder> gltf;
        if (!gltf_path.empty()) {
            gltf_file = std::make_unique<anthesis::io::AtomicFile>(gltf_path);
            gltf = std::make_unique<anthesis::render::GltfRecorder>(
                options,
                anthesis::render::petal_marks(scene ? scene->flowers.front().params : *params),
                obstacles);
        }
        std::unique_ptr<anthesis::render::OffscreenContext> context;
        if (!png_path.empty() || !gif_path.empty()) {
            context = std::make_unique<anthesis::render::OffscreenContext>();
            anthesis::render::VeinUpload().update(context->renderer(),
                                                  scene ? scene->flowers.front().params : *params);
            if (scene) {
                context->renderer().set_obstacles(scene->obstacles);
                context->renderer().set_ground(scene->ground);
            }
        }
        std::unique_ptr<anthesis::io::GifWriter> gif;
        if (!gif_path.empty()) {
            gif = std::make_unique<anthesis::io::GifWriter>(gif_path, size.width, size.height,
                                                            interval);
        }
        const bool progress = several && is_terminal();
        // The arrows of the forces on the masses, when drawn: the flower's, or every scene
        // flower's in the merged order (a frame keeps no forces: they are worked out again).
        auto forces_of = [&](const anthesis::Flower& flower, const anthesis::SceneFrame* at) {
            if (!options.forces) {
                return std::vector<anthesis::PetalForces>();
            }
            if (at != nullptr) {
                return anthesis::scene_forces(*scene_sim, *at);
            }
            const std::optional<anthesis::Push>& push = sim->push();
            return anthesis::flower_forces(sim->parameters(), sim->growth(), flower,
                                           push ? &*push : nullptr);
        };
        for (int frame = first; frame <= last; ++frame) {
            if (g_interrupted != 0) {
                std::fprintf(stderr,
                             "%santhesis-render: cancelled at frame %d; no partial file left\n",
                             progress ? "\n" : "", frame);
                return 130;
            }
            // The flower drawn and written: the preset's, or every flower of the scene in
            // scene coordinates as one (with its petals named flower_<i>_petal_<j>).
            const anthesis::Flower* shown = nullptr;
            const anthesis::SceneFrame* scene_frame = nullptr;
            anthesis::Flower all;
            std::vector<std::string> petal_names;
            int computed = 0;
            if (scene_sim) {
                scene_frame = &scene_sim->frame(frame);
                computed = scene_frame->frame;
                all = anthesis::merged(scene_sim->parameters(), *scene_frame);
                shown = &all;
                petal_names = anthesis::render::scene_petal_names(*scene_frame);
            } else {
                shown = &sim->frame(frame);
                computed = shown->frame;
            }
            if (computed != frame) {  // the physics diverged before it
                std::fprintf(stderr, "%santhesis-render: %s; frames before %d were written\n",
                             progress ? "\n" : "",
                             (scene_sim ? scene_sim->error() : sim->error()).c_str(), frame);
                return 1;
            }
            if (print_hash) {  // the state as simulated: the scene's flowers each in its own frame
                const std::uint64_t hash = scene_frame != nullptr
                                               ? anthesis::state_hash(*scene_frame)
                                               : anthesis::state_hash(*shown);
                std::printf("%s\n", anthesis::state_hash_line(frame, hash).c_str());
                std::fflush(stdout);
            }
            const anthesis::Flower& flower = *shown;
            const anthesis::FlowerMesh mesh = anthesis::tessellate(flower, tessellation);
            const bool keyframe = gltf && ((frame - first) % gltf_step == 0 || frame == last);
            const anthesis::render::Organs organs =
                context || !pov_path.empty() || keyframe
                    ? (scene_frame != nullptr
                           ? anthesis::render::scene_organs(scene_sim->parameters(), *scene_frame)
                           : anthesis::render::organs_of(flower, *params))
                    : anthesis::render::Organs{};
            if (keyframe && scene_frame != nullptr) {  // each flower's organs apart
                gltf->add(
                    flower, mesh,
                    anthesis::render::scene_organs_each(scene_sim->parameters(), *scene_frame),
                    (frame - first) * interval, petal_names);
            } else if (keyframe) {
                gltf->add(flower, mesh, organs, (frame - first) * interval, petal_names);
            }
            if (context) {
                context->renderer().set_flower(flower, mesh, forces_of(flower, scene_frame));
                context->renderer().set_organs(organs);
                const anthesis::io::Image image =
                    context->render(camera, options, size.width, size.height, antialiasing);
                if (!png_path.empty()) {
                    anthesis::io::write_png(anthesis::io::frame_path(png_path, frame), image);
                }
                if (gif) {
                    gif->add(image);
                }
            }
            if (!obj_path.empty()) {
                anthesis::io::write_obj(anthesis::io::frame_path(obj_path, frame), flower, mesh,
                                        obj_seeds, petal_names, obstacles);
            }
            if (!state_path.empty()) {
                const std::string at = anthesis::io::frame_path(state_path, frame);
                if (scene_frame != nullptr) {
                    anthesis::io::write_file_atomically(
                        at, anthesis::io::scene_state_text(*scene_sim, *scene_frame));
                } else {
                    const std::optional<anthesis::Push>& push = sim->push();
                    anthesis::io::write_state(at, flower, sim->parameters(), sim->growth(),
                                              push ? &*push : nullptr);
                }
            }
            if (!pov_path.empty()) {
                anthesis::io::write_pov(
                    anthesis::io::frame_path(pov_path, frame), flower,
                    anthesis::render::pov_camera(camera, size.width, size.height), colours,
                    obstacles,
                    anthesis::render::pov_natural(options, organs, &pov_marks,
                                                  scene ? scene->ground : anthesis::Ground{}));
            }
            if (progress) {
                std::fprintf(stderr, "\ranthesis-render: frame %d (%d of %d)", frame,
                             frame - first + 1, last - first + 1);
            }
        }
        if (gif) {
            gif->finish();
        }
        if (progress) {
            std::fprintf(stderr, "\n");
        }
        if (gltf) {
            const std::size_t keyframes = gltf->keyframes();
            const anthesis::io::GltfModel growth =
                gltf->finish(anthesis::render::gltf_camera(camera, size.width, size.height));
            anthesis::io::GltfReport report;
            const std::string bytes =
                anthesis::io::gltf_bytes(growth, &report, [&](std::size_t done, std::size_t of) {
                    if (is_terminal()) {
                        std::fprintf(stderr, "\ranthesis-render: %s: organ %zu of %zu",
                                     gltf_path.c_str(), done, of);
                    }
                    return g_interrupted == 0;
                });
            gltf_file->write(bytes);
            gltf_file->commit();
            std::fprintf(
                stderr,
                "%santhesis-render: wrote %s: %zu keyframes, %zu organs, %zu morph targets, "
                "%.1f MB\n",
                is_terminal() ? "\n" : "", gltf_path.c_str(), keyframes, growth.parts.size(),
                report.targets, static_cast<double>(report.bytes) / 1e6);
        }
    } catch (const anthesis::io::Cancelled&) {
        std::fprintf(stderr, "\nanthesis-render: cancelled; no partial file left\n");
        return 130;
    } catch (const anthesis::io::IoError& e) {
        return fail(e.what());
    } catch (const anthesis::render::RenderError& e) {
        std::fprintf(stderr, "anthesis-render: rendering failed: %s\n", e.what());
        return 1;
    }
    return 0;
}
