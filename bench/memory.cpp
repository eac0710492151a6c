// memory/...: what the frame history holds (MODEL.md §14.1; targets: §15), counted by replacing the
// global operator new and delete of the bench binary: atomic counters of the bytes held
// now, the most held, and every byte ever allocated (malloc_usable_size of each block, so
// a delete subtracts exactly what its new added). Every benchmark of this binary runs with
// the counters; they cost two atomic adds per allocation.
// - memory/history/default: a Simulation of the default preset (as shipped: collision
//   off), all 240 frames; held_per_frame is what the history holds per frame (the bytes
//   held after computing them, less those held before, over 240), the target;
//   allocated_per_frame is every byte allocated on the way (temporaries too).
// - memory/history/default/ga:1: the same with collision avoidance on (the GA's genome
//   and fitness curves are kept per petal).
// - memory/history/10000: the default preset with animation.frames = 10000, all computed:
//   history_MB, what the history holds.
#include "anthesis/simulation.hpp"
#include "common.hpp"

#include <benchmark/benchmark.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

std::atomic<std::int64_t> g_current{0}, g_peak{0}, g_allocated{0};

void note_alloc(void* p) {
    const auto n = static_cast<std::int64_t>(malloc_usable_size(p));
    g_allocated.fetch_add(n, std::memory_order_relaxed);
    const std::int64_t now = g_current.fetch_add(n, std::memory_order_relaxed) + n;
    std::int64_t peak = g_peak.load(std::memory_order_relaxed);
    while (now > peak && !g_peak.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
    }
}

void note_free(void* p) {
    if (p != nullptr) {
        g_current.fetch_sub(static_cast<std::int64_t>(malloc_usable_size(p)),
                            std::memory_order_relaxed);
    }
}

void* allocate(std::size_t n) {
    void* p = std::malloc(n == 0 ? 1 : n);
    if (p == nullptr) {
        throw std::bad_alloc();
    }
    note_alloc(p);
    return p;
}

void* allocate_aligned(std::size_t n, std::align_val_t al) {
    void* p = nullptr;
    const std::size_t a = std::max(sizeof(void*), static_cast<std::size_t>(al));
    if (posix_memalign(&p, a, n == 0 ? 1 : n) != 0) {
        throw std::bad_alloc();
    }
    note_alloc(p);
    return p;
}

void release(void* p) noexcept {
    note_free(p);
    std::free(p);
}

}  // namespace

void* operator new(std::size_t n) {
    return allocate(n);
}
void* operator new[](std::size_t n) {
    return allocate(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return allocate(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new(std::size_t n, std::align_val_t al) {
    return allocate_aligned(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al) {
    return allocate_aligned(n, al);
}
void operator delete(void* p) noexcept {
    release(p);
}
void operator delete[](void* p) noexcept {
    release(p);
}
void operator delete(void* p, std::size_t) noexcept {
    release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
    release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
    release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
    release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
    release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
    release(p);
}

namespace anthesis::bench {

HeapStats heap_stats() {
    return {g_current.load(), g_peak.load(), g_allocated.load()};
}

void reset_heap_peak() {
    g_peak.store(g_current.load());
}

}  // namespace anthesis::bench

namespace {

constexpr double kKB = 1024.0, kMB = 1024.0 * 1024.0;

// Computes every frame of `params` in a fresh Simulation; the counters say what the
// history holds.
void history(benchmark::State& state, const anthesis::Parameters& params) {
    using anthesis::bench::heap_stats;
    double held = 0.0, allocated = 0.0, peak = 0.0;
    int frames = 0;
    for (auto _ : state) {
        anthesis::bench::reset_heap_peak();
        const anthesis::bench::HeapStats before = heap_stats();
        {
            anthesis::Simulation sim(params);
            benchmark::DoNotOptimize(sim.frame(sim.frame_count() - 1).petals.data());
            frames = sim.computed_frames();
            const anthesis::bench::HeapStats after = heap_stats();
            held = static_cast<double>(after.current - before.current);
            allocated = static_cast<double>(after.allocated - before.allocated);
            peak = static_cast<double>(after.peak - before.current);
            if (!sim.error().empty()) {
                state.SkipWithError(sim.error().c_str());
            }
        }
    }
    state.counters["frames"] = frames;
    state.counters["held_per_frame_KB"] = held / frames / kKB;
    state.counters["allocated_per_frame_KB"] = allocated / frames / kKB;
    state.counters["history_MB"] = held / kMB;
    state.counters["peak_heap_MB"] = peak / kMB;
    state.counters["process_max_rss_MB"] = anthesis::bench::max_rss_mb();
    state.counters["sizeof_PetalState"] = sizeof(anthesis::PetalState);
}

void history_default(benchmark::State& state) {
    history(state, anthesis::bench::default_flower(0, false));
}

void history_default_ga(benchmark::State& state) {
    history(state, anthesis::bench::default_flower(0, true));
}

void history_10000(benchmark::State& state) {
    anthesis::Parameters p = anthesis::bench::default_flower(0, false);
    p.animation.frames = 10000;
    history(state, p);
}

}  // namespace

BENCHMARK(history_default)->Name("memory/history/default")->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(history_default_ga)
    ->Name("memory/history/default/ga:1")
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK(history_10000)->Name("memory/history/10000")->Iterations(1)->Unit(benchmark::kSecond);
