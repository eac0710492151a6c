#include "anthesis/obstacle.hpp"
#include "anthesis/exact_check.hpp"
#include "support/fcl_mesh.hpp"
#include "support/patches.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <memory>
#include <random>

using anthesis::BezierPatch;
using anthesis::Obstacle;
using anthesis::ObstacleShape;
using anthesis::Placement;
using anthesis::Vec3;
using anthesis::testing::random_petal;

namespace {

Obstacle random_obstacle(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1), size(0.2, 1.5);
    Obstacle o;
    o.shape = u(rng) < 0 ? ObstacleShape::Sphere : ObstacleShape::Box;
    o.centre = Vec3(1.5 * u(rng), 1.5 * u(rng), 1.5 + 1.5 * u(rng));
    o.radius = size(rng);
    o.half = Vec3(size(rng), size(rng), size(rng));
    o.yaw_deg = 180.0 * u(rng);
    return o;
}

// The same triangles against the same solid through FCL.
bool fcl_meets(const anthesis::TriangleMesh& m, const Obstacle& o) {
    const auto bvh = anthesis::testing::fcl_mesh(m);
    std::shared_ptr<fcl::CollisionGeometryd> solid;
    if (o.shape == ObstacleShape::Sphere) {
        solid = std::make_shared<fcl::Sphered>(o.radius);
    } else {
        solid = std::make_shared<fcl::Boxd>(2 * o.half.x(), 2 * o.half.y(), 2 * o.half.z());
    }
    fcl::Transform3d at = fcl::Transform3d::Identity();
    at.translation() = o.centre;
    at.linear() = o.rotation();
    fcl::CollisionObjectd a(bvh), b(solid, at);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&a, &b, request, result);
    return result.isCollision();
}

}  // namespace

TEST_CASE("obstacle: support points, bounds and insides of spheres and turned boxes") {
    Obstacle s;
    s.centre = Vec3(1, 2, 3);
    s.radius = 0.5;
    CHECK((s.support(Vec3(0, 0, 2)) - Vec3(1, 2, 3.5)).norm() < 1e-12);
    CHECK(s.contains(Vec3(1.3, 2, 3.3)));
    CHECK_FALSE(s.contains(Vec3(1.4, 2, 3.4)));
    Obstacle b;
    b.shape = ObstacleShape::Box;
    b.half = Vec3(2, 0.5, 1);
    b.yaw_deg = 90;  // its long side now along y
    CHECK(b.contains(Vec3(0.4, 1.9, 0)));
    CHECK_FALSE(b.contains(Vec3(1.9, 0.4, 0)));
    CHECK((b.support(Vec3(1, 1, 1)) - Vec3(0.5, 2, 1)).norm() < 1e-12);
    CHECK(b.bounds().max().isApprox(Vec3(0.5, 2, 1)));
}

TEST_CASE("obstacle: a placement maps there and back, and obstacles into a flower's frame") {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 200; ++n) {
        const Placement at{Vec3(5 * u(rng), 5 * u(rng), u(rng)), 180 * u(rng), 1.0 + 0.6 * u(rng)};
        const Vec3 x(3 * u(rng), 3 * u(rng), 3 * u(rng));
        CHECK((at.invert(at.apply(x)) - x).norm() < 1e-12);
        // Containment is the same in either frame.
        const Obstacle o = random_obstacle(rng);
        const Obstacle local = at.invert(o);
        const Vec3 q = o.centre + Vec3(u(rng), u(rng), u(rng)) * 1.6;
        if (std::abs((q - o.centre).norm() - o.radius) > 1e-6) {  // not on the boundary
            CHECK(o.contains(q) == local.contains(at.invert(q)));
        }
    }
}

TEST_CASE("obstacle: the hierarchy has no false negatives and agrees with FCL", "[slow]") {
    std::mt19937_64 rng(11);
    int meeting = 0, clear = 0, hull_maybe = 0, fcl_disagree = 0;
    const int cases = anthesis::testing::sample_size(600, 150);
    for (int n = 0; n < cases; ++n) {
        const BezierPatch patch = random_petal(rng, 1.5);
        const Obstacle o = random_obstacle(rng);
        const anthesis::TriangleMesh mesh = anthesis::patch_mesh(patch, anthesis::kExactCheckSteps);
        const bool exact = anthesis::mesh_meets_obstacle(mesh, o);
        const anthesis::PatchCollision pc = anthesis::patch_obstacle_collision(patch, o);
        fcl_disagree += exact != fcl_meets(mesh, o) ? 1 : 0;
        if (exact) {
            ++meeting;
            INFO("case " << n);
            CHECK(pc.collide);  // no false negatives
            bool flagged = false;
            for (bool f : pc.points_a) {
                flagged = flagged || f;
            }
            CHECK(flagged);
        } else {
            ++clear;
            hull_maybe += anthesis::hull_meets_obstacle(patch.p.data(), 16, o) ? 1 : 0;
            CHECK_FALSE(pc.collide);  // the leaves sample the surface as the exact mesh does
        }
    }
    INFO(meeting << " meeting, " << clear << " clear; the top hull says maybe for " << hull_maybe
                 << " clear ones; FCL disagrees on " << fcl_disagree);
    CHECK(meeting > cases / 6);
    CHECK(clear > cases / 6);
    CHECK(fcl_disagree == 0);
}

TEST_CASE("obstacle: the ground meets a patch where a point dips below it") {
    BezierPatch p;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            p(i, j) = Vec3(j, i, 1.0 - (i == 3 && j == 3 ? 1.5 : 0.0));  // a corner: on the surface
        }
    }
    anthesis::Ground g{true, 0.0};
    const anthesis::PatchCollision pc = anthesis::patch_ground_collision(p, g);
    CHECK(pc.collide);
    CHECK(pc.points_a[15]);  // the dipping point
    CHECK_FALSE(pc.points_a[0]);
    CHECK(pc.direction.isApprox(Vec3::UnitZ()));
    g.height = -2.0;
    CHECK_FALSE(anthesis::patch_ground_collision(p, g).collide);
    g.enabled = false;
    g.height = 5.0;
    CHECK_FALSE(anthesis::patch_ground_collision(p, g).collide);
}
