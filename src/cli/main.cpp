// anthesis-render: the headless front end. Same model options as the app, plus outputs.
#include "anthesis/anthesis.hpp"
#include "cli/offscreen.hpp"
#include "io/atomic_file.hpp"
#include "io/command_line.hpp"
#include "io/exporters.hpp"
#include "io/frame_pattern.hpp"
#include "io/gif_writer.hpp"
#include "render/view_setup.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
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
    std::string png_path, obj_path, state_path, gif_path, pov_path, size_text, frames_text;
    std::string single_frame;
    app.add_option("--png", png_path,
                   "write rendered frames as PNG (PATTERN, e.g. out/f_%04d.png)");
    app.add_option("--size", size_text, "image size WxH (default 960x720)");
    app.add_option("--obj", obj_path, "write the tessellated petals as Wavefront OBJ (PATTERN)");
    bool obj_seeds = false;
    app.add_flag("--obj-seeds", obj_seeds, "also write the seeds into the OBJ, as small spheres");
    app.add_option("--state", state_path, "write each frame's state file, JSON (PATTERN)");
    app.add_option("--gif", gif_path, "write the frames as one animated GIF (FILE)");
    app.add_option("--pov", pov_path,
                   "write a POV-Ray 3.7 scene per frame (PATTERN), framed for --size");
    std::string view_text;
    app.add_option("--view", view_text,
                   "camera direction YAW,PITCH in degrees (default 55,32; 0,0 looks along -x "
                   "from the side, 0,90 from above)");
    auto* frames_opt = app.add_option("--frames", frames_text, "frame range A:B (inclusive)");
    app.add_option("--frame", single_frame, "one frame: a number, or 'last' (default 0, the bud)")
        ->excludes(frames_opt);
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
        pov_path.empty()) {
        return fail("nothing to write: give --png, --gif, --pov, --obj or --state (see --help)");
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
    const std::optional<anthesis::Parameters> loaded = model.load("anthesis-render");
    if (!loaded) {
        return 2;
    }
    const anthesis::Parameters& params = *loaded;

    int first = 0, last = 0;
    if (!frames_text.empty()) {
        const std::string error = parse_frames(frames_text, first, last);
        if (!error.empty()) {
            return fail(error);
        }
    } else if (!single_frame.empty()) {
        std::string error;
        first = last = anthesis::io::parse_frame(single_frame, params.animation.frames, error);
        if (!error.empty()) {
            return fail(error);
        }
    }
    if (last >= params.animation.frames) {
        return fail("frame " + std::to_string(last) + " is past the animation's last frame " +
                    std::to_string(params.animation.frames - 1) +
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

    anthesis::Simulation sim(params);
    anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    if (!view_text.empty()) {
        camera.yaw_deg = yaw;
        camera.pitch_deg = pitch;
    }
    anthesis::render::RenderOptions options = anthesis::render::options_from(params.render);
    options.collisions = params.collision.enabled;  // colliding control points in red
    try {
        std::unique_ptr<anthesis::render::OffscreenContext> context;
        if (!png_path.empty() || !gif_path.empty()) {
            context = std::make_unique<anthesis::render::OffscreenContext>();
        }
        std::unique_ptr<anthesis::io::GifWriter> gif;
        if (!gif_path.empty()) {
            gif = std::make_unique<anthesis::io::GifWriter>(gif_path, size.width, size.height,
                                                            params.animation.interval);
        }
        const bool progress = several && is_terminal();
        for (int frame = first; frame <= last; ++frame) {
            if (g_interrupted != 0) {
                std::fprintf(stderr,
                             "%santhesis-render: cancelled at frame %d; no partial file left\n",
                             progress ? "\n" : "", frame);
                return 130;
            }
            const anthesis::Flower& flower = sim.frame(frame);
            if (flower.frame != frame) {  // the physics diverged before it
                std::fprintf(stderr, "%santhesis-render: %s; frames before %d were written\n",
                             progress ? "\n" : "", sim.error().c_str(), frame);
                return 1;
            }
            const anthesis::FlowerMesh mesh =
                anthesis::tessellate(flower, params.render.tessellation);
            if (context) {
                context->renderer().set_flower(flower, mesh);
                const anthesis::io::Image image =
                    context->render(camera, options, size.width, size.height);
                if (!png_path.empty()) {
                    anthesis::io::write_png(anthesis::io::frame_path(png_path, frame), image);
                }
                if (gif) {
                    gif->add(image);
                }
            }
            if (!obj_path.empty()) {
                anthesis::io::write_obj(anthesis::io::frame_path(obj_path, frame), flower, mesh,
                                        obj_seeds);
            }
            if (!state_path.empty()) {
                anthesis::io::write_state(anthesis::io::frame_path(state_path, frame), flower);
            }
            if (!pov_path.empty()) {
                anthesis::io::write_pov(
                    anthesis::io::frame_path(pov_path, frame), flower,
                    anthesis::render::pov_camera(camera, size.width, size.height),
                    anthesis::render::pov_colours(options));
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
    } catch (const anthesis::io::IoError& e) {
        return fail(e.what());
    } catch (const anthesis::render::RenderError& e) {
        std::fprintf(stderr, "anthesis-render: rendering failed: %s\n", e.what());
        return 1;
    }
    return 0;
}
