// Everything the app's window shows and edits, as one struct the panel functions take.
#pragma once

#include "anthesis/anthesis.hpp"
#include "app/drag.hpp"
#include "app/frame_stats.hpp"
#include "app/povray_render.hpp"
#include "app/settings.hpp"
#include "io/gif_writer.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"
#include "render/view_setup.hpp"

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

// "1 flower", "3 flowers".
inline std::string counted(std::size_t n, const char* noun) {
    return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

// Moving a flower or an obstacle of a scene with the mouse (Shift + left drag): it slides
// on the horizontal plane through where it stood when grabbed.
struct MoveDrag {
    bool obstacle = false;        // an obstacle (else a flower)
    int index = 0;                // which
    float plane_z = 0.0f;         // the horizontal plane the cursor's ray meets
    glm::vec2 grab_offset{0.0f};  // from that point to the item's x, y
};

// Scene mode (--scene, or "Make a scene of this flower"): several flowers and obstacles
// simulated together by SceneSimulation. The per-flower sections of the panel edit the
// selected flower.
struct SceneMode {
    SceneParams params;
    std::unique_ptr<SceneSimulation> sim;
    std::string path;            // the scene file; empty: not saved yet
    int selected = -1;           // the flower the per-flower sections edit; −1: none
    int obstacle = -1;           // the obstacle selected in the panel; −1: none
    bool move_obstacle = false;  // what a Shift + left drag moves when not over another item
    std::optional<MoveDrag> move;
    GardenParams garden;
    // The frame shown, all flowers in scene coordinates (merged), kept until the frame
    // or the scene changes.
    Flower shown;
    int shown_frame = -1;
    std::uint64_t shown_revision = 0;
    Flower job_flower;  // a frame merged for an export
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
    double tessellate_ms = 0.0;  // the last re-tessellation on the CPU
    // Where the frame time goes (frame_stats.hpp): the last app frames, and their mean and
    // worst as the panel shows them.
    RecentStages stages;
    StageTotals stage_means;
    // Frames from cost_from on were computed during this app frame: their Flower::cost is
    // this app frame's simulate and GA time. Whatever drops frames lowers it.
    int cost_from = 0;
    double relax_ms = 0.0;  // a dragged or released point settling this app frame
    std::size_t vertex_count = 0;
    std::size_t triangle_count = 0;

    // Scene mode; null: one flower (the single-flower app, as it always was).
    std::unique_ptr<SceneMode> scene;
    bool obstacles_dirty = true;  // upload the scene's obstacles and ground before drawing
    bool open_scene_dialog = false, save_scene_dialog = false, add_flower_dialog = false;

    explicit AppState(const Parameters& p)
        : params(p), defaults(p), sim(std::make_unique<Simulation>(p)) {}

    // ---- what the timeline and the view read, in either mode ----------------------------
    int frame_count() const { return scene ? scene->sim->frame_count() : sim->frame_count(); }
    double time_of(int k) const { return scene ? scene->sim->time_of(k) : sim->time_of(k); }
    int computed_frames() const {
        return scene ? scene->sim->computed_frames() : sim->computed_frames();
    }
    const std::string& sim_error() const { return scene ? scene->sim->error() : sim->error(); }

    // Frame k as drawn: the flower, or every flower of the scene in scene coordinates.
    const Flower& shown_at(int k) {
        if (!scene) {
            return sim->frame(k);
        }
        scene->job_flower = merged(scene->params, scene->sim->frame(k));
        return scene->job_flower;
    }
    const Flower& shown() {
        if (!scene) {
            return sim->frame(frame);
        }
        if (scene->shown_frame != frame || scene->shown_revision != revision) {
            scene->shown = merged(scene->params, scene->sim->frame(frame));
            scene->shown_frame = frame;
            scene->shown_revision = revision;
        }
        return scene->shown;
    }
    // The flower the per-flower sections show and edit, in its own frame: the one flower,
    // or the selected flower of the scene (an empty flower when there is none).
    const Flower& edited() {
        static const Flower none;
        if (!scene) {
            return sim->frame(frame);
        }
        const SceneFrame& f = scene->sim->frame(frame);
        const auto i = static_cast<std::size_t>(scene->selected);
        return scene->selected >= 0 && i < f.flowers.size() ? f.flowers[i] : none;
    }
    const FlowerGrowth& edited_growth() const {
        return scene && scene->selected >= 0
                   ? scene->sim->growth(static_cast<std::size_t>(scene->selected))
                   : sim->growth();
    }
    // Whether collision detection runs for what is shown (the scene's switch or a flower's).
    bool detecting() const {
        if (!scene) {
            return params.collision.enabled;
        }
        bool any = scene->params.collision;
        for (const SceneFlower& f : scene->params.flowers) {
            any = any || f.params.collision.enabled;
        }
        return any;
    }
    render::Camera default_camera() {
        return scene ? render::default_camera(scene->params) : render::default_camera(*sim);
    }

    // ---- the cost of simulating, for the frame-time read-out ----------------------------
    // Frames were dropped (an edit, a new flower or scene): those computed again from now
    // on are this app frame's.
    void frames_dropped() { cost_from = std::min(cost_from, computed_frames()); }
    // The simulate and GA ms of the frames computed since the last call (in a scene, summed
    // over its flowers), and any settling under a drag; frames played back cost nothing.
    void take_cost(double& simulate_ms, double& avoid_ms) {
        simulate_ms = relax_ms;
        avoid_ms = 0.0;
        relax_ms = 0.0;
        const int n = computed_frames();
        for (int k = std::max(cost_from, 0); k < n; ++k) {
            if (scene) {
                for (const Flower& f : scene->sim->frame(k).flowers) {
                    simulate_ms += f.cost.simulate_ms;
                    avoid_ms += f.cost.avoid_ms;
                }
            } else {
                const Flower& f = sim->frame(k);
                simulate_ms += f.cost.simulate_ms;
                avoid_ms += f.cost.avoid_ms;
            }
        }
        cost_from = n;
    }

    // ---- scenes ------------------------------------------------------------------------
    // Enters scene mode with a scene (from a file, or made here), at frame 0 of its own.
    void enter_scene(SceneParams p, const std::string& path) {
        drag.reset();
        settle_frames = 0;
        auto next = std::make_unique<SceneMode>();
        next->params = std::move(p);
        next->sim = std::make_unique<SceneSimulation>(next->params);
        next->path = path;
        if (scene) {
            next->garden = scene->garden;
        }
        scene = std::move(next);
        select_flower(scene->params.flowers.empty() ? -1 : 0);
        frame = std::clamp(frame, 0, frame_count() - 1);
        playing = false;
        ++revision;
        geometry_dirty = true;
        obstacles_dirty = true;
        camera_reset_requested = true;
        frames_dropped();
    }
    // The scene made of the one flower as it is now: where it stands, its timeline.
    SceneParams scene_of_flower() const {
        SceneParams s;
        s.frames = params.animation.frames;
        s.interval = params.animation.interval;
        s.history = params.animation.history;
        SceneFlower f;
        f.params = params;
        f.preset = preset_path.empty() ? "default" : preset_path;
        s.flowers.push_back(f);
        return s;
    }
    // The per-flower sections now edit flower i of the scene (−1: none).
    void select_flower(int i) {
        scene->selected = i;
        if (i < 0 || static_cast<std::size_t>(i) >= scene->params.flowers.size()) {
            scene->selected = -1;
            params.animation.frames = scene->params.frames;
            params.animation.interval = scene->params.interval;
            params.animation.history = scene->params.history;
            return;
        }
        // What the view shows (net, points, tessellation) stays as it is across flowers.
        const RenderParams view = params.render;
        params = scene->params.flowers[static_cast<std::size_t>(i)].params;
        params.render = view;
        params.animation.frames = scene->params.frames;
        params.animation.interval = scene->params.interval;
        params.animation.history = scene->params.history;
        defaults = params;
        scene->move_obstacle = false;
    }
    // Hands an edited scene (placements, obstacles, flowers, switches) to the simulation,
    // effective from the current frame.
    void commit_scene() {
        if (scene->selected >= static_cast<int>(scene->params.flowers.size())) {
            select_flower(static_cast<int>(scene->params.flowers.size()) - 1);
        }
        if (scene->obstacle >= static_cast<int>(scene->params.obstacles.size())) {
            scene->obstacle = static_cast<int>(scene->params.obstacles.size()) - 1;
        }
        scene->sim->update(scene->params, frame);
        frames_dropped();
        frame = std::clamp(frame, 0, frame_count() - 1);
        ++revision;
        geometry_dirty = true;
        obstacles_dirty = true;
    }

    // Replaces everything with a loaded preset (leaving scene mode).
    void load(const Parameters& p, const std::string& path) {
        drag.reset();
        settle_frames = 0;
        if (scene) {
            scene.reset();
            obstacles_dirty = true;
        }
        params = p;
        defaults = p;
        sim = std::make_unique<Simulation>(p);
        frame = 0;
        playing = false;
        preset_path = path;
        ++revision;
        geometry_dirty = true;
        camera_reset_requested = true;
        frames_dropped();
    }

    // Hands the edited parameters to the simulation, effective from the current frame.
    void commit() {
        if (scene) {  // the edits are the selected flower's, the timeline the scene's
            scene->params.frames = params.animation.frames;
            scene->params.interval = params.animation.interval;
            scene->params.history = params.animation.history;
            if (scene->selected >= 0) {
                scene->params.flowers[static_cast<std::size_t>(scene->selected)].params = params;
            }
            commit_scene();
            return;
        }
        sim->update(params, frame);
        frames_dropped();
        frame = std::clamp(frame, 0, sim->frame_count() - 1);
        ++revision;
        geometry_dirty = true;
    }

    void set_frame(int k) {
        k = std::clamp(k, 0, frame_count() - 1);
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
            if (frame + 1 < frame_count()) {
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
