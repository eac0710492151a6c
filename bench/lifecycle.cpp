// lifecycle/default: the default preset's whole animation with collision avoidance on
// (the GA): a fresh Simulation, all 240 frames computed and each tessellated at the
// preset's render.tessellation, as the app plays it from the start (MODEL.md §15). CPU time of
// the benchmark's thread (the work is single-threaded). Counters: seconds per life-cycle,
// fps (frames per CPU second), peak_heap_MB (the most the heap held during the run above
// what it held before; bench/memory.cpp counts it) and process_max_rss_MB (the process's
// peak resident set so far, getrusage: whatever ran before in the same process counts).
#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/simulation.hpp"
#include "common.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>

namespace {

void lifecycle(benchmark::State& state) {
    const anthesis::Parameters params = anthesis::bench::default_flower(0, true);
    double peak = 0.0, seconds = 0.0;
    int frames = 0;
    for (auto _ : state) {
        const double t0 = anthesis::bench::thread_cpu_seconds();
        anthesis::bench::reset_heap_peak();
        const std::int64_t before = anthesis::bench::heap_stats().current;
        anthesis::Simulation sim(params);
        for (int k = 0; k < sim.frame_count(); ++k) {
            const anthesis::FlowerMesh mesh =
                anthesis::tessellate(sim.frame(k), params.render.tessellation);
            benchmark::DoNotOptimize(mesh.vertices.data());
        }
        frames = sim.computed_frames();
        peak = std::max(peak, static_cast<double>(anthesis::bench::heap_stats().peak - before));
        seconds += anthesis::bench::thread_cpu_seconds() - t0;
        if (!sim.error().empty()) {
            state.SkipWithError(sim.error().c_str());
        }
    }
    const double lives = static_cast<double>(state.iterations());
    state.counters["seconds"] = seconds / lives;
    state.counters["fps"] = frames * lives / seconds;
    state.counters["peak_heap_MB"] = peak / (1024.0 * 1024.0);
    state.counters["process_max_rss_MB"] = anthesis::bench::max_rss_mb();
}

}  // namespace

BENCHMARK(lifecycle)->Name("lifecycle/default")->Iterations(3)->Unit(benchmark::kSecond);
