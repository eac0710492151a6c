// frame/petals:<n>/ga:<0|1>: what one frame of the default flower with n petals costs on
// average over its whole life (targets: MODEL.md §15): the physics of every petal, collision
// avoidance with the GA (ga:1; ga:0 has collision off) and the tessellation of every petal at the
// preset's render.tessellation, as the app computes and draws a frame.
//
// The flower's 240 frames are computed once per parameter set (not timed; kept in a
// static). Each iteration then computes frame k + 1 from the stored frame k with the call
// Simulation::frame makes (physics_frame_avoiding or physics_frame) and tessellates it,
// k running over all 239 steps of the life in the order k = 97·i mod 239 (239 is prime),
// so that any run of iterations samples the whole life evenly. Times are CPU time of the
// benchmark's thread (the work is single-threaded). Counters:
// - life_mean_ms, worst_ms: the mean and the worst frame of the one pass that computed
//   the reference, all 239 frames (CPU time, the same work as an iteration);
// - ga_runs: petals per frame the GA ran for (ga_best non-empty), over the whole life;
// - sampled: the frames the timed iterations computed (≥ 239: every frame at least once).
//
// preset/<name>/ga:<0|1>: the same for a shipped preset (daisy-13, head-21, sunflower), with
// its own bud (bud_nesting.hpp imbricate_bud), and the profile of its reference life:
// physics_ms and avoid_ms, a frame's mean growth-and-physics and collision avoidance
// (Flower::cost, wall-clock, on top of one another), and the share of frames where a
// petal of the exact checker's pairs (32 steps) intersects, intersecting_frames; and
// avoid_ms's profile (Flower::Cost), a frame's mean: query_ms in the hierarchy's queries
// (box, hull and leaf tests), trial_ms stepping trial states (the GA's, holding's), and
// the counts: pair_tests (petal pairs past the box test), hull_tests, triangle_tests and
// trials (trial states stepped), kept (petals that kept last frame's clear genome, no
// search). The rest of avoid_ms is the GA's own bookkeeping.
#include "anthesis/bud_nesting.hpp"
#include "anthesis/collision_avoidance.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/simulation.hpp"
#include "common.hpp"
#include "io/preset.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace {

using anthesis::bench::thread_cpu_seconds;

struct Reference {
    anthesis::Parameters params;
    anthesis::FlowerGrowth growth = anthesis::make_growth(anthesis::Parameters{});
    std::vector<anthesis::Flower> frames;
    double mean_ms = 0.0, worst_ms = 0.0, ga_runs = 0.0;
    double physics_ms = 0.0, avoid_ms = 0.0, intersecting = 0.0;
    // avoid_ms's profile, a frame's mean (Flower::Cost).
    double query_ms = 0.0, trial_ms = 0.0, pair_tests = 0.0, hull_tests = 0.0, triangle_tests = 0.0,
           trials = 0.0, kept = 0.0;
    std::size_t cursor = 0;  // where the cycle stands; carries over between runs
};

// Frame `frame` from `previous`, as Simulation::frame computes it (flower_frame: the petals
// and, where the preset has them, the sepals).
anthesis::Flower step(const Reference& r, const anthesis::Flower& previous, int frame) {
    const double t = frame * r.params.animation.interval;
    std::string error;
    return anthesis::flower_frame(r.params, r.growth, frame, t, &previous, nullptr, error);
}

int ga_runs(const anthesis::Flower& f) {
    return static_cast<int>(std::count_if(f.petals.begin(), f.petals.end(),
                                          [](const auto& p) { return !p.ga_best.empty(); }));
}

// Computes the reference life of `r.params` (set by the caller).
void compute_reference(Reference& r, const char* name) {
    const double start = thread_cpu_seconds();
    r.growth = anthesis::make_growth(r.params);
    r.frames.push_back(anthesis::physics_start(r.params, r.growth));
    if (r.params.collision.enabled) {
        anthesis::detect_collisions(r.params.collision, r.frames.back());
    }
    double total = 0.0;
    int runs = 0;
    for (int k = 1; k < r.params.animation.frames; ++k) {
        const double t0 = thread_cpu_seconds();
        anthesis::Flower next = step(r, r.frames.back(), k);
        const anthesis::FlowerMesh mesh = anthesis::tessellate(next, r.params.render.tessellation);
        benchmark::DoNotOptimize(mesh.vertices.data());
        const double ms = 1e3 * (thread_cpu_seconds() - t0);
        total += ms;
        r.worst_ms = std::max(r.worst_ms, ms);
        runs += ga_runs(next);
        r.physics_ms += next.cost.simulate_ms;
        r.avoid_ms += next.cost.avoid_ms;
        r.query_ms += next.cost.query_ms;
        r.trial_ms += next.cost.trial_ms;
        r.pair_tests += static_cast<double>(next.cost.pair_tests);
        r.hull_tests += static_cast<double>(next.cost.hull_tests);
        r.triangle_tests += static_cast<double>(next.cost.triangle_tests);
        r.trials += static_cast<double>(next.cost.trials);
        r.kept += static_cast<double>(next.cost.kept);
        r.frames.push_back(std::move(next));
    }
    const double steps = static_cast<double>(r.frames.size() - 1);
    r.mean_ms = total / steps;
    r.ga_runs = runs / steps;
    r.physics_ms /= steps;
    r.avoid_ms /= steps;
    for (double* v : {&r.query_ms, &r.trial_ms, &r.pair_tests, &r.hull_tests, &r.triangle_tests,
                      &r.trials, &r.kept}) {
        *v /= steps;
    }
    std::fprintf(stderr, "%s: the reference life took %.1f s (CPU)\n", name,
                 thread_cpu_seconds() - start);
}

Reference& reference(int petals, bool ga) {
    static std::map<std::pair<int, bool>, Reference> cache;
    auto [it, fresh] = cache.try_emplace({petals, ga});
    Reference& r = it->second;
    if (fresh) {
        r.params = anthesis::bench::default_flower(petals, ga);
        char name[64];
        std::snprintf(name, sizeof name, "frame/petals:%d/ga:%d", petals, ga ? 1 : 0);
        compute_reference(r, name);
    }
    return r;
}

// The timed cycle over a reference life.
void run_frames(benchmark::State& state, Reference& r) {
    const std::size_t steps = r.frames.size() - 1;  // 239
    for (auto _ : state) {
        const std::size_t k = (97 * r.cursor++) % steps;
        anthesis::Flower next = step(r, r.frames[k], static_cast<int>(k + 1));
        const anthesis::FlowerMesh mesh = anthesis::tessellate(next, r.params.render.tessellation);
        benchmark::DoNotOptimize(mesh.vertices.data());
        benchmark::DoNotOptimize(next.petals.back().patch.p[15]);
    }
    state.counters["life_mean_ms"] = r.mean_ms;
    state.counters["worst_ms"] = r.worst_ms;
    state.counters["ga_runs"] = r.ga_runs;
    state.counters["sampled"] = static_cast<double>(state.iterations());
}

void frame(benchmark::State& state) {
    const int petals = static_cast<int>(state.range(0));
    const bool ga = state.range(1) != 0;
    run_frames(state, reference(petals, ga));  // its cursor: the cycle goes on where it stopped
}

constexpr const char* kPresets[] = {"daisy-13", "head-21", "sunflower"};

void preset_frame_at(benchmark::State& state, int which, bool ga) {
    static std::map<std::pair<int, bool>, Reference> cache;
    auto [it, fresh] = cache.try_emplace({which, ga});
    Reference& r = it->second;
    if (fresh) {
        r.params = anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/" +
                                             kPresets[which] + ".json");
        r.params.collision.enabled = ga;
        char name[64];
        std::snprintf(name, sizeof name, "preset/%s/ga:%d", kPresets[which], ga ? 1 : 0);
        compute_reference(r, name);
        int intersecting = 0;
        for (const anthesis::Flower& f : r.frames) {
            intersecting += anthesis::exact_collisions(f).empty() ? 0 : 1;
        }
        r.intersecting = intersecting / static_cast<double>(r.frames.size());
    }
    run_frames(state, r);
    state.counters["physics_ms"] = r.physics_ms;
    state.counters["avoid_ms"] = r.avoid_ms;
    state.counters["intersecting_frames"] = r.intersecting;
    state.counters["query_ms"] = r.query_ms;
    state.counters["trial_ms"] = r.trial_ms;
    state.counters["pair_tests"] = r.pair_tests;
    state.counters["hull_tests"] = r.hull_tests;
    state.counters["triangle_tests"] = r.triangle_tests;
    state.counters["trials"] = r.trials;
    state.counters["kept"] = r.kept;
}

void frame_args(benchmark::internal::Benchmark* b) {
    b->ArgNames({"petals", "ga"});
    for (int ga : {0, 1}) {
        for (int n : {5, 13, 34, 89}) {
            b->Args({n, ga});
        }
    }
}

}  // namespace

BENCHMARK(frame)->Name("frame")->Apply(frame_args)->Unit(benchmark::kMillisecond);

// preset/<name>/ga:<0|1>, registered by name.
const bool kPresetBenchmarks = [] {
    for (int which = 0; which < 3; ++which) {
        for (int ga : {0, 1}) {
            benchmark::RegisterBenchmark(
                (std::string("preset/") + kPresets[which] + "/ga:" + std::to_string(ga)).c_str(),
                [which, ga](benchmark::State& state) { preset_frame_at(state, which, ga != 0); })
                ->Unit(benchmark::kMillisecond);
        }
    }
    return true;
}();
