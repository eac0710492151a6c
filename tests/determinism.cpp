// Determinism, as Box2D's determinism test does it: the state hash (anthesis/state_hash.hpp)
// of a run is compared with a committed golden value, so any change to the simulation's
// results, down to the last bit of one coordinate, fails here; and a scene gives the same
// hash on every frame for 1, 2 and 4 threads. The Release and the sanitizer build (make
// test) must both give the golden values: the build type must not change the floating
// point. tests/determinism.sh checks that anthesis-render --hash and the app's
// --print-hash print the same default-preset hash.
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/state_hash.hpp"
#include "io/scene.hpp"
#include "support/presets.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using anthesis::Flower;
using anthesis::SceneParams;
using anthesis::SceneSimulation;
using anthesis::Simulation;
using anthesis::state_hash;
using anthesis::testing::preset;

namespace {

// A frame and its committed state hash.
struct Checkpoint {
    int frame;
    std::uint64_t hash;
};

// The golden hashes. The last of each is the one that matters; the earlier ones say how
// soon a change shows. The default preset's frame 239 is also in tests/determinism.sh.
// Update them ONLY when a change to the simulation's results is intended (see mismatch()).
const std::vector<Checkpoint> kDefault = {
    {0, 0x341c112d2bfd8f0eULL},   {1, 0x385104c480b4336fULL},   {60, 0x03815ebde80b18c6ULL},
    {120, 0xe24215a442e67bc6ULL}, {180, 0x46b210f9655ac58cULL}, {239, 0xa01438399bb1c709ULL},
};
const std::vector<Checkpoint> kDefaultCollision = {
    {0, 0x341c112d2bfd8f0eULL},   {1, 0x385104c480b4336fULL},   {60, 0x03815ebde80b18c6ULL},
    {120, 0xc135e3794a0816d5ULL}, {180, 0x1fdfe7a9798ba537ULL}, {239, 0x1cb39d21f06ed79eULL},
};
const std::vector<Checkpoint> kFig75 = {
    {0, 0x61277c5b6b4b35d0ULL},   {1, 0xd8be50715cfbfeb5ULL},   {60, 0x875c506a68042aa5ULL},
    {120, 0x2cd0852d51feeff0ULL}, {180, 0x5e6d95f4c8f6f239ULL}, {239, 0x34cba6edc3aa235bULL},
};

// What a failed comparison says: which run, the first checkpoint that differs (and the
// last that still matched), and the lines to paste if the change is intended.
std::string mismatch(const std::string& what, const std::vector<Checkpoint>& golden,
                     const std::vector<std::uint64_t>& got) {
    std::ostringstream out;
    std::size_t first = 0;
    while (first < golden.size() && golden[first].hash == got[first]) {
        ++first;
    }
    out << "The state hash of " << what << " is not the committed one: the simulation's "
        << "results changed (bit for bit).\n";
    out << "First differs at frame " << golden[first].frame << ": got "
        << anthesis::hash_hex(got[first]) << ", committed "
        << anthesis::hash_hex(golden[first].hash)
        << (first == 0 ? " (so from the very first frame: the bud or the preset changed)"
                       : "; frame " + std::to_string(golden[first - 1].frame) + " still matches")
        << ".\n";
    out << "If the change was not meant to alter results (a refactor, an optimisation, a "
           "compiler flag), it did: find the first frame that differs with\n"
           "  anthesis-render --frames 0:239 --hash   (this build against one before the "
           "change)\n"
           "If the change IS meant to alter the simulation's results, replace the golden "
           "values in tests/determinism.cpp with\n";
    for (std::size_t k = 0; k < golden.size(); ++k) {
        out << "    {" << golden[k].frame << ", 0x" << anthesis::hash_hex(got[k]) << "ULL},\n";
    }
    out << "(and, for the default preset's frame 239, the golden hash in tests/determinism.sh),"
           " and say so in the commit.";
    return out.str();
}

// Computes `params` up to the last checkpoint and compares each checkpoint's hash.
void check_golden(const std::string& what, const anthesis::Parameters& params,
                  const std::vector<Checkpoint>& golden) {
    Simulation sim(params);
    std::vector<std::uint64_t> got;
    for (const Checkpoint& c : golden) {
        const Flower& f = sim.frame(c.frame);
        REQUIRE(sim.error().empty());
        REQUIRE(f.frame == c.frame);
        got.push_back(state_hash(f));
    }
    bool same = true;
    for (std::size_t k = 0; k < golden.size(); ++k) {
        same = same && got[k] == golden[k].hash;
    }
    if (!same) {
        FAIL(mismatch(what, golden, got));
    }
    SUCCEED(what << ": every checkpoint's state hash is the committed one");
}

}  // namespace

TEST_CASE("determinism: the state hash covers every control point, velocity and seed") {
    Simulation sim(preset("default"));
    const Flower base = sim.frame(3);
    const std::uint64_t h = state_hash(base);
    CHECK(state_hash(base) == h);  // a function of the state alone
    CHECK(state_hash(sim.frame(4)) != h);
    // One ulp anywhere changes it.
    auto nudged = [](double v) { return std::nextafter(v, 1e300); };
    Flower f = base;
    f.petals[4].patch.p[15].z() = nudged(f.petals[4].patch.p[15].z());
    CHECK(state_hash(f) != h);
    f = base;
    f.petals[0].velocity[7].x() = nudged(f.petals[0].velocity[7].x());
    CHECK(state_hash(f) != h);
    f = base;
    REQUIRE(!f.seeds.empty());
    f.seeds.back().position.y() = nudged(f.seeds.back().position.y());
    CHECK(state_hash(f) != h);
    f = base;
    f.seeds.front().radius = nudged(f.seeds.front().radius);
    CHECK(state_hash(f) != h);
    f = base;
    anthesis::PointLag lag{};
    lag[3][1] = 0.05;
    anthesis::set_lag(f.petals[1], lag);
    CHECK(state_hash(f) != h);
    f = base;
    std::swap(f.petals[0], f.petals[1]);  // the order counts
    CHECK(state_hash(f) != h);
    // Diagnostics are not state.
    f = base;
    f.cost.simulate_ms += 1.0;
    f.petals[2].ga_best.push_back(1.0);
    CHECK(state_hash(f) == h);
    CHECK(anthesis::state_hash_line(239, 0x0123456789abcdefULL) ==
          "state hash frame 239: 0123456789abcdef");
}

TEST_CASE("determinism: the default preset's 240 frames give the committed state hash") {
    const anthesis::Parameters p = preset("default");
    REQUIRE(p.animation.frames == 240);
    REQUIRE(!p.collision.enabled);
    check_golden("the default preset", p, kDefault);
}

TEST_CASE("determinism: the default preset with collision avoidance gives the committed hash") {
    const anthesis::Parameters p = preset("default", {"collision.enabled=true"});
    REQUIRE(p.physics.enabled);
    REQUIRE(p.collision.response == anthesis::CollisionResponse::GeneticAlgorithm);
    check_golden("the default preset with collision.enabled=true (the GA)", p, kDefaultCollision);
}

TEST_CASE("determinism: fig-7-5 (the GA at work) gives the committed state hash", "[slow]") {
    const anthesis::Parameters p = preset("fig-7-5");
    REQUIRE(p.collision.enabled);
    // The GA must have run, or this would not cover it.
    Simulation sim(p);
    int ga = 0;
    for (int k = 0; k <= kFig75.back().frame; ++k) {
        for (const auto& petal : sim.frame(k).petals) {
            ga += petal.ga_best.empty() ? 0 : 1;
        }
    }
    CHECK(ga > 0);
    check_golden("fig-7-5", p, kFig75);
}

namespace {

// Every frame's state hash of `scene` run on `threads` threads.
std::vector<std::uint64_t> scene_hashes(SceneParams scene, int threads) {
    scene.threads = threads;
    SceneSimulation sim(std::move(scene));
    std::vector<std::uint64_t> out;
    for (int k = 0; k < sim.frame_count(); ++k) {
        out.push_back(state_hash(sim.frame(k)));
    }
    REQUIRE(sim.error().empty());
    return out;
}

// How many petal-frames the GA ran for, and how many contacts (between flowers, with the
// ground) the hierarchy found.
std::pair<int, int> ga_and_contacts(SceneParams scene) {
    scene.threads = 1;
    SceneSimulation sim(std::move(scene));
    int ga = 0, contacts = 0;
    for (int k = 0; k < sim.frame_count(); ++k) {
        const anthesis::SceneFrame& f = sim.frame(k);
        for (const Flower& flower : f.flowers) {
            for (const auto& petal : flower.petals) {
                ga += petal.ga_best.empty() ? 0 : 1;
            }
        }
        for (const anthesis::SceneContact& c : f.contacts) {
            contacts += c.flower >= 0 ? 1 : 0;
        }
    }
    return {ga, contacts};
}

void check_threads(const SceneParams& scene) {
    const std::vector<std::uint64_t> one = scene_hashes(scene, 1);
    for (int threads : {2, 4}) {
        const std::vector<std::uint64_t> other = scene_hashes(scene, threads);
        REQUIRE(other.size() == one.size());
        for (std::size_t k = 0; k < one.size(); ++k) {
            INFO(threads << " threads, frame " << k << ": " << anthesis::hash_hex(other[k])
                         << " against " << anthesis::hash_hex(one[k]) << " on 1 thread");
            REQUIRE(other[k] == one[k]);
        }
    }
}

}  // namespace

TEST_CASE("determinism: bed-3x3 gives the same state hash every frame on 1, 2 and 4 threads") {
    // Its first 120 frames (all 240 take minutes under the sanitizers).
    SceneParams bed = anthesis::io::load_scene(std::string(ANTHESIS_SCENE_DIR) + "/bed-3x3.json",
                                               {"animation.frames=120"});
    REQUIRE(bed.flowers.size() == 9);
    REQUIRE(bed.collision);
    check_threads(bed);
}

TEST_CASE("determinism: a garden whose flowers touch gives the same hash on 1, 2 and 4 threads") {
    // Four default flowers 6 cm apart on a grid: they would meet as they open, so the GA
    // runs against the neighbouring flowers.
    SceneParams s;
    anthesis::GardenParams g;
    g.count = 4;
    g.spacing = 6.0;
    g.seed = 3;
    anthesis::SceneFlower flower;
    flower.params = preset("default");
    s.flowers = anthesis::garden(g, flower);
    s.collision = true;
    s.ground = {true, -1.0};
    s.frames = 120;
    const auto [ga, contacts] = ga_and_contacts(s);
    CHECK(ga > 0);  // the GA kept them apart, against the neighbouring flowers
    INFO("contacts: " << contacts);
    check_threads(s);
}
