// The SIMD paths of the float tessellation (forward_difference.hpp): the walk of
// detail/tessellate_lanes.inc on four rows at a time with AVX2 + FMA (tessellate_avx2),
// eight with AVX-512F (tessellate_avx512), each equal bit for bit to the other. On other
// machines only the scalar walk (surface_walk.hpp, tessellate_scalar) is there.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/detail/simd_lanes.hpp"
#include "anthesis/surface_walk.hpp"

#include <algorithm>
#include <cstddef>

#if ANTHESIS_FD_AVX2

namespace anthesis::detail {

// Samples one set of tables covers: kRestart additions at most.
inline constexpr int kBlock = kRestart + 1;

// The SIMD path normalises in float. Where the patch's diameter d is in this range every
// |a × b|² it normalises, from above the degenerate threshold (1e-12·d²)² up to (3d)⁴, is a
// normal float; other patches (far too small or large for a petal) take the scalar walk.
inline constexpr double kSimdDiameterMin = 1e-2, kSimdDiameterMax = 1e6;

// The lanes' walk compiled for each instruction set (tessellate_lanes.inc says why).
namespace avx2 {
#define ANTHESIS_FD_TARGET __attribute__((target("avx2,fma")))
#include "anthesis/detail/tessellate_lanes.inc"
#undef ANTHESIS_FD_TARGET
}  // namespace avx2

namespace avx512 {
#define ANTHESIS_FD_TARGET __attribute__((target("avx512f,avx2,fma")))
#include "anthesis/detail/tessellate_lanes.inc"
#undef ANTHESIS_FD_TARGET
}  // namespace avx512

// Four rows at a time; only where has_avx2_fma().
inline void tessellate_avx2(const BezierPatch& patch, int steps_s, int steps_t, float* out) {
    avx2::tessellate_lanes<Avx2Lanes>(patch, steps_s, steps_t, out);
}

// Eight rows at a time; only where has_avx512().
inline void tessellate_avx512(const BezierPatch& patch, int steps_s, int steps_t, float* out) {
    avx512::tessellate_lanes<Avx512Lanes>(patch, steps_s, steps_t, out);
}

}  // namespace anthesis::detail

#endif  // ANTHESIS_FD_AVX2
