// The SIMD lanes the float tessellation walks rows in (detail/tessellate_simd.hpp): one
// small traits type per instruction set, holding the double vectors the walk keeps its
// difference tables in, the float vectors it normalises and stores in, and the few
// operations it needs on them. Every operation is compiled for its own instruction set
// whatever the translation unit's flags (the binary stays baseline x86-64), and is only
// called after the CPU has said it has that set (has_avx2_fma, has_avx512). Plain inline
// functions (no multi-versioning, no ifunc), so every translation unit that includes this
// header links the same copies.
#pragma once

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANTHESIS_FD_AVX2 1
#include <immintrin.h>
#else
#define ANTHESIS_FD_AVX2 0
#endif

#include <cstddef>

#if ANTHESIS_FD_AVX2

#define ANTHESIS_AVX2_OP __attribute__((target("avx2,fma"), always_inline)) static inline
#define ANTHESIS_AVX512_OP __attribute__((target("avx512f,avx2,fma"), always_inline)) static inline

namespace anthesis::detail {

// Four rows at a time: doubles in 256 bits (AVX2 + FMA), their floats in 128.
struct Avx2Lanes {
    static constexpr int kWidth = 4;
    static constexpr unsigned kAllLanes = 0xF;
    using Doubles = __m256d;
    using Floats = __m128;

    ANTHESIS_AVX2_OP Doubles doubles(double x) { return _mm256_set1_pd(x); }
    ANTHESIS_AVX2_OP Doubles zero() { return _mm256_setzero_pd(); }
    // Lane l is rows[l].
    ANTHESIS_AVX2_OP Doubles of_rows(const int (&rows)[kWidth]) {
        return _mm256_set_pd(rows[3], rows[2], rows[1], rows[0]);
    }
    ANTHESIS_AVX2_OP Doubles add(Doubles a, Doubles b) { return _mm256_add_pd(a, b); }
    ANTHESIS_AVX2_OP Doubles mul(Doubles a, Doubles b) { return _mm256_mul_pd(a, b); }
    // a·b + c and a·b − c, each rounded once.
    ANTHESIS_AVX2_OP Doubles fmadd(Doubles a, Doubles b, Doubles c) {
        return _mm256_fmadd_pd(a, b, c);
    }
    ANTHESIS_AVX2_OP Doubles fmsub(Doubles a, Doubles b, Doubles c) {
        return _mm256_fmsub_pd(a, b, c);
    }
    // Bit l set where lane l of a is greater than that of b (false for NaN).
    ANTHESIS_AVX2_OP unsigned greater(Doubles a, Doubles b) {
        return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(a, b, _CMP_GT_OQ)));
    }
    // To kWidth doubles aligned to the vector.
    ANTHESIS_AVX2_OP void store(double* to, Doubles x) { _mm256_store_pd(to, x); }
    ANTHESIS_AVX2_OP Floats to_floats(Doubles x) { return _mm256_cvtpd_ps(x); }

    ANTHESIS_AVX2_OP Floats floats(float x) { return _mm_set1_ps(x); }
    ANTHESIS_AVX2_OP Floats mul(Floats a, Floats b) { return _mm_mul_ps(a, b); }
    ANTHESIS_AVX2_OP Floats fmadd(Floats a, Floats b, Floats c) { return _mm_fmadd_ps(a, b, c); }
    ANTHESIS_AVX2_OP Floats div(Floats a, Floats b) { return _mm_div_ps(a, b); }
    ANTHESIS_AVX2_OP Floats sqrt(Floats a) { return _mm_sqrt_ps(a); }

    // Lane l's vertex (px, py, pz, nx, ny, nz, s, t) to v[l] + at, for every lane: a 4 × 8
    // transpose. (px | ny), (py | nz), (pz | s), (nx | t) are the two halves of every
    // vertex; a 4 × 4 transpose in each 128-bit lane.
    ANTHESIS_AVX2_OP void store_vertices(float* const (&v)[kWidth], std::size_t at, Floats px,
                                         Floats py, Floats pz, Floats nx, Floats ny, Floats nz,
                                         Floats s, Floats t) {
        const __m256 r0 = _mm256_insertf128_ps(_mm256_castps128_ps256(px), ny, 1);
        const __m256 r1 = _mm256_insertf128_ps(_mm256_castps128_ps256(py), nz, 1);
        const __m256 r2 = _mm256_insertf128_ps(_mm256_castps128_ps256(pz), s, 1);
        const __m256 r3 = _mm256_insertf128_ps(_mm256_castps128_ps256(nx), t, 1);
        const __m256 u0 = _mm256_unpacklo_ps(r0, r1), u1 = _mm256_unpackhi_ps(r0, r1);
        const __m256 u2 = _mm256_unpacklo_ps(r2, r3), u3 = _mm256_unpackhi_ps(r2, r3);
        _mm256_storeu_ps(v[0] + at, _mm256_shuffle_ps(u0, u2, 0x44));
        _mm256_storeu_ps(v[1] + at, _mm256_shuffle_ps(u0, u2, 0xEE));
        _mm256_storeu_ps(v[2] + at, _mm256_shuffle_ps(u1, u3, 0x44));
        _mm256_storeu_ps(v[3] + at, _mm256_shuffle_ps(u1, u3, 0xEE));
    }
};

// Eight rows at a time, where the CPU has AVX-512F: doubles in 512 bits, their floats in
// 256.
struct Avx512Lanes {
    static constexpr int kWidth = 8;
    static constexpr unsigned kAllLanes = 0xFF;
    using Doubles = __m512d;
    using Floats = __m256;

    ANTHESIS_AVX512_OP Doubles doubles(double x) { return _mm512_set1_pd(x); }
    ANTHESIS_AVX512_OP Doubles zero() { return _mm512_setzero_pd(); }
    ANTHESIS_AVX512_OP Doubles of_rows(const int (&rows)[kWidth]) {
        return _mm512_set_pd(rows[7], rows[6], rows[5], rows[4], rows[3], rows[2], rows[1],
                             rows[0]);
    }
    ANTHESIS_AVX512_OP Doubles add(Doubles a, Doubles b) { return _mm512_add_pd(a, b); }
    ANTHESIS_AVX512_OP Doubles mul(Doubles a, Doubles b) { return _mm512_mul_pd(a, b); }
    ANTHESIS_AVX512_OP Doubles fmadd(Doubles a, Doubles b, Doubles c) {
        return _mm512_fmadd_pd(a, b, c);
    }
    ANTHESIS_AVX512_OP Doubles fmsub(Doubles a, Doubles b, Doubles c) {
        return _mm512_fmsub_pd(a, b, c);
    }
    ANTHESIS_AVX512_OP unsigned greater(Doubles a, Doubles b) {
        return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ);
    }
    ANTHESIS_AVX512_OP void store(double* to, Doubles x) { _mm512_store_pd(to, x); }
    // _mm512_cvtpd_ps, without the undefined pass-through GCC 12 warns about.
    ANTHESIS_AVX512_OP Floats to_floats(Doubles x) { return _mm512_maskz_cvtpd_ps(0xFF, x); }

    ANTHESIS_AVX512_OP Floats floats(float x) { return _mm256_set1_ps(x); }
    ANTHESIS_AVX512_OP Floats mul(Floats a, Floats b) { return _mm256_mul_ps(a, b); }
    ANTHESIS_AVX512_OP Floats fmadd(Floats a, Floats b, Floats c) {
        return _mm256_fmadd_ps(a, b, c);
    }
    ANTHESIS_AVX512_OP Floats div(Floats a, Floats b) { return _mm256_div_ps(a, b); }
    ANTHESIS_AVX512_OP Floats sqrt(Floats a) { return _mm256_sqrt_ps(a); }

    // The same through an 8 × 8 transpose of (px, py, pz, nx, ny, nz, s, t).
    ANTHESIS_AVX512_OP void store_vertices(float* const (&v)[kWidth], std::size_t at, Floats px,
                                           Floats py, Floats pz, Floats nx, Floats ny, Floats nz,
                                           Floats s, Floats t) {
        const __m256 q0 = _mm256_unpacklo_ps(px, py), q1 = _mm256_unpackhi_ps(px, py);
        const __m256 q2 = _mm256_unpacklo_ps(pz, nx), q3 = _mm256_unpackhi_ps(pz, nx);
        const __m256 q4 = _mm256_unpacklo_ps(ny, nz), q5 = _mm256_unpackhi_ps(ny, nz);
        const __m256 q6 = _mm256_unpacklo_ps(s, t), q7 = _mm256_unpackhi_ps(s, t);
        const __m256 w0 = _mm256_shuffle_ps(q0, q2, 0x44), w1 = _mm256_shuffle_ps(q0, q2, 0xEE);
        const __m256 w2 = _mm256_shuffle_ps(q1, q3, 0x44), w3 = _mm256_shuffle_ps(q1, q3, 0xEE);
        const __m256 w4 = _mm256_shuffle_ps(q4, q6, 0x44), w5 = _mm256_shuffle_ps(q4, q6, 0xEE);
        const __m256 w6 = _mm256_shuffle_ps(q5, q7, 0x44), w7 = _mm256_shuffle_ps(q5, q7, 0xEE);
        _mm256_storeu_ps(v[0] + at, _mm256_permute2f128_ps(w0, w4, 0x20));
        _mm256_storeu_ps(v[1] + at, _mm256_permute2f128_ps(w1, w5, 0x20));
        _mm256_storeu_ps(v[2] + at, _mm256_permute2f128_ps(w2, w6, 0x20));
        _mm256_storeu_ps(v[3] + at, _mm256_permute2f128_ps(w3, w7, 0x20));
        _mm256_storeu_ps(v[4] + at, _mm256_permute2f128_ps(w0, w4, 0x31));
        _mm256_storeu_ps(v[5] + at, _mm256_permute2f128_ps(w1, w5, 0x31));
        _mm256_storeu_ps(v[6] + at, _mm256_permute2f128_ps(w2, w6, 0x31));
        _mm256_storeu_ps(v[7] + at, _mm256_permute2f128_ps(w3, w7, 0x31));
    }
};

// Whether this CPU runs Avx2Lanes; asked once.
inline bool has_avx2_fma() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    }();
    return yes;
}

// Whether this CPU (and its OS) runs Avx512Lanes; asked once.
inline bool has_avx512() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && has_avx2_fma();
    }();
    return yes;
}

}  // namespace anthesis::detail

#undef ANTHESIS_AVX2_OP
#undef ANTHESIS_AVX512_OP

#endif  // ANTHESIS_FD_AVX2
