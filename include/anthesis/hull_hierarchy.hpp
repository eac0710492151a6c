// The collision hierarchy on pairs of Bezier patches: a box test on the control points,
// then the Bezier convex-hull property — a patch lies inside the convex hull of its 16
// control points — tested with libccd's GJK on the point sets (hull_query.hpp), then
// recursive de Casteljau subdivision of the larger patch towards the other, and at the
// leaves an exact test on forward-differenced triangles (triangle_predicates.hpp). A
// "maybe" from a hull is only confirmed by triangles, so the hierarchy has no false
// negatives at its leaf resolution. Collisions flag the control points whose region of
// the surface is involved (fitness S1 of collision avoidance) and give a penetration
// direction and depth for the penalty response.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/hull_query.hpp"
#include "anthesis/petal_outline.hpp"
#include "anthesis/triangle_mesh.hpp"
#include "anthesis/triangle_predicates.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace anthesis {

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
    int stop_at_b_points = kPatchPoints + 1;
};

// What the hierarchy found for one pair of patches.
struct PatchCollision {
    bool collide = false;
    std::array<bool, kPatchPoints> points_a{}, points_b{};  // control points whose regions collide
    double depth = 0.0;             // the deepest leaf-hull penetration found
    Vec3 direction = Vec3::Zero();  // moving b along it separates the deepest leaves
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
inline void flag_region(const SubPatch& sp, std::array<bool, kPatchPoints>& flags) {
    const FlagRange r = flag_range(sp);
    for (int i = r.i0; i <= r.i1; ++i) {
        for (int j = r.j0; j <= r.j1; ++j) {
            flags[static_cast<std::size_t>(i * 4 + j)] = true;
        }
    }
}
// Whether every point of the region is flagged already.
inline bool region_flagged(const SubPatch& sp, const std::array<bool, kPatchPoints>& flags) {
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
    LeafMesh(const BezierPatch& patch, int steps) : mesh(patch_mesh(patch, steps)) { box_up(); }
    // A leaf of a patch trimmed by `outline`: its samples beyond the outline are drawn back
    // along s onto it (where the outline crosses that column), and the triangles wholly
    // beyond it dropped, so the leaf holds only what is drawn.
    LeafMesh(const SubPatch& sub, int steps, const PetalOutline& outline)
        : mesh(patch_mesh(sub.patch, steps)) {
        if (outline.trims()) {
            trim(sub, steps, outline);
        }
        box_up();
    }

    void trim(const SubPatch& sub, int steps, const PetalOutline& outline) {
        const int row = steps + 1;
        std::vector<bool> beyond(mesh.vertices.size(), false);
        for (int i = 0; i <= steps; ++i) {
            for (int j = 0; j <= steps; ++j) {
                const double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
                const double s = sub.s0 + u * (sub.s1 - sub.s0), t = sub.t0 + v * (sub.t1 - sub.t0);
                const double reach = 1.0 - outline_cut(outline, t);
                if (s > reach) {
                    const auto k = static_cast<std::size_t>(i * row + j);
                    beyond[k] = true;
                    // The sub-patch is the whole patch's polynomial over its region, so
                    // it gives the point on the outline even below its own s0: the leaf's
                    // triangles are then exactly the exact checker's (patch_mesh).
                    const double back = (reach - sub.s0) / (sub.s1 - sub.s0);
                    mesh.vertices[k] = sub.patch.evaluate_de_casteljau(back, v).position;
                }
            }
        }
        std::erase_if(mesh.triangles, [&](const std::array<int, 3>& tri) {
            return beyond[static_cast<std::size_t>(tri[0])] &&
                   beyond[static_cast<std::size_t>(tri[1])] &&
                   beyond[static_cast<std::size_t>(tri[2])];
        });
    }

    void box_up() {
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
    explicit PatchTree(const BezierPatch& patch, const PetalOutline& outline = {}) {
        reset(patch, outline);
    }

    // Starts over on another patch (keeping the memory), trimmed by `outline`: its nodes
    // wholly beyond the outline meet nothing, and its leaves hold only what is drawn.
    void reset(const BezierPatch& patch, const PetalOutline& outline = {}) {
        nodes_.clear();
        leaf_count_ = 0;
        outline_ = outline;
        nodes_.push_back(make(detail::SubPatch{patch}));
    }
    // Whether this tree is of exactly that patch and outline.
    bool holds(const BezierPatch& patch, const PetalOutline& outline = {}) const {
        return !nodes_.empty() && nodes_.front().sub.patch.p == patch.p && outline_ == outline;
    }
    const PetalOutline& outline() const { return outline_; }
    // Whether node i's region lies wholly beyond the outline (it is not drawn).
    bool beyond_outline(int i) const {
        if (!outline_.trims()) {
            return false;
        }
        const detail::SubPatch& sub = nodes_[static_cast<std::size_t>(i)].sub;
        return sub.s0 > 1.0 - outline_min_cut(outline_, sub.t0, sub.t1);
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
            leaves_[slot] = detail::LeafMesh(n.sub, steps, outline_);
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
    PetalOutline outline_;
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
    if (ta.beyond_outline(a) || tb.beyond_outline(b)) {
        return;  // a region cut off by its petal's outline: nothing there is drawn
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
    if (!hulls_overlap(ta.node(a).sub.patch.p.data(), kPatchPoints, tb.node(b).sub.patch.p.data(),
                       kPatchPoints, margin)) {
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
                const auto [depth, dir] = hull_penetration(sa.patch.p.data(), kPatchPoints,
                                                           sb.patch.p.data(), kPatchPoints);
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
                                      const std::array<bool, kPatchPoints>& known) {
    PatchCollision out;
    out.points_b = known;
    detail::descend(a, 0, b, 0, params, out);
    return out;
}

inline PatchCollision patch_collision(const BezierPatch& a, const BezierPatch& b,
                                      const HierarchyParams& params = {},
                                      const PetalOutline& outline_a = {},
                                      const PetalOutline& outline_b = {}) {
    PatchTree ta(a, outline_a), tb(b, outline_b);
    return patch_collision(ta, tb, params);
}

}  // namespace anthesis
