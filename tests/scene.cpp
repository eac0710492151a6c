#include "anthesis/scene.hpp"
#include "io/exporters.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using anthesis::Flower;
using anthesis::GardenLayout;
using anthesis::GardenParams;
using anthesis::SceneFlower;
using anthesis::SceneParams;
using anthesis::SceneSimulation;
using anthesis::Vec3;
using anthesis::testing::preset;

namespace {

SceneFlower default_flower() {
    SceneFlower f;
    f.params = preset("default");
    return f;
}

// A square bed of `count` default flowers `spacing` apart (seed 3), above the ground at −1.
SceneParams bed(int count, double spacing, bool collision, int threads) {
    SceneParams s;
    GardenParams g;
    g.count = count;
    g.spacing = spacing;
    g.seed = 3;
    s.flowers = anthesis::garden(g, default_flower());
    s.collision = collision;
    s.ground = {true, -1.0};
    s.threads = threads;
    return s;
}

// A 2×2 bed close enough to meet as it opens, for 120 frames.
SceneParams small_bed(int threads) {
    SceneParams s = bed(4, 6.0, true, threads);
    s.frames = 120;
    return s;
}

std::string scene_text(SceneSimulation& sim, int frame) {
    std::string out;
    const auto& flowers = sim.frame(frame).flowers;
    for (std::size_t i = 0; i < flowers.size(); ++i) {
        out += anthesis::io::state_text(flowers[i], sim.flower_parameters(i), sim.growth(i));
    }
    return out;
}

}  // namespace

TEST_CASE("scene: gardens on a grid, at random and by phyllotaxis") {
    GardenParams g;
    g.count = 9;
    g.spacing = 7.0;
    auto grid = anthesis::garden(g, default_flower());
    REQUIRE(grid.size() == 9);
    CHECK(grid[0].placement.offset.isApprox(Vec3(-7, -7, 0)));
    CHECK(grid[8].placement.offset.isApprox(Vec3(7, 7, 0)));
    CHECK(grid[0].params.seed != grid[1].params.seed);  // each flower its own seed
    g.layout = GardenLayout::Random;
    g.count = 12;
    g.width = g.depth = 30.0;
    g.scale_min = 0.8;
    g.scale_max = 1.2;
    const auto random = anthesis::garden(g, default_flower());
    REQUIRE(random.size() == 12);
    for (std::size_t a = 0; a < random.size(); ++a) {
        CHECK(std::abs(random[a].placement.offset.x()) <= 15.0);
        CHECK(random[a].placement.scale >= 0.8);
        CHECK(random[a].placement.scale <= 1.2);
        for (std::size_t b = a + 1; b < random.size(); ++b) {
            CHECK((random[a].placement.offset - random[b].placement.offset).norm() >= 7.0);
        }
    }
    g.count = 400;  // cannot fit at 7 cm in 30 × 30: fewer, never too close
    CHECK(anthesis::garden(g, default_flower()).size() < 400);
    g.layout = GardenLayout::Phyllotaxis;
    g.count = 21;
    g.spacing = 2.0;
    const auto head = anthesis::garden(g, default_flower());
    REQUIRE(head.size() == 21);
    for (int k = 0; k < 21; ++k) {
        CHECK(head[static_cast<std::size_t>(k)].placement.offset.head<2>().norm() ==
              Approx(2.0 * std::sqrt(k + 0.5)));
    }
    // Same seed, same garden.
    CHECK(anthesis::garden(g, default_flower())[5].placement == head[5].placement);
}

TEST_CASE("scene: flowers stand where they are placed, and a delayed one waits as a bud") {
    SceneParams s;
    SceneFlower a = default_flower(), b = default_flower();
    b.placement = {Vec3(20, 0, 1), 45.0, 0.5};
    b.delay = 1.0;  // 20 frames
    s.flowers = {a, b};
    s.frames = 30;
    SceneSimulation sim(s);
    anthesis::Simulation alone(a.params);
    const auto& f10 = sim.frame(10);
    CHECK(f10.flowers[1].frame == 0);  // still the bud
    CHECK(sim.frame(25).flowers[1].frame == 5);
    // Flower 0 grows exactly as it would alone; flower 1 is flower 0's frame 5, placed.
    CHECK(anthesis::io::state_text(sim.frame(25).flowers[0], sim.flower_parameters(0),
                                   sim.growth(0)) ==
          anthesis::io::state_text(alone.frame(25), alone.parameters(), alone.growth()));
    const Flower world = anthesis::merged(s, sim.frame(25));
    REQUIRE(world.petals.size() == 10);
    for (std::size_t k = 0; k < 16; ++k) {
        const Vec3 want = b.placement.apply(alone.frame(5).petals[2].patch.p[k]);
        CHECK((world.petals[7].patch.p[k] - want).norm() < 1e-12);
    }
    CHECK(world.seeds.front().radius == Approx(2.0 * world.seeds.back().radius).epsilon(0.5));
}

TEST_CASE("scene: 1, 2 and 4 threads give bit-identical states") {
    SceneSimulation one(small_bed(1)), two(small_bed(2)), four(small_bed(4));
    // By frame 119 the flowers meet: the GA has run against neighbouring flowers.
    int ga = 0;
    for (int k = 60; k < 120; ++k) {
        for (const Flower& f : one.frame(k).flowers) {
            for (const auto& p : f.petals) {
                ga += p.ga_best.empty() ? 0 : 1;
            }
        }
    }
    CHECK(ga > 0);
    for (int f : {0, 60, 90, 119}) {
        INFO("frame " << f);
        const std::string want = scene_text(one, f);
        CHECK(scene_text(two, f) == want);
        CHECK(scene_text(four, f) == want);
        CHECK(two.frame(f).contacts == one.frame(f).contacts);
    }
}

TEST_CASE("scene: obstacles reach each flower in its own frame") {
    SceneParams s;
    SceneFlower f = default_flower();
    f.placement = {Vec3(10, 0, 0), 90.0, 2.0};
    s.flowers = {f};
    anthesis::Obstacle ball;
    ball.centre = Vec3(10, 4, 2);
    ball.radius = 1.0;
    s.obstacles = {ball};
    s.ground = {true, -1.0};
    SceneSimulation sim(s);
    const Flower& bud = sim.frame(0).flowers[0];
    const anthesis::Environment env = sim.environment(0, {&bud});
    REQUIRE(env.obstacles.size() == 1);
    CHECK(env.obstacles[0].radius == Approx(0.5));
    CHECK(f.placement.apply(env.obstacles[0].centre).isApprox(ball.centre));
    CHECK(env.ground.enabled);
    CHECK(env.ground.height == Approx(-0.5));
}

namespace {

// Frames of a scene where the exact checker (32 steps) finds flowers meeting each other,
// and frames where a petal enters an obstacle or the ground; and the last frame. Every
// `stride`-th frame is checked (every frame unless given).
struct SceneRun {
    int between_flowers = 0, into_obstacles = 0;
    std::vector<Flower> last;
};

SceneRun run_exact(const SceneParams& s, int stride = 1) {
    SceneSimulation sim(s);
    SceneRun r;
    for (int k = 0; k < sim.frame_count(); k += stride) {
        const auto contacts =
            anthesis::exact_scene_contacts(s, sim.frame(k), anthesis::kExactCheckSteps);
        bool flowers = false, obstacles = false;
        for (const auto& c : contacts) {
            (c.other_flower >= 0 ? flowers : obstacles) = true;
        }
        r.between_flowers += flowers ? 1 : 0;
        r.into_obstacles += obstacles ? 1 : 0;
    }
    REQUIRE(sim.error().empty());
    r.last = sim.frame(sim.frame_count() - 1).flowers;
    return r;
}

SceneParams bed_3x3(bool collision) {
    return bed(9, 10.0, collision, 2);
}

// A 13-petal default flower beside a wall whose face stands at x = 3.
SceneParams wall_13(bool collision) {
    SceneParams s;
    SceneFlower f = default_flower();
    f.params = preset("default", {"petals.count=13"});
    s.flowers = {f};
    anthesis::Obstacle wall;
    wall.shape = anthesis::ObstacleShape::Box;
    wall.centre = Vec3(3.5, 0, 2);
    wall.half = Vec3(0.5, 8, 6);
    s.obstacles = {wall};
    s.collision = collision;
    s.threads = 2;
    return s;
}

// How far the petals' surfaces reach along ±x.
double reach(const Flower& fl, double sign) {
    double r = 0;
    for (const auto& p : fl.petals) {
        for (const Vec3& q : anthesis::patch_mesh(p.patch, 32).vertices) {
            r = std::max(r, sign * q.x());
        }
    }
    return r;
}

}  // namespace

// (Each scene's two runs are separate cases, so CTest runs them side by side.)
TEST_CASE("scene: in a 3x3 bed the flowers meet without collision detection",
          "[slow][release-only]") {
    const SceneRun without = run_exact(bed_3x3(false));
    INFO("frames with flowers intersecting: " << without.between_flowers << " of 240");
    CHECK(without.between_flowers >= 24);
}

TEST_CASE("scene: in a 3x3 bed with collision detection the flowers never meet",
          "[slow][release-only]") {
    const SceneRun with = run_exact(bed_3x3(true));
    CHECK(with.between_flowers == 0);
    CHECK(with.into_obstacles == 0);  // nor the ground
}

TEST_CASE("scene: a 13-petal flower grows into a wall without collision detection", "[slow]") {
    // Every frame in Release; every 4th under the sanitizers, where the exact checker is
    // this case's whole cost (docs/RELIABILITY.md, "Where each case runs").
    const int stride = anthesis::testing::sample_size(1, 4);
    const SceneRun without = run_exact(wall_13(false), stride);
    INFO("frames in the wall: " << without.into_obstacles << " of those checked");
    CHECK(without.into_obstacles * stride >= 24);
    CHECK(reach(without.last[0], 1.0) > 5.0);  // through the face at x = 3
}

TEST_CASE("scene: a 13-petal flower against a wall never enters it and opens on its free side",
          "[slow][release-only]") {
    const SceneRun with = run_exact(wall_13(true));
    CHECK(with.into_obstacles == 0);
    anthesis::Simulation alone(preset("default", {"petals.count=13"}));
    const Flower& free = alone.frame(alone.frame_count() - 1);
    // Away from the wall the petals reach as far as a free flower's; at it, they stop.
    CHECK(reach(with.last[0], -1.0) == Approx(reach(free, -1.0)).epsilon(0.1));
    CHECK(reach(with.last[0], 1.0) < 3.0);
}
