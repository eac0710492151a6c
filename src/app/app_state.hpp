// Everything the app's window shows and edits, as one struct the panel functions take.
#pragma once

#include "anthesis/anthesis.hpp"
#include "app/drag.hpp"
#include "app/povray_render.hpp"
#include "app/settings.hpp"
#include "io/gif_writer.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace anthesis::app {

// A long piece of work done a frame at a time, so the window stays live: it shows its
// progress and can be cancelled.
struct Job {
    enum class Kind { GenerateFrames, Gif, PngSequence };
    Kind kind = Kind::GenerateFrames;
    std::string path;  // the GIF file, or the PNG pattern
    int next = 0;      // the next frame to do
    int last = 0;
    int width = 640, height = 480;
    std::unique_ptr<io::GifWriter> gif;
};

struct AppState {
    Parameters params;    // what the panel edits live; the simulation follows it
    Parameters defaults;  // the preset the app started from, for "Reset"
    std::unique_ptr<Simulation> sim;
    render::RenderOptions options;
    render::Camera camera;

    // The timeline.
    int frame = 0;
    bool playing = false;
    bool loop = true;
    double play_clock = 0.0;  // wall seconds since the last frame advance

    bool geometry_dirty = true;           // re-tessellate and upload before the next draw
    bool frame_requested = false;         // F: fit the current frame
    bool camera_reset_requested = false;  // a new flower: frame its whole animation
    float panel_width = 0.0f;             // pixels the panel covers at the window's left
    int curve_channel = 0;                // which petal channel the growth curves show

    // Files: the preset being edited (empty: the built-in default), recent ones, the path
    // typed in the open/save dialogs, and the last message (an error is shown in red).
    std::string preset_path;
    RecentFiles recent{config_dir() / "recent.txt"};
    std::string path_input;
    std::string message;
    bool message_is_error = false;
    bool open_dialog = false, save_dialog = false;  // requested this frame
    bool save_requested = false, screenshot_requested = false;

    // Exports.
    std::string gif_path = "anthesis.gif";
    std::string png_pattern = "frames/f_%04d.png";
    int export_width = 640, export_height = 480;
    std::unique_ptr<Job> job;

    // Render: POV-Ray on the current frame, and the image it made, shown in a window.
    bool render_requested = false;
    PovrayRender povray;
    unsigned render_texture = 0;
    int render_width = 0, render_height = 0;
    bool show_render = false;
    std::string render_path;

    void say(const std::string& text, bool error = false) {
        message = text;
        message_is_error = error;
    }

    // Dragging a control point: the one held, the one under the cursor (petal × 16 + point,
    // or −1), and how many more app frames a paused flower settles after the release.
    std::optional<Drag> drag;
    int hover_point = -1;
    int settle_frames = 0;

    // The force arrows of the frame shown: the largest force of each kind (dyn) and the
    // arrow length per dyn (cm), as the renderer fitted them.
    std::array<double, render::kForceKinds> force_max{};
    std::array<double, render::kForceKinds> force_cm_per_dyn{};

    // Collision avoidance (THESIS.md ch. 7): the petal whose GA run the panel plots (−1:
    // the first that ran), and the exact checker's intersecting petal pairs for one frame,
    // kept until the frame or the frames change (revision counts every change).
    int ga_petal = -1;
    bool show_colliding = true;  // colliding control points drawn red (with detection on)
    std::uint64_t revision = 0;
    int exact_frame = -1;
    std::uint64_t exact_revision = 0;
    std::vector<std::pair<int, int>> exact_pairs;
    double exact_ms = 0.0;

    // Read-outs.
    double frame_ms = 0.0;       // whole frame, averaged
    double tessellate_ms = 0.0;  // the last re-tessellation on the CPU
    std::size_t vertex_count = 0;
    std::size_t triangle_count = 0;

    explicit AppState(const Parameters& p)
        : params(p), defaults(p), sim(std::make_unique<Simulation>(p)) {}

    // Replaces everything with a loaded preset.
    void load(const Parameters& p, const std::string& path) {
        drag.reset();
        settle_frames = 0;
        params = p;
        defaults = p;
        sim = std::make_unique<Simulation>(p);
        frame = 0;
        playing = false;
        preset_path = path;
        ++revision;
        geometry_dirty = true;
        camera_reset_requested = true;
    }

    // Hands the edited parameters to the simulation, effective from the current frame.
    void commit() {
        sim->update(params, frame);
        frame = std::clamp(frame, 0, sim->frame_count() - 1);
        ++revision;
        geometry_dirty = true;
    }

    void set_frame(int k) {
        k = std::clamp(k, 0, sim->frame_count() - 1);
        if (k != frame) {
            frame = k;
            geometry_dirty = true;
        }
    }

    // Advances the animation by wall time: one frame per animation interval.
    void advance(double wall_seconds) {
        if (!playing) {
            play_clock = 0.0;
            return;
        }
        play_clock += wall_seconds;
        const double interval = params.animation.interval;
        while (play_clock >= interval) {
            play_clock -= interval;
            if (frame + 1 < sim->frame_count()) {
                set_frame(frame + 1);
            } else if (loop) {
                set_frame(0);
            } else {
                playing = false;
                play_clock = 0.0;
                break;
            }
        }
    }
};

}  // namespace anthesis::app
