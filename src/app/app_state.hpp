// Everything the app's window shows and edits, as one struct the panel functions take.
//
// The document (a preset is the scene of its one flower) lives in the Editor with its undo
// history; its simulation runs on the Editor's worker thread. The window keeps a working
// copy the panel edits in place (`doc`, and `params`, the selected flower's parameters),
// hands each edit to the Editor with commit(), and draws the newest frame the worker has
// published at or before the frame the timeline shows.
#pragma once

#include "anthesis/anthesis.hpp"
#include "app/drag.hpp"
#include "app/editor.hpp"
#include "app/frame_stats.hpp"
#include "app/povray_render.hpp"
#include "app/recovery.hpp"
#include "app/settings.hpp"
#include "io/atomic_file.hpp"
#include "io/gif_writer.hpp"
#include "io/gltf_writer.hpp"
#include "render/camera.hpp"
#include "render/gltf_export.hpp"
#include "render/renderer.hpp"
#include "render/view_setup.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace anthesis::app {

// A long piece of work done a frame at a time, so the window stays live: it shows its
// progress and can be cancelled. Each frame waits until the worker has computed it.
// The glTF file's last step, on a thread of its own so the window stays live: the keyframes
// encoded as morph targets (io::gltf_bytes), organ by organ, until done or cancelled.
struct GltfEncoding {
    std::atomic<std::size_t> done{0}, of{0};
    std::atomic<bool> cancel{false};
    io::GltfReport report;
    std::size_t keyframes = 0, organs = 0;
    std::future<std::string> bytes;  // empty when cancelled

    ~GltfEncoding() {
        cancel = true;
        if (bytes.valid()) {
            bytes.wait();
        }
    }
};

struct Job {
    enum class Kind { GenerateFrames, Gif, PngSequence, Gltf };
    Kind kind = Kind::GenerateFrames;
    std::string path;  // the GIF or glTF file, or the PNG pattern
    int next = 0;      // the next frame to do
    int last = 0;
    int width = 640, height = 480;
    std::unique_ptr<io::GifWriter> gif;
    // glTF: every gltf_step-th frame (and the last) recorded, then encoded; the file is
    // open from the start (under a temporary name, removed if the job ends unfinished).
    int gltf_step = 1;
    std::unique_ptr<io::AtomicFile> gltf_file;
    std::unique_ptr<render::GltfRecorder> gltf;
    std::unique_ptr<GltfEncoding> encoding;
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
    bool moved = false;           // it has moved: later moves merge into the same undo step
};

// Something the user asked for that would lose unsaved edits (quit, open another file):
// held until they say to save, discard or cancel.
struct PendingDiscard {
    std::string what;               // "quit", "open my.json"
    std::function<void()> proceed;  // what to do once the edits are saved or discarded
};

struct AppState {
    Editor editor;
    Document doc;         // the working copy the panel edits; commit() hands it on
    Parameters params;    // the selected flower's, with the scene's timeline: what the
                          // per-flower sections edit
    Parameters defaults;  // what "Reset" puts back: the selected flower as it was loaded
    render::RenderOptions options;
    render::Camera camera;

    // The scene's items as the panel selects them.
    int selected = 0;            // the flower the per-flower sections edit; −1: none
    int obstacle = -1;           // the obstacle selected in the panel; −1: none
    bool move_obstacle = false;  // what a Shift + left drag moves when not over another item
    std::optional<MoveDrag> move;
    GardenParams garden;

    // The timeline.
    int frame = 0;  // the frame asked for; the one drawn is the newest computed at or before
    bool playing = false;
    bool loop = true;
    double play_clock = 0.0;  // wall seconds since the last frame advance

    // What the worker has, read once per app frame.
    WorkerStatus status;
    FrameSnapshot snapshot;  // the frame drawn
    Flower shown_flower;     // snapshot's flowers in scene coordinates, as one
    const SceneFrame* shown_of = nullptr;

    bool geometry_dirty = true;           // re-tessellate and upload before the next draw
    bool frame_requested = false;         // F: fit the current frame
    bool camera_reset_requested = false;  // a new flower: frame its whole animation
    float panel_width = 0.0f;             // pixels the panel covers at the window's left
    int curve_channel = 0;                // which petal channel the growth curves show
    bool edit_open = false;  // a widget is still being dragged or typed in: its edits merge

    // Files: recent ones, the path typed in the open/save dialogs, the last message (an
    // error is shown in red).
    RecentFiles recent{config_dir() / "recent.txt"};
    std::string path_input;
    std::string message;
    bool message_is_error = false;
    bool open_dialog = false, save_dialog = false;  // requested this frame
    bool save_requested = false, screenshot_requested = false;
    bool undo_requested = false, redo_requested = false;
    std::optional<PendingDiscard> discard;  // asks "save your edits?" while set
    bool quit = false;                      // the edits are saved or discarded: close

    // Crash recovery: the unsaved document written in the background; and one found at
    // start from a run that did not end cleanly, offered until restored or dropped.
    std::unique_ptr<RecoveryWriter> recovery;
    std::uint64_t recovery_version = 0;
    std::optional<Recovered> recovered;

    // Exports.
    std::string gif_path = "anthesis.gif";
    std::string png_pattern = "frames/f_%04d.png";
    std::string gltf_path = "anthesis.glb";
    int gltf_step = 1;  // keyframes: every frame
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

    // Dragging a control point of the selected flower: the one held, the one under the
    // cursor (petal × kPatchPoints + point, or −1), and how many more app frames a paused
    // flower settles after the release.
    std::optional<Drag> drag;
    int hover_point = -1;
    int settle_frames = 0;

    // The force arrows of the frame shown: the largest force of each kind (dyn) and the
    // arrow length per dyn (cm), as the renderer fitted them.
    std::array<double, render::kForceKinds> force_max{};
    std::array<double, render::kForceKinds> force_cm_per_dyn{};

    // Collision avoidance: the petal whose GA run the panel plots (−1: the first that ran),
    // and the exact checker's intersecting petal pairs for one frame, kept until the frame
    // drawn changes.
    int ga_petal = -1;
    bool show_colliding = true;  // colliding control points drawn red (with detection on)
    // The view lowered while it changes, when the full picture costs more than the window can
    // spare (view_quality.hpp); false: always the full picture. The level shown now.
    bool fast_view = true;
    int view_level = 0;
    const SceneFrame* exact_of = nullptr;
    std::vector<std::pair<int, int>> exact_pairs;
    double exact_ms = 0.0;

    // Read-outs.
    double tessellate_ms = 0.0;  // the last re-tessellation on the CPU
    // Where the frame time goes (frame_stats.hpp): the last app frames, and their mean and
    // worst as the panel shows them.
    RecentStages stages;
    StageTotals stage_means;
    std::size_t vertex_count = 0;
    std::size_t triangle_count = 0;
    int cost_from = 0;            // frames from here on were computed since the last take_cost()
    bool obstacles_dirty = true;  // upload the scene's obstacles and ground before drawing
    bool open_scene_dialog = false, save_scene_dialog = false, add_flower_dialog = false;
    bool gltf_dialog = false;  // Export glTF… (Ctrl+E) asked for this frame

    explicit AppState(Document d) : editor(d), doc(std::move(d)) {
        if (!doc.scene.flowers.empty()) {  // the view's settings start as the flower's
            params.render = doc.scene.flowers.front().params.render;
        }
        select_flower(doc.scene.flowers.empty() ? -1 : 0);
        status = editor.worker().status();
    }

    // ---- what the document is -----------------------------------------------------------
    bool is_scene() const { return doc.kind == Document::Kind::Scene; }
    const SceneParams& scene() const { return editor.document().scene; }
    // The title's name for the document: its file, or what it is.
    std::string document_name() const {
        const Document& d = editor.document();
        if (!d.path.empty()) {
            return d.path;
        }
        return d.kind == Document::Kind::Scene ? "unsaved scene" : "default preset";
    }

    // ---- what the timeline and the view read --------------------------------------------
    int frame_count() const { return scene().frames; }
    double time_of(int k) const { return k * scene().interval; }
    int computed_frames() const { return status.computed; }
    const std::string& sim_error() const { return status.error; }
    // The frame drawn: the newest computed at or before the one asked for.
    int shown_index() const { return snapshot.index(); }
    bool shown_is_asked() const { return snapshot && snapshot.index() == frame; }

    // Reads the worker's state and the frame to draw; called once at the start of each app
    // frame (and after edits that must show at once). Marks the geometry dirty when the
    // frame drawn changed.
    void refresh() {
        SimWorker& worker = editor.worker();
        worker.show(frame);
        status = worker.status();
        FrameSnapshot next = worker.frame(frame);
        if (next.frame != snapshot.frame) {
            snapshot = std::move(next);
            geometry_dirty = true;
        } else {
            snapshot.setting = next.setting;
        }
    }

    // Frame drawn as one flower in scene coordinates (an empty flower before the bud).
    const Flower& shown() {
        static const Flower none;
        if (!snapshot) {
            return none;
        }
        if (shown_of != snapshot.frame.get()) {
            shown_flower = merged(snapshot.setting->scene, *snapshot.frame);
            shown_of = snapshot.frame.get();
        }
        return shown_flower;
    }
    // The flower the per-flower sections show and edit, in its own frame (an empty flower
    // when none is selected or nothing is computed yet).
    const Flower& edited() const {
        static const Flower none;
        const auto i = static_cast<std::size_t>(selected);
        return snapshot && selected >= 0 && i < snapshot.frame->flowers.size()
                   ? snapshot.frame->flowers[i]
                   : none;
    }
    // The selected flower's growth functions as the worker runs them.
    const FlowerGrowth& edited_growth() const {
        static const FlowerGrowth fallback = make_growth(Parameters{});
        const std::shared_ptr<const RunSetting> s = editor.worker().setting();
        latest_setting = s;
        const auto i = static_cast<std::size_t>(std::max(selected, 0));
        return s && i < s->growth.size() ? s->growth[i] : fallback;
    }
    mutable std::shared_ptr<const RunSetting> latest_setting;  // keeps edited_growth() alive

    // Whether collision detection runs for what is shown (the scene's switch or a flower's).
    bool detecting() const {
        bool any = scene().collision;
        for (const SceneFlower& f : scene().flowers) {
            any = any || f.params.collision.enabled;
        }
        return any;
    }
    render::Camera default_camera() const { return render::default_camera(scene()); }

    // ---- edits ----------------------------------------------------------------------------
    // Hands the working copy to the editor (and so to the worker), effective from the
    // current frame: a step of the undo history. The per-flower edits (`params`) go into
    // the selected flower first.
    void commit() {
        doc.scene.frames = params.animation.frames;
        doc.scene.interval = params.animation.interval;
        doc.scene.history = params.animation.history;
        const auto i = static_cast<std::size_t>(selected);
        if (selected >= 0 && i < doc.scene.flowers.size()) {
            SceneFlower& f = doc.scene.flowers[i];
            f.params = params;
            // A one-flower preset keeps its timeline in the flower too (it is saved so).
            if (doc.kind == Document::Kind::Preset) {
                f.params.animation = params.animation;
            }
        }
        commit_scene();
    }
    // The same for edits of the scene itself (placements, obstacles, flowers, switches).
    void commit_scene(bool merge = false) {
        if (selected >= static_cast<int>(doc.scene.flowers.size())) {
            select_flower(static_cast<int>(doc.scene.flowers.size()) - 1);
        }
        if (obstacle >= static_cast<int>(doc.scene.obstacles.size())) {
            obstacle = static_cast<int>(doc.scene.obstacles.size()) - 1;
        }
        if (editor.commit(doc, frame, merge || edit_open)) {
            obstacles_dirty = true;
        }
        edit_open = true;  // until no widget is active (main loop)
        after_change();
    }
    // A new document: the preset or scene opened, from its start.
    // `saved`: it is as its file has it (else, restored edits: unsaved).
    void load(Document next, const std::string& label, bool saved = true) {
        drag.reset();
        settle_frames = 0;
        editor.load(std::move(next), label, saved);
        reload();
        frame = 0;
        playing = false;
        camera_reset_requested = true;
    }
    // The working copy follows the editor's document (after a load, undo or redo).
    void reload() {
        doc = editor.document();
        const int keep = selected;
        select_flower(std::clamp(keep, doc.scene.flowers.empty() ? -1 : 0,
                                 static_cast<int>(doc.scene.flowers.size()) - 1));
        if (obstacle >= static_cast<int>(doc.scene.obstacles.size())) {
            obstacle = static_cast<int>(doc.scene.obstacles.size()) - 1;
        }
        obstacles_dirty = true;
        after_change();
    }
    void undo() {
        if (drag) {
            return;
        }
        const int k = editor.undo();
        if (k >= 0) {
            reload();
            say("Undid; Redo (Ctrl+Shift+Z) puts it back");
        }
    }
    void redo() {
        if (drag) {
            return;
        }
        if (editor.redo() >= 0) {
            reload();
            say("Redid");
        }
    }
    // Makes the one flower a scene of one (Scene > Make a scene of this flower): the same
    // simulation, saved from now on as a scene.
    void make_scene() {
        Document next = doc;
        next.kind = Document::Kind::Scene;
        next.path.clear();
        load(std::move(next), "make a scene of the flower");
    }

    // The per-flower sections now edit flower i of the scene (−1: none).
    void select_flower(int i) {
        selected = i;
        const RenderParams view = params.render;
        if (i < 0 || static_cast<std::size_t>(i) >= doc.scene.flowers.size()) {
            selected = -1;
        } else {
            params = doc.scene.flowers[static_cast<std::size_t>(i)].params;
            defaults = params;
            move_obstacle = false;
        }
        // What the view shows (net, points, tessellation) stays as it is across flowers.
        params.render = view;
        params.animation.frames = doc.scene.frames;
        params.animation.interval = doc.scene.interval;
        params.animation.history = doc.scene.history;
        if (i >= 0 && static_cast<std::size_t>(i) < doc.scene.flowers.size()) {
            defaults.render = view;
            defaults.animation = params.animation;
        }
    }

    void set_frame(int k) {
        k = std::clamp(k, 0, frame_count() - 1);
        if (k != frame) {
            frame = k;
            geometry_dirty = true;
        }
    }

    // Advances the animation by wall time: one frame per animation interval, never past the
    // frames computed (play waits there for the worker).
    void advance(double wall_seconds) {
        if (!playing) {
            play_clock = 0.0;
            return;
        }
        play_clock += wall_seconds;
        const double interval = scene().interval;
        while (play_clock >= interval) {
            play_clock -= interval;
            if (frame + 1 < frame_count()) {
                if (!editor.worker().ready(frame + 1)) {
                    play_clock = 0.0;  // at the frontier: wait for it
                    break;
                }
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

    // The worker's simulate and GA ms of the frames it computed since the last call (in a
    // scene, summed over its flowers): work done beside the window's frame, not in it.
    void take_cost(double& simulate_ms, double& avoid_ms) {
        simulate_ms = avoid_ms = 0.0;
        cost_from = std::min(cost_from, status.computed);
        for (int k = cost_from; k < status.computed; ++k) {
            const FrameSnapshot s = editor.worker().frame(k);
            if (s.index() != k) {
                continue;
            }
            for (const Flower& f : s.frame->flowers) {
                simulate_ms += f.cost.simulate_ms;
                avoid_ms += f.cost.avoid_ms;
            }
        }
        cost_from = status.computed;
    }

  private:
    void after_change() {
        frame = std::clamp(frame, 0, std::max(0, frame_count() - 1));
        geometry_dirty = true;
        refresh();
    }
};

}  // namespace anthesis::app
