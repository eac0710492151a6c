#include "anthesis/phyllotaxis.hpp"
#include "support/assert_near.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

using anthesis::PetalBase;
using anthesis::SpiralModel;
using anthesis::SpiralParams;
using anthesis::Vec3;
using anthesis::testing::assert_near;

namespace {

constexpr double kPi = 3.14159265358979323846;

// |a − b| measured round the circle, in [0, 180].
double circular_distance_deg(double a, double b) {
    const double d = std::fmod(std::fabs(a - b), 360.0);
    return std::min(d, 360.0 - d);
}

// The angle of a point about +z, degrees in (−180, 180].
double azimuth_deg(const Vec3& p) {
    return std::atan2(p.y(), p.x()) * 180.0 / kPi;
}

double radial_distance(const Vec3& p) {
    return std::hypot(p.x(), p.y());
}

SpiralParams cone_head() {
    SpiralParams head;
    head.D = 0.12;
    head.h = 0.003;
    return head;
}

}  // namespace

TEST_CASE("phyllotaxis: the golden angle is 360 deg (2 - phi)") {
    CHECK(std::fabs(anthesis::golden_angle_deg() - 137.50776405003785) < 1e-9);
    CHECK(std::fabs(anthesis::golden_angle_deg() - 180.0 * (3.0 - std::sqrt(5.0))) < 1e-12);
    CHECK(std::fabs(anthesis::golden_angle_deg() - 360.0 * (2.0 - anthesis::kGoldenRatio)) < 1e-12);
    CHECK(std::fabs(anthesis::kGoldenRatio - (1.0 + std::sqrt(5.0)) / 2.0) < 1e-15);
    // φ² = φ + 1, the defining property.
    CHECK(std::fabs(anthesis::kGoldenRatio * anthesis::kGoldenRatio - anthesis::kGoldenRatio -
                    1.0) < 1e-15);
    CHECK(std::fabs(anthesis::golden_angle_rad() - anthesis::golden_angle_deg() * kPi / 180.0) <
          1e-15);
    CHECK(std::fabs(anthesis::golden_angle_rad() - kPi * (3.0 - std::sqrt(5.0))) < 1e-15);
    // The default divergence of a spiral is the golden angle.
    CHECK(SpiralParams{}.divergence_deg == anthesis::golden_angle_deg());
}

TEST_CASE("phyllotaxis: successive seeds are 137.5078 deg apart") {
    const SpiralParams head = cone_head();
    const std::vector<Vec3> seeds = anthesis::seed_positions(500, head);
    REQUIRE(seeds.size() == 500);
    for (std::size_t i = 1; i < seeds.size(); ++i) {
        const double step = anthesis::wrap_deg(azimuth_deg(seeds[i]) - azimuth_deg(seeds[i - 1]));
        INFO("seed " << i + 1);
        REQUIRE(std::fabs(step - 137.50776405003785) < 1e-9);
    }
    for (int k = 1; k < 2000; ++k) {
        const double step =
            anthesis::organ_angle_deg(k + 1, head) - anthesis::organ_angle_deg(k, head);
        REQUIRE(std::fabs(step - anthesis::golden_angle_deg()) < 1e-9);
        // Not wrapped: θ_k is k·α itself.
        REQUIRE(anthesis::organ_angle_deg(k, head) == k * anthesis::golden_angle_deg());
    }
    // Another divergence is honoured too.
    SpiralParams other;
    other.divergence_deg = 99.5;
    for (int k = 1; k < 100; ++k) {
        const Vec3 a = anthesis::organ_position(SpiralModel::Vogel, k, other);
        const Vec3 b = anthesis::organ_position(SpiralModel::Vogel, k + 1, other);
        REQUIRE(std::fabs(anthesis::wrap_deg(azimuth_deg(b) - azimuth_deg(a)) - 99.5) < 1e-9);
    }
}

TEST_CASE("phyllotaxis: Vogel and FlowerHead radii are D sqrt(k)") {
    const SpiralParams head = cone_head();
    for (SpiralModel model : {SpiralModel::Vogel, SpiralModel::FlowerHead}) {
        for (int k = 1; k <= 1000; ++k) {
            const double r = anthesis::organ_radius(model, k, head);
            const Vec3 p = anthesis::organ_position(model, k, head);
            INFO("k = " << k);
            REQUIRE(std::fabs(r / std::sqrt(k) - head.D) < 1e-14);
            REQUIRE(std::fabs(radial_distance(p) / std::sqrt(k) - head.D) < 1e-13);
        }
    }
    // Vogel's head is planar even when a cone height is given.
    for (int k = 1; k <= 100; ++k) {
        REQUIRE(anthesis::organ_position(SpiralModel::Vogel, k, head).z() == 0.0);
    }
    // The seeds are the FlowerHead organs 1..N.
    const std::vector<Vec3> seeds = anthesis::seed_positions(200, head);
    for (int k = 1; k <= 200; ++k) {
        assert_near(seeds[static_cast<std::size_t>(k - 1)],
                    anthesis::organ_position(SpiralModel::FlowerHead, k, head), 0.0, "seed");
    }
    CHECK(anthesis::seed_positions(0, head).empty());
}

TEST_CASE("phyllotaxis: FlowerHead and Cylindrical rise by h per organ") {
    SpiralParams params = cone_head();
    params.cylinder_radius = 2.5;
    for (SpiralModel model : {SpiralModel::FlowerHead, SpiralModel::Cylindrical}) {
        for (int k = 1; k <= 500; ++k) {
            INFO("k = " << k);
            REQUIRE(std::fabs(anthesis::organ_position(model, k, params).z() - params.h * k) <
                    1e-14);
        }
    }
    // A flat head (h = 0, the default) stays in the x–y plane.
    CHECK(anthesis::organ_position(SpiralModel::FlowerHead, 40, SpiralParams{}).z() == 0.0);
}

TEST_CASE("phyllotaxis: Archimedes, Fermat, equiangular and cylindrical radii") {
    SpiralParams params;
    params.C = 0.3;
    params.cylinder_radius = 1.7;
    params.h = 0.05;
    for (int k = 1; k <= 200; ++k) {
        INFO("k = " << k);
        REQUIRE(std::fabs(anthesis::organ_radius(SpiralModel::Archimedes, k, params) -
                          params.C * k) < 1e-13);
        REQUIRE(std::fabs(
                    radial_distance(anthesis::organ_position(SpiralModel::Archimedes, k, params)) -
                    params.C * k) < 1e-12);
        REQUIRE(std::fabs(anthesis::organ_radius(SpiralModel::Fermat, k, params) -
                          params.C * std::sqrt(k)) < 1e-14);
        REQUIRE(std::fabs(
                    radial_distance(anthesis::organ_position(SpiralModel::Cylindrical, k, params)) -
                    1.7) < 1e-14);
        REQUIRE(anthesis::organ_radius(SpiralModel::Cylindrical, k, params) == 1.7);
        for (SpiralModel planar :
             {SpiralModel::Archimedes, SpiralModel::Fermat, SpiralModel::Equiangular}) {
            REQUIRE(anthesis::organ_position(planar, k, params).z() == 0.0);
        }
    }
    // Equiangular: r = C^k, growing for C > 1 and shrinking for C < 1; the ratio of
    // successive radii is C.
    for (double c : {1.05, 0.9}) {
        params.C = c;
        for (int k = 1; k <= 60; ++k) {
            const double r = anthesis::organ_radius(SpiralModel::Equiangular, k, params);
            INFO("C = " << c << ", k = " << k);
            REQUIRE(std::fabs(r - std::pow(c, k)) <= 1e-14 * std::pow(c, k));
            REQUIRE(std::fabs(anthesis::organ_radius(SpiralModel::Equiangular, k + 1, params) / r -
                              c) < 1e-13);
            REQUIRE(std::fabs(radial_distance(
                                  anthesis::organ_position(SpiralModel::Equiangular, k, params)) -
                              std::pow(c, k)) < 1e-13);
        }
    }
    // The default C = 1 keeps an equiangular spiral on the unit circle.
    CHECK(anthesis::organ_radius(SpiralModel::Equiangular, 17, SpiralParams{}) == 1.0);
}

TEST_CASE("phyllotaxis: Fibonacci petal counts get the thesis's divergence") {
    struct Row {
        int petals, numerator, denominator, degrees, minutes;
        double minute_tolerance;  // in minutes of arc
    };
    // The thesis's ch. 3 table (MODEL.md §3.4). Its 21-petal entry, 137°6', is not 8/21 of a turn
    // to the minute: 360°·8/21 = 137.142857° = 137°8.57'. The thesis evidently rounded to 137.1°
    // and wrote the tenth of a degree as 6'; that entry is checked to 3' instead of 1'.
    const Row rows[] = {
        {2, 1, 2, 180, 0, 1.0},     {3, 1, 3, 120, 0, 1.0},    {5, 2, 5, 144, 0, 1.0},
        {8, 3, 8, 135, 0, 1.0},     {13, 5, 13, 138, 28, 1.0}, {21, 8, 21, 137, 6, 3.0},
        {34, 13, 34, 137, 39, 1.0},
    };
    for (const Row& row : rows) {
        INFO(row.petals << " petals");
        const double got = anthesis::petal_divergence_deg(row.petals);
        const double thesis = row.degrees + row.minutes / 60.0;
        CHECK(std::fabs(got - thesis) <= row.minute_tolerance / 60.0);
        CHECK(std::fabs(got - 360.0 * row.numerator / row.denominator) < 1e-12);
        REQUIRE(anthesis::is_fibonacci(row.petals));
        const auto fraction = anthesis::petal_fraction(row.petals);
        REQUIRE(fraction.has_value());
        CHECK(fraction->numerator == row.numerator);
        CHECK(fraction->denominator == row.denominator);
    }
    // The 21-petal divergence to the minute, as computed: 137°9'.
    CHECK(std::fabs(anthesis::petal_divergence_deg(21) - (137.0 + 9.0 / 60.0)) <= 1.0 / 60.0);
    // 5 petals: 144°, not the 72° of an even 360°/5.
    CHECK(std::fabs(anthesis::petal_divergence_deg(5) - 72.0) > 1.0);
    // Further Fibonacci counts: F_{m−2}/F_m, tending to the golden angle's fraction 2 − φ.
    const int fib[] = {1, 1, 2, 3, 5, 8, 13, 21, 34, 55, 89, 144, 233, 377, 610, 987};
    for (std::size_t m = 4; m < std::size(fib); ++m) {
        const double expected = 360.0 * fib[m - 2] / fib[m];
        INFO(fib[m] << " petals");
        CHECK(std::fabs(anthesis::petal_divergence_deg(fib[m]) - expected) < 1e-12);
        CHECK(std::fabs(anthesis::petal_divergence_deg(fib[m]) - anthesis::golden_angle_deg()) <
              360.0 / (static_cast<double>(fib[m]) * fib[m - 1]));
    }
    // A lone petal does not turn.
    CHECK(anthesis::petal_divergence_deg(1) == 0.0);
    REQUIRE(anthesis::petal_fraction(1).has_value());
    CHECK(anthesis::petal_fraction(1)->numerator == 0);
}

TEST_CASE("phyllotaxis: non-Fibonacci petal counts get the golden angle") {
    for (int n : {4, 7, 10}) {
        INFO(n << " petals");
        CHECK_FALSE(anthesis::is_fibonacci(n));
        CHECK_FALSE(anthesis::petal_fraction(n).has_value());
        CHECK(anthesis::petal_divergence_deg(n) == anthesis::golden_angle_deg());
    }
    // is_fibonacci against the sequence itself, up to the largest int Fibonacci number.
    std::vector<long long> fib{1, 2};
    while (fib.back() < 1836311903LL) {
        fib.push_back(fib[fib.size() - 1] + fib[fib.size() - 2]);
    }
    for (int n = 1; n <= 1000; ++n) {
        const bool expected = std::find(fib.begin(), fib.end(), n) != fib.end();
        INFO("n = " << n);
        REQUIRE(anthesis::is_fibonacci(n) == expected);
    }
    CHECK(anthesis::is_fibonacci(1836311903));
    CHECK_FALSE(anthesis::is_fibonacci(1836311904));
    CHECK_FALSE(anthesis::is_fibonacci(2147483647));
    CHECK_FALSE(anthesis::is_fibonacci(0));
    CHECK_FALSE(anthesis::is_fibonacci(-3));
}

TEST_CASE("phyllotaxis: the first petal continues the seed spiral") {
    const SpiralParams head = cone_head();
    for (int seeds : {0, 1, 34, 250}) {
        const std::vector<PetalBase> bases = anthesis::petal_bases(8, seeds, head);
        REQUIRE(bases.size() == 8);
        INFO(seeds << " seeds");
        const PetalBase& first = bases.front();
        CHECK(first.index == 0);
        CHECK(first.phyllotactic_index == seeds + 1);
        CHECK(first.angle_deg == anthesis::organ_angle_deg(seeds + 1, head));
        assert_near(first.origin,
                    anthesis::organ_position(SpiralModel::FlowerHead, seeds + 1, head), 1e-15,
                    "first petal origin");
        CHECK(std::fabs(radial_distance(first.origin) - head.D * std::sqrt(seeds + 1.0)) < 1e-15);
        CHECK(std::fabs(first.origin.z() - head.h * (seeds + 1)) < 1e-15);
        for (std::size_t p = 0; p < bases.size(); ++p) {
            const int pi = static_cast<int>(p);
            CHECK(bases[p].index == pi);
            CHECK(bases[p].phyllotactic_index == seeds + 1 + pi);
            CHECK(std::fabs(bases[p].angle_deg -
                            (anthesis::organ_angle_deg(seeds + 1, head) + pi * 135.0)) < 1e-9);
            CHECK(std::fabs(anthesis::wrap_deg(azimuth_deg(bases[p].origin)) -
                            anthesis::wrap_deg(bases[p].angle_deg)) < 1e-9);
        }
    }
    // With zero seeds the first petal is at r = D·√1.
    const auto bare = anthesis::petal_bases(5, 0, head);
    CHECK(std::fabs(radial_distance(bare.front().origin) - head.D) < 1e-15);
}

TEST_CASE("phyllotaxis: no two petals share a base angle") {
    const SpiralParams head = cone_head();
    for (int n : {5, 8, 13, 21, 7}) {
        const std::vector<PetalBase> bases = anthesis::petal_bases(n, 120, head);
        REQUIRE(bases.size() == static_cast<std::size_t>(n));
        for (std::size_t a = 0; a < bases.size(); ++a) {
            for (std::size_t b = a + 1; b < bases.size(); ++b) {
                INFO(n << " petals: petals " << a << " and " << b);
                REQUIRE(circular_distance_deg(bases[a].angle_deg, bases[b].angle_deg) > 1e-6);
            }
        }
    }
    // A Fibonacci count divides the circle evenly: the sorted angles are 360°/n apart.
    for (int n : {5, 8, 13, 21}) {
        std::vector<double> angles;
        for (const PetalBase& b : anthesis::petal_bases(n, 120, head)) {
            angles.push_back(anthesis::wrap_deg(b.angle_deg));
        }
        std::sort(angles.begin(), angles.end());
        for (std::size_t i = 1; i < angles.size(); ++i) {
            INFO(n << " petals, gap " << i);
            CHECK(std::fabs(angles[i] - angles[i - 1] - 360.0 / n) < 1e-9);
        }
    }
}

TEST_CASE("phyllotaxis: later petals sit inside and above earlier ones") {
    const SpiralParams head = cone_head();
    for (int n : {3, 5, 7, 13}) {
        const std::vector<PetalBase> bases = anthesis::petal_bases(n, 60, head);
        const double r0 = head.D * std::sqrt(61.0), z0 = head.h * 61.0;
        for (std::size_t p = 0; p < bases.size(); ++p) {
            const double pd = static_cast<double>(p);
            INFO(n << " petals, petal " << p);
            CHECK(std::fabs(radial_distance(bases[p].origin) - r0 * (1.0 - 0.04 * pd / n)) < 1e-14);
            CHECK(std::fabs(bases[p].origin.z() - (z0 + 0.02 * pd)) < 1e-14);
            CHECK(radial_distance(bases[p].origin) > 0.0);
            if (p > 0) {
                CHECK(radial_distance(bases[p].origin) < radial_distance(bases[p - 1].origin));
                CHECK(bases[p].origin.z() > bases[p - 1].origin.z());
            }
        }
    }
    // Even a large inset keeps the radius positive.
    for (const PetalBase& b : anthesis::petal_bases(21, 10, head, 0.99, 0.01)) {
        CHECK(radial_distance(b.origin) > 0.0);
    }
}

TEST_CASE("phyllotaxis: petal frames are orthonormal, right-handed and curve towards the axis") {
    const SpiralParams head = cone_head();
    for (int n : {1, 2, 5, 7, 34}) {
        for (const PetalBase& b : anthesis::petal_bases(n, 90, head)) {
            INFO(n << " petals, petal " << b.index);
            CHECK(std::fabs(b.e_len.norm() - 1.0) < 1e-14);
            CHECK(std::fabs(b.e_wid.norm() - 1.0) < 1e-14);
            CHECK(std::fabs(b.e_dep.norm() - 1.0) < 1e-14);
            CHECK(std::fabs(b.e_len.dot(b.e_wid)) < 1e-14);
            CHECK(std::fabs(b.e_len.dot(b.e_dep)) < 1e-14);
            CHECK(std::fabs(b.e_wid.dot(b.e_dep)) < 1e-14);
            // e_dep = e_len × e_wid, and (e_wid, e_dep, e_len) — local (x, y, z) — is
            // right-handed.
            assert_near(b.e_dep, b.e_len.cross(b.e_wid), 1e-14, "e_dep = e_len x e_wid");
            CHECK(b.e_wid.cross(b.e_dep).dot(b.e_len) > 1.0 - 1e-14);
            // The bud petal stands up; e_wid is the receptacle circle's tangent.
            assert_near(b.e_len, Vec3::UnitZ(), 0.0, "e_len");
            const Vec3 radial = Vec3(b.origin.x(), b.origin.y(), 0.0).normalized();
            CHECK(std::fabs(b.e_wid.dot(radial)) < 1e-12);
            CHECK(Vec3::UnitZ().cross(radial).dot(b.e_wid) > 1.0 - 1e-12);
            CHECK(b.e_dep.dot(radial) < 0.0);
            CHECK(b.e_dep.dot(radial) < -1.0 + 1e-12);
        }
    }
}

TEST_CASE("phyllotaxis: to_world maps the local frame onto the petal's base") {
    const SpiralParams head = cone_head();
    for (const PetalBase& b : anthesis::petal_bases(13, 200, head)) {
        assert_near(anthesis::to_world(b, Vec3(0, 0, 0)), b.origin, 0.0, "local origin");
        assert_near(anthesis::to_world(b, Vec3(0, 0, 1)), b.origin + b.e_len, 1e-15,
                    "local z (length)");
        assert_near(anthesis::to_world(b, Vec3(1, 0, 0)), b.origin + b.e_wid, 1e-15,
                    "local x (width)");
        assert_near(anthesis::to_world(b, Vec3(0, 1, 0)), b.origin + b.e_dep, 1e-15,
                    "local y (depth)");
        const Vec3 local(0.3, -0.2, 2.5);
        assert_near(anthesis::to_world(b, local),
                    b.origin + 0.3 * b.e_wid - 0.2 * b.e_dep + 2.5 * b.e_len, 1e-14, "combination");
        // A rigid map: distances from the base are kept.
        CHECK(std::fabs((anthesis::to_world(b, local) - b.origin).norm() - local.norm()) < 1e-14);
    }
}

TEST_CASE("phyllotaxis: invalid counts throw") {
    const SpiralParams head = cone_head();
    CHECK_THROWS_AS(anthesis::petal_divergence_deg(0), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_divergence_deg(-5), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_fraction(0), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_bases(0, 10, head), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_bases(5, -1, head), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_bases(5, 10, head, 1.0), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_bases(5, 10, head, -0.1), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::petal_bases(5, 10, head, 0.04, -0.02), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::seed_positions(-1, head), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::organ_position(SpiralModel::FlowerHead, 0, head),
                    std::invalid_argument);
    CHECK_THROWS_AS(anthesis::organ_radius(SpiralModel::Vogel, -1, head), std::invalid_argument);
    CHECK_THROWS_AS(anthesis::organ_angle_deg(0, head), std::invalid_argument);
    CHECK_NOTHROW(anthesis::petal_bases(1, 0, head));
}
