// Tessellation of Bezier curves and patches by forward differencing (THESIS.md app. A.2).
//
// A cubic f(u) = a0·u³ + a1·u² + a2·u + a3 sampled at step δ needs three additions per
// sample: f += Δf; Δf += Δ²f; Δ²f += Δ³f. For a patch each row's cubic in t comes from
// the power-basis coefficients B·P·Bᵀ; positions, ∂P/∂s (a cubic in t) and ∂P/∂t (a
// quadratic in t) are all forward-differenced along the row, and the normal is their
// cross product.
//
// Exactness: the difference tables are kept in double and restarted from the closed form
// at the start of every row and every kRestart samples along it, so rounding error is
// bounded by kRestart additions whatever the step count (about 1e-14 of the patch size).
//
// The float VBO path (tessellate) runs the same walk on several rows at once, one row per
// SIMD lane: four with AVX2 + FMA, eight with AVX-512F, chosen at run time (the binary
// stays baseline x86-64; elsewhere it is the scalar walk). Each lane's tables are its own
// row's, in double, at step δ, restarted every kRestart additions; the cross product is in
// double too, only its normalisation in float. Lanes whose cross product is tiny (merged
// rows and columns) take the scalar limit normal.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ANTHESIS_FD_AVX2 1
#include <immintrin.h>
#else
#define ANTHESIS_FD_AVX2 0
#endif

namespace anthesis {

inline constexpr int kMinSteps = 1;
inline constexpr int kMaxSteps = 512;
// Floats per vertex in the VBO layout: position xyz, unit normal xyz, then (s, t).
inline constexpr int kFloatsPerVertex = 8;

// Forward differences of a cubic a0·u³ + a1·u² + a2·u + a3 at step δ.
struct CubicDifferences {
    double f = 0, d1 = 0, d2 = 0, d3 = 0;

    // Table for sampling from u0 on: the cubic is re-expanded about u0, then the
    // differences of app. A.2 are taken (Δf₀ = a0δ³ + a1δ² + a2δ, Δ²f₀ = 6a0δ³ + 2a1δ²,
    // Δ³f = 6a0δ³).
    void start(double a0, double a1, double a2, double a3, double u0, double delta) {
        const double b1 = a1 + 3.0 * a0 * u0;
        const double b2 = a2 + (2.0 * a1 + 3.0 * a0 * u0) * u0;
        const double b3 = ((a0 * u0 + a1) * u0 + a2) * u0 + a3;
        const double dd = delta * delta, ddd = dd * delta;
        f = b3;
        d1 = a0 * ddd + b1 * dd + b2 * delta;
        d2 = 6.0 * a0 * ddd + 2.0 * b1 * dd;
        d3 = 6.0 * a0 * ddd;
    }
    void step() {
        f += d1;
        d1 += d2;
        d2 += d3;
    }
};

inline constexpr int kRestart = 64;

inline void check_steps(int steps, const char* what) {
    if (steps < kMinSteps || steps > kMaxSteps) {
        throw std::out_of_range(std::string(what) + ": tessellation steps must be in " +
                                std::to_string(kMinSteps) + ".." + std::to_string(kMaxSteps) +
                                ", got " + std::to_string(steps));
    }
}

inline std::size_t vertex_count(int steps_s, int steps_t) {
    return static_cast<std::size_t>(steps_s + 1) * static_cast<std::size_t>(steps_t + 1);
}

// vertex_count after checking both step counts; `what` names the caller in the error.
inline std::size_t checked_vertex_count(int steps_s, int steps_t, const char* what) {
    check_steps(steps_s, what);
    check_steps(steps_t, what);
    return vertex_count(steps_s, steps_t);
}

// Samples a cubic Bezier curve at steps + 1 evenly spaced parameters by forward
// differencing; positions and (unnormalised) tangents.
inline void forward_difference_curve(const std::array<Vec3, 4>& control, int steps,
                                     std::vector<Vec3>& positions, std::vector<Vec3>* tangents) {
    check_steps(steps, "forward_difference_curve");
    const Eigen::Matrix4d& b = bezier_basis();
    const double delta = 1.0 / steps;
    positions.resize(static_cast<std::size_t>(steps) + 1);
    if (tangents != nullptr) {
        tangents->resize(positions.size());
    }
    std::array<CubicDifferences, 3> pos;
    std::array<CubicDifferences, 3> tan;
    std::array<double, 4> a{};
    for (int i0 = 0; i0 <= steps; i0 += kRestart) {
        const double u0 = i0 * delta;
        for (int k = 0; k < 3; ++k) {
            for (int r = 0; r < 4; ++r) {
                a[r] = b(r, 0) * control[0][k] + b(r, 1) * control[1][k] + b(r, 2) * control[2][k] +
                       b(r, 3) * control[3][k];
            }
            pos[k].start(a[0], a[1], a[2], a[3], u0, delta);
            tan[k].start(0.0, 3.0 * a[0], 2.0 * a[1], a[2], u0, delta);
        }
        const int i1 = std::min(steps, i0 + kRestart - 1);
        for (int i = i0; i <= i1; ++i) {
            positions[i] = Vec3(pos[0].f, pos[1].f, pos[2].f);
            if (tangents != nullptr) {
                (*tangents)[i] = Vec3(tan[0].f, tan[1].f, tan[2].f);
            }
            for (int k = 0; k < 3; ++k) {
                pos[k].step();
                tan[k].step();
            }
        }
    }
}

// Row s's cubics in t (power basis, highest first) of the position and of ∂P/∂s, by Horner
// in s: restarting per row keeps the s-direction exact instead of accumulating differences
// down the rows.
inline void row_cubics(const std::array<PowerCoefficients, 3>& c, double s, double (&row)[3][4],
                       double (&row_s)[3][4]) {
    for (int k = 0; k < 3; ++k) {
        for (int q = 0; q < 4; ++q) {
            row[k][q] = ((c[k](0, q) * s + c[k](1, q)) * s + c[k](2, q)) * s + c[k](3, q);
            row_s[k][q] = (3.0 * c[k](0, q) * s + 2.0 * c[k](1, q)) * s + c[k](2, q);
        }
    }
}

// The unit normal at (s, t) from a = ∂P/∂s and b = ∂P/∂t, on the row whose ∂P/∂s cubic
// in t is row_s. Where |a × b| ≤ tiny (a merged row or column) it is the limit normal from
// inside the patch, from the mixed derivative ∂²P/∂s∂t of that cubic.
inline void unit_normal(const BezierPatch& patch, const double (&row_s)[3][4], double s, double t,
                        const double* a, const double* b, double tiny, double* n) {
    n[0] = a[1] * b[2] - a[2] * b[1];
    n[1] = a[2] * b[0] - a[0] * b[2];
    n[2] = a[0] * b[1] - a[1] * b[0];
    const double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (len2 > tiny * tiny) {
        const double inv = 1.0 / std::sqrt(len2);
        n[0] *= inv;
        n[1] *= inv;
        n[2] *= inv;
        return;
    }
    Vec3 dst;
    for (int k = 0; k < 3; ++k) {
        dst[k] = (3.0 * row_s[k][0] * t + 2.0 * row_s[k][1]) * t + row_s[k][2];
    }
    const auto limit =
        BezierPatch::limit_normal(s, t, Vec3(a[0], a[1], a[2]), Vec3(b[0], b[1], b[2]), dst, tiny);
    const Vec3 m = limit ? *limit : patch.normal(s, t);
    n[0] = m.x();
    n[1] = m.y();
    n[2] = m.z();
}

// The surface walked by forward differencing. For every sample (i, j), i = 0..steps_s
// along s and j = 0..steps_t along t, calls
//     sink(index, s, t, position[3], unit_normal[3])
// with index = i·(steps_t + 1) + j. Shared by the float VBO path and the double path.
template <class Sink>
void forward_difference_surface(const BezierPatch& patch, int steps_s, int steps_t, Sink&& sink) {
    checked_vertex_count(steps_s, steps_t, "forward_difference_surface");
    const auto c = patch.power_coefficients();
    const double ds_step = 1.0 / steps_s, dt_step = 1.0 / steps_t;
    const double tiny = patch.degenerate_threshold();

    CubicDifferences pos[3], der_s[3], der_t[3];
    double row[3][4], row_s[3][4];
    std::size_t index = 0;
    for (int i = 0; i <= steps_s; ++i) {
        const double s = i * ds_step;
        row_cubics(c, s, row, row_s);
        for (int j0 = 0; j0 <= steps_t; j0 += kRestart) {
            const double t0 = j0 * dt_step;
            for (int k = 0; k < 3; ++k) {
                pos[k].start(row[k][0], row[k][1], row[k][2], row[k][3], t0, dt_step);
                der_s[k].start(row_s[k][0], row_s[k][1], row_s[k][2], row_s[k][3], t0, dt_step);
                der_t[k].start(0.0, 3.0 * row[k][0], 2.0 * row[k][1], row[k][2], t0, dt_step);
            }
            const int j1 = std::min(steps_t, j0 + kRestart - 1);
            for (int j = j0; j <= j1; ++j, ++index) {
                const double px[3] = {pos[0].f, pos[1].f, pos[2].f};
                const double a[3] = {der_s[0].f, der_s[1].f, der_s[2].f};
                const double b[3] = {der_t[0].f, der_t[1].f, der_t[2].f};
                double n[3];
                unit_normal(patch, row_s, s, j * dt_step, a, b, tiny, n);
                sink(index, s, j * dt_step, px, n);
                for (int k = 0; k < 3; ++k) {
                    pos[k].step();
                    der_s[k].step();
                    der_t[k].step();
                }
            }
        }
    }
}

namespace detail {

// The float vertices by the scalar walk: the portable path, and the reference for the SIMD one.
inline void tessellate_scalar(const BezierPatch& patch, int steps_s, int steps_t, float* out) {
    forward_difference_surface(
        patch, steps_s, steps_t,
        [out](std::size_t index, double s, double t, const double* p, const double* n) {
            float* v = out + index * kFloatsPerVertex;
            v[0] = static_cast<float>(p[0]);
            v[1] = static_cast<float>(p[1]);
            v[2] = static_cast<float>(p[2]);
            v[3] = static_cast<float>(n[0]);
            v[4] = static_cast<float>(n[1]);
            v[5] = static_cast<float>(n[2]);
            v[6] = static_cast<float>(s);
            v[7] = static_cast<float>(t);
        });
}

#if ANTHESIS_FD_AVX2
// Compiled for AVX2 + FMA whatever the translation unit's flags; only called after
// has_avx2_fma() said yes. Plain inline functions (no multi-versioning, no ifunc), so
// every translation unit that includes this header links the same copies.
#define ANTHESIS_FD_TARGET __attribute__((target("avx2,fma"), always_inline)) inline

// Four lanes of CubicDifferences: lane l is the cubic of row l of a group of four rows.
struct CubicLanes {
    __m256d f, d1, d2, d3;
};

// CubicDifferences::start, lane by lane: cubic a0·u³ + a1·u² + a2·u + a3 (one per lane)
// from u0 on at step h.
ANTHESIS_FD_TARGET void start_lanes(CubicLanes& d, __m256d a0, __m256d a1, __m256d a2, __m256d a3,
                                    double u0, double h) {
    const __m256d u = _mm256_set1_pd(u0);
    const __m256d three_a0_u0 = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(3.0), a0), u);
    const __m256d b1 = _mm256_add_pd(a1, three_a0_u0);
    const __m256d b2 =
        _mm256_fmadd_pd(_mm256_fmadd_pd(_mm256_set1_pd(2.0), a1, three_a0_u0), u, a2);
    const __m256d b3 = _mm256_fmadd_pd(_mm256_fmadd_pd(_mm256_fmadd_pd(a0, u, a1), u, a2), u, a3);
    const double dd = h * h, ddd = dd * h;
    const __m256d a0_ddd = _mm256_mul_pd(a0, _mm256_set1_pd(ddd));
    d.f = b3;
    d.d1 = _mm256_fmadd_pd(b1, _mm256_set1_pd(dd), _mm256_fmadd_pd(b2, _mm256_set1_pd(h), a0_ddd));
    d.d3 = _mm256_mul_pd(_mm256_set1_pd(6.0), a0_ddd);
    d.d2 = _mm256_fmadd_pd(b1, _mm256_set1_pd(2.0 * dd), d.d3);
}

// Samples one set of tables covers: kRestart additions at most.
inline constexpr int kBlock = kRestart + 1;

// Steps three cubics' tables n times, storing every value: dst[3m + k] is cubic k at the
// block's sample m (one lane per row). The tables live in locals, hence registers.
ANTHESIS_FD_TARGET void walk_cubics(const CubicLanes (&d)[3], int n, __m256d* dst) {
    __m256d f0 = d[0].f, f1 = d[1].f, f2 = d[2].f;
    __m256d e0 = d[0].d1, e1 = d[1].d1, e2 = d[2].d1;
    __m256d g0 = d[0].d2, g1 = d[1].d2, g2 = d[2].d2;
    const __m256d h0 = d[0].d3, h1 = d[1].d3, h2 = d[2].d3;
    for (int m = 0; m < n; ++m, dst += 3) {
        dst[0] = f0;
        dst[1] = f1;
        dst[2] = f2;
        f0 = _mm256_add_pd(f0, e0);
        f1 = _mm256_add_pd(f1, e1);
        f2 = _mm256_add_pd(f2, e2);
        e0 = _mm256_add_pd(e0, g0);
        e1 = _mm256_add_pd(e1, g1);
        e2 = _mm256_add_pd(e2, g2);
        g0 = _mm256_add_pd(g0, h0);
        g1 = _mm256_add_pd(g1, h1);
        g2 = _mm256_add_pd(g2, h2);
    }
}

// The SIMD path normalises in float. Where the patch's diameter d is in this range every
// |a × b|² it normalises, from above the degenerate threshold (1e-12·d²)² up to (3d)⁴, is a
// normal float; other patches (far too small or large for a petal) take the scalar walk.
inline constexpr double kSimdDiameterMin = 1e-2, kSimdDiameterMax = 1e6;

// Four rows at a time, one per lane, each walked along t at step δ as the scalar walk does,
// its tables restarted every kBlock samples; lanes past the last row repeat the last row.
__attribute__((target("avx2,fma"))) inline void tessellate_avx2(const BezierPatch& patch,
                                                                int steps_s, int steps_t,
                                                                float* out) {
    checked_vertex_count(steps_s, steps_t, "tessellate");
    const double diameter = patch.diameter();
    if (!(diameter >= kSimdDiameterMin && diameter <= kSimdDiameterMax)) {
        tessellate_scalar(patch, steps_s, steps_t, out);
        return;
    }
    const auto c = patch.power_coefficients();
    const double ds_step = 1.0 / steps_s, dt_step = 1.0 / steps_t;
    const double tiny = patch.degenerate_threshold();
    const __m256d tiny2 = _mm256_set1_pd(tiny * tiny);
    const std::size_t row_floats = static_cast<std::size_t>(steps_t + 1) * kFloatsPerVertex;
    alignas(16) float t_f[kMaxSteps + 1][4];  // j·δt, as the scalar walk, four times
    for (int j = 0; j <= steps_t; ++j) {
        t_f[j][0] = t_f[j][1] = t_f[j][2] = t_f[j][3] = static_cast<float>(j * dt_step);
    }

    CubicLanes pos[3], der_s[3], der_t[3];
    alignas(32) double row_s[3][4][4];  // [k][q][lane]: each lane's ∂P/∂s cubic, for fallbacks
    // One block's positions and ∂P/∂s, sample by sample, as walk_cubics stores them.
    __m256d p_buf[3 * kBlock], a_buf[3 * kBlock];
    for (int i0 = 0; i0 <= steps_s; i0 += 4) {
        int rows[4];
        float* v[4];
        for (int l = 0; l < 4; ++l) {
            rows[l] = std::min(i0 + l, steps_s);
            v[l] = out + static_cast<std::size_t>(rows[l]) * row_floats;
        }
        const __m256d s = _mm256_mul_pd(_mm256_set_pd(rows[3], rows[2], rows[1], rows[0]),
                                        _mm256_set1_pd(ds_step));  // i·δs, as the scalar walk
        const __m128 s_f = _mm256_cvtpd_ps(s);
        // Each lane's row cubics, by Horner in s (row_cubics, lane by lane).
        __m256d row[3][4], row_sv[3][4];
        for (int k = 0; k < 3; ++k) {
            for (int q = 0; q < 4; ++q) {
                const __m256d c0 = _mm256_set1_pd(c[k](0, q)), c1 = _mm256_set1_pd(c[k](1, q));
                const __m256d c2 = _mm256_set1_pd(c[k](2, q)), c3 = _mm256_set1_pd(c[k](3, q));
                row[k][q] =
                    _mm256_fmadd_pd(_mm256_fmadd_pd(_mm256_fmadd_pd(c0, s, c1), s, c2), s, c3);
                row_sv[k][q] =
                    _mm256_fmadd_pd(_mm256_fmadd_pd(_mm256_mul_pd(_mm256_set1_pd(3.0), c0), s,
                                                    _mm256_mul_pd(_mm256_set1_pd(2.0), c1)),
                                    s, c2);
                _mm256_store_pd(row_s[k][q], row_sv[k][q]);
            }
        }
        for (int j0 = 0; j0 <= steps_t; j0 += kBlock) {
            const int n = std::min(kBlock, steps_t + 1 - j0);
            const double t0 = j0 * dt_step;
            for (int k = 0; k < 3; ++k) {
                start_lanes(pos[k], row[k][0], row[k][1], row[k][2], row[k][3], t0, dt_step);
                start_lanes(der_s[k], row_sv[k][0], row_sv[k][1], row_sv[k][2], row_sv[k][3], t0,
                            dt_step);
                start_lanes(der_t[k], _mm256_setzero_pd(),
                            _mm256_mul_pd(_mm256_set1_pd(3.0), row[k][0]),
                            _mm256_mul_pd(_mm256_set1_pd(2.0), row[k][1]), row[k][2], t0, dt_step);
            }
            // Three passes, so that each one's tables stay in registers: positions, ∂P/∂s,
            // then ∂P/∂t with the normals and the stores.
            walk_cubics(pos, n, p_buf);
            walk_cubics(der_s, n, a_buf);
            __m256d bx = der_t[0].f, by = der_t[1].f, bz = der_t[2].f;
            __m256d ex = der_t[0].d1, ey = der_t[1].d1, ez = der_t[2].d1;
            const __m256d gx = der_t[0].d2, gy = der_t[1].d2, gz = der_t[2].d2;
            for (int m = 0; m < n; ++m) {
                const int j = j0 + m;
                const __m256d ax = a_buf[3 * m], ay = a_buf[3 * m + 1], az = a_buf[3 * m + 2];
                const __m256d nx = _mm256_fmsub_pd(ay, bz, _mm256_mul_pd(az, by));
                const __m256d ny = _mm256_fmsub_pd(az, bx, _mm256_mul_pd(ax, bz));
                const __m256d nz = _mm256_fmsub_pd(ax, by, _mm256_mul_pd(ay, bx));
                const __m256d len2 =
                    _mm256_fmadd_pd(nx, nx, _mm256_fmadd_pd(ny, ny, _mm256_mul_pd(nz, nz)));
                const int good = _mm256_movemask_pd(_mm256_cmp_pd(len2, tiny2, _CMP_GT_OQ));
                const __m128 px = _mm256_cvtpd_ps(p_buf[3 * m]);
                const __m128 py = _mm256_cvtpd_ps(p_buf[3 * m + 1]);
                const __m128 pz = _mm256_cvtpd_ps(p_buf[3 * m + 2]);
                // Normalised in float: the direction is fixed by the double cross product.
                __m128 nxf = _mm256_cvtpd_ps(nx), nyf = _mm256_cvtpd_ps(ny);
                __m128 nzf = _mm256_cvtpd_ps(nz);
                const __m128 len2_f =
                    _mm_fmadd_ps(nxf, nxf, _mm_fmadd_ps(nyf, nyf, _mm_mul_ps(nzf, nzf)));
                const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_sqrt_ps(len2_f));
                nxf = _mm_mul_ps(nxf, inv);
                nyf = _mm_mul_ps(nyf, inv);
                nzf = _mm_mul_ps(nzf, inv);
                const __m128 t = _mm_load_ps(t_f[j]);
                // 4 × 8 transpose: (px | ny), (py | nz), (pz | s), (nx | t) are the two
                // halves of every vertex; a 4 × 4 transpose in each 128-bit lane.
                const __m256 r0 = _mm256_insertf128_ps(_mm256_castps128_ps256(px), nyf, 1);
                const __m256 r1 = _mm256_insertf128_ps(_mm256_castps128_ps256(py), nzf, 1);
                const __m256 r2 = _mm256_insertf128_ps(_mm256_castps128_ps256(pz), s_f, 1);
                const __m256 r3 = _mm256_insertf128_ps(_mm256_castps128_ps256(nxf), t, 1);
                const __m256 u0 = _mm256_unpacklo_ps(r0, r1), u1 = _mm256_unpackhi_ps(r0, r1);
                const __m256 u2 = _mm256_unpacklo_ps(r2, r3), u3 = _mm256_unpackhi_ps(r2, r3);
                const std::size_t at = static_cast<std::size_t>(j) * kFloatsPerVertex;
                // Lanes past the last row store the last row's vertex again: same values.
                _mm256_storeu_ps(v[0] + at, _mm256_shuffle_ps(u0, u2, 0x44));
                _mm256_storeu_ps(v[1] + at, _mm256_shuffle_ps(u0, u2, 0xEE));
                _mm256_storeu_ps(v[2] + at, _mm256_shuffle_ps(u1, u3, 0x44));
                _mm256_storeu_ps(v[3] + at, _mm256_shuffle_ps(u1, u3, 0xEE));
                if (good != 0xF) {
                    alignas(32) double a[3][4], b[3][4];
                    _mm256_store_pd(a[0], ax);
                    _mm256_store_pd(a[1], ay);
                    _mm256_store_pd(a[2], az);
                    _mm256_store_pd(b[0], bx);
                    _mm256_store_pd(b[1], by);
                    _mm256_store_pd(b[2], bz);
                    for (int l = 0; l < 4; ++l) {
                        if ((good >> l & 1) == 0) {
                            const double al[3] = {a[0][l], a[1][l], a[2][l]};
                            const double bl[3] = {b[0][l], b[1][l], b[2][l]};
                            double rs[3][4];
                            for (int k = 0; k < 3; ++k) {
                                for (int q = 0; q < 4; ++q) {
                                    rs[k][q] = row_s[k][q][l];
                                }
                            }
                            double nl[3];
                            unit_normal(patch, rs, rows[l] * ds_step, j * dt_step, al, bl, tiny,
                                        nl);
                            v[l][at + 3] = static_cast<float>(nl[0]);
                            v[l][at + 4] = static_cast<float>(nl[1]);
                            v[l][at + 5] = static_cast<float>(nl[2]);
                        }
                    }
                }
                bx = _mm256_add_pd(bx, ex);
                by = _mm256_add_pd(by, ey);
                bz = _mm256_add_pd(bz, ez);
                ex = _mm256_add_pd(ex, gx);
                ey = _mm256_add_pd(ey, gy);
                ez = _mm256_add_pd(ez, gz);
            }
        }
    }
}
#undef ANTHESIS_FD_TARGET

// The same walk eight rows at a time, where the CPU has AVX-512F: tables in 512-bit
// registers, vertices through an 8 × 8 float transpose.
#define ANTHESIS_FD_TARGET512 __attribute__((target("avx512f,avx2,fma"), always_inline)) inline

// _mm512_cvtpd_ps, without the undefined pass-through GCC 12 warns about.
ANTHESIS_FD_TARGET512 __m256 to_float(__m512d x) {
    return _mm512_maskz_cvtpd_ps(0xFF, x);
}

struct CubicLanes8 {
    __m512d f, d1, d2, d3;
};

ANTHESIS_FD_TARGET512 void start_lanes(CubicLanes8& d, __m512d a0, __m512d a1, __m512d a2,
                                       __m512d a3, double u0, double h) {
    const __m512d u = _mm512_set1_pd(u0);
    const __m512d three_a0_u0 = _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(3.0), a0), u);
    const __m512d b1 = _mm512_add_pd(a1, three_a0_u0);
    const __m512d b2 =
        _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_set1_pd(2.0), a1, three_a0_u0), u, a2);
    const __m512d b3 = _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(a0, u, a1), u, a2), u, a3);
    const double dd = h * h, ddd = dd * h;
    const __m512d a0_ddd = _mm512_mul_pd(a0, _mm512_set1_pd(ddd));
    d.f = b3;
    d.d1 = _mm512_fmadd_pd(b1, _mm512_set1_pd(dd), _mm512_fmadd_pd(b2, _mm512_set1_pd(h), a0_ddd));
    d.d3 = _mm512_mul_pd(_mm512_set1_pd(6.0), a0_ddd);
    d.d2 = _mm512_fmadd_pd(b1, _mm512_set1_pd(2.0 * dd), d.d3);
}

ANTHESIS_FD_TARGET512 void walk_cubics(const CubicLanes8 (&d)[3], int n, __m512d* dst) {
    __m512d f0 = d[0].f, f1 = d[1].f, f2 = d[2].f;
    __m512d e0 = d[0].d1, e1 = d[1].d1, e2 = d[2].d1;
    __m512d g0 = d[0].d2, g1 = d[1].d2, g2 = d[2].d2;
    const __m512d h0 = d[0].d3, h1 = d[1].d3, h2 = d[2].d3;
    for (int m = 0; m < n; ++m, dst += 3) {
        dst[0] = f0;
        dst[1] = f1;
        dst[2] = f2;
        f0 = _mm512_add_pd(f0, e0);
        f1 = _mm512_add_pd(f1, e1);
        f2 = _mm512_add_pd(f2, e2);
        e0 = _mm512_add_pd(e0, g0);
        e1 = _mm512_add_pd(e1, g1);
        e2 = _mm512_add_pd(e2, g2);
        g0 = _mm512_add_pd(g0, h0);
        g1 = _mm512_add_pd(g1, h1);
        g2 = _mm512_add_pd(g2, h2);
    }
}

__attribute__((target("avx512f,avx2,fma"))) inline void tessellate_avx512(const BezierPatch& patch,
                                                                          int steps_s, int steps_t,
                                                                          float* out) {
    checked_vertex_count(steps_s, steps_t, "tessellate");
    const double diameter = patch.diameter();
    if (!(diameter >= kSimdDiameterMin && diameter <= kSimdDiameterMax)) {
        tessellate_scalar(patch, steps_s, steps_t, out);
        return;
    }
    const auto c = patch.power_coefficients();
    const double ds_step = 1.0 / steps_s, dt_step = 1.0 / steps_t;
    const double tiny = patch.degenerate_threshold();
    const __m512d tiny2 = _mm512_set1_pd(tiny * tiny);
    const std::size_t row_floats = static_cast<std::size_t>(steps_t + 1) * kFloatsPerVertex;
    float t_f[kMaxSteps + 1];  // j·δt, as the scalar walk
    for (int j = 0; j <= steps_t; ++j) {
        t_f[j] = static_cast<float>(j * dt_step);
    }

    CubicLanes8 pos[3], der_s[3], der_t[3];
    alignas(64) double row_s[3][4][8];  // [k][q][lane]: each lane's ∂P/∂s cubic, for fallbacks
    __m512d p_buf[3 * kBlock], a_buf[3 * kBlock];
    for (int i0 = 0; i0 <= steps_s; i0 += 8) {
        int rows[8];
        float* v[8];
        for (int l = 0; l < 8; ++l) {
            rows[l] = std::min(i0 + l, steps_s);
            v[l] = out + static_cast<std::size_t>(rows[l]) * row_floats;
        }
        const __m512d s = _mm512_mul_pd(
            _mm512_set_pd(rows[7], rows[6], rows[5], rows[4], rows[3], rows[2], rows[1], rows[0]),
            _mm512_set1_pd(ds_step));  // i·δs, as the scalar walk
        const __m256 s_f = to_float(s);
        __m512d row[3][4], row_sv[3][4];
        for (int k = 0; k < 3; ++k) {
            for (int q = 0; q < 4; ++q) {
                const __m512d c0 = _mm512_set1_pd(c[k](0, q)), c1 = _mm512_set1_pd(c[k](1, q));
                const __m512d c2 = _mm512_set1_pd(c[k](2, q)), c3 = _mm512_set1_pd(c[k](3, q));
                row[k][q] =
                    _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_fmadd_pd(c0, s, c1), s, c2), s, c3);
                row_sv[k][q] =
                    _mm512_fmadd_pd(_mm512_fmadd_pd(_mm512_mul_pd(_mm512_set1_pd(3.0), c0), s,
                                                    _mm512_mul_pd(_mm512_set1_pd(2.0), c1)),
                                    s, c2);
                _mm512_store_pd(row_s[k][q], row_sv[k][q]);
            }
        }
        for (int j0 = 0; j0 <= steps_t; j0 += kBlock) {
            const int n = std::min(kBlock, steps_t + 1 - j0);
            const double t0 = j0 * dt_step;
            for (int k = 0; k < 3; ++k) {
                start_lanes(pos[k], row[k][0], row[k][1], row[k][2], row[k][3], t0, dt_step);
                start_lanes(der_s[k], row_sv[k][0], row_sv[k][1], row_sv[k][2], row_sv[k][3], t0,
                            dt_step);
                start_lanes(der_t[k], _mm512_setzero_pd(),
                            _mm512_mul_pd(_mm512_set1_pd(3.0), row[k][0]),
                            _mm512_mul_pd(_mm512_set1_pd(2.0), row[k][1]), row[k][2], t0, dt_step);
            }
            walk_cubics(pos, n, p_buf);
            walk_cubics(der_s, n, a_buf);
            __m512d bx = der_t[0].f, by = der_t[1].f, bz = der_t[2].f;
            __m512d ex = der_t[0].d1, ey = der_t[1].d1, ez = der_t[2].d1;
            const __m512d gx = der_t[0].d2, gy = der_t[1].d2, gz = der_t[2].d2;
            for (int m = 0; m < n; ++m) {
                const int j = j0 + m;
                const __m512d ax = a_buf[3 * m], ay = a_buf[3 * m + 1], az = a_buf[3 * m + 2];
                const __m512d nx = _mm512_fmsub_pd(ay, bz, _mm512_mul_pd(az, by));
                const __m512d ny = _mm512_fmsub_pd(az, bx, _mm512_mul_pd(ax, bz));
                const __m512d nz = _mm512_fmsub_pd(ax, by, _mm512_mul_pd(ay, bx));
                const __m512d len2 =
                    _mm512_fmadd_pd(nx, nx, _mm512_fmadd_pd(ny, ny, _mm512_mul_pd(nz, nz)));
                const unsigned good = _mm512_cmp_pd_mask(len2, tiny2, _CMP_GT_OQ);
                const __m256 px = to_float(p_buf[3 * m]);
                const __m256 py = to_float(p_buf[3 * m + 1]);
                const __m256 pz = to_float(p_buf[3 * m + 2]);
                __m256 nxf = to_float(nx), nyf = to_float(ny);
                __m256 nzf = to_float(nz);
                const __m256 len2_f =
                    _mm256_fmadd_ps(nxf, nxf, _mm256_fmadd_ps(nyf, nyf, _mm256_mul_ps(nzf, nzf)));
                const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_sqrt_ps(len2_f));
                nxf = _mm256_mul_ps(nxf, inv);
                nyf = _mm256_mul_ps(nyf, inv);
                nzf = _mm256_mul_ps(nzf, inv);
                const __m256 t = _mm256_broadcast_ss(&t_f[j]);
                // 8 × 8 transpose of (px, py, pz, nx, ny, nz, s, t), lane by lane.
                const __m256 q0 = _mm256_unpacklo_ps(px, py), q1 = _mm256_unpackhi_ps(px, py);
                const __m256 q2 = _mm256_unpacklo_ps(pz, nxf), q3 = _mm256_unpackhi_ps(pz, nxf);
                const __m256 q4 = _mm256_unpacklo_ps(nyf, nzf), q5 = _mm256_unpackhi_ps(nyf, nzf);
                const __m256 q6 = _mm256_unpacklo_ps(s_f, t), q7 = _mm256_unpackhi_ps(s_f, t);
                const __m256 w0 = _mm256_shuffle_ps(q0, q2, 0x44),
                             w1 = _mm256_shuffle_ps(q0, q2, 0xEE);
                const __m256 w2 = _mm256_shuffle_ps(q1, q3, 0x44),
                             w3 = _mm256_shuffle_ps(q1, q3, 0xEE);
                const __m256 w4 = _mm256_shuffle_ps(q4, q6, 0x44),
                             w5 = _mm256_shuffle_ps(q4, q6, 0xEE);
                const __m256 w6 = _mm256_shuffle_ps(q5, q7, 0x44),
                             w7 = _mm256_shuffle_ps(q5, q7, 0xEE);
                const std::size_t at = static_cast<std::size_t>(j) * kFloatsPerVertex;
                // Lanes past the last row store the last row's vertex again: same values.
                _mm256_storeu_ps(v[0] + at, _mm256_permute2f128_ps(w0, w4, 0x20));
                _mm256_storeu_ps(v[1] + at, _mm256_permute2f128_ps(w1, w5, 0x20));
                _mm256_storeu_ps(v[2] + at, _mm256_permute2f128_ps(w2, w6, 0x20));
                _mm256_storeu_ps(v[3] + at, _mm256_permute2f128_ps(w3, w7, 0x20));
                _mm256_storeu_ps(v[4] + at, _mm256_permute2f128_ps(w0, w4, 0x31));
                _mm256_storeu_ps(v[5] + at, _mm256_permute2f128_ps(w1, w5, 0x31));
                _mm256_storeu_ps(v[6] + at, _mm256_permute2f128_ps(w2, w6, 0x31));
                _mm256_storeu_ps(v[7] + at, _mm256_permute2f128_ps(w3, w7, 0x31));
                if (good != 0xFF) {
                    alignas(64) double a[3][8], b[3][8];
                    _mm512_store_pd(a[0], ax);
                    _mm512_store_pd(a[1], ay);
                    _mm512_store_pd(a[2], az);
                    _mm512_store_pd(b[0], bx);
                    _mm512_store_pd(b[1], by);
                    _mm512_store_pd(b[2], bz);
                    for (int l = 0; l < 8; ++l) {
                        if ((good >> l & 1) == 0) {
                            const double al[3] = {a[0][l], a[1][l], a[2][l]};
                            const double bl[3] = {b[0][l], b[1][l], b[2][l]};
                            double rs[3][4];
                            for (int k = 0; k < 3; ++k) {
                                for (int q = 0; q < 4; ++q) {
                                    rs[k][q] = row_s[k][q][l];
                                }
                            }
                            double nl[3];
                            unit_normal(patch, rs, rows[l] * ds_step, j * dt_step, al, bl, tiny,
                                        nl);
                            v[l][at + 3] = static_cast<float>(nl[0]);
                            v[l][at + 4] = static_cast<float>(nl[1]);
                            v[l][at + 5] = static_cast<float>(nl[2]);
                        }
                    }
                }
                bx = _mm512_add_pd(bx, ex);
                by = _mm512_add_pd(by, ey);
                bz = _mm512_add_pd(bz, ez);
                ex = _mm512_add_pd(ex, gx);
                ey = _mm512_add_pd(ey, gy);
                ez = _mm512_add_pd(ez, gz);
            }
        }
    }
}
#undef ANTHESIS_FD_TARGET512

// Whether this CPU runs tessellate_avx2; asked once.
inline bool has_avx2_fma() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    }();
    return yes;
}

// Whether this CPU (and its OS) runs tessellate_avx512; asked once.
inline bool has_avx512() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx512f") && has_avx2_fma();
    }();
    return yes;
}
#endif

}  // namespace detail

// Interleaved float vertices for one VBO (kFloatsPerVertex per vertex); `out` must hold
// vertex_count(steps_s, steps_t) · kFloatsPerVertex floats.
inline void tessellate(const BezierPatch& patch, int steps_s, int steps_t, float* out) {
#if ANTHESIS_FD_AVX2
    if (detail::has_avx512()) {
        detail::tessellate_avx512(patch, steps_s, steps_t, out);
        return;
    }
    if (detail::has_avx2_fma()) {
        detail::tessellate_avx2(patch, steps_s, steps_t, out);
        return;
    }
#endif
    detail::tessellate_scalar(patch, steps_s, steps_t, out);
}

// Two triangles per grid cell, counter-clockwise seen from the side ∂P/∂s × ∂P/∂t points to.
inline void append_grid_indices(int steps_s, int steps_t, std::uint32_t base,
                                std::vector<std::uint32_t>& out) {
    const std::uint32_t row = static_cast<std::uint32_t>(steps_t) + 1;
    // Grown geometrically: reserving just enough on every call would copy the whole list
    // once per patch appended (quadratic in the petal count).
    const std::size_t needed = out.size() + static_cast<std::size_t>(steps_s) * steps_t * 6;
    if (out.capacity() < needed) {
        out.reserve(std::max(needed, 2 * out.capacity()));
    }
    for (int i = 0; i < steps_s; ++i) {
        for (int j = 0; j < steps_t; ++j) {
            const std::uint32_t v00 = base + static_cast<std::uint32_t>(i) * row + j;
            const std::uint32_t v10 = v00 + row, v01 = v00 + 1, v11 = v10 + 1;
            out.insert(out.end(), {v00, v10, v01, v10, v11, v01});
        }
    }
}

// A tessellated patch ready for the GPU.
struct PatchMesh {
    int steps_s = 0;
    int steps_t = 0;
    std::vector<float> vertices;         // kFloatsPerVertex per vertex
    std::vector<std::uint32_t> indices;  // triangles

    std::size_t vertex_count() const { return vertices.size() / kFloatsPerVertex; }
};

inline PatchMesh tessellate(const BezierPatch& patch, int steps_s, int steps_t) {
    PatchMesh mesh{steps_s, steps_t, {}, {}};
    mesh.vertices.resize(checked_vertex_count(steps_s, steps_t, "tessellate") * kFloatsPerVertex);
    tessellate(patch, steps_s, steps_t, mesh.vertices.data());
    append_grid_indices(steps_s, steps_t, 0, mesh.indices);
    return mesh;
}

// The same walk kept in double: for tests and for exact geometry (collision leaves).
struct SurfaceSamples {
    int steps_s = 0;
    int steps_t = 0;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
};

inline SurfaceSamples tessellate_double(const BezierPatch& patch, int steps_s, int steps_t) {
    SurfaceSamples out{steps_s, steps_t, {}, {}};
    out.positions.resize(checked_vertex_count(steps_s, steps_t, "tessellate_double"));
    out.normals.resize(out.positions.size());
    forward_difference_surface(
        patch, steps_s, steps_t,
        [&out](std::size_t index, double, double, const double* p, const double* n) {
            out.positions[index] = Vec3(p[0], p[1], p[2]);
            out.normals[index] = Vec3(n[0], n[1], n[2]);
        });
    return out;
}

}  // namespace anthesis
