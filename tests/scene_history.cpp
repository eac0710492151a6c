// The bounded frame history of scenes (SceneParams::history, the scene file's
// animation.history), as tests/soak.cpp checks it for one flower:
//
// - A scene of three default flowers close enough to touch, collision detection on (so the
//   GA holds petals back against the neighbours), history 4: never more than 4 frames
//   kept, and every frame asked for, forward, backward and in a random order, the same
//   bit for bit as in the same scene with every frame kept (every control point, velocity,
//   lag, genome, … of every petal of every flower, the seeds, the contacts; all but the
//   wall-clock cost).
// - After changes from a middle frame (growth and physics), then from a later one (a
//   flower moved, an obstacle added) and an earlier one (the ground, the late flower's
//   growth from its own start), the same against the unbounded simulation given the same
//   changes: the frames before each change, dropped, come back as they were computed.
//   After a change of structure, the same as a fresh unbounded simulation of the new scene.
// - Scene files read, check and write animation.history; --set sets it.
// - A scene of one flower is its Simulation, bit for bit, through a push, relax(), updates
//   and a bounded history (the default preset, daisy-13 with the GA, the kinematic model,
//   divergence); a push on one flower of several pulls that flower alone, and
//   scene_forces() draws it.
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/state_hash.hpp"
#include "io/scene.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace anthesis;
using nlohmann::json;

// ---- bit-for-bit comparison --------------------------------------------------------------

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool same_bits(const Vec3& a, const Vec3& b) {
    return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

template <typename T, std::size_t N>
bool same_bits(const std::array<T, N>& a, const std::array<T, N>& b) {
    for (std::size_t k = 0; k < N; ++k) {
        if (!same_bits(a[k], b[k])) {
            return false;
        }
    }
    return true;
}

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!same_bits(a[k], b[k])) {
            return false;
        }
    }
    return true;
}

// What differs between two frames of a scene ("" when nothing does): every field of every
// flower but the wall-clock cost, compared bit for bit.
std::string difference(const SceneFrame& a, const SceneFrame& b) {
    std::ostringstream out;
    auto differs = [&](bool same, const std::string& what) {
        if (!same && out.tellp() == 0) {
            out << "frame " << a.frame << " (asked " << b.frame << "): " << what;
        }
        return !same;
    };
    if (differs(a.frame == b.frame, "frame") || differs(same_bits(a.time, b.time), "time") ||
        differs(a.contacts == b.contacts, "contacts") ||
        differs(a.flowers.size() == b.flowers.size(), "flower count")) {
        return out.str();
    }
    for (std::size_t i = 0; i < a.flowers.size(); ++i) {
        const Flower &f = a.flowers[i], &g = b.flowers[i];
        const std::string flower = "flower " + std::to_string(i) + ": ";
        if (differs(f.frame == g.frame, flower + "frame") ||
            differs(same_bits(f.time, g.time), flower + "time") ||
            differs(f.physics == g.physics, flower + "physics") ||
            differs(same_bits(f.gravity, g.gravity), flower + "gravity") ||
            differs(f.collisions == g.collisions, flower + "collisions") ||
            differs(f.seeds.size() == g.seeds.size(), flower + "seed count") ||
            differs(f.petals.size() == g.petals.size(), flower + "petal count")) {
            return out.str();
        }
        for (std::size_t k = 0; k < f.seeds.size(); ++k) {
            if (differs(same_bits(f.seeds[k].position, g.seeds[k].position) &&
                            same_bits(f.seeds[k].radius, g.seeds[k].radius),
                        flower + "seed " + std::to_string(k))) {
                return out.str();
            }
        }
        for (std::size_t k = 0; k < f.petals.size(); ++k) {
            const PetalState &p = f.petals[k], &q = g.petals[k];
            const std::string petal = flower + "petal " + std::to_string(k) + ": ";
            if (differs(p.index == q.index, petal + "index") ||
                differs(same_bits(p.base_angle_deg, q.base_angle_deg), petal + "base angle") ||
                differs(same_bits(p.patch.p, q.patch.p), petal + "control points") ||
                differs(same_bits(p.velocity, q.velocity), petal + "velocities") ||
                differs(same_bits(p.progress, q.progress), petal + "progress") ||
                differs(same_bits(p.value, q.value), petal + "values") ||
                differs(same_bits(p.strain, q.strain), petal + "strain") ||
                differs(same_bits(p.step_time, q.step_time), petal + "step time") ||
                differs(p.detached == q.detached, petal + "detached") ||
                differs(p.time_held == q.time_held, petal + "time held") ||
                differs(same_bits(p.lag, q.lag), petal + "lag") ||
                differs(p.genome == q.genome, petal + "genome") ||
                differs(p.colliding == q.colliding, petal + "colliding") ||
                differs(same_bits(p.ga_best, q.ga_best), petal + "GA best") ||
                differs(same_bits(p.ga_mean, q.ga_mean), petal + "GA mean")) {
                return out.str();
            }
        }
    }
    return "";
}

// ---- the scene -----------------------------------------------------------------------------

constexpr int kFrames = 14;
constexpr int kBound = 4;

// Three default flowers in a row, `spacing` apart, the last 5 frames late; collision
// detection on, a short, coarse timeline (7 s of growth). 4 cm apart, their petals reach
// each other from frame 11 on and the GA holds them back; alone, a flower's own petals
// first need it at frame 19.
SceneParams touching(int history, double spacing = 4.0) {
    SceneParams s;
    s.frames = kFrames;
    s.interval = 0.5;
    s.collision = true;
    s.ground = {true, -1.0};
    s.threads = 2;
    s.history = history;
    for (int i = 0; i < 3; ++i) {
        SceneFlower f;
        f.params = testing::preset("default");
        f.params.seed = 3 + 7 * static_cast<std::uint64_t>(i);
        f.placement.offset = Vec3(spacing * (i - 1), 0.0, 0.0);
        f.placement.yaw_deg = 40.0 * i;
        f.delay = i == 2 ? 5 * s.interval : 0.0;
        s.flowers.push_back(f);
    }
    return s;
}

// The frames in the orders a timeline is scrubbed: forward, backward, then at random.
std::vector<int> scrub_order(int frames, unsigned seed) {
    std::vector<int> order;
    for (int k = 0; k < frames; ++k) {
        order.push_back(k);
    }
    for (int k = frames - 1; k >= 0; --k) {
        order.push_back(k);
    }
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> any(0, frames - 1);
    for (int n = 0; n < frames; ++n) {
        order.push_back(any(rng));
    }
    return order;
}

// Every frame of `bounded`, in the scrub order, against `all`; the bound always held.
void require_same_frames(SceneSimulation& bounded, SceneSimulation& all, unsigned seed) {
    for (int k : scrub_order(bounded.frame_count(), seed)) {
        INFO("frame " << k);
        const std::string diff = difference(bounded.frame(k), all.frame(k));
        REQUIRE(diff == "");
        REQUIRE(bounded.kept_frames() <= kBound);
        REQUIRE(bounded.is_kept(k));
        REQUIRE(bounded.is_kept(0));
    }
}

std::string scene_text_error_of(const json& doc, const std::vector<std::string>& set = {}) {
    try {
        io::parse_scene(doc.dump(), "scene.json", "", set);
    } catch (const io::PresetError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("scene history: a bounded history keeps its bound, and every frame comes back the same",
          "[scene][history][slow]") {
    SceneSimulation all(touching(0));
    SceneSimulation bounded(touching(kBound));
    // The frames computed in a row, forward: the same as with every frame kept.
    bool held = false;  // the GA held a petal back (the flowers really interact)
    for (int k = 0; k < kFrames; ++k) {
        INFO("frame " << k);
        const SceneFrame& expected = all.frame(k);
        REQUIRE(difference(bounded.frame(k), expected) == "");
        REQUIRE(bounded.computed_frames() == k + 1);
        REQUIRE(bounded.kept_frames() == std::min(k + 1, kBound));
        for (const Flower& f : expected.flowers) {
            for (const PetalState& p : f.petals) {
                held = held || !p.lag.empty();
            }
        }
    }
    REQUIRE(held);
    SceneSimulation apart(touching(0, 100.0));  // the same flowers far apart: nothing held
    for (const Flower& f : apart.frame(kFrames - 1).flowers) {
        for (const PetalState& p : f.petals) {
            REQUIRE(p.lag.empty());
        }
    }
    REQUIRE(all.kept_frames() == kFrames);
    REQUIRE(all.computed_frames() == kFrames);
    REQUIRE(bounded.computed_frames() == kFrames);
    REQUIRE(bounded.is_kept(0));
    REQUIRE(bounded.is_kept(kFrames - 1));
    REQUIRE_FALSE(bounded.is_kept(kFrames / 2));
    REQUIRE(bounded.history_bytes() * kFrames < all.history_bytes() * kBound * 2);
    // Scrubbed back and forth and at random: each frame dropped comes back the same.
    require_same_frames(bounded, all, 1);
    REQUIRE(bounded.computed_frames() == kFrames);
    const SceneFrame before = all.frame(kFrames - 1);

    // Changes from a middle frame, with the frames before it dropped: they come back as
    // they were computed, and the frames from it as the unbounded simulation given the
    // same change computes them.
    auto change = [&](const SceneParams& next, int from) {
        CAPTURE(from);
        bounded.frame(kFrames - 1);
        bounded.frame(from);
        REQUIRE_FALSE(bounded.is_kept(from - 4));  // frames before it dropped
        REQUIRE(bounded.update(next, from) == from);
        REQUIRE(bounded.computed_frames() == from);
        REQUIRE(bounded.kept_frames() <= kBound);
        SceneParams unbounded = next;
        unbounded.history = 0;
        REQUIRE(all.update(unbounded, from) == from);
        require_same_frames(bounded, all, static_cast<unsigned>(from));
    };
    SceneParams next = bounded.parameters();
    // Growth (the middle flower opens wider) and physics (the last one's damping).
    next.flowers[1].params.petal.growth[PetalChannel::Opening].final_value = 50.0;
    next.flowers[2].params.physics.damping = 3.0;
    change(next, kFrames / 2);
    REQUIRE(difference(all.frame(kFrames - 1), before) != "");  // the change shows
    // A later change (a flower moved, an obstacle added), then an earlier one (the ground
    // lowered, the late flower's damping and growth): each frame with the parameters it
    // was computed with.
    next.flowers[0].placement.offset.x() -= 0.5;
    Obstacle ball;
    ball.centre = Vec3(0.0, 3.0, 1.0);
    ball.radius = 0.8;
    next.obstacles.push_back(ball);
    change(next, kFrames - 4);
    // (The late flower's growth changes from its own start: a frame of its bud before it is
    // recomputed with the growth functions as they were.)
    // The margin of the flowers' boxes decides which flowers meet which: a change of it
    // alone re-computes too (it was ignored).
    next.margin = 0.0;
    change(next, kFrames - 6);
    next.ground.height = -1.5;
    next.flowers[2].params.physics.damping = 2.5;
    next.flowers[2].params.petal.growth[PetalChannel::Length].rate = 1.5;
    change(next, 5);

    // A change of structure re-simulates from the bud, as a fresh simulation does.
    next.flowers[0].params.petal.count = 6;
    REQUIRE(bounded.update(next, kFrames / 2) == 0);
    REQUIRE(bounded.computed_frames() == 0);
    next.history = 0;
    SceneSimulation fresh(next);
    for (int k : {kFrames - 1, 3, kFrames / 2, 0, kFrames - 2}) {
        INFO("frame " << k);
        REQUIRE(difference(bounded.frame(k), fresh.frame(k)) == "");
        REQUIRE(bounded.kept_frames() <= kBound);
    }

    // The history alone changes no frame: 0 keeps every frame again, 2 the bud and one.
    REQUIRE(bounded.update(next, 5) == kFrames);
    REQUIRE(bounded.computed_frames() == kFrames);
    for (int k = 0; k < kFrames; ++k) {
        REQUIRE(difference(bounded.frame(k), fresh.frame(k)) == "");
    }
    REQUIRE(bounded.kept_frames() == kFrames);
    next.history = 2;
    REQUIRE(bounded.update(next, 5) == kFrames);
    REQUIRE(bounded.kept_frames() == 2);
    REQUIRE(bounded.is_kept(0));
    REQUIRE(bounded.is_kept(5));
    REQUIRE(difference(bounded.frame(9), fresh.frame(9)) == "");
    REQUIRE(bounded.kept_frames() == 2);
}

TEST_CASE("scene history: scene files read, check and write animation.history",
          "[scene][history][scene_io]") {
    const json base = json::parse(R"({"version": 1, "flowers": [{}]})");
    // Absent (a file from before the setting): every frame kept.
    REQUIRE(io::parse_scene(base.dump(), "scene.json", "").history == 0);
    for (int good : {0, 2, 64, 100000}) {
        json doc = base;
        doc["animation"]["history"] = good;
        REQUIRE(io::parse_scene(doc.dump(), "scene.json", "").history == good);
        // --set reaches it, whether the file has it or not.
        REQUIRE(io::parse_scene(base.dump(), "scene.json", "",
                                {"animation.history=" + std::to_string(good)})
                    .history == good);
    }
    for (const char* bad : {"1", "-1", "100001", "2.5", "\"x\"", "true", "[4]"}) {
        INFO(bad);
        json doc = base;
        doc["animation"]["history"] = json::parse(bad);
        const std::string what = scene_text_error_of(doc);
        REQUIRE(what.find("scene.json: 'animation.history': expected ") == 0);
        REQUIRE(what.find(std::string("got ") + bad) != std::string::npos);
        const std::string set =
            scene_text_error_of(base, {std::string("animation.history=") + bad});
        REQUIRE(set.find("scene.json with --set: 'animation.history': expected ") == 0);
    }
    REQUIRE(scene_text_error_of([&] {
                json doc = base;
                doc["animation"]["history"] = 1;
                return doc;
            }())
                .find("0 (keep every frame) or an integer in 2..100000") != std::string::npos);

    // Written back, by scene_to_json and save_scene.
    SceneParams s = io::parse_scene(base.dump(), "scene.json", "");
    s.history = 16;
    const json written = io::scene_to_json(s);
    REQUIRE(written["animation"]["history"] == 16);
    REQUIRE(io::scene_from_json(written, "again", "").history == 16);
    const std::filesystem::path file =
        std::filesystem::temp_directory_path() /
        ("anthesis-scene-history-" + std::to_string(::getpid()) + ".json");
    io::save_scene(file.string(), s);
    const int loaded = io::load_scene(file.string()).history;
    std::filesystem::remove(file);
    REQUIRE(loaded == 16);
    s.history = 0;
    REQUIRE(io::scene_to_json(s)["animation"]["history"] == 0);
}

// ---- a scene of one flower is the flower ---------------------------------------------------
//
// A scene of one flower at the identity placement with no delay computes Simulation's
// states, bit for bit (the state hash and every other field), frame by frame: the same
// pushes (set while playing, cleared later), relax() calls, update()s of growth rates
// from the frame reached and from an earlier one, and bounded histories (scrubbed, so
// dropped frames are computed again with the setting and the push they had).

namespace {

// The scene of `p`'s flower alone, standing at the origin unturned, unscaled, undelayed.
SceneParams one_flower_scene(const Parameters& p) {
    SceneParams s;
    s.frames = p.animation.frames;
    s.interval = p.animation.interval;
    s.history = p.animation.history;
    s.threads = 1;
    SceneFlower f;
    f.params = p;
    s.flowers = {f};
    return s;
}

// The calls a user makes, to a Simulation and to the scene of its flower alike.
void set_push_on(Simulation& s, const std::optional<Push>& push) {
    s.set_push(push);
}
void set_push_on(SceneSimulation& s, const std::optional<Push>& push) {
    s.set_push(push ? std::optional<ScenePush>(ScenePush{0, *push}) : std::nullopt);
}
// (each keeps its own bound)
void update_to(Simulation& s, Parameters p, int from) {
    p.animation.history = s.parameters().animation.history;
    s.update(p, from);
}
void update_to(SceneSimulation& s, const Parameters& p, int from) {
    SceneParams next = s.parameters();
    next.flowers[0].params = p;
    s.update(next, from);
}
SceneFrame scene_frame_of(Simulation& s, int k) {
    const Flower& f = s.frame(k);
    return SceneFrame{f.frame, f.time, {f}, {}};
}
const SceneFrame& scene_frame_of(SceneSimulation& s, int k) {
    return s.frame(k);
}

// What a life is given: a push on `push` from frame push_from to push_to (set while the
// frames are played forward, as the app's drag sets it), frame relax_pushed settled under
// it and frame relax_free after it is released, growth rates changed at frame update_at
// once it is reached, and again from the earlier frame `rewind` once the last frame is
// reached (the push before it replayed from its record, the one after it lost alike).
struct OneFlowerLife {
    int push_from = 0, push_to = 0, relax_pushed = 0, relax_free = 0, update_at = 0;
    int rewind = 0;
    Push push;
};

// A Simulation of `p` (unbounded: the reference), one bounded by `bound`, and scenes of
// its flower alone, unbounded and bounded, given the same life: every frame of each the
// reference's, as it is played, and after the rewind, and then the `spots` asked again.
void require_one_flower_alike(const Parameters& p, const OneFlowerLife& life, int bound,
                              const std::vector<int>& spots) {
    Parameters bounded = p;
    bounded.animation.history = bound;
    Simulation alone(p), alone_bounded(bounded);
    SceneSimulation scene(one_flower_scene(p)), scene_bounded(one_flower_scene(bounded));
    auto on_all = [&](const auto& call) {
        call(alone);
        call(alone_bounded);
        call(scene);
        call(scene_bounded);
    };
    auto require_alike = [&](int k) {
        INFO("frame " << k);
        const SceneFrame expected = scene_frame_of(alone, k);
        REQUIRE(expected.flowers[0].frame == k);
        const std::uint64_t hash = state_hash(expected.flowers[0]);
        for (const SceneFrame* got :
             {&scene_frame_of(scene, k), &scene_frame_of(scene_bounded, k)}) {
            REQUIRE(got->flowers.size() == 1);
            REQUIRE(state_hash(got->flowers[0]) == hash);
            REQUIRE(difference(*got, expected) == "");
        }
        REQUIRE(state_hash(alone_bounded.frame(k)) == hash);
        REQUIRE(scene.error() == alone.error());
        REQUIRE(scene_bounded.computed_frames() == alone_bounded.computed_frames());
        REQUIRE(scene_bounded.kept_frames() == alone_bounded.kept_frames());
        REQUIRE(scene_bounded.kept_frames() <= std::max(bound, 2));
    };
    Parameters faster = p;
    faster.petal.growth[PetalChannel::Length].rate *= 1.5;
    faster.petal.growth[PetalChannel::Opening].rate *= 0.8;
    const int last = p.animation.frames - 1;
    for (int k = 0; k <= last; ++k) {
        if (k == life.push_from) {
            on_all([&](auto& s) { set_push_on(s, life.push); });
        }
        if (k == life.push_to) {
            on_all([&](auto& s) { set_push_on(s, std::nullopt); });
        }
        require_alike(k);
        if (k == life.relax_pushed || k == life.relax_free) {
            on_all([&](auto& s) { s.relax(k); });
            require_alike(k);
        }
        if (k == life.update_at) {
            on_all([&](auto& s) { update_to(s, faster, k); });
        }
    }
    Parameters slower = faster;
    slower.petal.growth[PetalChannel::Width].rate *= 0.7;
    on_all([&](auto& s) { update_to(s, slower, life.rewind); });
    REQUIRE(scene.computed_frames() == life.rewind);
    // Every frame again from the rewind on, then frames here and there (dropped ones, of
    // the bounded histories, computed again from the nearest kept before each).
    for (int k = life.rewind; k <= last; ++k) {
        require_alike(k);
    }
    for (int k : spots) {
        require_alike(k);
    }
    REQUIRE(scene_bounded.is_kept(life.relax_pushed));  // settled: never dropped
    REQUIRE(alone_bounded.is_kept(life.relax_pushed));
}

}  // namespace

namespace {

// A life of 240 frames: a push from frame 40 to 90, frame 60 settled under it and frame 100
// after it, growth rates changed at frame 130 and then from frame 75 (inside the push:
// frames 40..74 keep theirs, 75.. are computed free); and the frames asked for again.
OneFlowerLife whole_life(const Push& push) {
    OneFlowerLife life;
    life.push_from = 40;
    life.relax_pushed = 60;
    life.push_to = 90;
    life.relax_free = 100;
    life.update_at = 130;
    life.rewind = 75;
    life.push = push;
    return life;
}
const std::vector<int> kWholeLifeSpots = {45, 60, 61,  39,  40,  74,  75,  1,
                                          89, 90, 100, 131, 130, 239, 150, 59};

}  // namespace

TEST_CASE(
    "scene history: a scene of one flower is its Simulation, bit for bit: the default "
    "preset's 240 frames with a push, relax(), updates and a bounded history",
    "[scene][history]") {
    const Parameters p = testing::preset("default");
    REQUIRE(p.animation.frames == 240);
    REQUIRE(p.physics.enabled);
    const OneFlowerLife life = whole_life(Push{1, 14, Vec3(0.5, -0.3, 4.0), 3000.0});
    require_one_flower_alike(p, life, 8, kWholeLifeSpots);
    // The push shows (or the life would not test it): frame 60 differs from a flower left
    // alone.
    Simulation untouched(p);
    SceneSimulation pushed(one_flower_scene(p));
    pushed.frame(39);
    pushed.set_push(ScenePush{0, life.push});
    REQUIRE(state_hash(pushed.frame(60).flowers[0]) != state_hash(untouched.frame(60)));
}

TEST_CASE(
    "scene history: a scene of one flower is its Simulation, bit for bit, with collision "
    "avoidance: the default preset (the GA at work) and daisy-13",
    "[scene][history][slow]") {
    // The default flower's petals meet from frame 87 on, and the GA holds them back; the
    // daisy's 13 never do, but each frame takes the avoidance's path all the same (in
    // Release only: under the sanitizers the default flower covers that path).
    const std::vector<std::string> names = testing::kSanitized
                                               ? std::vector<std::string>{"default"}
                                               : std::vector<std::string>{"default", "daisy-13"};
    for (const std::string& name : names) {
        INFO(name);
        const Parameters p = testing::preset(name, {"collision.enabled=true"});
        REQUIRE(p.animation.frames == 240);
        REQUIRE(p.physics.enabled);
        REQUIRE(p.collision.response == CollisionResponse::GeneticAlgorithm);
        require_one_flower_alike(p, whole_life(Push{3, 15, Vec3(0.2, 0.4, 2.5), 3000.0}), 6,
                                 kWholeLifeSpots);
        if (name == "default") {
            SceneSimulation scene(one_flower_scene(p));
            int ga = 0;
            for (int k = 0; k < p.animation.frames; ++k) {
                for (const PetalState& petal : scene.frame(k).flowers[0].petals) {
                    ga += petal.ga_best.empty() ? 0 : 1;
                }
            }
            REQUIRE(ga > 0);
        }
    }
}

TEST_CASE(
    "scene history: a scene of one flower diverges where its Simulation does, and says so "
    "in its words, and the kinematic model alike",
    "[scene][history]") {
    const Parameters p = testing::preset(
        "default", {"physics.integrator=symplectic", "physics.springs.structural.stiffness=1000000",
                    "physics.stretch_limit=0", "physics.substeps=1"});
    Simulation alone(p);
    SceneSimulation scene(one_flower_scene(p));
    const Flower& last = alone.frame(p.animation.frames - 1);
    const SceneFrame& scene_last = scene.frame(p.animation.frames - 1);
    REQUIRE_FALSE(alone.error().empty());
    REQUIRE(scene.error() == alone.error());
    REQUIRE(scene.computed_frames() == alone.computed_frames());
    REQUIRE(scene_last.frame == last.frame);
    REQUIRE(state_hash(scene_last.flowers[0]) == state_hash(last));
    // Of several flowers, the one that diverged is named.
    SceneParams two = one_flower_scene(p);
    two.flowers.push_back(two.flowers[0]);
    two.flowers[0].params = testing::preset("default");
    two.flowers[1].placement.offset = Vec3(40.0, 0.0, 0.0);
    SceneSimulation both(two);
    both.frame(p.animation.frames - 1);
    REQUIRE(both.computed_frames() == alone.computed_frames());
    REQUIRE(both.error().find("the simulation diverged at frame ") == 0);
    REQUIRE(both.error().find(": flower 1's control points left every bound") != std::string::npos);

    // Collision detection on frame 0, the bud, as on every other (a clearance makes the
    // buds' nested petals count as touching); the kinematic model, bounded to 3 frames.
    const Parameters touching_bud =
        testing::preset("default", {"collision.enabled=true", "collision.clearance=0.2"});
    Simulation bud(touching_bud);
    SceneSimulation bud_scene(one_flower_scene(touching_bud));
    REQUIRE_FALSE(bud.frame(0).collisions.empty());
    REQUIRE(difference(bud_scene.frame(0), scene_frame_of(bud, 0)) == "");
    Parameters kinematic =
        testing::preset("fig-4-11", {"collision.enabled=true", "collision.clearance=0.2"});
    REQUIRE_FALSE(kinematic.physics.enabled);
    kinematic.animation.frames = 30;
    kinematic.animation.history = 3;
    Simulation k_alone(kinematic);
    SceneSimulation k_scene(one_flower_scene(kinematic));
    for (int k : scrub_order(kinematic.animation.frames, 2)) {
        INFO("frame " << k);
        REQUIRE(difference(k_scene.frame(k), scene_frame_of(k_alone, k)) == "");
    }
    REQUIRE_FALSE(k_alone.frame(0).collisions.empty());
    k_scene.relax(10);  // nothing to settle
    REQUIRE(k_scene.computed_frames() == kinematic.animation.frames);
}

TEST_CASE(
    "scene history: a push on one flower of two pulls that flower alone, in its own frame, "
    "and scene_forces draws it",
    "[scene][history]") {
    // Two default flowers far apart, the second placed, turned and scaled: pushed, it
    // grows as its Simulation pushed the same way in its own frame; the other as its
    // Simulation with nothing pushed.
    Parameters p = testing::preset("default");
    p.animation.frames = 30;
    SceneParams s = one_flower_scene(p);
    s.flowers.push_back(s.flowers[0]);
    s.flowers[1].params.seed = 11;
    s.flowers[1].placement = {Vec3(50.0, 10.0, 0.0), 70.0, 1.5};
    SceneSimulation scene(s);
    Simulation first(s.flowers[0].params), second(s.flowers[1].params);
    const Push push{2, 15, Vec3(-0.4, 0.2, 3.0), 2000.0};
    for (int k = 0; k < p.animation.frames; ++k) {
        if (k == 10) {
            scene.set_push(ScenePush{1, push});
            second.set_push(push);
        }
        if (k == 20) {  // every flower settles, the pushed one under the push
            scene.relax(k - 1);
            first.relax(k - 1);
            second.relax(k - 1);
        }
        INFO("frame " << k);
        const SceneFrame& f = scene.frame(k);
        REQUIRE(state_hash(f.flowers[0]) == state_hash(first.frame(k)));
        REQUIRE(state_hash(f.flowers[1]) == state_hash(second.frame(k)));
    }
    REQUIRE(scene.push().has_value());
    REQUIRE(scene.push()->flower == 1);
    // The forces drawn: each flower's, in merged() order, the push on the pushed flower.
    const int k = p.animation.frames - 1;
    const std::vector<PetalForces> forces = scene_forces(scene, k);
    const std::vector<PetalForces> a =
        flower_forces(first.parameters(), first.growth(), first.frame(k));
    const std::vector<PetalForces> b =
        flower_forces(second.parameters(), second.growth(), second.frame(k), &push);
    REQUIRE(forces.size() == merged(s, scene.frame(k)).petals.size());
    REQUIRE(forces.size() == a.size() + b.size());
    for (std::size_t j = 0; j < forces.size(); ++j) {
        INFO("petal " << j);
        const PetalForces& want = j < a.size() ? a[j] : b[j - a.size()];
        REQUIRE(same_bits(forces[j].mass, want.mass));
        REQUIRE(same_bits(forces[j].push, want.push));
        for (std::size_t c = 0; c < 4; ++c) {
            REQUIRE(same_bits(forces[j].growth[c], want.growth[c]));
        }
    }
    REQUIRE(forces[a.size() + 2].push[15].norm() > 0.0);  // the pull shows
    REQUIRE(forces[2].push[15].norm() == 0.0);
    scene.set_push(std::nullopt);
    REQUIRE(scene_forces(scene, k)[a.size() + 2].push[15].norm() == 0.0);
}
