// A bicubic Bezier patch: the thesis's whole petal (MODEL.md §2.1).
//
// Control point P[i][j]: row i = 0 at the petal's base to 3 at its tip (parameter s),
// column j = 0..3 across the width (parameter t). The surface is
//     P(s, t) = S · B · P · Bᵀ · Tᵀ,   S = [s³ s² s 1], T = [t³ t² t 1],
// evaluated here both in that matrix form and by de Casteljau's algorithm.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <optional>
#include <utility>

namespace anthesis {

using Vec3 = Eigen::Vector3d;
using Box3 = Eigen::AlignedBox3d;

// The control points of a bicubic patch: a 4 × 4 net.
inline constexpr int kPatchPoints = 16;

// kPatchPoints zero vectors (Eigen's vectors are not zeroed by {}).
inline std::array<Vec3, kPatchPoints> zero_points() {
    std::array<Vec3, kPatchPoints> z;
    z.fill(Vec3::Zero());
    return z;
}

// The Bezier basis matrix B (MODEL.md §2.1), acting on [P0 P1 P2 P3]ᵀ.
inline const Eigen::Matrix4d& bezier_basis() {
    static const Eigen::Matrix4d b = (Eigen::Matrix4d() << -1, 3, -3, 1,  //
                                      3, -6, 3, 0,                        //
                                      -3, 3, 0, 0,                        //
                                      1, 0, 0, 0)
                                         .finished();
    return b;
}

// Power-basis coefficients of one coordinate: value = Σ_a Σ_b c(a, b) · s^(3−a) · t^(3−b).
using PowerCoefficients = Eigen::Matrix4d;

// One point of the surface with its two partial derivatives.
struct SurfacePoint {
    Vec3 position;
    Vec3 ds;  // ∂P/∂s, along the petal's length
    Vec3 dt;  // ∂P/∂t, across the petal's width
};

struct BezierPatch {
    // Row-major: p[i * 4 + j] is P[i][j].
    std::array<Vec3, kPatchPoints> p;

    BezierPatch() { p.fill(Vec3::Zero()); }
    explicit BezierPatch(const std::array<Vec3, kPatchPoints>& points) : p(points) {}

    Vec3& operator()(int i, int j) { return p[static_cast<std::size_t>(i * 4 + j)]; }
    const Vec3& operator()(int i, int j) const { return p[static_cast<std::size_t>(i * 4 + j)]; }

    // The 4×4 matrix of one coordinate (0 = x, 1 = y, 2 = z) of the control points.
    Eigen::Matrix4d coordinate(int axis) const {
        Eigen::Matrix4d m;
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                m(i, j) = (*this)(i, j)[axis];
            }
        }
        return m;
    }

    // B · P · Bᵀ per coordinate: the cubic-in-s, cubic-in-t polynomial of the surface.
    std::array<PowerCoefficients, 3> power_coefficients() const {
        const Eigen::Matrix4d& b = bezier_basis();
        return {b * coordinate(0) * b.transpose(), b * coordinate(1) * b.transpose(),
                b * coordinate(2) * b.transpose()};
    }

    // The thesis's matrix form S · B · P · Bᵀ · Tᵀ.
    Vec3 evaluate(double s, double t) const {
        const Eigen::RowVector4d sv(s * s * s, s * s, s, 1.0);
        const Eigen::Vector4d tv(t * t * t, t * t, t, 1.0);
        const auto c = power_coefficients();
        return {sv * c[0] * tv, sv * c[1] * tv, sv * c[2] * tv};
    }

    // Position and both partial derivatives by de Casteljau: rows are reduced in s to one
    // cubic in t (and its s-derivative curve), which is then reduced in t.
    SurfacePoint evaluate_de_casteljau(double s, double t) const {
        std::array<Vec3, 4> curve;     // the iso-curve at s
        std::array<Vec3, 4> curve_ds;  // its derivative in s
        for (int j = 0; j < 4; ++j) {
            Vec3 a = (*this)(0, j), b = (*this)(1, j), c = (*this)(2, j), d = (*this)(3, j);
            Vec3 ab = lerp(a, b, s), bc = lerp(b, c, s), cd = lerp(c, d, s);
            Vec3 abc = lerp(ab, bc, s), bcd = lerp(bc, cd, s);
            curve[j] = lerp(abc, bcd, s);
            curve_ds[j] = 3.0 * (bcd - abc);
        }
        SurfacePoint out;
        Vec3 ab = lerp(curve[0], curve[1], t), bc = lerp(curve[1], curve[2], t),
             cd = lerp(curve[2], curve[3], t);
        Vec3 abc = lerp(ab, bc, t), bcd = lerp(bc, cd, t);
        out.position = lerp(abc, bcd, t);
        out.dt = 3.0 * (bcd - abc);
        out.ds = de_casteljau_curve(curve_ds, t);
        return out;
    }

    // Partial derivatives in the matrix form: S' · B · P · Bᵀ · Tᵀ and S · B · P · Bᵀ · T'ᵀ.
    Vec3 derivative_s(double s, double t) const {
        const Eigen::RowVector4d sv(3 * s * s, 2 * s, 1.0, 0.0);
        const Eigen::Vector4d tv(t * t * t, t * t, t, 1.0);
        const auto c = power_coefficients();
        return {sv * c[0] * tv, sv * c[1] * tv, sv * c[2] * tv};
    }
    Vec3 derivative_t(double s, double t) const {
        const Eigen::RowVector4d sv(s * s * s, s * s, s, 1.0);
        const Eigen::Vector4d tv(3 * t * t, 2 * t, 1.0, 0.0);
        const auto c = power_coefficients();
        return {sv * c[0] * tv, sv * c[1] * tv, sv * c[2] * tv};
    }

    // ∂²P/∂s∂t, which gives the normal where one first derivative vanishes.
    Vec3 derivative_st(double s, double t) const {
        const Eigen::RowVector4d sv(3 * s * s, 2 * s, 1.0, 0.0);
        const Eigen::Vector4d tv(3 * t * t, 2 * t, 1.0, 0.0);
        const auto c = power_coefficients();
        return {sv * c[0] * tv, sv * c[1] * tv, sv * c[2] * tv};
    }

    // Unit normal ∂P/∂s × ∂P/∂t. Where the cross product vanishes — a merged row of
    // control points (the lanceolate base or tip), or a collapsed column — the normal is
    // the limit taken from inside the patch, so it stays finite and continuous.
    Vec3 normal(double s, double t) const {
        const double tiny = degenerate_threshold();
        const Vec3 ds = derivative_s(s, t), dt = derivative_t(s, t);
        const Vec3 n = ds.cross(dt);
        const double len = n.norm();
        if (len > tiny) {
            return n / len;
        }
        if (auto limit = limit_normal(s, t, ds, dt, derivative_st(s, t), tiny)) {
            return *limit;
        }
        // Both derivatives vanish or are parallel (a pinched corner): step towards the
        // patch centre until the cross product is defined; the direction changes by
        // O(step) rad.
        for (double h = 1e-6; h <= 0.5; h *= 10.0) {
            const double s2 = s + (0.5 - s) * h, t2 = t + (0.5 - t) * h;
            const Vec3 m = derivative_s(s2, t2).cross(derivative_t(s2, t2));
            if (m.norm() > tiny) {
                return m.normalized();
            }
        }
        return Vec3::UnitZ();  // the whole patch is degenerate (a point or a curve)
    }

    // The limit normal where ∂P/∂t ≡ 0 along a row (a merged row: ∂P/∂t ≈ (s − s0)·∂²P/∂s∂t
    // nearby) or ∂P/∂s ≡ 0 along a column; the sign is that of the normal just inside the
    // patch. Empty when neither case gives a defined direction.
    static std::optional<Vec3> limit_normal(double s, double t, const Vec3& ds, const Vec3& dt,
                                            const Vec3& dst, double tiny) {
        if (dt.norm() <= ds.norm()) {
            const Vec3 n = ds.cross(dst) * (s < 0.5 ? 1.0 : -1.0);
            if (n.norm() > tiny) {
                return n.normalized();
            }
        } else {
            const Vec3 n = dst.cross(dt) * (t < 0.5 ? 1.0 : -1.0);
            if (n.norm() > tiny) {
                return n.normalized();
            }
        }
        return std::nullopt;
    }

    // |∂s × ∂t| below this is treated as degenerate.
    double degenerate_threshold() const {
        const double d = diameter();
        return 1e-12 * d * d + 1e-300;
    }

    // de Casteljau split along s at s0: the first patch covers s ∈ [0, s0], the second
    // [s0, 1]; both are reparametrised onto [0, 1].
    std::pair<BezierPatch, BezierPatch> split_s(double s0) const {
        BezierPatch lo, hi;
        for (int j = 0; j < 4; ++j) {
            std::array<Vec3, 4> c{(*this)(0, j), (*this)(1, j), (*this)(2, j), (*this)(3, j)};
            auto [a, b] = split_curve(c, s0);
            for (int i = 0; i < 4; ++i) {
                lo(i, j) = a[i];
                hi(i, j) = b[i];
            }
        }
        return {lo, hi};
    }

    // de Casteljau split along t at t0.
    std::pair<BezierPatch, BezierPatch> split_t(double t0) const {
        BezierPatch lo, hi;
        for (int i = 0; i < 4; ++i) {
            std::array<Vec3, 4> c{(*this)(i, 0), (*this)(i, 1), (*this)(i, 2), (*this)(i, 3)};
            auto [a, b] = split_curve(c, t0);
            for (int j = 0; j < 4; ++j) {
                lo(i, j) = a[j];
                hi(i, j) = b[j];
            }
        }
        return {lo, hi};
    }

    // Split at (s0, t0) into four patches: [s-lo t-lo, s-lo t-hi, s-hi t-lo, s-hi t-hi].
    std::array<BezierPatch, 4> split(double s0, double t0) const {
        auto [lo, hi] = split_s(s0);
        auto [a, b] = lo.split_t(t0);
        auto [c, d] = hi.split_t(t0);
        return {a, b, c, d};
    }

    // The control points' box: by the convex-hull property it contains the surface.
    Box3 bounds() const {
        Box3 box;
        for (const Vec3& q : p) {
            box.extend(q);
        }
        return box;
    }

    double diameter() const { return bounds().diagonal().norm(); }

    static Vec3 lerp(const Vec3& a, const Vec3& b, double u) { return a + (b - a) * u; }

    static Vec3 de_casteljau_curve(const std::array<Vec3, 4>& c, double u) {
        Vec3 ab = lerp(c[0], c[1], u), bc = lerp(c[1], c[2], u), cd = lerp(c[2], c[3], u);
        return lerp(lerp(ab, bc, u), lerp(bc, cd, u), u);
    }

    static std::pair<std::array<Vec3, 4>, std::array<Vec3, 4>> split_curve(
        const std::array<Vec3, 4>& c, double u) {
        Vec3 ab = lerp(c[0], c[1], u), bc = lerp(c[1], c[2], u), cd = lerp(c[2], c[3], u);
        Vec3 abc = lerp(ab, bc, u), bcd = lerp(bc, cd, u);
        Vec3 m = lerp(abc, bcd, u);
        return {{c[0], ab, abc, m}, {m, bcd, cd, c[3]}};
    }
};

}  // namespace anthesis
