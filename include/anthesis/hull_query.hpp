// Convex hulls of point sets, by libccd: whether two hulls overlap (GJK) and how deep they
// interpenetrate (MPR). A Bezier patch lies inside the convex hull of its 16 control
// points, so hulls that do not overlap hold patches that do not meet: the hierarchy
// (hull_hierarchy.hpp) and the obstacles (obstacle.hpp) ask these of control nets and
// sub-patches, and the bud's nesting of whole petals.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <csetjmp>
#include <type_traits>
#include <utility>

namespace anthesis {

namespace detail {

// libccd bounds GJK, and MPR's last phase, by max_iterations, but not MPR's portal
// discovery and refinement: once rounding has made their direction NaN (its tolerances
// are absolute, so nets far apart in scale do it: one the explicit integrator threw 1e33
// cm away, within the frame that then reports the divergence) the discovery asks for
// support points forever. Each query is therefore made through bounded_query, with a
// budget of support points shared by its two objects: a query needs a few dozen, and past
// kMostSupports the support function leaves libccd by longjmp, back to bounded_query, which
// answers as though nothing was found. That is well defined: libccd's GJK intersection and
// MPR allocate nothing, and the frames skipped (libccd's C and the support function, which
// checks the budget first) hold only trivially destructible values.
constexpr int kMostSupports = 2000;
static_assert(std::is_trivially_destructible_v<Vec3>, "longjmp skips Vec3 locals");

struct SupportBudget {
    std::jmp_buf exit;
    int left = kMostSupports;
    void spend() {
        if (--left < 0) {
            std::longjmp(exit, 1);
        }
    }
};

// Runs query() (a libccd call on objects that spend `budget`, its answer kept by the
// query itself, which is left as it was if the budget runs out).
template <class Query>
void bounded_query(SupportBudget& budget, const Query& query) {
    if (setjmp(budget.exit) != 0) {
        return;
    }
    query();
}

// MPR's depth and direction (moving obj2 along it ends the overlap) of two objects that
// spend `budget`; depth 0 where they do not meet, or the query gave up.
inline std::pair<double, Vec3> mpr_penetration(const void* obj1, const void* obj2, const ccd_t& ccd,
                                               SupportBudget& budget) {
    std::pair<double, Vec3> answer{0.0, Vec3::Zero()};
    bounded_query(budget, [&] {
        ccd_real_t depth = 0;
        ccd_vec3_t dir, pos;
        if (ccdMPRPenetration(obj1, obj2, &ccd, &depth, &dir, &pos) == 0) {
            answer = {depth, Vec3(dir.v[0], dir.v[1], dir.v[2])};
        }
    });
    return answer;
}

struct PointSet {
    const Vec3* points;
    int count;
    double margin;          // the set grown by a sphere of this radius (Minkowski sum)
    SupportBudget* budget;  // spent by each support point asked of the set
};

inline void point_set_support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
    const auto* set = static_cast<const PointSet*>(object);
    set->budget->spend();
    const Vec3 d(dir->v[0], dir->v[1], dir->v[2]);
    int best = 0;
    double best_dot = set->points[0].dot(d);
    for (int k = 1; k < set->count; ++k) {
        const double x = set->points[k].dot(d);
        if (x > best_dot) {
            best_dot = x;
            best = k;
        }
    }
    Vec3 s = set->points[best];
    if (set->margin > 0.0) {
        const double len = d.norm();
        if (len > 0.0) {
            s += d * (set->margin / len);
        }
    }
    out->v[0] = s.x();
    out->v[1] = s.y();
    out->v[2] = s.z();
}

inline void point_set_centre(const void* object, ccd_vec3_t* out) {
    const auto* set = static_cast<const PointSet*>(object);
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < set->count; ++k) {
        c += set->points[k];
    }
    c /= set->count;
    out->v[0] = c.x();
    out->v[1] = c.y();
    out->v[2] = c.z();
}

inline ccd_t ccd_setup() {
    ccd_t ccd;
    CCD_INIT(&ccd);
    ccd.support1 = point_set_support;
    ccd.support2 = point_set_support;
    ccd.center1 = point_set_centre;
    ccd.center2 = point_set_centre;
    ccd.max_iterations = 200;
    ccd.epa_tolerance = 1e-6;
    ccd.mpr_tolerance = 1e-9;
    return ccd;
}

}  // namespace detail

namespace detail {

// Whether the two point sets, each grown by `margin`, are apart along direction d: a
// separating axis settles many pairs that are apart at the cost of 2·16 dot products, and
// GJK is left the rest.
inline bool apart_along(const Vec3* a, int na, const Vec3* b, int nb, const Vec3& d,
                        double margin) {
    double min_a = a[0].dot(d), max_a = min_a, min_b = b[0].dot(d), max_b = min_b;
    for (int k = 1; k < na; ++k) {
        const double x = a[k].dot(d);
        min_a = std::min(min_a, x);
        max_a = std::max(max_a, x);
    }
    for (int k = 1; k < nb; ++k) {
        const double x = b[k].dot(d);
        min_b = std::min(min_b, x);
        max_b = std::max(max_b, x);
    }
    const double grown = 2.0 * margin * d.norm();
    return max_a + grown < min_b || max_b + grown < min_a;
}

}  // namespace detail

// Whether the convex hulls of two point sets, each grown by `margin`, overlap (GJK, after
// a separating-axis test along the line between their centroids).
inline bool hulls_overlap(const Vec3* a, int na, const Vec3* b, int nb, double margin = 0.0) {
    Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
    for (int k = 0; k < na; ++k) {
        ca += a[k];
    }
    for (int k = 0; k < nb; ++k) {
        cb += b[k];
    }
    const Vec3 axis = cb / nb - ca / na;
    if (axis.squaredNorm() > 0.0 && detail::apart_along(a, na, b, nb, axis, margin)) {
        return false;
    }
    // Two control nets of a patch (4×4, row-major), nearly flat once subdivided and often
    // stacked one over the other (nested petals): the axis that parts them is then a
    // normal, which the diagonals' cross product gives.
    if (na == kPatchPoints && nb == kPatchPoints) {
        for (const Vec3* net : {a, b}) {
            const Vec3 normal = (net[15] - net[0]).cross(net[12] - net[3]);
            if (normal.squaredNorm() > 0.0 && detail::apart_along(a, na, b, nb, normal, margin)) {
                return false;
            }
        }
    }
    detail::SupportBudget budget;
    const detail::PointSet sa{a, na, margin, &budget}, sb{b, nb, margin, &budget};
    const ccd_t ccd = detail::ccd_setup();
    bool overlap = false;  // (and so if the query gives up)
    detail::bounded_query(budget, [&] { overlap = ccdGJKIntersect(&sa, &sb, &ccd) != 0; });
    return overlap;
}

// How deep two overlapping hulls interpenetrate and the direction that separates them
// (moving b by depth·dir ends the overlap); depth 0 if they do not overlap (MPR).
inline std::pair<double, Vec3> hull_penetration(const Vec3* a, int na, const Vec3* b, int nb) {
    detail::SupportBudget budget;
    const detail::PointSet sa{a, na, 0.0, &budget}, sb{b, nb, 0.0, &budget};
    const ccd_t ccd = detail::ccd_setup();
    return detail::mpr_penetration(&sa, &sb, ccd, budget);
}

}  // namespace anthesis
