// A petal's spots (petal_spots.hpp, MODEL.md §20.4): seeded, within their band and the
// blade, thinning out towards the tip, round on the petal, and mapped onto (s, t).
#include "anthesis/petal_spots.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

using anthesis::kSpotElongation;
using anthesis::PetalSpot;
using anthesis::PetalSpots;

namespace {

PetalSpots lily_spots() {
    PetalSpots p;
    p.count = 150;
    p.size = 0.011;
    p.from = 0.08;
    p.to = 0.62;
    p.spread = 0.8;
    return p;
}

}  // namespace

TEST_CASE("petal spots: seeded, within their band and the blade, apart from each other",
          "[spots]") {
    const PetalSpots p = lily_spots();
    const anthesis::HalfWidth w = anthesis::ovate_half_width(0.4);
    const std::vector<PetalSpot> spots = anthesis::place_spots(p, w, 3);
    INFO(spots.size() << " spots placed of " << p.count);
    CHECK(spots.size() > 100);
    CHECK(spots.size() <= static_cast<std::size_t>(p.count));
    for (const PetalSpot& s : spots) {
        CHECK(s.y >= p.from);
        CHECK(s.y <= p.to);
        CHECK(s.radius > 0.0);
        CHECK(s.radius <= p.size);
        // Inside the spread's share of the half-width, and so inside the blade.
        CHECK(std::abs(s.x) <= p.spread * w(s.y) + 1e-12);
        CHECK(std::abs(s.x) + s.radius <= w(s.y) + 1e-12);
    }
    for (std::size_t a = 0; a < spots.size(); ++a) {
        for (std::size_t b = a + 1; b < spots.size(); ++b) {
            const double d =
                std::hypot(spots[a].x - spots[b].x, (spots[a].y - spots[b].y) / kSpotElongation);
            const double q = 0.5 * (spots[a].y + spots[b].y - 2.0 * p.from) / (p.to - p.from);
            CHECK(d >= 1.25 * (spots[a].radius + spots[b].radius) * (1.0 + 1.5 * q) - 1e-9);
        }
    }
    // The same seed places the same spots; another seed others.
    const std::vector<PetalSpot> again = anthesis::place_spots(p, w, 3);
    REQUIRE(again.size() == spots.size());
    for (std::size_t k = 0; k < spots.size(); ++k) {
        CHECK(again[k].x == spots[k].x);
        CHECK(again[k].y == spots[k].y);
    }
    const std::vector<PetalSpot> other = anthesis::place_spots(p, w, 4);
    REQUIRE_FALSE(other.empty());
    CHECK((other.size() != spots.size() || other[0].x != spots[0].x));
    // None: no count, or no spread.
    PetalSpots none = p;
    none.count = 0;
    CHECK(anthesis::place_spots(none, w, 3).empty());
    none = p;
    none.spread = 0.0;
    CHECK(anthesis::place_spots(none, w, 3).empty());
}

TEST_CASE("petal spots: they thin out and shrink towards the tip", "[spots]") {
    const PetalSpots p = lily_spots();
    const anthesis::HalfWidth w = anthesis::ovate_half_width(0.4);
    const std::vector<PetalSpot> spots = anthesis::place_spots(p, w, 11);
    const double middle = 0.5 * (p.from + p.to);
    // The blade's area within the spread, below and above the band's middle.
    auto area = [&](double y0, double y1) {
        double a = 0.0;
        for (int k = 0; k < 1000; ++k) {
            a += 2.0 * p.spread * w(y0 + (k + 0.5) * (y1 - y0) / 1000.0) * (y1 - y0) / 1000.0;
        }
        return a;
    };
    int lower = 0, upper = 0;
    double lower_r = 0.0, upper_r = 0.0;
    for (const PetalSpot& s : spots) {
        if (s.y < middle) {
            ++lower;
            lower_r += s.radius;
        } else {
            ++upper;
            upper_r += s.radius;
        }
    }
    const double lower_density = lower / area(p.from, middle);
    const double upper_density = upper / area(middle, p.to);
    INFO(lower << " spots in the lower half of the band, " << upper << " in the upper; "
               << lower_density << " and " << upper_density << " per unit area");
    REQUIRE(upper > 0);
    // The keep chance falls from 1 to 0.15 along the band, and the darts fall evenly across
    // a blade that widens upwards: many more a unit of area below.
    CHECK(lower_density > 1.5 * upper_density);
    CHECK(lower_r / lower > 1.1 * (upper_r / upper));
}

TEST_CASE("petal spots: the map is 1 at each spot's centre, 0 away from all", "[spots]") {
    const PetalSpots p = lily_spots();
    const anthesis::HalfWidth w = anthesis::ovate_half_width(0.4);
    const int n = 512;
    const anthesis::VeinMap map = anthesis::spot_map(p, w, 3, n, n);
    REQUIRE(map.width == n);
    REQUIRE(map.height == n);
    const std::vector<PetalSpot> spots = anthesis::place_spots(p, w, 3);
    for (const PetalSpot& s : spots) {
        // The centre's (s, t): s = y, t = ½ + x / (2·w(y)).
        const double t = 0.5 + s.x / (2.0 * w(s.y));
        CHECK(map.at(s.y, t) > 0.6f);
    }
    // Nothing beyond the band, near the base or the tip.
    for (int j = 0; j < n; ++j) {
        CHECK(map.texel(2, j) == 0.0f);
        CHECK(map.texel(n - 3, j) == 0.0f);
    }
    // The marks cover a share of the band like their area: some, not all.
    std::size_t marked = 0;
    for (float v : map.value) {
        marked += v > 0.5f ? 1 : 0;
    }
    const double share = static_cast<double>(marked) / map.value.size();
    INFO("share of the map in spots: " << share);
    CHECK(share > 0.01);
    CHECK(share < 0.3);
    // Round on the petal: a spot's extent in t is its diameter over the blade's width.
    const PetalSpot& s = spots.front();
    const int row = static_cast<int>(s.y * n);
    int across = 0;
    for (int j = 0; j < n; ++j) {
        across += map.texel(row, j) > 0.5f ? 1 : 0;
    }
    const double expected = 2.0 * s.radius * 0.85 / (2.0 * w(s.y)) * n;  // the half-value width
    INFO("spot across: " << across << " texels, about " << expected << " expected");
    CHECK(across >= 0.6 * expected);
}

TEST_CASE("petal spots: bad parameters are refused by name", "[spots]") {
    const anthesis::HalfWidth w = anthesis::ovate_half_width(0.4);
    PetalSpots p = lily_spots();
    p.from = 0.7;  // not before `to`
    CHECK_THROWS_AS(anthesis::place_spots(p, w, 1), std::invalid_argument);
    p = lily_spots();
    p.size = 0.0;
    CHECK_THROWS_AS(anthesis::place_spots(p, w, 1), std::invalid_argument);
    p = lily_spots();
    CHECK_THROWS_WITH(anthesis::spot_map(p, w, 1, 0, 8), Catch::Contains("at least 1 x 1 texels"));
}
