// garden/flowers:<n>/threads:<t>: a garden of n default flowers, the whole 240-frame
// life-cycle of its SceneSimulation on t worker threads (MODEL.md §15). The garden is the bed
// scene's (assets/scenes/bed-3x3.json) with more flowers: garden() on a grid, 10 cm apart,
// each turned at random, collision detection and avoidance (the GA) on for all; but no
// ground, so that what is measured is flowers beside flowers (the default flower's petals
// reach the bed's ground at -1 cm as they open, and the GA then runs for them in most
// frames: one flower's life costs some 70 times the lifecycle/default one). Simulation
// only, no tessellation. Wall-clock time (UseRealTime: the work is spread over threads).
// Counters: fps (frames per wall second), worst_ms (the slowest frame), contacts (between
// flowers, over the whole life).
#include "anthesis/scene.hpp"
#include "common.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>

namespace {

anthesis::SceneParams garden_scene(int flowers, int threads) {
    anthesis::SceneParams scene;
    scene.frames = 240;
    scene.interval = 0.05;
    scene.collision = true;
    scene.threads = threads;
    anthesis::GardenParams g;
    g.layout = anthesis::GardenLayout::Grid;
    g.count = flowers;
    g.spacing = 10.0;
    g.seed = 1;
    anthesis::SceneFlower flower;
    flower.params = anthesis::bench::default_flower(0, false);  // the scene turns collision on
    scene.flowers = anthesis::garden(g, flower);
    return scene;
}

void garden(benchmark::State& state) {
    const anthesis::SceneParams scene =
        garden_scene(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
    using clock = std::chrono::steady_clock;
    double seconds = 0.0, worst = 0.0;
    std::size_t contacts = 0;
    int frames = 0;
    for (auto _ : state) {
        const auto t0 = clock::now();
        anthesis::SceneSimulation sim(scene);
        contacts = 0;
        for (int k = 0; k < sim.frame_count(); ++k) {
            const auto f0 = clock::now();
            contacts += sim.frame(k).contacts.size();
            worst = std::max(worst, std::chrono::duration<double>(clock::now() - f0).count());
        }
        frames = sim.computed_frames();
        seconds += std::chrono::duration<double>(clock::now() - t0).count();
        if (!sim.error().empty()) {
            state.SkipWithError(sim.error().c_str());
        }
    }
    const double lives = static_cast<double>(state.iterations());
    state.counters["fps"] = frames * lives / seconds;
    state.counters["worst_ms"] = 1e3 * worst;
    state.counters["contacts"] = static_cast<double>(contacts);
}

}  // namespace

BENCHMARK(garden)
    ->Name("garden")
    ->ArgNames({"flowers", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({10, 1})
    ->Args({10, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK(garden)
    ->Name("garden")
    ->ArgNames({"flowers", "threads"})
    ->Args({100, 1})
    ->Args({100, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
