// anthesis: the interactive app. A GLFW window with the shared renderer and a Dear ImGui
// panel; the geometry comes from the same library calls anthesis-render makes.
#include "app/actions.hpp"
#include "app/app_state.hpp"
#include "app/panel.hpp"
#include "app/view_target.hpp"
#include "io/command_line.hpp"
#include "io/exporters.hpp"
#include "io/frame_pattern.hpp"
#include "render/gl.hpp"
#include "render/image_target.hpp"
#include "render/view_setup.hpp"

#include <stb/stb_image.h>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#if defined(__SANITIZE_ADDRESS__)
#include <dlfcn.h>
#include <link.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

std::string g_glfw_error;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Lets the frame shown settle for one frame's worth of steps under the user's pull (or
// after it), timed for the read-out's simulate stage.
void relax_frame(anthesis::app::AppState& state) {
    const auto start = Clock::now();
    state.sim->relax(state.frame);
    state.relax_ms += ms_since(start);
    state.frames_dropped();
}
// The forces on the masses of frame k as drawn (AppState::shown_at): the flower's, with the
// user's pull as it is now, or every flower's of the scene in the merged order, each as its
// flower's own frame has it (a frame keeps no forces: they are worked out again).
std::vector<anthesis::PetalForces> forces_at(anthesis::app::AppState& state, int k) {
    if (!state.scene) {
        const std::optional<anthesis::Push>& push = state.sim->push();
        return anthesis::flower_forces(state.sim->parameters(), state.sim->growth(),
                                       state.sim->frame(k), push ? &*push : nullptr);
    }
    anthesis::SceneSimulation& sim = *state.scene->sim;
    const anthesis::SceneFrame& frame = sim.frame(k);
    std::vector<anthesis::PetalForces> all;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        const std::vector<anthesis::PetalForces> one =
            anthesis::flower_forces(sim.flower_parameters(i), sim.growth(i), frame.flowers[i]);
        all.insert(all.end(), one.begin(), one.end());
    }
    return all;
}

double g_scroll = 0.0;

struct KeyEvents {
    bool frame = false, toggle_net = false, toggle_points = false, toggle_forces = false;
    bool toggle_collision = false;
    bool quit = false;
    bool play = false, home = false, end = false;
    bool save = false, open = false, screenshot = false;
    int step = 0;  // frames to step: ←/→
} g_keys;

void on_glfw_error(int, const char* description) {
    g_glfw_error = description;
}

void on_scroll(GLFWwindow*, double, double dy) {
    g_scroll += dy;
}

std::string g_dropped;  // a file dropped on the window, opened on the next frame

void on_drop(GLFWwindow*, int count, const char** paths) {
    if (count > 0) {
        g_dropped = paths[0];
    }
}

// Writes the panel layout (imgui.ini) atomically. A failure is said once (ImGui asks again
// every few seconds) and kept in `error`; the old file stays as it was.
void save_layout(anthesis::app::AppState& state, const std::string& path, std::string& error) {
    ImGui::GetIO().WantSaveIniSettings = false;
    std::size_t size = 0;
    const char* text = ImGui::SaveIniSettingsToMemory(&size);
    try {
        anthesis::io::write_file_atomically(path, std::string_view(text, size));
        error.clear();
    } catch (const anthesis::io::IoError& e) {
        if (error != e.what()) {
            error = e.what();
            state.say(error + " (the panel layout was not saved)", true);
        }
    }
}

// Writes the current frame's POV-Ray scene, seen as the window sees it, and starts POV-Ray.
void start_render(anthesis::app::AppState& state) {
    if (state.povray.running()) {
        return;
    }
    const std::string base = "anthesis-frame" + std::to_string(state.frame);
    anthesis::render::Camera camera = state.camera;
    camera.lens_shift_x = 0.0f;
    try {
        anthesis::io::write_pov(
            base + ".pov", state.shown(),
            anthesis::render::pov_camera(camera, state.export_width, state.export_height),
            anthesis::render::pov_colours(state.options),
            state.scene ? state.scene->params.obstacles : std::vector<anthesis::Obstacle>{});
    } catch (const anthesis::io::IoError& e) {
        state.say(e.what(), true);
        return;
    }
    const std::string error =
        state.povray.start(base + ".pov", base + ".png", state.export_width, state.export_height);
    if (!error.empty()) {
        state.say(error, true);
    }
}

// Loads POV-Ray's image into a texture and opens the window that shows it.
void show_render(anthesis::app::AppState& state) {
    int w = 0, h = 0, channels = 0;
    unsigned char* pixels = stbi_load(state.povray.image().c_str(), &w, &h, &channels, 4);
    if (pixels == nullptr) {
        state.say(state.povray.image() + ": cannot read the rendered image", true);
        return;
    }
    if (state.render_texture == 0) {
        glGenTextures(1, &state.render_texture);
    }
    glBindTexture(GL_TEXTURE_2D, state.render_texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
    glBindTexture(GL_TEXTURE_2D, 0);
    stbi_image_free(pixels);
    state.render_width = w;
    state.render_height = h;
    state.render_path = state.povray.image();
    state.show_render = true;
    state.say("POV-Ray rendered " + state.render_path);
}

// One step of a long job: a frame rendered and written, or a few frames computed.
void step_job(anthesis::app::AppState& state, anthesis::render::Renderer& renderer,
              anthesis::render::ImageTarget& target, const anthesis::render::Camera& camera) {
    using Kind = anthesis::app::Job::Kind;
    anthesis::app::Job& job = *state.job;
    try {
        if (job.kind == Kind::GenerateFrames) {
            for (int k = 0; k < 8 && job.next <= job.last; ++k, ++job.next) {
                if (state.scene) {
                    state.scene->sim->frame(job.next);
                } else {
                    state.sim->frame(job.next);
                }
            }
        } else {
            const anthesis::Flower& flower = state.shown_at(job.next);
            renderer.set_flower(flower,
                                anthesis::tessellate(flower, state.params.render.tessellation),
                                forces_at(state, job.next));
            const anthesis::io::Image image =
                target.render(renderer, camera, state.options, job.width, job.height);
            if (job.kind == Kind::Gif) {
                if (!job.gif) {
                    job.gif = std::make_unique<anthesis::io::GifWriter>(
                        job.path, job.width, job.height, state.params.animation.interval);
                }
                job.gif->add(image);
            } else {
                const std::string path = anthesis::io::frame_path(job.path, job.next);
                const auto folder = std::filesystem::path(path).parent_path();
                if (!folder.empty()) {
                    std::filesystem::create_directories(folder);
                }
                anthesis::io::write_png(path, image);
            }
            ++job.next;
            state.geometry_dirty = true;  // the view shows the current frame again
        }
        if (job.next > job.last) {
            if (job.gif) {
                job.gif->finish();
            }
            const Kind kind = job.kind;
            const std::string path = job.path;
            state.job.reset();
            if (kind == Kind::GenerateFrames) {
                state.say("All frames generated; playing them one by one");
                state.set_frame(0);
                state.playing = true;
            } else {
                state.say(std::string(kind == Kind::Gif ? "Wrote " : "Wrote frames ") + path);
            }
        }
    } catch (const std::exception& e) {
        state.job.reset();
        state.say(e.what(), true);
    }
}

void on_key(GLFWwindow*, int key, int, int action, int mods) {
    if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) {
        return;
    }
    if (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT) {  // steps repeat while held
        g_keys.step += key == GLFW_KEY_LEFT ? -1 : 1;
        return;
    }
    if (action != GLFW_PRESS) {
        return;
    }
    if ((mods & GLFW_MOD_CONTROL) != 0 && key != GLFW_KEY_Q && key != GLFW_KEY_S &&
        key != GLFW_KEY_O) {
        return;
    }
    if (key == GLFW_KEY_F) {
        g_keys.frame = true;
    } else if (key == GLFW_KEY_B) {
        g_keys.toggle_net = true;
    } else if (key == GLFW_KEY_C) {
        g_keys.toggle_points = true;
    } else if (key == GLFW_KEY_G) {
        g_keys.toggle_forces = true;
    } else if (key == GLFW_KEY_K) {
        g_keys.toggle_collision = true;
    } else if (key == GLFW_KEY_Q && (mods & GLFW_MOD_CONTROL) != 0) {
        g_keys.quit = true;
    } else if (key == GLFW_KEY_S && (mods & GLFW_MOD_CONTROL) != 0) {
        g_keys.save = true;
    } else if (key == GLFW_KEY_O && (mods & GLFW_MOD_CONTROL) != 0) {
        g_keys.open = true;
    } else if (key == GLFW_KEY_P) {
        g_keys.screenshot = true;
    } else if (key == GLFW_KEY_SPACE) {
        g_keys.play = true;
    } else if (key == GLFW_KEY_HOME) {
        g_keys.home = true;
    } else if (key == GLFW_KEY_END) {
        g_keys.end = true;
    }
}

// The mouse on the view: with the control points shown, a left press on a marker (not a
// point the receptacle holds) grabs that point and pulls it towards the cursor in the plane
// through it facing the camera; a paused flower settles under the pull every app frame, a
// playing one grows under it. Anywhere else the left button orbits, as before. Returns
// whether a point is held.
bool drag_points(anthesis::app::AppState& state, const anthesis::app::View& view, float x, float y,
                 bool left, bool pressed, bool over_panel) {
    using anthesis::app::Drag;
    state.hover_point = -1;
    if (state.scene) {  // a scene's flowers move whole (move_items), not point by point
        return false;
    }
    anthesis::Simulation& sim = *state.sim;
    if (state.drag) {
        Drag& drag = *state.drag;
        if (!left) {  // released: the point springs back (a paused flower settles)
            sim.set_push(std::nullopt);
            state.drag.reset();
            state.settle_frames = state.playing ? 0 : 45;
            return false;
        }
        drag.target = view.on_plane(x, y, drag.origin) + drag.grab_offset;
        sim.set_push(anthesis::Push{drag.petal, drag.point,
                                    anthesis::Vec3(drag.target.x, drag.target.y, drag.target.z)});
        if (!state.playing) {
            relax_frame(state);
            ++state.revision;
            state.geometry_dirty = true;
        }
        return true;
    }
    if (over_panel || !state.params.render.control_points || (left && !pressed)) {
        return false;
    }
    const anthesis::Flower& flower = sim.frame(state.frame);
    const auto pick = anthesis::app::pick_point(flower, state.params.petal.shape, view, x, y);
    if (!pick) {
        return false;
    }
    if (!flower.physics) {
        ImGui::BeginTooltip();
        ImGui::TextUnformatted("Dragging a point needs the physics model (Physics > Model)");
        ImGui::EndTooltip();
        return false;
    }
    state.hover_point = pick->petal * 16 + pick->point;
    ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
    if (!pressed) {
        return false;
    }
    Drag drag;
    drag.petal = pick->petal;
    drag.point = pick->point;
    drag.origin = anthesis::app::to_glm(flower.petals[static_cast<std::size_t>(pick->petal)]
                                            .patch.p[static_cast<std::size_t>(pick->point)]);
    // The cursor was up to a marker's radius off the point: keep that offset, so the
    // point does not jump when grabbed.
    drag.grab_offset = drag.origin - view.on_plane(x, y, drag.origin);
    drag.target = drag.origin;
    state.drag = drag;
    state.settle_frames = 0;
    sim.set_push(anthesis::Push{drag.petal, drag.point,
                                anthesis::Vec3(drag.target.x, drag.target.y, drag.target.z)});
    // Frames already computed ahead did not feel the pull: drop them (and let this one
    // settle under it), so the frames grown while the point is held do.
    relax_frame(state);
    ++state.revision;
    state.geometry_dirty = true;
    return true;
}

// Scene mode, Shift + left drag on the view: the press picks the flower or obstacle whose
// centre on screen is nearest the cursor (within 60 px; else what the panel selected), and
// the drag slides it on the horizontal plane through where it stood, re-simulating from
// the frame shown at every step. Returns whether something is being moved.
bool move_items(anthesis::app::AppState& state, const anthesis::app::View& view, float x, float y,
                bool left, bool pressed, bool shift, bool over_panel) {
    anthesis::app::SceneMode* scene = state.scene.get();
    if (scene == nullptr) {
        return false;
    }
    anthesis::SceneParams& params = scene->params;
    if (scene->move) {
        const anthesis::app::MoveDrag& move = *scene->move;
        const bool gone = move.obstacle ? move.index >= static_cast<int>(params.obstacles.size())
                                        : move.index >= static_cast<int>(params.flowers.size());
        if (!left || gone) {
            scene->move.reset();
            return false;
        }
        const auto hit = view.on_horizontal(x, y, move.plane_z);
        if (!hit) {
            return true;
        }
        const glm::vec2 xy = glm::vec2(*hit) + move.grab_offset;
        const auto i = static_cast<std::size_t>(move.index);
        anthesis::Vec3& at =
            move.obstacle ? params.obstacles[i].centre : params.flowers[i].placement.offset;
        // To a hundredth of a millimetre, so a saved scene reads well.
        const double x_cm = std::round(xy.x * 1000.0) / 1000.0;
        const double y_cm = std::round(xy.y * 1000.0) / 1000.0;
        if (x_cm != at.x() || y_cm != at.y()) {
            at.x() = x_cm;
            at.y() = y_cm;
            state.commit_scene();
        }
        ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeAll);
        return true;
    }
    if (over_panel || !pressed || !shift) {
        return false;
    }
    // The item nearest the cursor on screen: a flower by its box's centre or its base.
    const anthesis::SceneFrame& frame = scene->sim->frame(state.frame);
    int best = -1;
    bool best_obstacle = false;
    float best_d = 60.0f;
    auto consider = [&](const anthesis::Vec3& p, int index, bool obstacle) {
        const auto at = view.project(anthesis::app::to_glm(p));
        const float d = at ? glm::length(*at - glm::vec2(x, y)) : 1e9f;
        if (d < best_d) {
            best_d = d;
            best = index;
            best_obstacle = obstacle;
        }
    };
    for (std::size_t i = 0; i < params.flowers.size() && i < frame.flowers.size(); ++i) {
        const anthesis::Box3 box =
            anthesis::to_world(frame.flowers[i], params.flowers[i].placement).bounds();
        if (!box.isEmpty()) {
            consider(box.center(), static_cast<int>(i), false);
        }
        consider(params.flowers[i].placement.offset, static_cast<int>(i), false);
    }
    for (std::size_t o = 0; o < params.obstacles.size(); ++o) {
        consider(params.obstacles[o].centre, static_cast<int>(o), true);
    }
    if (best < 0) {  // nothing near: what the panel selected
        best_obstacle = scene->move_obstacle && scene->obstacle >= 0;
        best = best_obstacle ? scene->obstacle : scene->selected;
    }
    if (best < 0) {
        return false;  // an empty scene: the drag pans as usual
    }
    if (best_obstacle) {
        scene->obstacle = best;
        scene->move_obstacle = true;
    } else if (best != scene->selected) {
        state.select_flower(best);
    } else {
        scene->move_obstacle = false;
    }
    const auto i = static_cast<std::size_t>(best);
    const anthesis::Vec3 at =
        best_obstacle ? params.obstacles[i].centre : params.flowers[i].placement.offset;
    anthesis::app::MoveDrag move;
    move.obstacle = best_obstacle;
    move.index = best;
    move.plane_z = static_cast<float>(at.z());
    const auto hit = view.on_horizontal(x, y, move.plane_z);
    if (hit) {
        move.grab_offset =
            glm::vec2(static_cast<float>(at.x()), static_cast<float>(at.y())) - glm::vec2(*hit);
    }
    scene->move = move;
    return true;
}

#if defined(__SANITIZE_ADDRESS__)
// Under AddressSanitizer only: keeps every shared library loaded so far (GLFW's libGL, Xi,
// Xrandr..., Mesa's swrast_dri driver) mapped until the process ends. glfwTerminate and
// Mesa dlclose them, and LeakSanitizer, which runs after, no longer scans their data, so
// what only they still point to reads as leaked and under an unknown module that the
// suppressions (tests/lsan.supp) cannot name. Pinned, their memory stays reachable.
void keep_libraries_loaded_for_leak_check() {
    dl_iterate_phdr(
        [](dl_phdr_info* info, std::size_t, void*) {
            if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0') {
                // RTLD_NOLOAD: only a library already there; RTLD_NODELETE: never unmapped.
                dlopen(info->dlpi_name, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
            }
            return 0;
        },
        nullptr);
}
#else
void keep_libraries_loaded_for_leak_check() {}
#endif

// Frames the benchmark draws before it measures (the shaders compile on first use).
constexpr int kBenchmarkWarmup = 10;

// The benchmark's report on stdout: each stage's mean and worst ms, then the frame rate.
void print_benchmark(const anthesis::app::StageTotals& totals, const std::string& mode,
                     anthesis::app::AppState& state, int width, int height, double wall_ms) {
    using anthesis::app::Stage;
    std::printf("anthesis benchmark: %ld frames (after %d to warm up), %s, %dx%d, %s\n",
                totals.frames, kBenchmarkWarmup, mode.c_str(), width, height,
                state.scene ? "scene" : "one flower");
    std::printf("%-12s %10s %10s\n", "stage", "mean ms", "worst ms");
    for (std::size_t k = 0; k < anthesis::app::kStages; ++k) {
        const auto stage = static_cast<Stage>(k);
        std::printf("%-12s %10.3f %10.3f\n", anthesis::app::kStageNames[k], totals.mean(stage),
                    totals.max(stage));
    }
    std::printf("fps %.1f\n", totals.fps());
    std::printf("at frame %d of %d, %d computed, %.1f s in all\n", state.frame, state.frame_count(),
                state.computed_frames(), wall_ms / 1000.0);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App cli{"anthesis: grows a flower from bud to bloom, live"};
    anthesis::io::ModelOptions model;
    model.add_to(cli);
    std::string start_frame;
    cli.add_option("--frame", start_frame, "frame to start at: a number, or 'last' (default 0)");
    std::string scene_path;
    cli.add_option("--scene", scene_path,
                   "scene JSON file: several flowers and obstacles (--set then applies to the "
                   "scene file's keys)");
    // Hidden: the frame-rate benchmark (scripts/app-fps.sh). Draws N frames after a few to
    // warm up, playing, paused, or stepping one animation frame every app frame, prints
    // each stage's mean and worst ms and the frames per second, and exits.
    int benchmark_frames = 0;
    cli.add_option("--benchmark-frames", benchmark_frames,
                   "draw this many frames, print the time of each stage and exit")
        ->check(CLI::Range(1, 1000000))
        ->group("");
    std::string benchmark_mode = "play";
    cli.add_option("--benchmark-mode", benchmark_mode,
                   "play (the animation at its pace), paused, or step (a new frame every frame)")
        ->check(CLI::IsMember({"play", "paused", "step"}))
        ->group("");
    // Hidden: the determinism check (tests/determinism.sh). Computes the flower or scene the
    // app set up, as the window would show it, up to FRAME (a number or 'last'), prints its
    // state hash as anthesis-render --hash does and exits, without opening a window.
    std::string print_hash_frame;
    cli.add_option("--print-hash", print_hash_frame,
                   "compute up to FRAME, print its state hash and exit (no window)")
        ->group("");
    if (auto status = anthesis::io::parse_command_line(cli, argc, argv, "anthesis")) {
        return *status;
    }

    // With a scene, --set is the scene's; the preset (if any) is only the flower the app
    // falls back on when the scene cannot be read.
    anthesis::io::ModelOptions flower_model = model;
    if (!scene_path.empty()) {
        flower_model.overrides.clear();
    }
    const std::optional<anthesis::Parameters> loaded = flower_model.load("anthesis");
    if (!loaded) {
        return 2;
    }
    anthesis::app::AppState state(*loaded);
    state.preset_path = model.preset_path;
    if (!model.preset_path.empty()) {
        if (const std::string unlisted = state.recent.add(model.preset_path); !unlisted.empty()) {
            state.say(unlisted, true);
        }
    }
    if (!scene_path.empty()) {
        // A scene that cannot be read is reported in the panel; the flower stays.
        anthesis::app::open_scene(state, scene_path, model.overrides);
        if (!state.scene) {
            std::fprintf(stderr, "anthesis: %s\n", state.message.c_str());
        }
    }
    if (!start_frame.empty()) {
        std::string error;
        const int frame = anthesis::io::parse_frame(start_frame, state.frame_count(), error);
        if (!error.empty()) {
            std::fprintf(stderr, "anthesis: %s\n", error.c_str());
            return 2;
        }
        state.set_frame(frame);
    }
    state.options = anthesis::render::options_from(state.params.render);
    if (!print_hash_frame.empty()) {
        if (!scene_path.empty() && !state.scene) {
            return 2;  // the scene was refused (said above): no hash of the fallback flower
        }
        std::string error;
        const int k = anthesis::io::parse_frame(print_hash_frame, state.frame_count(), error);
        if (!error.empty()) {
            std::fprintf(stderr, "anthesis: --print-hash: %s\n", error.c_str());
            return 2;
        }
        const int computed =
            state.scene ? state.scene->sim->frame(k).frame : state.sim->frame(k).frame;
        if (computed != k) {
            std::fprintf(stderr, "anthesis: %s\n", state.sim_error().c_str());
            return 1;
        }
        const std::uint64_t hash = state.scene ? anthesis::state_hash(state.scene->sim->frame(k))
                                               : anthesis::state_hash(state.sim->frame(k));
        std::printf("%s\n", anthesis::state_hash_line(k, hash).c_str());
        return 0;
    }

    glfwSetErrorCallback(on_glfw_error);
    if (glfwInit() == GLFW_FALSE) {
        std::fprintf(stderr,
                     "anthesis: no display to open a window on (%s); for pictures without a "
                     "display use anthesis-render, e.g. anthesis-render --png petal.png\n",
                     g_glfw_error.empty() ? "GLFW cannot start" : g_glfw_error.c_str());
        return 2;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    // The window single-sampled: the view is multisampled on its own (ViewTarget).
    glfwWindowHint(GLFW_SAMPLES, 0);
    std::string title = "Anthesis - " + (model.preset_path.empty() ? std::string("default preset")
                                                                   : model.preset_path);
    GLFWwindow* window = glfwCreateWindow(1280, 800, title.c_str(), nullptr, nullptr);
    if (window == nullptr) {
        std::fprintf(stderr, "anthesis: cannot open an OpenGL 3.3 core window (%s)\n",
                     g_glfw_error.c_str());
        glfwTerminate();
        return 1;
    }
    glfwMakeContextCurrent(window);
    keep_libraries_loaded_for_leak_check();  // the GL driver is loaded by now
    glfwSwapInterval(1);
    // Our callbacks first: the ImGui backend chains to them.
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetDropCallback(window, on_drop);

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    // The panel layout persists between runs, written by save_layout through atomic_file
    // (ImGui's own saving writes imgui.ini in place: a full disk would leave half of it).
    const std::string ini_path = (anthesis::app::config_dir() / "imgui.ini").string();
    ImGui::GetIO().IniFilename = nullptr;
    try {
        const std::string ini = anthesis::io::read_file(ini_path);
        ImGui::LoadIniSettingsFromMemory(ini.data(), ini.size());
    } catch (const anthesis::io::IoError&) {
        // no layout saved yet: ImGui's defaults
    }
    std::string layout_error;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");

    anthesis::render::Renderer renderer;
    anthesis::render::ImageTarget target;
    anthesis::app::ViewTarget view_target;
    try {
        renderer.init();
    } catch (const anthesis::render::RenderError& e) {
        std::fprintf(stderr, "anthesis: %s\n", e.what());
        return 1;
    }

    state.camera = state.default_camera();
    state.camera_reset_requested = false;

    double last_x = 0, last_y = 0;
    glfwGetCursorPos(window, &last_x, &last_y);
    bool left_was_down = false;
    auto last_frame = Clock::now();
    // The frame-time read-out: where this app frame's time went (frame_stats.hpp).
    using anthesis::app::at;
    using anthesis::app::Stage;
    anthesis::app::StageTimes times{};
    auto frame_start = Clock::now();
    state.cost_from = state.computed_frames();  // what was computed before the first frame
    // The benchmark: warm-up frames, then those measured.
    int benchmark_frame = 0;
    anthesis::app::StageTotals benchmark;
    const auto benchmark_clock = Clock::now();
    if (benchmark_frames > 0) {
        state.playing = benchmark_mode == "play";
    }

    while (glfwWindowShouldClose(window) == GLFW_FALSE) {
        if (benchmark_frames > 0 && benchmark_mode == "step") {
            state.set_frame(state.frame + 1 < state.frame_count() ? state.frame + 1 : 0);
        }
        glfwPollEvents();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();

        const ImGuiIO& io = ImGui::GetIO();
        double x = 0, y = 0;
        glfwGetCursorPos(window, &x, &y);
        const float dx = static_cast<float>(x - last_x), dy = static_cast<float>(y - last_y);
        last_x = x;
        last_y = y;
        int fb_width = 0, fb_height = 0;
        glfwGetFramebufferSize(window, &fb_width, &fb_height);
        int win_width = 0, win_height = 0;
        glfwGetWindowSize(window, &win_width, &win_height);
        const bool left_down = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
        const bool left_pressed = left_down && !left_was_down;
        left_was_down = left_down;
        const anthesis::app::View view{state.camera, static_cast<float>(std::max(win_width, 1)),
                                       static_cast<float>(std::max(win_height, 1))};
        const bool shift_down = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                                glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
        const bool dragging = drag_points(state, view, static_cast<float>(x), static_cast<float>(y),
                                          left_down, left_pressed, io.WantCaptureMouse) ||
                              move_items(state, view, static_cast<float>(x), static_cast<float>(y),
                                         left_down, left_pressed, shift_down, io.WantCaptureMouse);
        if (!state.drag && state.settle_frames > 0 &&
            !state.scene) {  // released: let it spring back
            if (state.playing) {
                state.settle_frames = 0;
            } else {
                --state.settle_frames;
                relax_frame(state);
                ++state.revision;
                state.geometry_dirty = true;
            }
        }
        if (!io.WantCaptureMouse && !dragging) {
            const bool left = left_down;
            const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
            if (right || (left && shift_down)) {
                state.camera.pan(dx, dy, static_cast<float>(fb_height));
            } else if (left) {
                state.camera.orbit(dx, dy);
            }
            if (g_scroll != 0.0) {
                state.camera.zoom(static_cast<float>(g_scroll));
            }
        }
        g_scroll = 0.0;
        if (g_keys.toggle_net) {
            state.params.render.control_net = !state.params.render.control_net;
            state.options.control_net = state.params.render.control_net;
        }
        if (g_keys.toggle_points) {
            state.params.render.control_points = !state.params.render.control_points;
            state.options.control_points = state.params.render.control_points;
        }
        if (g_keys.toggle_forces) {
            state.options.forces = !state.options.forces;
        }
        if (g_keys.toggle_collision) {  // K: as the checkbox does, re-simulating from here
            if (state.scene) {          // the scene's switch, for every flower
                state.scene->params.collision = !state.scene->params.collision;
                state.commit_scene();
            } else {
                state.params.collision.enabled = !state.params.collision.enabled;
                state.commit();
            }
        }
        if (g_keys.frame) {
            state.frame_requested = true;
        }
        if (g_keys.play) {
            state.playing = !state.playing;
        }
        state.set_frame(state.frame + g_keys.step);
        if (g_keys.home) {
            state.set_frame(0);
        }
        if (g_keys.end) {
            state.set_frame(state.frame_count() - 1);
        }
        if (g_keys.save) {
            state.save_requested = true;
        }
        if (g_keys.open) {
            state.open_dialog = true;
        }
        if (g_keys.screenshot) {
            state.screenshot_requested = true;
        }
        if (g_keys.quit) {  // Ctrl+Q: the flag itself is cleared with the others below
            glfwSetWindowShouldClose(window, GLFW_TRUE);
        }
        g_keys = KeyEvents{};
        if (!g_dropped.empty()) {
            anthesis::app::open_dropped(state, g_dropped);
            g_dropped.clear();
        }
        const auto now = Clock::now();
        state.advance(std::chrono::duration<double>(now - last_frame).count());
        last_frame = now;

        anthesis::app::draw_panel(state);
        anthesis::app::draw_dialogs(state);
        if (state.save_requested) {
            state.save_requested = false;
            if (state.scene) {  // a scene saves the scene
                if (state.scene->path.empty()) {
                    state.save_scene_dialog = true;
                } else {
                    anthesis::app::save_scene_to(state, state.scene->path);
                }
            } else if (state.preset_path.empty()) {
                state.save_dialog = true;  // the default has no file: ask for a name
            } else {
                anthesis::app::save_preset_to(state, state.preset_path);
            }
        }
        bool view_changed = false;  // something new uploaded: the view is rendered again
        if (state.job) {
            step_job(state, renderer, target, state.default_camera());
            view_changed = true;  // an export uploads its own frames
        }
        if (state.render_requested) {
            state.render_requested = false;
            start_render(state);
        }
        if (std::string error; state.povray.finished(error)) {
            if (error.empty()) {
                show_render(state);
            } else {
                state.say(error, true);
            }
        }
        // Centre the petal in the part of the window right of the panel.
        state.camera.lens_shift_x =
            fb_width > 0 ? std::min(state.panel_width, 0.5f * fb_width) / fb_width : 0.0f;

        at(times, Stage::Tessellate) = 0.0;
        at(times, Stage::Upload) = 0.0;
        if (state.obstacles_dirty) {  // a scene's obstacles and ground; none for one flower
            const auto t0 = Clock::now();
            renderer.set_obstacles(state.scene ? state.scene->params.obstacles
                                               : std::vector<anthesis::Obstacle>{});
            renderer.set_ground(state.scene ? state.scene->params.ground : anthesis::Ground{});
            state.obstacles_dirty = false;
            at(times, Stage::Upload) += ms_since(t0);
            view_changed = true;
        }
        if (state.geometry_dirty) {
            // The frame computed first (simulate), so the clock times only the geometry: a
            // scene's flowers merged and the forward differencing.
            if (state.scene) {
                state.scene->sim->frame(state.frame);
            } else {
                state.sim->frame(state.frame);
            }
            const auto t0 = Clock::now();
            const anthesis::Flower& flower = state.shown();
            const anthesis::FlowerMesh mesh =
                anthesis::tessellate(flower, state.params.render.tessellation);
            state.tessellate_ms = ms_since(t0);
            at(times, Stage::Tessellate) = state.tessellate_ms;
            state.vertex_count = mesh.vertex_count();
            state.triangle_count = mesh.indices.size() / 3;
            const auto t1 = Clock::now();
            renderer.set_flower(flower, mesh, forces_at(state, state.frame));
            at(times, Stage::Upload) += ms_since(t1);
            state.geometry_dirty = false;
            view_changed = true;
        }
        for (std::size_t k = 0; k < anthesis::render::kForceKinds; ++k) {
            const auto kind = static_cast<anthesis::render::ForceKind>(k);
            state.force_max[k] = renderer.largest_force(kind);
            state.force_cm_per_dyn[k] = renderer.arrow_cm_per_dyn(kind, state.options);
        }
        // Colliding points are red only while detection is on: a frame simulated without it
        // may carry the flags of the frame before.
        state.options.collisions = state.show_colliding && state.detecting();
        // The obstacle selected in the Scene section (what a Shift+drag moves) is lighter.
        state.options.highlight_obstacle =
            state.scene && state.scene->move_obstacle ? state.scene->obstacle : -1;
        if (state.drag) {  // the held point, red, with a line to where it is pulled
            state.options.highlight_point = state.drag->petal * 16 + state.drag->point;
            state.options.highlight_colour = glm::vec3(1.0f, 0.25f, 0.25f);
            state.options.show_drag_target = true;
            state.options.drag_target = state.drag->target;
        } else {  // the point a press would grab, white
            state.options.highlight_point = state.hover_point;
            state.options.highlight_colour = glm::vec3(1.0f, 1.0f, 1.0f);
            state.options.show_drag_target = false;
        }
        {  // the title names the preset and carries the stretch read-out
            std::string next =
                "Anthesis - " +
                (state.preset_path.empty() ? std::string("default preset") : state.preset_path);
            if (state.scene) {
                next = "Anthesis - scene " +
                       (state.scene->path.empty() ? std::string("(unsaved)") : state.scene->path) +
                       " - " + anthesis::app::counted(state.scene->params.flowers.size(), "flower");
            }
            const anthesis::Flower& shown = state.edited();
            if (!state.sim_error().empty()) {
                next += " - the simulation diverged";
            } else if (state.scene) {
                // Strain is each flower's own (a scaled flower's springs scale with it).
                double strain = 0.0;
                for (const anthesis::Flower& f : state.scene->sim->frame(state.frame).flowers) {
                    strain = f.physics ? std::max(strain, f.max_strain()) : strain;
                }
                char text[64];
                std::snprintf(text, sizeof text, " - largest spring strain %.1f %%",
                              100.0 * strain);
                next += text;
            } else if (shown.physics) {
                next += " - " + anthesis::app::strain_text(shown, state.params.physics);
            }
            if (next != title) {
                title = next;
                glfwSetWindowTitle(window, title.c_str());
            }
        }
        if (state.camera_reset_requested) {
            state.camera = state.default_camera();
            state.camera_reset_requested = false;
        }
        if (state.frame_requested) {  // the frame shown, with any obstacles
            state.camera.frame(renderer.bounds());
            state.frame_requested = false;
        }

        // The frames computed this app frame, anywhere above (the panel, a drag, the view).
        state.take_cost(at(times, Stage::Simulate), at(times, Stage::Avoid));

        ImGui::Render();
        if (ImGui::GetIO().WantSaveIniSettings) {
            save_layout(state, ini_path, layout_error);
        }
        // Draw: the GL calls of the view and the panel until glFinish returns, as llvmpipe
        // (and any driver) does the work only when the commands are flushed.
        const auto draw_start = Clock::now();
        view_target.draw(renderer, state.camera, fb_width, fb_height, state.options, view_changed);
        if (state.screenshot_requested) {  // the view as it is, without the panel
            state.screenshot_requested = false;
            char name[96];
            const std::time_t now_t = std::time(nullptr);
            std::strftime(name, sizeof name, "anthesis-%Y%m%d-%H%M%S", std::localtime(&now_t));
            const std::string path =
                std::string(name) + "-frame" + std::to_string(state.frame) + ".png";
            try {
                anthesis::io::write_png(
                    path, anthesis::render::ImageTarget::read_back(fb_width, fb_height));
                state.say("Screenshot saved to " + path);
            } catch (const anthesis::io::IoError& e) {
                state.say(e.what(), true);
            }
        }
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        glFinish();
        at(times, Stage::Draw) = ms_since(draw_start);
        const auto swap_start = Clock::now();
        glfwSwapBuffers(window);
        at(times, Stage::Swap) = ms_since(swap_start);

        const auto frame_end = Clock::now();
        at(times, Stage::Frame) =
            std::chrono::duration<double, std::milli>(frame_end - frame_start).count();
        frame_start = frame_end;
        double staged = 0.0;
        for (Stage s : {Stage::Simulate, Stage::Avoid, Stage::Tessellate, Stage::Upload,
                        Stage::Draw, Stage::Swap}) {
            staged += at(times, s);
        }
        at(times, Stage::Other) = std::max(0.0, at(times, Stage::Frame) - staged);
        state.stages.add(times);
        state.stage_means = state.stages.totals();

        if (benchmark_frames > 0) {
            if (++benchmark_frame > kBenchmarkWarmup) {
                benchmark.add(times);
            }
            if (benchmark.frames >= benchmark_frames) {
                print_benchmark(benchmark, benchmark_mode, state, fb_width, fb_height,
                                ms_since(benchmark_clock));
                glfwSetWindowShouldClose(window, GLFW_TRUE);
            }
        }
    }

    state.job.reset();
    state.povray.cancel();
    if (state.render_texture != 0) {
        glDeleteTextures(1, &state.render_texture);
    }
    view_target.release();
    renderer.shutdown();
    save_layout(state, ini_path, layout_error);
    if (!layout_error.empty()) {
        std::fprintf(stderr, "anthesis: %s\n", layout_error.c_str());
    }
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return 0;
}
