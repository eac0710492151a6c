// Triangle predicates: whether two triangles in space intersect, touching included, with
// relative tolerances. The leaves of the hierarchy (hull_hierarchy.hpp) and the exact
// checker (exact_check.hpp) both end in these.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <algorithm>
#include <array>

namespace anthesis {

namespace detail {

// Sign of the volume of tetrahedron (a, b, c, d), with a relative tolerance.
inline int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 ab = b - a, ac = c - a, ad = d - a;
    const double v = ab.cross(ac).dot(ad);
    // |v| ≤ 1e-12·|ab|·|ac|·|ad|, squared (no square roots).
    if (v * v <= 1e-24 * (ab.squaredNorm() * ac.squaredNorm() * ad.squaredNorm())) {
        return 0;
    }
    return v > 0 ? 1 : -1;
}

// 2D: segment–segment and point-in-triangle, for coplanar triangles, in the plane that
// drops axis `drop`.
inline std::array<double, 2> flat(const Vec3& p, int drop) {
    return drop == 0   ? std::array<double, 2>{p.y(), p.z()}
           : drop == 1 ? std::array<double, 2>{p.x(), p.z()}
                       : std::array<double, 2>{p.x(), p.y()};
}
inline double cross2(const std::array<double, 2>& o, const std::array<double, 2>& a,
                     const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}
inline bool segments_cross_2d(const std::array<double, 2>& p, const std::array<double, 2>& q,
                              const std::array<double, 2>& r, const std::array<double, 2>& s) {
    const double d1 = cross2(r, s, p), d2 = cross2(r, s, q), d3 = cross2(p, q, r),
                 d4 = cross2(p, q, s);
    return ((d1 >= 0) != (d2 >= 0) || d1 == 0 || d2 == 0) &&
           ((d3 >= 0) != (d4 >= 0) || d3 == 0 || d4 == 0) &&
           std::min(p[0], q[0]) <= std::max(r[0], s[0]) &&
           std::min(r[0], s[0]) <= std::max(p[0], q[0]) &&
           std::min(p[1], q[1]) <= std::max(r[1], s[1]) &&
           std::min(r[1], s[1]) <= std::max(p[1], q[1]);
}
inline bool inside_2d(const std::array<double, 2>& p, const std::array<double, 2>& a,
                      const std::array<double, 2>& b, const std::array<double, 2>& c) {
    const double d1 = cross2(a, b, p), d2 = cross2(b, c, p), d3 = cross2(c, a, p);
    return (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
}

// Segment pq against triangle abc (not coplanar): the segment's ends on opposite sides
// (or on) the plane, and the line through it passing inside the triangle's edges.
inline bool segment_hits_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b,
                                  const Vec3& c) {
    const int sp = orient3d(a, b, c, p), sq = orient3d(a, b, c, q);
    if (sp == sq && sp != 0) {
        return false;
    }
    const int e1 = orient3d(p, q, a, b), e2 = orient3d(p, q, b, c), e3 = orient3d(p, q, c, a);
    const bool pos = e1 >= 0 && e2 >= 0 && e3 >= 0, neg = e1 <= 0 && e2 <= 0 && e3 <= 0;
    return pos || neg;
}

}  // namespace detail

// Whether two triangles intersect (touching counts). Two triangles that are not coplanar
// meet along a segment whose ends lie on edges of one or the other, so it is enough to
// test the six edges against the other triangle; coplanar ones are tested in their plane.
inline bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0,
                                const Vec3& b1, const Vec3& b2) {
    // One triangle wholly on one side of the other's plane (each vertex off it by more than
    // orient3d's tolerance): no edge of either can reach the other. Settles most pairs.
    auto one_side = [](const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0,
                       const Vec3& q1, const Vec3& q2) {
        const int s0 = detail::orient3d(p0, p1, p2, q0);
        return s0 != 0 && detail::orient3d(p0, p1, p2, q1) == s0 &&
               detail::orient3d(p0, p1, p2, q2) == s0;
    };
    if (one_side(a0, a1, a2, b0, b1, b2) || one_side(b0, b1, b2, a0, a1, a2)) {
        return false;
    }
    const bool coplanar = detail::orient3d(a0, a1, a2, b0) == 0 &&
                          detail::orient3d(a0, a1, a2, b1) == 0 &&
                          detail::orient3d(a0, a1, a2, b2) == 0;
    if (coplanar) {
        const Vec3 n = (a1 - a0).cross(a2 - a0);
        int drop = 0;
        n.cwiseAbs().maxCoeff(&drop);
        const std::array<std::array<double, 2>, 3> A{detail::flat(a0, drop), detail::flat(a1, drop),
                                                     detail::flat(a2, drop)};
        const std::array<std::array<double, 2>, 3> B{detail::flat(b0, drop), detail::flat(b1, drop),
                                                     detail::flat(b2, drop)};
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                if (detail::segments_cross_2d(A[i], A[(i + 1) % 3], B[j], B[(j + 1) % 3])) {
                    return true;
                }
            }
        }
        return detail::inside_2d(A[0], B[0], B[1], B[2]) ||
               detail::inside_2d(B[0], A[0], A[1], A[2]);
    }
    return detail::segment_hits_triangle(a0, a1, b0, b1, b2) ||
           detail::segment_hits_triangle(a1, a2, b0, b1, b2) ||
           detail::segment_hits_triangle(a2, a0, b0, b1, b2) ||
           detail::segment_hits_triangle(b0, b1, a0, a1, a2) ||
           detail::segment_hits_triangle(b1, b2, a0, a1, a2) ||
           detail::segment_hits_triangle(b2, b0, a0, a1, a2);
}

}  // namespace anthesis
