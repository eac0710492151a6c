#include "anthesis/bezier_patch.hpp"
#include "support/assert_near.hpp"
#include "support/patches.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using anthesis::BezierPatch;
using anthesis::Vec3;
using anthesis::testing::assert_near;

namespace {

// Σ_i Σ_j P_ij · B_i,3(s) · B_j,3(t): the Bernstein form, written out independently.
Vec3 bernstein(const BezierPatch& p, double s, double t) {
    auto b = [](int i, double u) {
        const double c[4] = {1, 3, 3, 1};
        return c[i] * std::pow(u, i) * std::pow(1 - u, 3 - i);
    };
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            sum += p(i, j) * b(i, s) * b(j, t);
        }
    }
    return sum;
}

}  // namespace

TEST_CASE("bezier_patch: matrix form and de Casteljau equal the Bernstein sum") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 50; ++k) {
        const BezierPatch p = anthesis::testing::random_patch(rng);
        for (int n = 0; n < 20; ++n) {
            const double s = u(rng), t = u(rng);
            const Vec3 expected = bernstein(p, s, t);
            assert_near(p.evaluate(s, t), expected, 1e-13, "matrix form");
            assert_near(p.evaluate_de_casteljau(s, t).position, expected, 1e-13, "de Casteljau");
        }
    }
}

TEST_CASE("bezier_patch: only the four corners lie on the surface") {
    std::mt19937_64 rng(12);
    const BezierPatch p = anthesis::testing::random_patch(rng);
    assert_near(p.evaluate(0, 0), p(0, 0), 1e-14, "P00");
    assert_near(p.evaluate(0, 1), p(0, 3), 1e-14, "P03");
    assert_near(p.evaluate(1, 0), p(3, 0), 1e-14, "P30");
    assert_near(p.evaluate(1, 1), p(3, 3), 1e-14, "P33");
    // An inner control point is not interpolated.
    CHECK((p.evaluate(1.0 / 3.0, 1.0 / 3.0) - p(1, 1)).norm() > 1e-3);
}

TEST_CASE("bezier_patch: partial derivatives match central differences") {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int k = 0; k < 20; ++k) {
        const BezierPatch p = anthesis::testing::random_patch(rng);
        const double s = u(rng), t = u(rng), h = 1e-6;
        const Vec3 fd_s = (p.evaluate(s + h, t) - p.evaluate(s - h, t)) / (2 * h);
        const Vec3 fd_t = (p.evaluate(s, t + h) - p.evaluate(s, t - h)) / (2 * h);
        assert_near(p.derivative_s(s, t), fd_s, 1e-7, "dP/ds");
        assert_near(p.derivative_t(s, t), fd_t, 1e-7, "dP/dt");
        const auto dc = p.evaluate_de_casteljau(s, t);
        assert_near(dc.ds, p.derivative_s(s, t), 1e-12, "de Casteljau dP/ds");
        assert_near(dc.dt, p.derivative_t(s, t), 1e-12, "de Casteljau dP/dt");
    }
}

TEST_CASE("bezier_patch: normal is the limit from inside at merged rows and columns") {
    auto angle = [](const Vec3& a, const Vec3& b) {
        return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    BezierPatch p = anthesis::testing::lanceolate_base_patch();
    // Also merge the tip row (a pointed, lanceolate tip) ...
    for (int j = 0; j < 4; ++j) {
        p(3, j) = Vec3(0.0, 0.2, 3.4);
    }
    // At s = 0 and s = 1 the whole row is one point, so dP/dt = 0 there.
    REQUIRE(p.derivative_t(0.0, 0.5).norm() < 1e-14);
    REQUIRE(p.derivative_t(1.0, 0.3).norm() < 1e-14);
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        for (auto [edge, inside] : {std::pair{0.0, 1e-6}, std::pair{1.0, 1.0 - 1e-6}}) {
            const Vec3 n = p.normal(edge, t);
            INFO("s = " << edge << ", t = " << t);
            REQUIRE(std::isfinite(n.x()));
            REQUIRE(n.norm() == Approx(1.0).epsilon(1e-12));
            CHECK(angle(n, p.normal(inside, std::clamp(t, 1e-6, 1 - 1e-6))) < 1e-4);
        }
    }
    // ... and a patch whose first column collapses to one point (dP/ds = 0 along t = 0).
    BezierPatch q = anthesis::testing::lanceolate_base_patch();
    for (int i = 0; i < 4; ++i) {
        q(i, 0) = Vec3(-1.0, 0.3, 1.5);
    }
    REQUIRE(q.derivative_s(0.5, 0.0).norm() < 1e-14);
    for (double s : {0.2, 0.5, 0.8}) {
        CHECK(angle(q.normal(s, 0.0), q.normal(s, 1e-6)) < 1e-4);
    }
    // A fully degenerate patch (all points equal) still gives a unit vector.
    BezierPatch point;
    CHECK(point.normal(0.3, 0.3).norm() == Approx(1.0));
}

TEST_CASE("bezier_patch: split at 0.5 reproduces the original") {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 20; ++k) {
        const BezierPatch p = anthesis::testing::random_patch(rng);
        const double s0 = k == 0 ? 0.5 : u(rng), t0 = k == 0 ? 0.5 : u(rng);
        const auto [lo, hi] = p.split_s(s0);
        const auto [left, right] = p.split_t(t0);
        const auto quads = p.split(s0, t0);
        for (int n = 0; n < 10; ++n) {
            const double a = u(rng), b = u(rng);
            assert_near(lo.evaluate(a, b), p.evaluate(a * s0, b), 1e-13, "split_s low");
            assert_near(hi.evaluate(a, b), p.evaluate(s0 + a * (1 - s0), b), 1e-13, "split_s high");
            assert_near(left.evaluate(a, b), p.evaluate(a, b * t0), 1e-13, "split_t low");
            assert_near(right.evaluate(a, b), p.evaluate(a, t0 + b * (1 - t0)), 1e-13,
                        "split_t high");
            assert_near(quads[3].evaluate(a, b), p.evaluate(s0 + a * (1 - s0), t0 + b * (1 - t0)),
                        1e-13, "split quad 3");
            assert_near(quads[1].evaluate(a, b), p.evaluate(a * s0, t0 + b * (1 - t0)), 1e-13,
                        "split quad 1");
        }
    }
}

TEST_CASE("bezier_patch: surface points lie inside the control points' box") {
    std::mt19937_64 rng(15);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 50; ++k) {
        const BezierPatch p = anthesis::testing::random_patch(rng, Vec3(3, -2, 5));
        const anthesis::Box3 box = p.bounds();
        for (int n = 0; n < 200; ++n) {
            const Vec3 q = p.evaluate(u(rng), u(rng));
            REQUIRE(box.exteriorDistance(q) <= 1e-12);
        }
        // Sub-patches of a split are tighter: their boxes lie inside the parent's.
        for (const BezierPatch& sub : p.split(0.5, 0.5)) {
            CHECK(box.exteriorDistance(sub.bounds().min()) <= 1e-12);
            CHECK(box.exteriorDistance(sub.bounds().max()) <= 1e-12);
        }
    }
}
