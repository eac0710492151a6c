// Petal collisions (THESIS.md §4.5.4, §6.6, DESIGN.md "Collision").
//
// The hierarchy: a box test on the control points, then the Bezier convex-hull property —
// a patch lies inside the convex hull of its 16 control points — tested with libccd's GJK
// on the point sets, then recursive de Casteljau subdivision of the larger patch towards
// the other, and at the leaves an exact test on forward-differenced triangles. A "maybe"
// from a hull is only confirmed by triangles, so the hierarchy has no false negatives at
// its leaf resolution. Collisions flag the control points whose region of the surface is
// involved (fitness S1 of ch. 7) and give a penetration direction and depth for the
// penalty response.
//
// The exact checker: every triangle pair of two dense tessellations, pruned by a bounding
// volume tree — the ground truth for tests and for the on-screen count.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/forward_difference.hpp"

#include <ccd/ccd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <type_traits>
#include <utility>
#include <vector>

namespace anthesis {

// ---- convex hulls of point sets (libccd) ---------------------------------------------------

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
    if (na == 16 && nb == 16) {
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

// ---- triangles ---------------------------------------------------------------------------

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

// ---- the exact checker: dense tessellations and a bounding-volume tree ----------------------

struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
};

// A patch forward-differenced at steps × steps, two triangles per cell.
inline TriangleMesh patch_mesh(const BezierPatch& patch, int steps) {
    TriangleMesh mesh;
    mesh.vertices = tessellate_double(patch, steps, steps).positions;
    const int row = steps + 1;
    for (int i = 0; i < steps; ++i) {
        for (int j = 0; j < steps; ++j) {
            const int v00 = i * row + j, v10 = v00 + row, v01 = v00 + 1, v11 = v10 + 1;
            mesh.triangles.push_back({v00, v10, v01});
            mesh.triangles.push_back({v10, v11, v01});
        }
    }
    // Cells collapsed at a merged row (the petal's base) give zero-area triangles: drop
    // them, they are points or segments already on their neighbours.
    std::erase_if(mesh.triangles, [&](const std::array<int, 3>& t) {
        const Vec3 &a = mesh.vertices[static_cast<std::size_t>(t[0])],
                   &b = mesh.vertices[static_cast<std::size_t>(t[1])],
                   &c = mesh.vertices[static_cast<std::size_t>(t[2])];
        return (b - a).cross(c - a).norm() <= 1e-14 * (1.0 + (b - a).squaredNorm());
    });
    return mesh;
}

// An axis-aligned box tree over a mesh's triangles (median split on the longest axis).
class TriangleTree {
  public:
    explicit TriangleTree(TriangleMesh mesh) : mesh_(std::move(mesh)) {
        const int n = static_cast<int>(mesh_.triangles.size());
        order_.reserve(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k) {
            order_.push_back(k);
        }
        if (!order_.empty()) {
            build(0, static_cast<int>(order_.size()));
        }
    }

    const TriangleMesh& mesh() const { return mesh_; }
    bool empty() const { return nodes_.empty(); }

    // Whether any triangle of this mesh intersects any of the other's; counts the
    // triangle pairs tested.
    bool intersects(const TriangleTree& other, long* pair_tests = nullptr) const {
        if (empty() || other.empty()) {
            return false;
        }
        return descend(0, other, 0, pair_tests);
    }

  private:
    struct Node {
        Box3 box;
        int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
        int left = -1, right = -1;
    };

    Box3 triangle_box(int t) const {
        Box3 b;
        for (int v : mesh_.triangles[static_cast<std::size_t>(t)]) {
            b.extend(mesh_.vertices[static_cast<std::size_t>(v)]);
        }
        return b;
    }

    int build(int first, int count) {
        const int index = static_cast<int>(nodes_.size());
        nodes_.push_back({});
        Box3 box;
        for (int k = first; k < first + count; ++k) {
            box.extend(triangle_box(order_[static_cast<std::size_t>(k)]));
        }
        nodes_[static_cast<std::size_t>(index)].box = box;
        if (count <= 4) {
            nodes_[static_cast<std::size_t>(index)].first = first;
            nodes_[static_cast<std::size_t>(index)].count = count;
            return index;
        }
        int axis = 0;
        box.diagonal().maxCoeff(&axis);
        const auto mid = order_.begin() + first + count / 2;
        std::nth_element(order_.begin() + first, mid, order_.begin() + first + count,
                         [&](int a, int b) {
                             return triangle_box(a).center()[axis] < triangle_box(b).center()[axis];
                         });
        const int left = build(first, count / 2);
        const int right = build(first + count / 2, count - count / 2);
        nodes_[static_cast<std::size_t>(index)].left = left;
        nodes_[static_cast<std::size_t>(index)].right = right;
        return index;
    }

    bool descend(int a, const TriangleTree& other, int b, long* pair_tests) const {
        const Node& na = nodes_[static_cast<std::size_t>(a)];
        const Node& nb = other.nodes_[static_cast<std::size_t>(b)];
        if (!na.box.intersects(nb.box)) {
            return false;
        }
        const bool leaf_a = na.left < 0, leaf_b = nb.left < 0;
        if (leaf_a && leaf_b) {
            for (int i = na.first; i < na.first + na.count; ++i) {
                const auto& ta =
                    mesh_.triangles[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
                for (int j = nb.first; j < nb.first + nb.count; ++j) {
                    const auto& tb = other.mesh_.triangles[static_cast<std::size_t>(
                        other.order_[static_cast<std::size_t>(j)])];
                    if (pair_tests != nullptr) {
                        ++*pair_tests;
                    }
                    if (triangles_intersect(
                            mesh_.vertices[static_cast<std::size_t>(ta[0])],
                            mesh_.vertices[static_cast<std::size_t>(ta[1])],
                            mesh_.vertices[static_cast<std::size_t>(ta[2])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[0])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[1])],
                            other.mesh_.vertices[static_cast<std::size_t>(tb[2])])) {
                        return true;
                    }
                }
            }
            return false;
        }
        // Open the larger box (or the one that is not a leaf).
        const bool open_a = leaf_b || (!leaf_a && na.box.diagonal().squaredNorm() >=
                                                      nb.box.diagonal().squaredNorm());
        if (open_a) {
            return descend(na.left, other, b, pair_tests) ||
                   descend(na.right, other, b, pair_tests);
        }
        return descend(a, other, nb.left, pair_tests) || descend(a, other, nb.right, pair_tests);
    }

    TriangleMesh mesh_;
    std::vector<int> order_;
    std::vector<Node> nodes_;
};

// The exact checker: which petal pairs of a flower intersect, at `steps` per side.
inline std::vector<std::pair<int, int>> exact_collisions(const Flower& flower, int steps = 24) {
    std::vector<TriangleTree> trees;
    trees.reserve(flower.petals.size());
    for (const PetalState& p : flower.petals) {
        trees.emplace_back(patch_mesh(p.patch, steps));
    }
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t a = 0; a < trees.size(); ++a) {
        for (std::size_t b = a + 1; b < trees.size(); ++b) {
            if (flower.petals[a].patch.bounds().intersects(flower.petals[b].patch.bounds()) &&
                trees[a].intersects(trees[b])) {
                pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
            }
        }
    }
    return pairs;
}

// ---- the hierarchy -------------------------------------------------------------------------

struct HierarchyParams {
    int depth = 3;       // subdivisions of each patch (each halves s and t), 0..6
    int leaf_steps = 4;  // forward-differencing steps per side of a leaf, 1..32
    // > 0: patches closer than this (cm) count as colliding too — the hulls are grown by
    // half of it each, and leaves whose grown hulls meet collide (collision avoidance keeps
    // this much room, so the next petal's small moves do not close the gap).
    double clearance = 0.0;
    // Whether colliding leaves get their penetration depth and direction (MPR): the
    // penalty response pushes along them; detection and the GA need only which regions.
    // Without it, a node pair is not descended once the patches collide and both its
    // regions' points are flagged (nothing below can flag more).
    bool penetration = true;
    // Whether only b's flagged points are wanted (with penetration off): a pair of nodes
    // whose b-region's points are all flagged already is not descended, since no leaf in
    // it can flag more. `collide` and `points_b` come out as the whole descent gives them
    // (points_b seeded beforehand stays set); `points_a` may be partial.
    bool only_b_points = false;
    // With only_b_points: the descent stops (PatchCollision::stopped) once this many of b's
    // points are flagged — enough for a caller that needs only to know S1 reached it.
    int stop_at_b_points = 17;
};

// What the hierarchy found for one pair of patches.
struct PatchCollision {
    bool collide = false;
    std::array<bool, 16> points_a{}, points_b{};  // control points whose regions collide
    double depth = 0.0;                           // the deepest leaf-hull penetration found
    Vec3 direction = Vec3::Zero();                // moving b along it separates the deepest leaves
    int hull_tests = 0;
    long triangle_tests = 0;
    bool stopped = false;  // HierarchyParams::stop_at_b_points was reached: points_b partial
};

namespace detail {

struct SubPatch {
    BezierPatch patch;
    double s0 = 0, s1 = 1, t0 = 0, t1 = 1;
    int level = 0;
};

// The control points whose region of influence (their Greville cell) meets [s0,s1]×[t0,t1]:
// rows lo(s0)..max(lo(s0), hi(s1)), columns likewise in t. Both bounds grow with their
// argument, so a node's region holds every region of the leaves below it.
struct FlagRange {
    int i0, i1, j0, j1;
};
inline FlagRange flag_range(const SubPatch& sp) {
    auto lo = [](double u) {
        return std::clamp(static_cast<int>(std::floor(u * 3.0 + 0.5)), 0, 3);
    };
    auto hi = [](double u) { return std::clamp(static_cast<int>(std::ceil(u * 3.0 - 0.5)), 0, 3); };
    return {lo(sp.s0), std::max(lo(sp.s0), hi(sp.s1)), lo(sp.t0), std::max(lo(sp.t0), hi(sp.t1))};
}
inline void flag_region(const SubPatch& sp, std::array<bool, 16>& flags) {
    const FlagRange r = flag_range(sp);
    for (int i = r.i0; i <= r.i1; ++i) {
        for (int j = r.j0; j <= r.j1; ++j) {
            flags[static_cast<std::size_t>(i * 4 + j)] = true;
        }
    }
}
// Whether every point of the region is flagged already.
inline bool region_flagged(const SubPatch& sp, const std::array<bool, 16>& flags) {
    const FlagRange r = flag_range(sp);
    for (int i = r.i0; i <= r.i1; ++i) {
        for (int j = r.j0; j <= r.j1; ++j) {
            if (!flags[static_cast<std::size_t>(i * 4 + j)]) {
                return false;
            }
        }
    }
    return true;
}

inline std::array<SubPatch, 4> split4(const SubPatch& sp) {
    const auto parts = sp.patch.split(0.5, 0.5);
    const double sm = 0.5 * (sp.s0 + sp.s1), tm = 0.5 * (sp.t0 + sp.t1);
    return {SubPatch{parts[0], sp.s0, sm, sp.t0, tm, sp.level + 1},
            SubPatch{parts[1], sp.s0, sm, tm, sp.t1, sp.level + 1},
            SubPatch{parts[2], sm, sp.s1, sp.t0, tm, sp.level + 1},
            SubPatch{parts[3], sm, sp.s1, tm, sp.t1, sp.level + 1}};
}

// A leaf's triangles with each one's box, and the box of them all.
struct LeafMesh {
    TriangleMesh mesh;
    std::vector<Box3> boxes;
    Box3 box;

    LeafMesh() = default;
    LeafMesh(const BezierPatch& patch, int steps) : mesh(patch_mesh(patch, steps)) {
        boxes.reserve(mesh.triangles.size());
        for (const auto& t : mesh.triangles) {
            Box3 b;
            for (int v : t) {
                b.extend(mesh.vertices[static_cast<std::size_t>(v)]);
            }
            boxes.push_back(b);
            box.extend(b);
        }
    }
};

inline bool leaves_intersect(const LeafMesh& a, const LeafMesh& b, long& tests) {
    const TriangleMesh &ma = a.mesh, &mb = b.mesh;
    for (std::size_t i = 0; i < ma.triangles.size(); ++i) {
        const Box3& box_a = a.boxes[i];
        if (!box_a.intersects(b.box)) {  // then it meets none of b's triangles' boxes
            continue;
        }
        const auto& ta = ma.triangles[i];
        for (std::size_t j = 0; j < mb.triangles.size(); ++j) {
            if (!box_a.intersects(b.boxes[j])) {
                continue;
            }
            ++tests;
            const auto& tb = mb.triangles[j];
            if (triangles_intersect(ma.vertices[static_cast<std::size_t>(ta[0])],
                                    ma.vertices[static_cast<std::size_t>(ta[1])],
                                    ma.vertices[static_cast<std::size_t>(ta[2])],
                                    mb.vertices[static_cast<std::size_t>(tb[0])],
                                    mb.vertices[static_cast<std::size_t>(tb[1])],
                                    mb.vertices[static_cast<std::size_t>(tb[2])])) {
                return true;
            }
        }
    }
    return false;
}

inline bool leaves_intersect(const BezierPatch& a, const BezierPatch& b, int steps, long& tests) {
    return leaves_intersect(LeafMesh(a, steps), LeafMesh(b, steps), tests);
}

}  // namespace detail

// A patch's de Casteljau subdivision as the hierarchy asks for it, kept: each node's
// sub-patch, box and diameter, its four children once split, and a leaf's triangles once
// tessellated. A patch tested against several others (a trial petal against each of its
// neighbours; a petal already decided against every trial of the GA) is split and
// tessellated once instead of once per test. The answers are those of the patch itself.
class PatchTree {
  public:
    struct Node {
        detail::SubPatch sub;
        Box3 box;
        double diameter = 0.0;
        int children = -1;  // the first of its four children in nodes(), or −1
        int leaf = -1;      // its triangles in leaves, or −1
    };

    PatchTree() = default;
    explicit PatchTree(const BezierPatch& patch) { reset(patch); }

    // Starts over on another patch (keeping the memory).
    void reset(const BezierPatch& patch) {
        nodes_.clear();
        leaf_count_ = 0;
        nodes_.push_back(make(detail::SubPatch{patch}));
    }
    // Whether this tree is of exactly that patch.
    bool holds(const BezierPatch& patch) const {
        return !nodes_.empty() && nodes_.front().sub.patch.p == patch.p;
    }

    const Node& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }

    // The first of node i's four children (split4 order), splitting it the first time.
    int split(int i) {
        if (nodes_[static_cast<std::size_t>(i)].children < 0) {
            const auto parts = detail::split4(nodes_[static_cast<std::size_t>(i)].sub);
            const int first = static_cast<int>(nodes_.size());
            for (const detail::SubPatch& part : parts) {
                nodes_.push_back(make(part));
            }
            nodes_[static_cast<std::size_t>(i)].children = first;
        }
        return nodes_[static_cast<std::size_t>(i)].children;
    }

    // Node i's triangles at `steps` per side, tessellated the first time.
    const detail::LeafMesh& leaf(int i, int steps) {
        Node& n = nodes_[static_cast<std::size_t>(i)];
        if (n.leaf < 0 || leaf_steps_[static_cast<std::size_t>(n.leaf)] != steps) {
            if (n.leaf < 0) {
                n.leaf = static_cast<int>(leaf_count_++);
            }
            const auto slot = static_cast<std::size_t>(n.leaf);
            if (slot >= leaves_.size()) {
                leaves_.resize(slot + 1);
                leaf_steps_.resize(slot + 1);
            }
            leaves_[slot] = detail::LeafMesh(n.sub.patch, steps);
            leaf_steps_[slot] = steps;
        }
        return leaves_[static_cast<std::size_t>(n.leaf)];
    }

  private:
    static Node make(const detail::SubPatch& sub) {
        Node n;
        n.sub = sub;
        n.box = sub.patch.bounds();
        n.diameter = n.box.diagonal().norm();  // BezierPatch::diameter()
        return n;
    }

    std::vector<Node> nodes_;
    std::vector<detail::LeafMesh> leaves_;
    std::vector<int> leaf_steps_;
    std::size_t leaf_count_ = 0;
};

namespace detail {

inline void descend(PatchTree& ta, int a, PatchTree& tb, int b, const HierarchyParams& params,
                    PatchCollision& out) {
    if (out.stopped || (params.only_b_points && !params.penetration &&
                        region_flagged(tb.node(b).sub, out.points_b))) {
        return;  // enough found, or nothing below can flag more of b
    }
    // Nothing below can change the answer either once the pair collides and both regions
    // are flagged (no depth asked): stacked petals within the clearance of each other,
    // where nearly every pair of leaves would be reached (a bud of 12 at depth 6: 2,250 s
    // of detection for 6 frames before).
    if (!params.penetration && out.collide && region_flagged(ta.node(a).sub, out.points_a) &&
        region_flagged(tb.node(b).sub, out.points_b)) {
        return;
    }
    const double margin = 0.5 * params.clearance;
    Box3 box_a = ta.node(a).box;
    if (margin > 0.0) {
        box_a.min().array() -= params.clearance;
        box_a.max().array() += params.clearance;
    }
    if (!box_a.intersects(tb.node(b).box)) {
        return;
    }
    ++out.hull_tests;
    if (!hulls_overlap(ta.node(a).sub.patch.p.data(), 16, tb.node(b).sub.patch.p.data(), 16,
                       margin)) {
        return;
    }
    const bool leaf_a = ta.node(a).sub.level >= params.depth,
               leaf_b = tb.node(b).sub.level >= params.depth;
    if (leaf_a && leaf_b) {
        if (margin > 0.0 || leaves_intersect(ta.leaf(a, params.leaf_steps),
                                             tb.leaf(b, params.leaf_steps), out.triangle_tests)) {
            const SubPatch &sa = ta.node(a).sub, &sb = tb.node(b).sub;
            out.collide = true;
            flag_region(sa, out.points_a);
            flag_region(sb, out.points_b);
            if (params.only_b_points && !params.penetration &&
                std::count(out.points_b.begin(), out.points_b.end(), true) >=
                    params.stop_at_b_points) {
                out.stopped = true;
                return;
            }
            if (params.penetration) {
                const auto [depth, dir] =
                    hull_penetration(sa.patch.p.data(), 16, sb.patch.p.data(), 16);
                if (depth > out.depth) {
                    out.depth = depth;
                    out.direction = dir;
                }
            }
        }
        return;
    }
    // Subdivide the larger of the two (or the one not yet a leaf) towards the other.
    const bool split_a = leaf_b || (!leaf_a && ta.node(a).diameter >= tb.node(b).diameter);
    if (split_a) {
        const int first = ta.split(a);
        for (int c = 0; c < 4; ++c) {
            descend(ta, first + c, tb, b, params, out);
        }
    } else {
        const int first = tb.split(b);
        for (int c = 0; c < 4; ++c) {
            descend(ta, a, tb, first + c, params, out);
        }
    }
}

}  // namespace detail

// The hierarchy on one pair of patches: every colliding leaf is visited, so the flags
// cover all the regions involved.
inline PatchCollision patch_collision(PatchTree& a, PatchTree& b,
                                      const HierarchyParams& params = {}) {
    PatchCollision out;
    detail::descend(a, 0, b, 0, params, out);
    return out;
}

// The same, b's points `known` flagged beforehand (with params.only_b_points, what lies
// only in their regions is not descended): points_b comes out as known ∪ what the whole
// descent flags, while collide says only whether a leaf outside them was found.
inline PatchCollision patch_collision(PatchTree& a, PatchTree& b, const HierarchyParams& params,
                                      const std::array<bool, 16>& known) {
    PatchCollision out;
    out.points_b = known;
    detail::descend(a, 0, b, 0, params, out);
    return out;
}

inline PatchCollision patch_collision(const BezierPatch& a, const BezierPatch& b,
                                      const HierarchyParams& params = {}) {
    PatchTree ta(a), tb(b);
    return patch_collision(ta, tb, params);
}

}  // namespace anthesis
