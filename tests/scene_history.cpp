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
#include "anthesis/scene.hpp"
#include "io/scene.hpp"
#include "support/presets.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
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
