// What the benchmarks of whole frames, life-cycles, gardens and memory share: the default
// flower as a user gets it, the heap counters of bench/memory.cpp and CPU clocks.
#pragma once

#include "anthesis/parameters.hpp"

#include <cstdint>

namespace anthesis::bench {

// The built-in default preset (assets/presets/default.json, compiled in) with `petals`
// petals (0: the preset's 5); ga: collision avoidance on with the preset's response (the
// GA), else collision off.
Parameters default_flower(int petals, bool ga);

// The heap as the bench binary's global operator new/delete see it (bench/memory.cpp):
// bytes held now, the most held since the last reset_heap_peak(), and every byte ever
// allocated. Eigen's dynamic matrices (the implicit step's 36 x 36 system) come from
// malloc directly and are not counted; they live for one step only.
struct HeapStats {
    std::int64_t current = 0, peak = 0, allocated = 0;
};
HeapStats heap_stats();
void reset_heap_peak();  // peak := current

// The process's peak resident set (getrusage ru_maxrss), MB.
double max_rss_mb();

// CPU seconds of the calling thread (what Google Benchmark's CPU time counts).
double thread_cpu_seconds();

}  // namespace anthesis::bench
