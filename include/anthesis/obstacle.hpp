// Obstacles in a scene (MODEL.md §11.6; the thesis, ch. 1 and 7: the GA avoids collisions
// "among the flower organs and the environments"): spheres, boxes turned about the vertical,
// and the ground plane. A petal meets an obstacle where its surface enters the solid. The same
// hierarchy as petal–petal (hull_hierarchy.hpp): a box test, the convex hull of the (sub-)patch's
// control points against the solid with libccd's GJK, de Casteljau subdivision, and at the leaves
// forward-differenced triangles, each tested against the solid with GJK (exact for a
// triangle against a sphere or box, up to GJK's tolerance). The ground is a half-space:
// a hull or triangle meets it when one of its points lies at or below it.
#pragma once

#include "anthesis/hull_hierarchy.hpp"
#include "anthesis/hull_query.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/triangle_mesh.hpp"

#include <ccd/ccd.h>

#include <cmath>
#include <vector>

namespace anthesis {

enum class ObstacleShape { Sphere, Box };

struct Obstacle {
    ObstacleShape shape = ObstacleShape::Sphere;
    Vec3 centre = Vec3::Zero();       // cm
    double radius = 1.0;              // sphere, cm
    Vec3 half = Vec3(1.0, 1.0, 1.0);  // box: half its size along its own axes, cm
    double yaw_deg = 0.0;             // box: turned about +z

    // The box's axes in the world.
    Eigen::Matrix3d rotation() const {
        return Eigen::AngleAxisd(deg_to_rad(yaw_deg), Vec3::UnitZ()).toRotationMatrix();
    }

    // The solid's farthest point along d (GJK's support function).
    Vec3 support(const Vec3& d) const {
        const double len = d.norm();
        if (shape == ObstacleShape::Sphere) {
            return len > 0.0 ? Vec3(centre + d * (radius / len)) : centre;
        }
        const Eigen::Matrix3d r = rotation();
        const Vec3 local = r.transpose() * d;
        const Vec3 corner(local.x() >= 0 ? half.x() : -half.x(),
                          local.y() >= 0 ? half.y() : -half.y(),
                          local.z() >= 0 ? half.z() : -half.z());
        return centre + r * corner;
    }

    Box3 bounds() const {
        Box3 b;
        if (shape == ObstacleShape::Sphere) {
            b.extend(Vec3(centre - Vec3::Constant(radius)));
            b.extend(Vec3(centre + Vec3::Constant(radius)));
            return b;
        }
        for (int k = 0; k < 8; ++k) {
            const Vec3 c((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                         (k & 4) ? half.z() : -half.z());
            b.extend(Vec3(centre + rotation() * c));
        }
        return b;
    }

    // Whether a point lies inside (or on) the solid.
    bool contains(const Vec3& q) const {
        if (shape == ObstacleShape::Sphere) {
            return (q - centre).norm() <= radius;
        }
        const Vec3 local = rotation().transpose() * (q - centre);
        return std::abs(local.x()) <= half.x() && std::abs(local.y()) <= half.y() &&
               std::abs(local.z()) <= half.z();
    }

    bool operator==(const Obstacle&) const = default;
};

// A similarity transform x ↦ offset + scale·Rz(yaw)·x: where a flower stands in a scene.
struct Placement {
    Vec3 offset = Vec3::Zero();
    double yaw_deg = 0.0;
    double scale = 1.0;

    Eigen::Matrix3d rotation() const {
        return Eigen::AngleAxisd(deg_to_rad(yaw_deg), Vec3::UnitZ()).toRotationMatrix();
    }
    Vec3 apply(const Vec3& x) const { return offset + scale * (rotation() * x); }
    Vec3 invert(const Vec3& y) const { return rotation().transpose() * (y - offset) / scale; }
    // A patch's control points mapped (an affine map moves a Bezier surface with them).
    BezierPatch apply(const BezierPatch& p) const {
        BezierPatch out;
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            out.p[k] = apply(p.p[k]);
        }
        return out;
    }
    BezierPatch invert(const BezierPatch& p) const {
        BezierPatch out;
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            out.p[k] = invert(p.p[k]);
        }
        return out;
    }
    // An obstacle given in the scene, in this placement's own (the flower's) frame.
    Obstacle invert(const Obstacle& o) const {
        Obstacle out = o;
        out.centre = invert(o.centre);
        out.radius = o.radius / scale;
        out.half = o.half / scale;
        out.yaw_deg = o.yaw_deg - yaw_deg;
        return out;
    }
    bool operator==(const Placement&) const = default;
};

namespace detail {

struct SolidSupport {
    const Obstacle* obstacle;
    double margin;
    SupportBudget* budget;  // as a point set's (hull_query.hpp, bounded_query)
};

inline void solid_support(const void* object, const ccd_vec3_t* dir, ccd_vec3_t* out) {
    const auto* s = static_cast<const SolidSupport*>(object);
    s->budget->spend();
    const Vec3 d(dir->v[0], dir->v[1], dir->v[2]);
    Vec3 p = s->obstacle->support(d);
    const double len = d.norm();
    if (s->margin > 0.0 && len > 0.0) {
        p += d * (s->margin / len);
    }
    out->v[0] = p.x();
    out->v[1] = p.y();
    out->v[2] = p.z();
}

inline void solid_centre(const void* object, ccd_vec3_t* out) {
    const auto* s = static_cast<const SolidSupport*>(object);
    out->v[0] = s->obstacle->centre.x();
    out->v[1] = s->obstacle->centre.y();
    out->v[2] = s->obstacle->centre.z();
}

inline ccd_t ccd_point_set_vs_solid() {
    ccd_t ccd = ccd_setup();
    ccd.support2 = solid_support;
    ccd.center2 = solid_centre;
    return ccd;
}

}  // namespace detail

// Whether the convex hull of a point set, grown by `margin`, meets the obstacle (GJK).
inline bool hull_meets_obstacle(const Vec3* points, int n, const Obstacle& o, double margin = 0.0) {
    detail::SupportBudget budget;
    const detail::PointSet set{points, n, margin, &budget};
    const detail::SolidSupport solid{&o, 0.0, &budget};
    const ccd_t ccd = detail::ccd_point_set_vs_solid();
    bool meets = false;  // (and so if the query gives up)
    detail::bounded_query(budget, [&] { meets = ccdGJKIntersect(&set, &solid, &ccd) != 0; });
    return meets;
}

// How deep a point set's hull enters the obstacle, and the direction that moves the hull
// out (MPR); depth 0 when they do not meet.
inline std::pair<double, Vec3> hull_obstacle_penetration(const Vec3* points, int n,
                                                         const Obstacle& o) {
    detail::SupportBudget budget;
    const detail::SolidSupport solid{&o, 0.0, &budget};
    const detail::PointSet set{points, n, 0.0, &budget};
    const ccd_t ccd = detail::ccd_point_set_vs_solid();
    // MPR's direction moves the second object (the solid) out of the first: the patch
    // leaves the other way.
    const auto [depth, dir] = detail::mpr_penetration(&set, &solid, ccd, budget);
    return {depth, -dir};
}

// Whether a triangle mesh enters the obstacle: any triangle (GJK per triangle, boxes
// first). The exact checker for obstacles at the mesh's resolution.
inline bool mesh_meets_obstacle(const TriangleMesh& mesh, const Obstacle& o, double margin = 0.0,
                                long* tests = nullptr) {
    Box3 solid = o.bounds();
    solid.min().array() -= margin;
    solid.max().array() += margin;
    for (const auto& t : mesh.triangles) {
        const std::array<Vec3, 3> tri{mesh.vertices[static_cast<std::size_t>(t[0])],
                                      mesh.vertices[static_cast<std::size_t>(t[1])],
                                      mesh.vertices[static_cast<std::size_t>(t[2])]};
        Box3 b;
        for (const Vec3& v : tri) {
            b.extend(v);
        }
        if (!b.intersects(solid)) {
            continue;
        }
        if (tests != nullptr) {
            ++*tests;
        }
        if (hull_meets_obstacle(tri.data(), 3, o, margin)) {
            return true;
        }
    }
    return false;
}

// The ground: the half-space z ≤ height.
struct Ground {
    bool enabled = false;
    double height = 0.0;  // cm
    bool operator==(const Ground&) const = default;
};

inline double min_z(const Vec3* points, int n) {
    double z = points[0].z();
    for (int k = 1; k < n; ++k) {
        z = std::min(z, points[k].z());
    }
    return z;
}

namespace detail {

// The hierarchy against one solid: `hits` tests a hull (control points) and `leaf` the
// leaf's triangles; `depth_of` gives the penetration and the way out.
template <typename HullTest, typename LeafTest, typename Depth>
void descend_solid(PatchTree& tree, int a, const Box3& solid, const HierarchyParams& params,
                   PatchCollision& out, const HullTest& hits, const LeafTest& leaf,
                   const Depth& depth_of) {
    if (tree.beyond_outline(a)) {
        return;  // cut off by the petal's outline: not drawn
    }
    Box3 box = tree.node(a).box;
    box.min().array() -= params.clearance;
    box.max().array() += params.clearance;
    if (!box.intersects(solid)) {
        return;
    }
    ++out.hull_tests;
    if (!hits(tree.node(a).sub.patch.p.data())) {
        return;
    }
    if (tree.node(a).sub.level >= params.depth) {
        if (params.clearance > 0.0 || leaf(tree.leaf(a, params.leaf_steps).mesh, out)) {
            out.collide = true;
            flag_region(tree.node(a).sub, out.points_a);
            if (params.penetration) {
                const auto [d, dir] = depth_of(tree.node(a).sub.patch.p.data());
                if (d > out.depth) {
                    out.depth = d;
                    out.direction = dir;
                }
            }
        }
        return;
    }
    const int first = tree.split(a);
    for (int c = 0; c < 4; ++c) {
        descend_solid(tree, first + c, solid, params, out, hits, leaf, depth_of);
    }
}

}  // namespace detail

// The hierarchy on a patch against an obstacle: points_a flags the patch's control points
// whose regions enter it (or come within the clearance); direction moves the patch out.
inline PatchCollision patch_obstacle_collision(PatchTree& tree, const Obstacle& o,
                                               const HierarchyParams& params = {}) {
    PatchCollision out;
    const double margin = params.clearance;
    detail::descend_solid(
        tree, 0, o.bounds(), params, out,
        [&](const Vec3* p) { return hull_meets_obstacle(p, kPatchPoints, o, margin); },
        [&](const TriangleMesh& mesh, PatchCollision& pc) {
            return mesh_meets_obstacle(mesh, o, 0.0, &pc.triangle_tests);
        },
        [&](const Vec3* p) { return hull_obstacle_penetration(p, kPatchPoints, o); });
    return out;
}

inline PatchCollision patch_obstacle_collision(const BezierPatch& patch, const Obstacle& o,
                                               const HierarchyParams& params = {},
                                               const PetalOutline& outline = {}) {
    PatchTree tree(patch, outline);
    return patch_obstacle_collision(tree, o, params);
}

// The same against the ground: the ground's box is everything below its height.
inline PatchCollision patch_ground_collision(PatchTree& tree, const Ground& g,
                                             const HierarchyParams& params = {}) {
    PatchCollision out;
    if (!g.enabled) {
        return out;
    }
    constexpr double kFar = 1e9;
    const Box3 below(Vec3(-kFar, -kFar, -kFar), Vec3(kFar, kFar, g.height));
    detail::descend_solid(
        tree, 0, below, params, out,
        [&](const Vec3* p) { return min_z(p, kPatchPoints) <= g.height + params.clearance; },
        [&](const TriangleMesh& mesh, PatchCollision&) {
            return !mesh.vertices.empty() &&
                   min_z(mesh.vertices.data(), static_cast<int>(mesh.vertices.size())) <= g.height;
        },
        [&](const Vec3* p) {
            return std::pair<double, Vec3>{g.height - min_z(p, kPatchPoints), Vec3::UnitZ()};
        });
    return out;
}

inline PatchCollision patch_ground_collision(const BezierPatch& patch, const Ground& g,
                                             const HierarchyParams& params = {},
                                             const PetalOutline& outline = {}) {
    if (!g.enabled) {
        return {};
    }
    PatchTree tree(patch, outline);
    return patch_ground_collision(tree, g, params);
}

}  // namespace anthesis
