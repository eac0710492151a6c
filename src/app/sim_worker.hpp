// The app's simulation, on a thread of its own, so the window stays live however costly the
// flower or the scene: the worker owns the SceneSimulation (one flower is a scene of one),
// takes the window's edits as commands, and publishes every frame it computes as an
// immutable snapshot, together with the setting it was made with. The window draws the
// newest snapshot at or before the frame it shows and never waits for the worker.
//
// Commands are applied in the order they were given, all that are waiting at once before
// the next frame is computed: a burst of slider ticks costs one recomputation, the latest,
// and a new edit stops the work in flight after the frame being computed. The states are
// the ones the simulation gives when the same edits are made to it directly (the worker
// adds no state of its own), so the app, the CLI and the tests agree bit for bit.
#pragma once

#include "anthesis/scene.hpp"

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

namespace anthesis::app {

// What the frames of a snapshot were computed with, as the worker had it when it
// published them: the scene, each flower's parameters as the scene runs them, their growth
// functions, and the user's push. Shared by every snapshot published until the next edit.
struct RunSetting {
    SceneParams scene;
    std::vector<Parameters> runs;
    std::vector<FlowerGrowth> growth;
    std::optional<ScenePush> push;
};

// One computed scene frame, immutable, with its setting. Empty (no frame) until the bud
// has been computed.
struct FrameSnapshot {
    std::shared_ptr<const SceneFrame> frame;
    std::shared_ptr<const RunSetting> setting;
    std::uint64_t revision = 0;  // the edits the worker had applied when it published it
    explicit operator bool() const { return frame != nullptr; }
    int index() const { return frame ? frame->frame : -1; }
};

// Where the worker stands, as the window shows it.
struct WorkerStatus {
    int frame_count = 0;
    int computed = 0;      // frames 0 .. computed − 1 have been computed (some maybe dropped)
    int target = 0;        // the frame the worker is computing towards
    int computing = -1;    // the frame being computed now; −1: idle
    bool pending = false;  // edits given and not yet applied
    int kept = 0;          // frames whose state is held (a bounded history holds fewer)
    std::size_t history_bytes = 0;
    std::string error;  // why frames stopped being computed; empty while all is well
    std::vector<double> flower_seconds;  // CPU s each flower took in the last frame computed
    std::uint64_t revision = 0;          // edits applied so far
    bool kept_all = true;                // every frame is kept (no bounded history)
    bool busy() const { return pending || computing >= 0; }
};

class SimWorker {
  public:
    explicit SimWorker(SceneParams scene);
    ~SimWorker();
    SimWorker(const SimWorker&) = delete;
    SimWorker& operator=(const SimWorker&) = delete;

    // ---- commands (any thread; they return at once) -------------------------------------
    // A new scene: everything is computed from its start.
    void reset(SceneParams scene);
    // New scene parameters, effective from frame k (SceneSimulation::update).
    void update(SceneParams scene, int from_frame);
    // The user's push on one control point from the next frame computed on (nullopt: let go).
    void set_push(std::optional<ScenePush> push);
    // Frame k settles for one frame's worth of steps with time held (a paused flower under a
    // drag), and the frames after it are grown again.
    void relax(int k);
    // The frame the window shows: the worker computes up to it, and, while every frame is
    // kept (no bounded history), on to the last.
    void show(int k);
    // Keeps a copy of the simulation as it stands once every command given so far has been
    // applied, under `id` (an undo step of a drag); restore(id) puts it back.
    void checkpoint(std::uint64_t id);
    void restore(std::uint64_t id);
    void forget(std::uint64_t id);

    // ---- reads (any thread) -------------------------------------------------------------
    // The newest frame computed at or before k; if there is none, the nearest after it;
    // empty before the bud is computed.
    FrameSnapshot frame(int k) const;
    // Whether frame k is computed and published with every edit given so far applied.
    bool ready(int k) const;
    WorkerStatus status() const;
    // The setting as it stands after the edits applied so far.
    std::shared_ptr<const RunSetting> setting() const;
    // Blocks until every command given so far is applied and frame k (clamped) is ready,
    // or the simulation stopped at an error. For the headless paths and the tests.
    void wait_for(int k) const;
    // Blocks until every command given so far is applied and no frame is being computed.
    void wait_idle() const;

    // The worker thread's nice value: the lowest priority there is.
    static constexpr int kNice = 19;

  private:
    struct Reset {
        SceneParams scene;
    };
    struct Update {
        SceneParams scene;
        int from = 0;
    };
    struct SetPush {
        std::optional<ScenePush> push;
    };
    struct Relax {
        int frame = 0;
    };
    struct Checkpoint {
        std::uint64_t id = 0;
    };
    struct Restore {
        std::uint64_t id = 0;
    };
    struct Forget {
        std::uint64_t id = 0;
    };
    using Command = std::variant<Reset, Update, SetPush, Relax, Checkpoint, Restore, Forget>;

    void give(Command c);
    void run();
    // Applies one command to sim_ (the worker thread alone touches sim_); returns the first
    // frame it changed (frame_count() when none).
    int apply(Command& c);
    // Publishes the setting (made beforehand, outside the lock) and drops the published
    // frames the commands changed or the simulation no longer keeps (mutex_ held).
    void republish(int first_changed, std::shared_ptr<const RunSetting> setting);
    // The next frame to compute, or −1 (mutex_ held).
    int next_frame() const;
    std::shared_ptr<const RunSetting> make_setting() const;

    // Touched by the worker thread alone.
    std::unique_ptr<SceneSimulation> sim_;
    std::map<std::uint64_t, std::unique_ptr<SceneSimulation>> checkpoints_;

    // Shared, under mutex_.
    mutable std::mutex mutex_;
    mutable std::condition_variable wake_;  // the worker: a command, or a frame wanted
    mutable std::condition_variable done_;  // waiters: a frame published, a command applied
    std::deque<Command> commands_;
    struct Published {
        std::shared_ptr<const SceneFrame> frame;
        std::shared_ptr<const RunSetting> setting;  // what computed it
    };
    std::map<int, Published> published_;
    std::shared_ptr<const RunSetting> setting_;
    WorkerStatus status_;
    int shown_ = 0;
    std::uint64_t given_ = 0, applied_ = 0;  // commands given, applied
    bool stop_ = false;

    std::thread thread_;  // last: started once everything above is set
};

}  // namespace anthesis::app
