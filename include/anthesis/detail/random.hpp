// The project's one hash of a seed: splitmix64 (Steele, Lea and Flood 2014), and a
// uniform number from it. Every seeded choice that must not depend on the order it is
// asked in (a petal's variation, the stem's lean) hashes the preset's seed with a salt.
#pragma once

#include <cstdint>

namespace anthesis::detail {

inline std::uint64_t splitmix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

// A uniform number in [0, 1) from a hash's top 53 bits.
inline double unit_double(std::uint64_t hash) {
    return static_cast<double>(hash >> 11) * 0x1.0p-53;
}

}  // namespace anthesis::detail
