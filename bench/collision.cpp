// collision/...: the cost of collision detection and avoidance (MODEL.md §11–§12).
// - collision/hull: one convex-hull test (GJK on 16 + 16 control points), against
//   collision/exact/24: the exact checker on the same petal pair (two 24-step tessellations,
//   their box trees and the triangle tests), and collision/hierarchy: hull tests,
//   subdivision and exact leaves (depth 3, 4-step leaves).
// Whole frames with and without collision avoidance: frame/petals:<n>/ga:<0|1>
// (bench/frame.cpp). CPU time.
#include "anthesis/collision_avoidance.hpp"
#include "anthesis/simulation.hpp"

#include <benchmark/benchmark.h>

namespace {

using anthesis::Vec3;

// The fig. 7.5 flower (assets/presets/fig-7-5.json, built here so the benchmark needs no
// files): the narrow nested bud, widening and flattening faster than it opens, with the
// softer bending springs of the thesis's figures.
anthesis::Parameters fig_7_5(int petals, bool avoid) {
    anthesis::Parameters p;
    p.petal.control_points = anthesis::slender_ovate_petal();
    p.physics.flexion.stiffness = 1500.0;
    p.petal.count = petals;
    p.petal.nesting = 0.02;
    p.petal.growth[anthesis::PetalChannel::Opening] = {0.0, 30.0, 0.6};
    p.petal.growth[anthesis::PetalChannel::Width] = {1.0, 5.0, 1.1};
    p.petal.growth[anthesis::PetalChannel::Curvature] = {1.0, 0.1, 1.0};
    p.physics.gravity = Vec3::Zero();
    p.collision.enabled = avoid;
    return p;
}

// Two neighbouring petals of the crossing flower at frame 150.
std::pair<anthesis::BezierPatch, anthesis::BezierPatch> touching_pair() {
    anthesis::Simulation sim(fig_7_5(5, false));
    const anthesis::Flower& f = sim.frame(150);
    const auto pairs = anthesis::exact_collisions(f);
    const auto [a, b] = pairs.empty() ? std::pair{0, 1} : pairs.front();
    return {f.petals[static_cast<std::size_t>(a)].patch,
            f.petals[static_cast<std::size_t>(b)].patch};
}

void hull(benchmark::State& state) {
    const auto [a, b] = touching_pair();
    for (auto _ : state) {
        benchmark::DoNotOptimize(anthesis::hulls_overlap(a.p.data(), 16, b.p.data(), 16));
    }
}

void exact(benchmark::State& state) {
    const auto [a, b] = touching_pair();
    const int steps = static_cast<int>(state.range(0));
    for (auto _ : state) {
        const anthesis::TriangleTree ta(anthesis::patch_mesh(a, steps)),
            tb(anthesis::patch_mesh(b, steps));
        benchmark::DoNotOptimize(ta.intersects(tb));
    }
}

void hierarchy(benchmark::State& state) {
    const auto [a, b] = touching_pair();
    for (auto _ : state) {
        benchmark::DoNotOptimize(anthesis::patch_collision(a, b).collide);
    }
}

}  // namespace

BENCHMARK(hull)->Name("collision/hull");
BENCHMARK(exact)->Name("collision/exact")->Arg(24);
BENCHMARK(hierarchy)->Name("collision/hierarchy");
