// The app's core without its window (src/app/sim_worker, editor, recovery), as the window
// drives it; this file also runs under ThreadSanitizer (make test-tsan), which must report
// no race:
//
// - The worker's frames are the simulation's, bit for bit: a preset through the worker
//   (one flower is a scene of one) hashes as Simulation does, frame by frame.
// - A burst of edits given at once gives the state that making the same edits to a
//   SceneSimulation directly gives; a push and relax() likewise; a bounded history too.
// - A new edit stops the work in flight: it is applied after at most the frame that was
//   being computed.
// - Reads never wait for the worker: frame(k) gives the newest frame at or before k
//   while later ones are computed, and ready(k) says whether k itself is there.
// - The editor: each edit is an undo step named by what it changed; the ticks of one
//   slider drag merge; undo and redo give back the documents and the frames; a drag's
//   step restores the very states; dirty() follows saves, undos and redos.
// - Crash recovery: the unsaved document is written in the background and reads back as
//   it was; a clean discard removes it; a file left by a process that is gone is found,
//   one whose process still runs is not, and a broken one is named.
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/state_hash.hpp"
#include "app/editor.hpp"
#include "app/recovery.hpp"
#include "app/sim_worker.hpp"
#include "app/view_quality.hpp"
#include "io/atomic_file.hpp"
#include "support/presets.hpp"

#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace anthesis;
using app::Document;
using app::Editor;
using app::SimWorker;

// The default preset, shortened so the sanitizers get through it.
Parameters short_default(int frames = 40) {
    Parameters p = testing::preset("default");
    p.animation.frames = frames;
    return p;
}

std::uint64_t flower_hash(const SimWorker& w, int k) {
    const app::FrameSnapshot s = w.frame(k);
    REQUIRE(s.index() == k);
    return state_hash(s.frame->flowers.front());
}

std::uint64_t scene_hash(const SimWorker& w, int k) {
    const app::FrameSnapshot s = w.frame(k);
    REQUIRE(s.index() == k);
    return state_hash(*s.frame);
}

struct TempDir {
    std::filesystem::path path;
    TempDir() {
        char name[] = "/tmp/anthesis-app-core-XXXXXX";
        path = mkdtemp(name);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

}  // namespace

TEST_CASE("worker: a preset's frames are the simulation's and bit for bit", "[app-core]") {
    // The default flower, and with its sepals (a second whorl, MODEL.md §6.6).
    for (const bool sepals : {false, true}) {
        INFO("sepals " << sepals);
        Parameters p = short_default();
        p.sepals.enabled = sepals;
        SimWorker worker(app::preset_document(p, "").scene);
        worker.show(p.animation.frames - 1);
        worker.wait_for(p.animation.frames - 1);
        Simulation sim(p);
        REQUIRE(sim.frame(0).petals.size() == (sepals ? 10U : 5U));
        for (int k = 0; k < p.animation.frames; ++k) {
            INFO("frame " << k);
            CHECK(flower_hash(worker, k) == state_hash(sim.frame(k)));
        }
        const app::WorkerStatus st = worker.status();
        CHECK(st.computed == p.animation.frames);
        CHECK(st.error.empty());
        CHECK_FALSE(st.busy());
    }
}

TEST_CASE("worker: a burst of edits gives the state of the same edits made directly",
          "[app-core]") {
    const Parameters p = short_default();
    const Document doc = app::preset_document(p, "");
    SimWorker worker(doc.scene);
    SceneSimulation direct(doc.scene);
    worker.show(p.animation.frames - 1);
    worker.wait_for(15);
    direct.frame(15);
    // Twenty slider ticks of the opening's rate from frame 15, given as fast as they come:
    // the worker applies all that wait at once before computing on.
    SceneParams s = doc.scene;
    for (int tick = 1; tick <= 20; ++tick) {
        s.flowers[0].params.petal.growth.channels[3].rate *= 1.02;
        worker.update(s, 15);
        direct.update(s, 15);
    }
    worker.wait_for(p.animation.frames - 1);
    for (int k : {0, 14, 15, 16, 25, p.animation.frames - 1}) {
        INFO("frame " << k);
        CHECK(scene_hash(worker, k) == state_hash(direct.frame(k)));
    }
    // And the result differs from the unedited flower's (the edits took).
    SceneSimulation unedited(doc.scene);
    CHECK(scene_hash(worker, p.animation.frames - 1) !=
          state_hash(unedited.frame(p.animation.frames - 1)));
}

TEST_CASE("worker: a push and relax and a bounded history as the simulation gives them",
          "[app-core]") {
    Parameters p = short_default(30);
    p.animation.history = 6;
    const Document doc = app::preset_document(p, "");
    SimWorker worker(doc.scene);
    SceneSimulation direct(doc.scene);
    // A point pulled at frame 10 while paused, settled three times, let go, settled once;
    // then the flower grows on.
    const ScenePush push{0, Push{0, 15, Vec3(1.0, 0.5, 3.0)}};
    worker.show(10);
    worker.wait_for(10);
    direct.frame(10);
    worker.set_push(push);
    direct.set_push(push);
    for (int n = 0; n < 3; ++n) {
        worker.relax(10);
        direct.relax(10);
    }
    worker.set_push(std::nullopt);
    direct.set_push(std::nullopt);
    worker.relax(10);
    direct.relax(10);
    worker.show(29);
    worker.wait_for(29);
    CHECK(scene_hash(worker, 29) == state_hash(direct.frame(29)));
    CHECK(worker.status().kept <= 6);
    // Frame 4 was dropped by the history: asked for, it is computed again from the bud
    // and comes back as it was; meanwhile frame(4) shows the newest frame before it.
    const app::FrameSnapshot before = worker.frame(4);
    CHECK(before.index() <= 4);
    worker.show(4);
    worker.wait_for(4);
    CHECK(scene_hash(worker, 4) == state_hash(direct.frame(4)));
}

TEST_CASE("worker: reads never wait and a new edit stops the work in flight", "[app-core]") {
    // daisy-13 with detection: tens of ms a frame, so the worker is busy for a while.
    Parameters p = testing::preset("daisy-13", {"collision.enabled=true"});
    p.animation.frames = 120;
    const Document doc = app::preset_document(p, "");
    SimWorker worker(doc.scene);
    worker.show(119);
    while (worker.status().computed < 3) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // While the worker computes, frame(119) is the newest computed, not frame 119.
    const app::FrameSnapshot early = worker.frame(119);
    REQUIRE(early);
    CHECK(early.index() < 119);
    CHECK_FALSE(worker.ready(119));
    // A change of the petal count restarts everything: applied after at most the frame in
    // flight, not after the whole animation.
    const int at_edit = worker.status().computed;
    SceneParams s = doc.scene;
    s.flowers[0].params.petal.count = 8;
    worker.update(s, 0);
    worker.wait_for(0);
    const app::WorkerStatus st = worker.status();
    CHECK(st.computed <= 2);  // frames of the new flower only, not the old one's
    CHECK(at_edit < 119);
    const app::FrameSnapshot bud = worker.frame(0);
    REQUIRE(bud);
    // 8 rays, and the preset's 21 bracts after them (MODEL.md §6.6).
    CHECK(bud.frame->flowers.front().petals.size() ==
          static_cast<std::size_t>(8 + p.sepals.count * (p.sepals.enabled ? 1 : 0)));
    CHECK(bud.setting->runs.front().petal.count == 8);
}

TEST_CASE("editor: undo steps named by their change and merged drags and undo and redo",
          "[app-core]") {
    const Parameters p = short_default(20);
    Editor editor(app::preset_document(p, "flower.json"));
    SimWorker& w = editor.worker();
    w.show(19);
    w.wait_for(19);
    const std::uint64_t original = flower_hash(w, 19);
    CHECK_FALSE(editor.dirty());
    CHECK_FALSE(editor.commit(editor.document(), 0));  // nothing changed: no step

    // A slider dragged through three values: one step.
    Document d = editor.document();
    for (double rate : {1.1, 1.2, 1.3}) {
        d.scene.flowers[0].params.petal.growth.channels[0].rate = rate;
        CHECK(editor.commit(d, 5, true));
    }
    REQUIRE(editor.undo_labels().size() == 1);
    CHECK(editor.undo_labels().front().find("petals.growth") != std::string::npos);
    CHECK(editor.dirty());
    // The petal count: a step of its own, named with its values.
    d.scene.flowers[0].params.petal.count = 7;
    CHECK(editor.commit(d, 5));
    REQUIRE(editor.undo_labels().size() == 2);
    CHECK(editor.undo_labels().front().find("count: 5 \u2192 7") != std::string::npos);
    w.wait_for(19);
    const std::uint64_t edited = flower_hash(w, 19);
    CHECK(edited != original);

    CHECK(editor.undo() == 5);
    CHECK(editor.document().flower().petal.count == 5);
    CHECK(editor.undo() == 5);
    CHECK(editor.document().flower().petal.growth.channels[0].rate ==
          p.petal.growth.channels[0].rate);
    CHECK_FALSE(editor.dirty());  // back as the file has it
    CHECK(editor.undo() == -1);
    w.wait_for(19);
    CHECK(flower_hash(w, 19) == original);
    REQUIRE(editor.redo_labels().size() == 2);
    CHECK(editor.redo() == 5);
    CHECK(editor.redo() == 5);
    CHECK(editor.dirty());
    w.wait_for(19);
    CHECK(flower_hash(w, 19) == edited);
    // Saved: clean; an undo after the save is an unsaved change again.
    editor.saved("other.json");
    CHECK_FALSE(editor.dirty());
    CHECK(editor.document().path == "other.json");
    editor.undo();
    CHECK(editor.dirty());
    // A new edit after an undo drops what could be redone.
    d = editor.document();
    d.scene.flowers[0].params.seed += 1;
    editor.commit(d, 0);
    CHECK_FALSE(editor.can_redo());
}

TEST_CASE("editor: a control point drag is one step that restores the very states", "[app-core]") {
    const Parameters p = short_default(20);
    Editor editor(app::preset_document(p, ""));
    SimWorker& w = editor.worker();
    w.show(8);
    w.wait_for(8);
    const std::uint64_t before = flower_hash(w, 8);
    editor.begin_drag(8);
    w.set_push(ScenePush{0, Push{1, 14, Vec3(-1.0, 1.0, 2.5)}});
    for (int n = 0; n < 4; ++n) {
        w.relax(8);
    }
    w.set_push(std::nullopt);
    w.relax(8);
    editor.end_drag();
    w.wait_for(8);
    const std::uint64_t dragged = flower_hash(w, 8);
    CHECK(dragged != before);
    REQUIRE(editor.undo_labels().size() == 1);
    CHECK_FALSE(editor.dirty());  // a drag changes no setting: nothing to save
    editor.undo();
    w.wait_for(8);
    CHECK(flower_hash(w, 8) == before);
    editor.redo();
    w.wait_for(8);
    CHECK(flower_hash(w, 8) == dragged);
}

TEST_CASE("editor: a load is a step and describe_change names scene edits", "[app-core]") {
    Editor editor(app::preset_document(short_default(10), "a.json"));
    Document scene;
    scene.kind = Document::Kind::Scene;
    scene.scene = app::preset_document(short_default(10), "").scene;
    scene.scene.flowers.push_back(scene.scene.flowers.front());
    scene.scene.flowers.back().placement.offset = Vec3(7.0, 0.0, 0.0);
    editor.load(scene, "open scene s.json");
    CHECK_FALSE(editor.dirty());
    CHECK(editor.document().scene.flowers.size() == 2);
    Document moved = editor.document();
    moved.scene.flowers[1].placement.offset.x() = 9.0;
    CHECK(app::describe_change(editor.document(), moved).find("flowers.1.position") !=
          std::string::npos);
    editor.undo();
    CHECK(editor.document().kind == Document::Kind::Preset);
    CHECK(editor.document().path == "a.json");
    editor.worker().wait_for(9);
    CHECK(editor.worker().frame(9).frame->flowers.size() == 1);
}

TEST_CASE("recovery: written in the background and read back and removed and found after a crash",
          "[app-core]") {
    TempDir dir;
    Document doc = app::preset_document(short_default(10), "edited.json");
    doc.scene.flowers[0].params.petal.count = 9;
    const std::filesystem::path mine =
        dir.path / ("recovery-" + std::to_string(getpid()) + ".json");
    {
        app::RecoveryWriter writer(mine);
        writer.keep(doc);
        writer.flush();
        REQUIRE(std::filesystem::exists(mine));
        const Document back = app::document_from_recovery(io::read_file(mine.string()), "test");
        CHECK(back.kind == Document::Kind::Preset);
        CHECK(back.path == "edited.json");
        CHECK(back.flower().petal.count == 9);
        CHECK(app::describe_change(doc, back).empty());  // every setting as it was
        // This process is alive: its own file is never offered.
        std::string problems;
        CHECK_FALSE(app::find_recovery(dir.path, problems));
        writer.discard();
        writer.flush();
        CHECK_FALSE(std::filesystem::exists(mine));
    }
    // A file left by a process that is gone (a child that has exited), and a broken one.
    const pid_t child = fork();
    if (child == 0) {
        _exit(0);
    }
    REQUIRE(child > 0);
    waitpid(child, nullptr, 0);
    Document scene;
    scene.kind = Document::Kind::Scene;
    scene.scene = doc.scene;
    io::write_file_atomically((dir.path / ("recovery-" + std::to_string(child) + ".json")).string(),
                              app::recovery_text(scene));
    io::write_file_atomically((dir.path / "recovery-1.json").string(), "{ not json");
    std::string problems;
    const auto found = app::find_recovery(dir.path, problems);
    REQUIRE(found);
    CHECK(found->doc.kind == Document::Kind::Scene);
    CHECK(found->doc.scene.flowers.front().params.petal.count == 9);
    // pid 1 is alive (init): its file is not read at all.
    CHECK(problems.empty());
    io::write_file_atomically((dir.path / "recovery-999999999.json").string(), "{ not json");
    problems.clear();
    CHECK(app::find_recovery(dir.path, problems));
    CHECK(problems.find("recovery-999999999.json") != std::string::npos);
}

TEST_CASE("view quality: a view within the budget is always drawn in full", "[app-core]") {
    anthesis::app::ViewQuality q;  // budget 22 ms
    for (int k = 0; k < 100; ++k) {
        const auto plan = q.plan(true, true, 0.01 * k);
        REQUIRE(plan.render);
        REQUIRE(plan.level == 0);
        q.rendered(plan.level, 15.0);
    }
    CHECK(q.moving_level() == 0);
    CHECK_FALSE(q.plan(false, false, 10.0).render);  // still, and already in full
}

TEST_CASE("view quality: a costly view is lowered while it changes and drawn in full when still",
          "[app-core]") {
    anthesis::app::ViewQuality q;
    const double budget = q.settings().budget_ms;
    // Each level a little over half the one before it, the full picture 5x the first
    // lowered one (llvmpipe's multisampling): it settles at the first level in budget.
    const double cost[] = {100.0, 40.0, 24.0, 12.0};
    double t = 0.0;
    int level = -1;
    for (int k = 0; k < 200; ++k, t += 0.02) {
        const auto plan = q.plan(true, true, t);
        REQUIRE(plan.render);
        level = plan.level;
        q.rendered(level, cost[level]);
    }
    CHECK(level == 3);
    CHECK(cost[level] <= budget);
    CHECK(q.renders(0) == 1);  // measured once, never again while it moves
    CHECK(q.renders(1) == 1);
    CHECK(q.renders(2) == 1);
    CHECK(q.shown_level() == 3);

    // Let go, then still: nothing until settle_s has passed since the last change, then the
    // full picture once.
    CHECK_FALSE(q.plan(false, false, t + 0.1).render);
    const auto settle = q.plan(false, false, t + q.settings().settle_s + 0.01);
    CHECK(settle.render);
    CHECK(settle.level == 0);
    q.rendered(0, cost[0]);
    CHECK_FALSE(q.plan(false, false, t + 5.0).render);
    CHECK(q.moving_level() == 3);  // the full picture still over the budget

    // Held (a button or a slider): a lowered picture is not replaced until let go.
    const auto moved = q.plan(true, true, 10.0);
    REQUIRE(moved.level == 3);
    q.rendered(3, cost[3]);
    CHECK_FALSE(q.plan(false, true, 11.0).render);
    CHECK_FALSE(q.plan(false, false, 11.0 + 0.5 * q.settings().settle_s).render);
    CHECK(q.plan(false, false, 11.0 + 1.01 * q.settings().settle_s).render);
}

TEST_CASE("view quality: a view that gets cheaper is drawn finer again", "[app-core]") {
    anthesis::app::ViewQuality q;
    double t = 0.0;
    auto frame = [&](double ms_at_level_2) {
        const auto plan = q.plan(true, false, t += 0.02);
        // Each level's cost at this zoom: the full picture 4x the first lowered one.
        const double ms[] = {4.0 * 1.78 * ms_at_level_2, 1.78 * ms_at_level_2, ms_at_level_2,
                             0.44 * ms_at_level_2};
        q.rendered(plan.level, ms[plan.level]);
        return plan.level;
    };
    int level = 0;
    for (int k = 0; k < 50; ++k) {
        level = frame(20.0);  // 36 ms at level 1, 20 ms at level 2: level 2
    }
    CHECK(level == 2);
    for (int k = 0; k < 100; ++k) {
        level = frame(5.0);  // zoomed out: level 1 costs 9 ms, the full picture 36
    }
    CHECK(level == 1);
    // Level 0 (36 ms) is never tried at these costs once its ratio is known.
    CHECK(q.renders(0) == 1);

    // The full picture within the budget when still: moving views are drawn in full.
    const auto settle = q.plan(false, false, t + 1.0);
    REQUIRE(settle.level == 0);
    q.rendered(0, 15.0);
    CHECK(q.moving_level() == 0);
}

TEST_CASE("view quality: off draws the full picture always", "[app-core]") {
    anthesis::app::ViewQuality q;
    q.rendered(q.plan(true, false, 0.0).level, 100.0);
    REQUIRE(q.moving_level() == 1);
    q.rendered(q.plan(true, false, 0.02).level, 40.0);
    REQUIRE(q.shown_level() > 0);
    q.set_adaptive(false);
    const auto now = q.plan(false, true, 0.03);  // even held: the lowered picture goes at once
    CHECK(now.render);
    CHECK(now.level == 0);
    q.rendered(0, 100.0);
    for (int k = 0; k < 10; ++k) {
        const auto plan = q.plan(true, true, 0.04 + 0.02 * k);
        CHECK(plan.level == 0);
        q.rendered(plan.level, 100.0);
    }
}

TEST_CASE("view quality: a smaller picture tessellates its petals as much coarser", "[app-core]") {
    using anthesis::app::kViewLevels;
    CHECK(kViewLevels[0].petal_steps(32) == 32);
    CHECK(kViewLevels[1].petal_steps(32) == 32);  // single-sampled, full size
    CHECK(kViewLevels[2].petal_steps(32) == 24);
    CHECK(kViewLevels[3].petal_steps(32) == 16);
    CHECK(kViewLevels[3].petal_steps(6) == 4);  // never under 4
    CHECK(kViewLevels[3].petal_steps(3) == 3);  // nor over the full picture's
}

TEST_CASE("view quality: a smaller picture of a flower small on screen takes fewer steps still",
          "[app-core]") {
    using anthesis::app::kLoweredStepPixels;
    using anthesis::app::kViewLevels;
    // The longest petal 230 pixels of the full view: 115 at half size, 12 steps of 10 pixels.
    CHECK(kViewLevels[3].petal_steps(32, 230.0f) == 12);
    CHECK(kViewLevels[2].petal_steps(32, 230.0f) == 18);  // 75%: 172.5 pixels
    // Large on screen: no more than the picture's size allows.
    CHECK(kViewLevels[3].petal_steps(32, 2000.0f) == 16);
    CHECK(kViewLevels[3].petal_steps(32, 32.0f * kLoweredStepPixels) == 16);
    // Tiny, or far off: at least 4 (and no more than the full picture's).
    CHECK(kViewLevels[3].petal_steps(32, 5.0f) == 4);
    CHECK(kViewLevels[3].petal_steps(3, 5.0f) == 3);
    // The full-size levels keep the preset's steps; an unknown size changes nothing.
    CHECK(kViewLevels[0].petal_steps(32, 50.0f) == 32);
    CHECK(kViewLevels[1].petal_steps(32, 50.0f) == 32);
    CHECK(kViewLevels[3].petal_steps(32, 0.0f) == 16);
}
