// The cost of the mass-spring model (MODEL.md §7–§8; the step/petal target: §15).
// - step/petal: one implicit (Baraff-Witkin) step of one petal's net (12 free masses, 58
//   springs), against physics/step/symplectic, one explicit step, the baseline.
// - kinematic/frame/<petals>: one frame of the closed-form kinematic model (what the
//   thesis's first model costs), the baseline of frame/petals:<n>/ga:0 (bench/frame.cpp).
// The counter per_petal_step is what docs/BENCHMARKS.md reports. CPU time.
#include "anthesis/bud_nesting.hpp"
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

void kinematic_frame(benchmark::State& state) {
    // The wide ovate petal of the figure presets, with the automatic bud (not the default
    // preset's slender nested one): the flower these numbers were first taken on.
    anthesis::Parameters params;
    params.petal.control_points = anthesis::petal_shape(anthesis::PetalShape::Ovate);
    params.petal.nesting = 0.0;
    params.petal.growth[anthesis::PetalChannel::Width] = {1.0, 1.45, 1.1};
    params.petal.growth[anthesis::PetalChannel::Curvature] = {1.0, 0.45, 1.0};
    params.petal.growth[anthesis::PetalChannel::Opening] = {-12.0, 70.0, 1.1};
    params.petal.count = static_cast<int>(state.range(0));
    const anthesis::FlowerGrowth growth = anthesis::make_growth(params);
    const double t = 101 * params.animation.interval;  // mid-opening
    for (auto _ : state) {
        const anthesis::Flower next = anthesis::grow_kinematic(params, growth, t, 101);
        benchmark::DoNotOptimize(next.petals.back().patch.p[15]);
    }
}

}  // namespace

BENCHMARK_CAPTURE(step, implicit, true)->Name("step/petal");
BENCHMARK_CAPTURE(step, symplectic, false)->Name("physics/step/symplectic");
BENCHMARK(kinematic_frame)->Name("kinematic/frame")->Arg(5)->Arg(13)->Arg(34)->Arg(89);
