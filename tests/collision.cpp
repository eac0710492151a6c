#include "anthesis/collision.hpp"
#include "anthesis/bud_nesting.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "support/fcl_mesh.hpp"
#include "support/patches.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <random>
#include <thread>
#include <utility>

using anthesis::BezierPatch;
using anthesis::Vec3;
using anthesis::testing::random_petal;

namespace {

bool exact(const BezierPatch& a, const BezierPatch& b, int steps) {
    const anthesis::TriangleTree ta(anthesis::patch_mesh(a, steps)),
        tb(anthesis::patch_mesh(b, steps));
    return ta.intersects(tb);
}

// The same triangle sets through FCL (OBBRSS trees).
bool fcl_collide(const anthesis::TriangleMesh& a, const anthesis::TriangleMesh& b) {
    fcl::CollisionObjectd oa(anthesis::testing::fcl_mesh(a)), ob(anthesis::testing::fcl_mesh(b));
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&oa, &ob, request, result);
    return result.isCollision();
}

// A narrow, upright bud: the ovate petal at half its width and depth, opening from 0°,
// kinematic (the width and depth growing as in the ovate presets).
anthesis::Parameters narrow_bud() {
    anthesis::Parameters p;
    p.physics.enabled = false;
    p.petal.control_points = anthesis::petal_shape(anthesis::PetalShape::Ovate);
    for (Vec3& q : p.petal.control_points.p) {
        q.x() *= 0.5;
        q.y() *= 0.5;
    }
    p.petal.growth[anthesis::PetalChannel::Width] = {1.0, 1.45, 1.1};
    p.petal.growth[anthesis::PetalChannel::Curvature] = {1.0, 0.45, 1.0};
    p.petal.growth[anthesis::PetalChannel::Opening] = {0.0, 70.0, 1.1};
    return p;
}

}  // namespace

TEST_CASE("collision: triangle pairs, crossing, apart, touching and coplanar") {
    const Vec3 a0(0, 0, 0), a1(1, 0, 0), a2(0, 1, 0);
    CHECK(anthesis::triangles_intersect(a0, a1, a2, Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1),
                                        Vec3(0.3, 0.9, 1)));  // pierces it
    CHECK_FALSE(anthesis::triangles_intersect(a0, a1, a2, Vec3(0.2, 0.2, 0.1), Vec3(0.8, 0.2, 1),
                                              Vec3(0.3, 0.9, 1)));  // above it
    CHECK_FALSE(anthesis::triangles_intersect(a0, a1, a2, Vec3(2, 2, -1), Vec3(2, 2, 1),
                                              Vec3(3, 2, 0)));  // beside its plane crossing
    CHECK(anthesis::triangles_intersect(a0, a1, a2, Vec3(0.5, 0.5, 0), Vec3(2, 2, 1),
                                        Vec3(2, 0, 1)));  // a vertex on its edge
    CHECK(anthesis::triangles_intersect(a0, a1, a2, Vec3(0.5, -0.5, 0), Vec3(0.5, 0.5, 0),
                                        Vec3(1.5, 0, 0)));  // coplanar, overlapping
    CHECK_FALSE(anthesis::triangles_intersect(a0, a1, a2, Vec3(2, 0, 0), Vec3(3, 0, 0),
                                              Vec3(2, 1, 0)));  // coplanar, apart
    CHECK(anthesis::triangles_intersect(a0, a1, a2, Vec3(0.1, 0.1, 0), Vec3(0.2, 0.1, 0),
                                        Vec3(0.1, 0.2, 0)));  // coplanar, inside
}

TEST_CASE("collision: hulls of point sets overlap as GJK says, with and without a margin") {
    const std::array<Vec3, 4> a{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    std::array<Vec3, 4> b = a;
    for (Vec3& q : b) {
        q += Vec3(0.2, 0.2, 0.2);
    }
    CHECK(anthesis::hulls_overlap(a.data(), 4, b.data(), 4));
    for (Vec3& q : b) {
        q += Vec3(1.5, 0, 0);
    }
    CHECK_FALSE(anthesis::hulls_overlap(a.data(), 4, b.data(), 4));
    // 0.5 apart along x (b's nearest point x = 1.7 ... a's farthest at the face x + y + z = 1).
    std::array<Vec3, 1> p{Vec3(1.3, 0, 0)};
    CHECK_FALSE(anthesis::hulls_overlap(a.data(), 4, p.data(), 1));
    CHECK(anthesis::hulls_overlap(a.data(), 4, p.data(), 1, 0.16));  // grown by 0.16 each
    CHECK_FALSE(anthesis::hulls_overlap(a.data(), 4, p.data(), 1, 0.14));
}

// Penetration depth (MPR): two unit cubes overlapping by 0.3 along x.
TEST_CASE("collision: hull_penetration gives the overlap of two cubes") {
    std::array<Vec3, 8> a, b;
    for (int k = 0; k < 8; ++k) {
        a[static_cast<std::size_t>(k)] = Vec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
        b[static_cast<std::size_t>(k)] = a[static_cast<std::size_t>(k)] + Vec3(0.7, 0, 0);
    }
    const auto [depth, dir] = anthesis::hull_penetration(a.data(), 8, b.data(), 8);
    CHECK(depth == Approx(0.3).margin(1e-6));
    CHECK(std::abs(dir.x()) == Approx(1.0).margin(1e-6));
    for (Vec3& q : b) {
        q.x() += 0.5;  // apart
    }
    CHECK(anthesis::hull_penetration(a.data(), 8, b.data(), 8).first == 0.0);
}

// Two control nets of a frame the explicit integrator threw apart within its substeps
// (random set 869 of seed 3, tests/properties.cpp: 47 petals, the penalty response), one
// some 1e18 cm out, the other 1e33: libccd's MPR looked for its portal forever on them (its
// discovery and refinement loops have no bound of their own). The bound on support points
// (collision.hpp, kMostSupports) ends the query. Run on a thread, so a hang fails here
// rather than stopping the suite.
TEST_CASE("collision: hull_penetration returns on nets far apart in scale") {
    const std::array<Vec3, 16> a{
        Vec3(0x1.460c1b633bad1p+3, 0x1.a9455d6de372ap+3, 0x0p+0),
        Vec3(0x1.460c1b633bad1p+3, 0x1.a9455d6de372ap+3, 0x0p+0),
        Vec3(0x1.460c1b633bad1p+3, 0x1.a9455d6de372ap+3, 0x0p+0),
        Vec3(0x1.460c1b633bad1p+3, 0x1.a9455d6de372ap+3, 0x0p+0),
        Vec3(0x1.e0254ede469f6p+58, 0x1.39cb2d5ee19edp+59, -0x1.79b22344b5aa5p+57),
        Vec3(0x1.b506bdd0db5c8p+57, 0x1.2e069498f3984p+58, -0x1.627246aa22c4fp+56),
        Vec3(0x1.75d2fcfb3630dp+56, 0x1.0da8ae723f5e9p+57, -0x1.33f28d74e9f78p+55),
        Vec3(0x1.d57165fc120acp+56, 0x1.d202392f01906p+56, -0x1.33f28d750cb86p+55),
        Vec3(0x1.88d24aad41228p+55, -0x1.0db6b73321b93p+59, 0x1.5a5bd869b1041p+57),
        Vec3(0x1.0a7cf4ef37198p+55, -0x1.07e83ee122ab2p+58, 0x1.44dc7610cf8fep+56),
        Vec3(0x1.48fbf98c3e182p+54, -0x1.e9b416e3b47ep+56, 0x1.19ddb15f1fac5p+55),
        Vec3(-0x1.0ece04f1c5901p+55, -0x1.42d623460d85bp+56, 0x1.19ddb15efcf18p+55),
        Vec3(-0x1.3458aded7a433p+58, -0x1.67072ee412226p+60, 0x1.c34761416235p+58),
        Vec3(-0x1.3fefa952a62b4p+56, -0x1.666cb9d15740bp+59, 0x1.90ce075003e7ap+57),
        Vec3(-0x1.c8d43611f9eap+53, -0x1.400dfccf5cf47p+58, 0x1.2bdb536d3c65p+56),
        Vec3(-0x1.2cea8c356958p+57, -0x1.af4ae72194cabp+57, 0x1.2bdb536d2bfeep+56)};
    const std::array<Vec3, 16> b{
        Vec3(-0x1.07d77dec45066p+4, -0x1.755bf0ff495aep+1, 0x1.47ae147ae147bp-6),
        Vec3(-0x1.07d77dec45066p+4, -0x1.755bf0ff495aep+1, 0x1.47ae147ae147bp-6),
        Vec3(-0x1.07d77dec45066p+4, -0x1.755bf0ff495aep+1, 0x1.47ae147ae147bp-6),
        Vec3(-0x1.07d77dec45066p+4, -0x1.755bf0ff495aep+1, 0x1.47ae147ae147bp-6),
        Vec3(-0x1.dbda027c16954p+106, -0x1.775648ead5ca4p+105, 0x1.9ec9e5416cedp+106),
        Vec3(-0x1.dbda027c1695p+106, -0x1.775648ead5cap+105, 0x1.9ec9e5416cedp+106),
        Vec3(-0x1.8965f2ca618a7p+109, -0x1.364ce5d66990cp+108, 0x1.56ea7ea2a2a53p+109),
        Vec3(-0x1.094ed5f007be8p+111, -0x1.a2888fa4439fdp+109, 0x1.ce86814bc65a3p+110),
        Vec3(-0x1.2b006e3dbb858p+109, -0x1.d7afc45be555dp+107, 0x1.04a1fb1ad1573p+109),
        Vec3(-0x1.2b006e3dbb858p+109, -0x1.d7afc45be555cp+107, 0x1.04a1fb1ad1572p+109),
        Vec3(-0x1.d19ccda72418ap+110, -0x1.6f42c217e299p+109, 0x1.95dd0d324d704p+110),
        Vec3(-0x1.12757eadec311p+112, -0x1.b0f8320cda902p+110, 0x1.de7a963e0b7cep+111),
        Vec3(-0x1.2d1a146bc4d4cp+110, -0x1.daffedda23626p+108, 0x1.0676a31219ab8p+110),
        Vec3(-0x1.2d1a146bc4d4cp+110, -0x1.daffedda23627p+108, 0x1.0676a31219ab8p+110),
        Vec3(-0x1.348bffb1ab0e4p+111, -0x1.e6be96db7b92cp+109, 0x1.0cf3fb5850184p+111),
        Vec3(-0x1.3844f5549e2bp+112, -0x1.ec9deb5c27aaep+110, 0x1.1032a77b6b4eap+112)};
    using Result = std::pair<double, Vec3>;
    auto result = std::make_shared<std::promise<Result>>();
    std::future<Result> done = result->get_future();
    std::thread([a, b, result] {
        result->set_value(anthesis::hull_penetration(a.data(), 16, b.data(), 16));
    }).detach();
    REQUIRE(done.wait_for(std::chrono::seconds(30)) == std::future_status::ready);
    const Result r = done.get();
    CHECK(std::isfinite(r.first));
    CHECK(r.second.allFinite());
}

TEST_CASE("collision: the hierarchy has no false negatives against the exact checker", "[slow]") {
    // Depth 3 with 4 steps per leaf samples the same surface points as the exact checker
    // at 32 steps, and every leaf it skips had hulls apart, which hold their surfaces.
    std::mt19937_64 rng(21);
    int both = 0, hierarchy_only = 0, neither = 0, missed = 0, hull_false = 0, hull_clear = 0;
    long hull_tests = 0;
    const int pairs = anthesis::testing::sample_size(2000, 300);
    for (int n = 0; n < pairs; ++n) {
        const BezierPatch a = random_petal(rng, 1.5), b = random_petal(rng, 1.5);
        const bool truth = exact(a, b, anthesis::kExactCheckSteps);
        const anthesis::PatchCollision h = anthesis::patch_collision(a, b);
        // The top-level hull test alone: its "maybe"s that are not collisions.
        hull_false += !truth && anthesis::hulls_overlap(a.p.data(), 16, b.p.data(), 16);
        hull_clear += !truth;
        hull_tests += h.hull_tests;
        if (truth && h.collide) {
            ++both;
            bool any_a = false, any_b = false;
            for (int k = 0; k < 16; ++k) {
                any_a = any_a || h.points_a[k];
                any_b = any_b || h.points_b[k];
            }
            CHECK(any_a);  // a collision always flags points on both sides
            CHECK(any_b);
        } else if (truth) {
            ++missed;
        } else if (h.collide) {
            ++hierarchy_only;
        } else {
            ++neither;
        }
    }
    INFO("colliding " << both << ", missed " << missed << ", false positives " << hierarchy_only
                      << ", clear " << neither << "; hull tests per pair "
                      << static_cast<double>(hull_tests) / pairs
                      << "; the top hull test alone says maybe for " << hull_false << " of "
                      << hull_clear << " clear pairs");
    CHECK(missed == 0);
    CHECK(both > pairs * 3 / 20);  // the sample has plenty of both kinds
    CHECK(neither > pairs * 3 / 20);
    // At the same resolution the leaves are the exact test, so false positives are none.
    CHECK(hierarchy_only == 0);
}

TEST_CASE("collision: the exact checker agrees with FCL on the same triangle sets") {
    std::mt19937_64 rng(8);
    int agree = 0, collide = 0;
    const int pairs = anthesis::testing::sample_size(500, 100);
    for (int n = 0; n < pairs; ++n) {
        const BezierPatch a = random_petal(rng, 1.5), b = random_petal(rng, 1.5);
        const anthesis::TriangleMesh ma = anthesis::patch_mesh(a, 16),
                                     mb = anthesis::patch_mesh(b, 16);
        const bool ours = anthesis::TriangleTree(ma).intersects(anthesis::TriangleTree(mb));
        const bool theirs = fcl_collide(ma, mb);
        agree += ours == theirs;
        collide += ours;
    }
    INFO(agree << " of " << pairs << " agree; " << collide << " collide");
    CHECK(agree == pairs);
    CHECK(collide > pairs / 5);
}

TEST_CASE("collision: flags fall on the colliding side of the patches") {
    // a: flat in the plane y = 0, x in [0, 1.5], z in [0, 3]. b: flat in the plane
    // x = 1.2, crossing a only near a's edge column (j = 3) and upper rows, with b's own
    // lower rows.
    BezierPatch a, b;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            a(i, j) = Vec3(j * 0.5, 0, i * 1.0);
            b(i, j) = Vec3(1.2, -0.5 + j / 3.0, 2.0 + i * 0.5);
        }
    }
    const auto h = anthesis::patch_collision(a, b);
    REQUIRE(h.collide);
    CHECK(h.depth > 0);
    CHECK(h.points_a[15]);        // a's edge near the tip is involved
    CHECK_FALSE(h.points_a[0]);   // its far base corner is not
    CHECK_FALSE(h.points_a[12]);  // nor its far tip corner
    for (int j = 0; j < 4; ++j) {
        CHECK_FALSE(h.points_b[12 + j]);  // b's top row is above a
    }
    CHECK(h.points_b[1]);
}

TEST_CASE("collision: nesting the bud in priority order leaves it free of intersections") {
    // A narrow, upright bud (the default petal at half its width and depth): unnested,
    // neighbouring petals cross; nested, each later petal is inside the earlier ones and
    // the exact checker finds nothing.
    anthesis::Parameters p = narrow_bud();
    for (int petals : {5, 8, 13}) {
        p.petal.count = petals;
        p.petal.nesting = 0.0;
        anthesis::FlowerGrowth loose = anthesis::make_growth(p);
        loose.clear_pose();  // the bud as the preset gives it, no pose (imbricate_bud's own)
        INFO(petals << " petals");
        CHECK_FALSE(anthesis::exact_collisions(anthesis::grow_kinematic(p, loose, 0.0),
                                               anthesis::kNestSteps)
                        .empty());
        p.petal.nesting = 0.02;
        const anthesis::FlowerGrowth nested = anthesis::make_growth(p);
        REQUIRE(nested.nest.size() == static_cast<std::size_t>(petals));
        CHECK(nested.nest[0] == 1.0);
        for (std::size_t k = 1; k < nested.nest.size(); ++k) {
            CHECK(nested.nest[k] <= nested.nest[k - 1] - 0.02 + 1e-12);
            CHECK(nested.nest[k] >= 0.2);
        }
        CHECK(anthesis::exact_collisions(anthesis::grow_kinematic(p, nested, 0.0),
                                         anthesis::kNestSteps)
                  .empty());
    }
}

namespace {

// The bud nested the plain way: every scale on the step's grid tried in turn, each against
// every earlier petal with the exact checker at kNestSteps (nest_bud before its pre-tests
// and its coarse scan).
std::vector<double> nest_every_step(const anthesis::Parameters& params,
                                    const anthesis::FlowerGrowth& growth) {
    const auto bases = anthesis::petal_bases_at(params, growth, 0.0);
    const anthesis::ShapeValues bud = anthesis::shape_values(growth, 0.0);
    std::vector<double> scale(bases.size(), 1.0);
    std::vector<anthesis::TriangleTree> placed;
    for (std::size_t k = 0; k < bases.size(); ++k) {
        double c = k == 0 ? 1.0 : std::max(0.2, scale[k - 1] - params.petal.nesting);
        while (true) {
            BezierPatch patch;
            patch.p = anthesis::petal_points(params, bases[k], bud, 1.0, c);
            anthesis::TriangleTree tree(anthesis::patch_mesh(patch, anthesis::kNestSteps));
            bool clear = true;
            for (const auto& e : placed) {
                clear = clear && !tree.intersects(e);
            }
            if (clear || c <= 0.2) {
                scale[k] = c;
                placed.push_back(std::move(tree));
                break;
            }
            c = std::max(0.2, c - params.petal.nesting);
        }
    }
    return scale;
}

}  // namespace

TEST_CASE("collision: nest_bud's pre-tests and coarse scan nest as trying every step does") {
    // Steps of 0.01 and more: the same scales bit for bit (the hull pre-test only skips
    // pairs apart). Finer steps are scanned 0.01 at a time and refined by bisection: the
    // same scales as trying every step (to rounding: the grid is c0 − m·step, not a sum).
    anthesis::Parameters p = narrow_bud();
    int finer = 0;
    for (int petals : {5, 8}) {
        for (double step : {0.05, 0.02, 0.004, 0.001}) {
            p.petal.count = petals;
            p.petal.nesting = step;
            const anthesis::FlowerGrowth nested = anthesis::make_growth(p);
            const std::vector<double> plain = nest_every_step(p, nested);
            INFO(petals << " petals, step " << step);
            REQUIRE(nested.nest.size() == plain.size());
            for (std::size_t k = 0; k < plain.size(); ++k) {
                INFO("petal " << k << ": " << nested.nest[k] << " against " << plain[k]);
                if (step >= 0.01) {
                    CHECK(nested.nest[k] == plain[k]);
                } else {
                    CHECK(std::abs(nested.nest[k] - plain[k]) < 1e-9);
                    finer += k > 0 && plain[k] < plain[k - 1] - 2 * step;  // scanned past one
                }
            }
            CHECK(anthesis::exact_collisions(anthesis::grow_kinematic(p, nested, 0.0),
                                             anthesis::kNestSteps)
                      .empty());
        }
    }
    CHECK(finer > 2);  // the fine steps did need scanning, and the bisection found the same
}

// With no depth asked, a node pair is not descended once the pair collides and both its
// regions are flagged; the descent that computes depths (and so visits every colliding
// leaf pair) is the reference: the same collide, points_a and points_b. Random petal pairs
// and petals stacked a little above a copy of themselves (a bud's nesting), with and
// without a clearance, at depths 0 to 4.
TEST_CASE("collision: skipping flagged regions leaves which points collide as they were") {
    std::mt19937_64 rng(91);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int colliding = 0, pruned = 0;
    for (int n = 0; n < 400; ++n) {
        const BezierPatch a = random_petal(rng, 1.5);
        BezierPatch b = random_petal(rng, 1.5);
        if (n % 2 == 1) {
            const Vec3 lift(0.0, 0.0, 0.3 * u(rng));
            for (std::size_t k = 0; k < 16; ++k) {
                b.p[k] = a.p[k] + lift;
            }
        }
        anthesis::HierarchyParams deep;
        deep.depth = n % 5;
        deep.leaf_steps = 1 + n % 3;
        deep.clearance = (n / 5) % 3 == 0 ? 0.0 : 0.25 * ((n / 5) % 3);
        deep.penetration = true;
        anthesis::HierarchyParams flags = deep;
        flags.penetration = false;
        const anthesis::PatchCollision full = anthesis::patch_collision(a, b, deep);
        const anthesis::PatchCollision part = anthesis::patch_collision(a, b, flags);
        INFO("pair " << n << ", depth " << deep.depth << ", clearance " << deep.clearance);
        REQUIRE(part.collide == full.collide);
        REQUIRE(part.points_a == full.points_a);
        REQUIRE(part.points_b == full.points_b);
        colliding += full.collide;
        pruned += part.hull_tests < full.hull_tests;
    }
    CHECK(colliding > 150);
    CHECK(pruned > 100);
}

TEST_CASE("collision: asking only for b's points gives b's points, and stops where asked") {
    // only_b_points skips node pairs whose b-region is flagged already; with known points
    // seeded they are skipped from the start; stop_at_b_points ends the search early. On
    // random petal pairs (and on a petal against two others, as the GA's fitness asks):
    // the same collide and points_b as the whole descent, known ∪ the whole answer, and a
    // stopped search that has at least the points asked for, all of them true ones.
    std::mt19937_64 rng(77);
    int colliding = 0, pruned = 0, stopped = 0;
    for (int n = 0; n < 1500; ++n) {
        const BezierPatch a = random_petal(rng, 1.5), b = random_petal(rng, 1.5),
                          c = random_petal(rng, 1.5);
        anthesis::HierarchyParams whole;
        whole.penetration = false;
        anthesis::HierarchyParams only_b = whole;
        only_b.only_b_points = true;
        const anthesis::PatchCollision full = anthesis::patch_collision(a, b, whole);
        anthesis::PatchTree ta(a), tb(b);
        const anthesis::PatchCollision part = anthesis::patch_collision(ta, tb, only_b);
        REQUIRE(part.collide == full.collide);
        REQUIRE(part.points_b == full.points_b);
        REQUIRE_FALSE(part.stopped);
        colliding += full.collide;
        pruned += part.hull_tests < full.hull_tests;
        // b against c, then against a with c's points known: the union of both.
        const anthesis::PatchCollision with_c = anthesis::patch_collision(c, b, whole);
        const anthesis::PatchCollision seeded =
            anthesis::patch_collision(ta, tb, only_b, with_c.points_b);
        for (std::size_t k = 0; k < 16; ++k) {
            REQUIRE(seeded.points_b[k] == (with_c.points_b[k] || full.points_b[k]));
        }
        // Stopping at half the points the whole descent flags.
        const int all =
            static_cast<int>(std::count(full.points_b.begin(), full.points_b.end(), true));
        if (all >= 2) {
            anthesis::HierarchyParams early = only_b;
            early.stop_at_b_points = all / 2;
            anthesis::PatchTree ta2(a), tb2(b);
            const anthesis::PatchCollision cut = anthesis::patch_collision(ta2, tb2, early);
            const int got =
                static_cast<int>(std::count(cut.points_b.begin(), cut.points_b.end(), true));
            CHECK(cut.collide);
            CHECK(got >= all / 2);
            for (std::size_t k = 0; k < 16; ++k) {
                CHECK((!cut.points_b[k] || full.points_b[k]));  // only true points
            }
            stopped += cut.stopped && got < all;
        }
    }
    INFO("colliding " << colliding << ", searched less " << pruned << ", stopped short "
                      << stopped);
    CHECK(colliding > 300);
    CHECK(pruned > 100);  // the pruning does skip work
    CHECK(stopped > 50);  // and the stop does end searches early
}

TEST_CASE("collision: a petal's outline cuts what collides: nothing meets the notch") {
    using anthesis::BezierPatch;
    using anthesis::Vec3;
    const BezierPatch petal = anthesis::petal_shape(anthesis::PetalShape::Ligulate);
    const anthesis::PetalOutline notch{anthesis::OutlineKind::Notched, 3, 0.2};
    // A small flat square through the petal where the notch cuts it away (s = 0.93 of the
    // length in the middle), standing across the blade.
    auto square_at = [&](double s, double t) {
        const anthesis::SurfacePoint at = petal.evaluate_de_casteljau(s, t);
        const Vec3 n = at.ds.cross(at.dt).normalized(), along = at.ds.normalized();
        BezierPatch sq;
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                sq(i, j) =
                    at.position + (i / 3.0 - 0.5) * 0.12 * n + (j / 3.0 - 0.5) * 0.08 * along;
            }
        }
        return sq;
    };
    const BezierPatch in_notch = square_at(0.93, 0.5), on_blade = square_at(0.6, 0.5);
    const anthesis::HierarchyParams hp{};
    CHECK(anthesis::patch_collision(petal, in_notch, hp).collide);
    CHECK_FALSE(anthesis::patch_collision(petal, in_notch, hp, notch).collide);
    CHECK(anthesis::patch_collision(petal, on_blade, hp, notch).collide);  // below the cut
    // The exact checker sees the same: the trimmed mesh misses the square in the notch.
    using anthesis::TriangleTree;
    const TriangleTree whole(anthesis::patch_mesh(petal, 32)),
        cut(anthesis::patch_mesh(petal, 32, notch)), square(anthesis::patch_mesh(in_notch, 8)),
        blade(anthesis::patch_mesh(on_blade, 8));
    CHECK(whole.intersects(square));
    CHECK_FALSE(cut.intersects(square));
    CHECK(cut.intersects(blade));
    // And a flower's petals carry their outline into the checks.
    anthesis::Flower f;
    f.petals.resize(2);
    f.petals[0].patch = petal;
    f.petals[0].outline = notch;
    f.petals[1].patch = in_notch;
    CHECK(anthesis::exact_collisions(f).empty());
    f.petals[0].outline = {};
    CHECK(anthesis::exact_collisions(f).size() == 1);
}
