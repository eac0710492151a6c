// physics/...: the cost of the mass-spring model (issue "Physics").
// - physics/step/implicit and physics/step/symplectic: one integration step of one
//   petal's net (12 free masses, 58 springs), the explicit step as the baseline.
// - physics/frame/<petals> against kinematic/frame/<petals>: one frame of a flower with
//   that many petals (4 substeps each), against the closed-form kinematic frame.
// The counter per_petal_step is what docs/BENCHMARKS.md reports.
#include "anthesis/petal_physics.hpp"
#include "support/patches.hpp"

#include <benchmark/benchmark.h>

namespace {

using anthesis::Vec3;

void step(benchmark::State& state, bool implicit) {
    anthesis::NetParams p;
    anthesis::PetalNet net =
        anthesis::PetalNet::from_patch(anthesis::testing::lanceolate_base_patch(), 1.0, p);
    const anthesis::PetalNet start = net;
    int n = 0;
    for (auto _ : state) {
        if (++n == 1000) {  // keep it near rest, away from any steady state
            net = start;
            n = 0;
        }
        if (implicit) {
            anthesis::implicit_euler_step(net, p, 1e-3);
        } else {
            anthesis::symplectic_euler_step(net, p, 1e-3);
        }
        benchmark::DoNotOptimize(net.x[15]);
    }
    state.counters["per_petal_step"] =
        benchmark::Counter(static_cast<double>(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void frame(benchmark::State& state, bool physics) {
    anthesis::Parameters params;
    params.petal.count = static_cast<int>(state.range(0));
    const anthesis::FlowerGrowth growth(params);
    const anthesis::Flower start = anthesis::physics_start(params, growth);
    const double t0 = 100 * params.animation.interval;  // mid-opening
    anthesis::Flower previous = anthesis::physics_frame(params, growth, start, t0, 100);
    for (auto _ : state) {
        if (physics) {
            const anthesis::Flower next = anthesis::physics_frame(
                params, growth, previous, t0 + params.animation.interval, 101);
            benchmark::DoNotOptimize(next.petals.back().patch.p[15]);
        } else {
            const anthesis::Flower next =
                anthesis::grow_kinematic(params, growth, t0 + params.animation.interval, 101);
            benchmark::DoNotOptimize(next.petals.back().patch.p[15]);
        }
    }
    const double steps =
        static_cast<double>(state.iterations()) * params.petal.count * params.physics.substeps;
    state.counters["per_petal_step"] =
        benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

BENCHMARK_CAPTURE(step, implicit, true)->Name("physics/step/implicit");
BENCHMARK_CAPTURE(step, symplectic, false)->Name("physics/step/symplectic");
BENCHMARK_CAPTURE(frame, physics, true)->Name("physics/frame")->Arg(5)->Arg(21)->Arg(89);
BENCHMARK_CAPTURE(frame, kinematic, false)->Name("kinematic/frame")->Arg(5)->Arg(21)->Arg(89);
