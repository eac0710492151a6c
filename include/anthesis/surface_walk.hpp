// Tessellation of Bezier curves and patches by forward differencing (MODEL.md §2.6; the
// thesis's app. A.2): the walk, in double, and the float vertices it gives without SIMD.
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
// The renderer's float path, which runs the same walk on several rows at once in SIMD
// lanes, is forward_difference.hpp.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis {

inline constexpr int kMinSteps = 1;
inline constexpr int kMaxSteps = 512;
// Floats per vertex in the VBO layout: position xyz, unit normal xyz, then (s, t).
inline constexpr int kFloatsPerVertex = 8;

// One vertex in the VBO layout: position, unit normal, (s, t).
inline void store_vertex(float* v, const Vec3& p, const Vec3& n, double s, double t) {
    v[0] = static_cast<float>(p.x());
    v[1] = static_cast<float>(p.y());
    v[2] = static_cast<float>(p.z());
    v[3] = static_cast<float>(n.x());
    v[4] = static_cast<float>(n.y());
    v[5] = static_cast<float>(n.z());
    v[6] = static_cast<float>(s);
    v[7] = static_cast<float>(t);
}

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

}  // namespace detail

}  // namespace anthesis
