#include "anthesis/venation.hpp"
#include "support/pgm.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using anthesis::grow_venation;
using anthesis::HalfWidth;
using anthesis::VeinMap;
using anthesis::VeinNode;
using anthesis::Venation;
using anthesis::VenationParams;

namespace venation_test {

using Vec2 = Eigen::Vector2d;

Venation grown(std::uint64_t seed) {
    VenationParams p;
    p.seed = seed;
    return grow_venation(p);
}

HalfWidth default_outline() {
    return anthesis::ovate_half_width(VenationParams{}.aspect);
}

// An obovate petal given as a table of half-widths at y = 0, 0.1, …, 1, linearly
// interpolated: narrow claw, widest at 0.7, blunt tip.
HalfWidth obovate_table() {
    static const std::vector<double> table = {0.0,  0.03, 0.06,  0.09, 0.12, 0.145,
                                              0.16, 0.17, 0.165, 0.13, 0.05};
    return [](double y) {
        if (!(y >= 0.0 && y <= 1.0)) {
            return 0.0;
        }
        const double u = y * 10.0;
        const auto k = std::min(static_cast<std::size_t>(u), table.size() - 2);
        const double f = u - static_cast<double>(k);
        return table[k] * (1.0 - f) + table[k + 1] * f;
    };
}

// A narrow pointed petal.
HalfWidth lanceolate() {
    return [](double y) {
        if (!(y > 0.0 && y < 1.0)) {
            return 0.0;
        }
        return 0.1 * std::sqrt(std::sin(std::numbers::pi * y)) * (1.0 - 0.5 * y);
    };
}

// A spatulate petal: a narrow claw widening into a broad blade (not convex: a vein
// heading straight for the blade's lower corners from the claw would leave it).
HalfWidth spatulate() {
    return [](double y) {
        if (!(y > 0.0 && y < 1.0)) {
            return 0.0;
        }
        const double u = std::clamp((y - 0.2) / 0.35, 0.0, 1.0);
        return (0.03 + 0.15 * u * u * (3.0 - 2.0 * u)) * std::sqrt(std::sin(std::numbers::pi * y));
    };
}

struct Run {
    int first, end;  // columns [first, end)
    int width() const { return end - first; }
};

// Runs of value > 0.5 along a row of samples.
std::vector<Run> vein_runs(const std::vector<float>& row) {
    std::vector<Run> runs;
    const int n = static_cast<int>(row.size());
    for (int j = 0; j < n;) {
        if (row[static_cast<std::size_t>(j)] > 0.5f) {
            int k = j;
            while (k < n && row[static_cast<std::size_t>(k)] > 0.5f) {
                ++k;
            }
            runs.push_back({j, k});
            j = k;
        } else {
            ++j;
        }
    }
    return runs;
}

// The map at the blade point p (0 outside the blade).
float value_at(const VeinMap& map, const HalfWidth& w, const Vec2& p) {
    if (!(p.y() > 0.0 && p.y() < 1.0) || std::fabs(p.x()) > w(p.y())) {
        return 0.0f;
    }
    const Vec2 st = anthesis::vein_st(p, w);
    return map.at(st.x(), st.y());
}

// How wide the vein through p is, across it: the shortest chord of {value > 0.5} through
// p over 36 directions, in units of the petal's length. (A run along a line is as long as
// the vein is wide only where the vein crosses it square; this is not fooled by a thin
// vein crossing at a slant.)
double width_across(const VeinMap& map, const HalfWidth& w, const Vec2& p) {
    constexpr double h = 1e-4;
    double shortest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 36; ++k) {
        const double a = k * std::numbers::pi / 36.0;
        const Vec2 d(std::cos(a), std::sin(a));
        double chord = 0.0;
        for (const double side : {-1.0, 1.0}) {
            int n = 0;
            while (n < 1000 && value_at(map, w, p + side * (n + 1) * h * d) > 0.5f) {
                ++n;
            }
            chord += n * h;
        }
        shortest = std::min(shortest, chord);
    }
    return shortest;
}

// The midrib: in the map, a vein at t = 0.5 for most s in [0.05, 0.8], and the row's
// strongest feature there; in the graph, a chain from the root up the midline to near the
// tip.
void check_midrib(const Venation& v) {
    const VeinMap& m = v.map;
    const double centre = m.width / 2.0;  // t = 0.5, in columns
    int rows = 0, on_midline = 0, strongest_at_midline = 0;
    for (int i = 0; i < m.height; ++i) {
        const double s = (i + 0.5) / m.height;
        if (s < 0.05 || s > 0.8) {
            continue;
        }
        ++rows;
        float near_midline = 0.0f;  // within 2.5 texels of t = 0.5
        float row_max = 0.0f;
        for (int j = 0; j < m.width; ++j) {
            row_max = std::max(row_max, m.texel(i, j));
            if (std::fabs(j + 0.5 - centre) <= 2.5) {
                near_midline = std::max(near_midline, m.texel(i, j));
            }
        }
        on_midline += near_midline > 0.5f;
        // Every vein is 1 on its centreline, so a row has its maximum on several: the
        // midline must reach it (but for the few hundredths a narrowing midrib loses
        // where no texel centre falls on its centreline).
        strongest_at_midline += near_midline >= row_max - 0.05f;
    }
    INFO("rows " << rows << ", a vein on the midline in " << on_midline
                 << ", the strongest there in " << strongest_at_midline);
    CHECK(on_midline >= 0.95 * rows);
    CHECK(strongest_at_midline >= 0.9 * rows);

    // The graph: the highest node near the midline is near the tip, and its path down to
    // the root never leaves the midline.
    int top = -1;
    for (std::size_t i = 0; i < v.nodes.size(); ++i) {
        const Vec2& p = v.nodes[i].position;
        if (std::fabs(p.x()) <= 0.01 &&
            (top < 0 || p.y() > v.nodes[static_cast<std::size_t>(top)].position.y())) {
            top = static_cast<int>(i);
        }
    }
    REQUIRE(top >= 0);
    CHECK(v.nodes[static_cast<std::size_t>(top)].position.y() >= 0.9);
    double wander = 0.0;
    for (int i = top; i >= 0; i = v.nodes[static_cast<std::size_t>(i)].parent) {
        wander = std::max(wander, std::fabs(v.nodes[static_cast<std::size_t>(i)].position.x()));
    }
    CHECK(wander <= 0.015);
}

}  // namespace venation_test

using namespace venation_test;

TEST_CASE("venation: a midrib runs up the midline to near the tip", "[venation]") {
    for (const std::uint64_t seed : {1, 2, 3}) {
        INFO("seed " << seed);
        check_midrib(grown(seed));
    }
}

TEST_CASE("venation: laterals cross mid-length on both sides, the midrib the widest",
          "[venation]") {
    const HalfWidth w = default_outline();
    for (const std::uint64_t seed : {1, 2, 3, 4, 5}) {
        INFO("seed " << seed);
        const Venation v = grown(seed);
        const VeinMap& m = v.map;
        std::vector<float> row(static_cast<std::size_t>(m.width));
        for (int j = 0; j < m.width; ++j) {
            row[static_cast<std::size_t>(j)] = m.at(0.5, (j + 0.5) / m.width);
        }
        const std::vector<Run> runs = vein_runs(row);
        int mid = -1;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            if (runs[r].first <= m.width / 2 && runs[r].end >= m.width / 2) {
                mid = static_cast<int>(r);
            }
        }
        REQUIRE(mid >= 0);
        const int left = mid;
        const int right = static_cast<int>(runs.size()) - 1 - mid;
        INFO(runs.size() << " veins cross s = 0.5, " << left << " left and " << right
                         << " right of the midrib");
        CHECK(left >= 2);
        CHECK(right >= 2);

        // Each crossing's width across its vein, measured through its peak.
        std::vector<double> across;
        for (const Run& r : runs) {
            int peak = r.first;
            for (int j = r.first; j < r.end; ++j) {
                if (row[static_cast<std::size_t>(j)] > row[static_cast<std::size_t>(peak)]) {
                    peak = j;
                }
            }
            const double t = (peak + 0.5) / m.width;
            across.push_back(width_across(m, w, Vec2((2.0 * t - 1.0) * w(0.5), 0.5)));
        }
        for (std::size_t r = 0; r < runs.size(); ++r) {
            if (static_cast<int>(r) != mid) {
                INFO("crossing " << r << " at columns " << runs[r].first << ".." << runs[r].end
                                 << ": " << across[r] << " wide, the midrib "
                                 << across[static_cast<std::size_t>(mid)]);
                CHECK(across[r] < across[static_cast<std::size_t>(mid)]);
            }
        }

        // In the graph too: of the veins crossing y = 0.5, the midrib is the widest.
        double widest = 0.0, widest_x = 1.0;
        for (const VeinNode& n : v.nodes) {
            if (n.parent < 0) {
                continue;
            }
            const Vec2 a = v.nodes[static_cast<std::size_t>(n.parent)].position;
            const Vec2 b = n.position;
            if ((a.y() - 0.5) * (b.y() - 0.5) <= 0.0 && a.y() != b.y() && n.width > widest) {
                widest = n.width;
                widest_x = a.x() + (0.5 - a.y()) / (b.y() - a.y()) * (b.x() - a.x());
            }
        }
        CHECK(std::fabs(widest_x) < 0.015);
    }
}

TEST_CASE("venation: veins taper from the base, by the pipe model", "[venation]") {
    const VenationParams params;
    const Venation v = grown(1);
    REQUIRE(v.nodes.size() > 100);
    REQUIRE(v.nodes[0].parent == -1);
    CHECK(v.nodes[0].position == Vec2(0.0, 0.0));
    std::vector<double> sum(v.nodes.size(), 0.0);  // Σ w_child^γ
    std::vector<int> children(v.nodes.size(), 0);
    double widest = 0.0;
    bool parents_first = true, tapers = true;
    for (std::size_t i = 1; i < v.nodes.size(); ++i) {
        const VeinNode& n = v.nodes[i];
        parents_first = parents_first && n.parent >= 0 && n.parent < static_cast<int>(i);
        const auto up = static_cast<std::size_t>(n.parent);
        tapers = tapers && n.width <= v.nodes[up].width;
        sum[up] += std::pow(n.width, params.murray_exponent);
        ++children[up];
        widest = std::max(widest, n.width);
    }
    CHECK(parents_first);
    CHECK(tapers);
    CHECK(v.nodes[0].width >= widest);
    CHECK(v.nodes[0].width > 4.0 * params.tip_width);
    int tips = 0;
    bool pipe = true;
    for (std::size_t i = 0; i < v.nodes.size(); ++i) {
        const double own = std::pow(v.nodes[i].width, params.murray_exponent);
        if (children[i] == 0) {
            ++tips;
            // The tips, the thinnest veins.
            pipe = pipe && std::fabs(v.nodes[i].width - params.tip_width) <= 1e-12;
        } else {
            pipe = pipe && std::fabs(own - sum[i]) <= 1e-9 * own;
        }
    }
    CHECK(pipe);
    CHECK(tips > 50);
    // The pipe model's root: w_root^γ = tips · w_tip^γ.
    CHECK(std::fabs(v.nodes[0].width -
                    params.tip_width * std::pow(tips, 1.0 / params.murray_exponent)) <
          1e-9 * v.nodes[0].width);
}

TEST_CASE("venation: every vein lies inside the blade", "[venation]") {
    struct Case {
        std::string name;
        HalfWidth outline;
        double stretch = 0.0;  // 1: uniform growth instead of marginal
    };
    const std::vector<Case> cases = {{"ovate", default_outline()},
                                     {"ovate, aspect 0.8", anthesis::ovate_half_width(0.8)},
                                     {"obovate table", obovate_table()},
                                     {"lanceolate", lanceolate()},
                                     {"spatulate", spatulate()},
                                     {"ovate, uniform growth", default_outline(), 1.0},
                                     {"spatulate, uniform growth", spatulate(), 1.0}};
    for (const Case& c : cases) {
        INFO(c.name);
        const HalfWidth& w = c.outline;
        VenationParams p;
        p.seed = 7;
        p.stretch = c.stretch;
        const Venation v = grow_venation(p, w);
        REQUIRE(v.nodes.size() > 100);
        double worst = -1.0;  // the largest |x| − w(y)
        bool along = true;    // 0 ≤ y ≤ 1
        for (const VeinNode& n : v.nodes) {
            const Vec2& q = n.position;
            along = along && q.y() >= 0.0 && q.y() <= 1.0;
            worst = std::max(worst, std::fabs(q.x()) - w(q.y()));
        }
        CHECK(along);
        CHECK(worst <= 0.0);
        // The veins fill the blade: some come near the margin at mid-length.
        double outermost = 0.0;
        for (const VeinNode& n : v.nodes) {
            if (std::fabs(n.position.y() - 0.6) < 0.1) {
                outermost = std::max(outermost, std::fabs(n.position.x()) / w(n.position.y()));
            }
        }
        CHECK(outermost > 0.75);
    }
    // The default outline is the ovate one.
    VenationParams p;
    p.seed = 7;
    CHECK(grow_venation(p).map.value == grow_venation(p, default_outline()).map.value);
}

TEST_CASE("venation: every vein shows along its whole length", "[venation]") {
    // A vein narrower than a texel still covers texels all along it (spread, and fainter):
    // it is never lost between texel centres, as point-sampled lines would be.
    const HalfWidth w = default_outline();
    for (const std::uint64_t seed : {1, 2}) {
        INFO("seed " << seed);
        const Venation v = grown(seed);
        float faintest = 1.0f;
        for (const VeinNode& n : v.nodes) {
            if (n.parent < 0) {
                continue;
            }
            const Vec2 a = v.nodes[static_cast<std::size_t>(n.parent)].position;
            if (std::min(a.y(), n.position.y()) < 0.02) {
                continue;  // the base, where the blade has no width to map across
            }
            for (int k = 0; k <= 8; ++k) {
                faintest = std::min(faintest, value_at(v.map, w, a + k / 8.0 * (n.position - a)));
            }
        }
        CHECK(faintest > 0.2f);
    }
}

TEST_CASE("venation: a seed gives one pattern, another seed another", "[venation]") {
    const Venation a = grown(11), b = grown(11), c = grown(12);
    REQUIRE(a.nodes.size() == b.nodes.size());
    bool same = true;
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
        same = same && a.nodes[i].position == b.nodes[i].position &&
               a.nodes[i].parent == b.nodes[i].parent && a.nodes[i].width == b.nodes[i].width;
    }
    CHECK(same);
    CHECK(a.map.value == b.map.value);
    CHECK(a.map.value != c.map.value);
    int differ = 0;
    for (std::size_t k = 0; k < a.map.value.size(); ++k) {
        differ += std::fabs(a.map.value[k] - c.map.value[k]) > 0.5f;
    }
    CHECK(differ > static_cast<int>(a.map.value.size() / 50));
    check_midrib(c);
}

TEST_CASE("venation: the map is finite, in [0, 1], and falls off smoothly", "[venation]") {
    for (const std::uint64_t seed : {1, 4}) {
        INFO("seed " << seed);
        const Venation v = grown(seed);
        const VeinMap& m = v.map;
        REQUIRE(m.width == VenationParams{}.texture_size);
        REQUIRE(m.height == VenationParams{}.texture_size);
        REQUIRE(m.value.size() == static_cast<std::size_t>(m.width * m.height));
        bool in_range = true;
        int veined = 0, between = 0, full = 0;
        for (const float x : m.value) {
            in_range = in_range && std::isfinite(x) && x >= 0.0f && x <= 1.0f;
            veined += x > 0.0f;
            between += x > 0.05f && x < 0.95f;
            full += x >= 0.99f;
        }
        CHECK(in_range);
        CHECK(full > 0);
        // Antialiased: most vein texels lie on a falloff, not on a hard edge.
        CHECK(between > veined / 2);

        // Away from the midrib's centre its value falls without steps: at each row of
        // s in [0.1, 0.7], from the peak outward the texels decrease, through at least two
        // between 0.05 and 0.95 on each side before another vein.
        int rows = 0, smooth = 0;
        for (int i = 0; i < m.height; ++i) {
            const double s = (i + 0.5) / m.height;
            if (s < 0.1 || s > 0.7) {
                continue;
            }
            ++rows;
            int peak = m.width / 2 - 3;
            for (int j = m.width / 2 - 3; j <= m.width / 2 + 2; ++j) {
                if (m.texel(i, j) > m.texel(i, peak)) {
                    peak = j;
                }
            }
            bool ok = true;
            for (const int dir : {-1, 1}) {
                int soft = 0;
                for (int j = peak; j + dir >= 0 && j + dir < m.width; j += dir) {
                    const float next = m.texel(i, j + dir);
                    if (next > m.texel(i, j) || next <= 0.05f) {
                        break;
                    }
                    soft += next < 0.95f;
                }
                ok = ok && soft >= 2;
            }
            smooth += ok;
        }
        INFO(smooth << " of " << rows << " rows fall off smoothly");
        CHECK(smooth >= 0.8 * rows);

        // at() stays in range anywhere, in the square or not.
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(-0.5, 1.5);
        bool at_in_range = true;
        for (int k = 0; k < 2000; ++k) {
            const float x = m.at(u(rng), u(rng));
            at_in_range = at_in_range && std::isfinite(x) && x >= 0.0f && x <= 1.0f;
        }
        const float nan = m.at(std::numeric_limits<double>::quiet_NaN(), 0.5);
        CHECK(at_in_range);
        CHECK((std::isfinite(nan) && nan >= 0.0f && nan <= 1.0f));
        // at() at a texel's centre is that texel.
        CHECK(m.at((10 + 0.5) / m.height, (20 + 0.5) / m.width) == m.texel(10, 20));
    }
}

TEST_CASE("venation: the mapping puts the midline at t = 0.5 and the margin at 0 and 1",
          "[venation]") {
    for (const HalfWidth& w : {default_outline(), obovate_table()}) {
        for (const double y : {0.1, 0.35, 0.5, 0.8, 0.95}) {
            CHECK(anthesis::vein_st(Vec2(0.0, y), w).isApprox(Vec2(y, 0.5)));
            CHECK(anthesis::vein_st(Vec2(w(y), y), w).isApprox(Vec2(y, 1.0)));
            CHECK(anthesis::vein_st(Vec2(-w(y), y), w).isApprox(Vec2(y, 0.0)));
            for (const double t : {0.0, 0.2, 0.5, 0.9, 1.0}) {
                const Vec2 xy = anthesis::vein_xy(Vec2(y, t), w);
                CHECK(std::fabs(xy.x()) <= w(y) + 1e-15);
                CHECK((anthesis::vein_st(xy, w) - Vec2(y, t)).norm() < 1e-12);
            }
        }
        // Where the blade has no width every x maps to the midline.
        CHECK(anthesis::vein_st(Vec2(0.01, 0.0), w).y() == 0.5);
    }
}

TEST_CASE("venation: parameters out of range are refused", "[venation]") {
    const auto refused = [](auto change) {
        VenationParams p;
        change(p);
        CHECK_THROWS_AS(grow_venation(p), std::invalid_argument);
    };
    refused([](VenationParams& p) { p.sources = 0; });
    refused([](VenationParams& p) { p.sources = 100000; });  // birth distance < kill
    refused([](VenationParams& p) { p.kill_distance = 0.05; });
    refused([](VenationParams& p) { p.step = p.kill_distance; });
    refused([](VenationParams& p) { p.aspect = 0.0; });
    refused([](VenationParams& p) { p.texture_size = 1; });
    refused([](VenationParams& p) { p.murray_exponent = 0.5; });
    refused([](VenationParams& p) { p.elongation = 1.0; });
    refused([](VenationParams& p) { p.midrib_bias = 1.5; });
    CHECK_THROWS_AS(grow_venation(VenationParams{}, [](double) { return 0.0; }),
                    std::invalid_argument);
}

// Not a check: writes the map for a person to look at. Run with
//   ANTHESIS_VENATION_DUMP=/tmp/veins anthesis-tests "[venation-dump]"
// (ANTHESIS_VENATION_SEED picks the seed) and convert the PGMs with ImageMagick.
TEST_CASE("venation: dump the map as PGM", "[venation-dump][.]") {
    const char* dir = std::getenv("ANTHESIS_VENATION_DUMP");
    if (dir == nullptr) {
        WARN("set ANTHESIS_VENATION_DUMP to a directory to write the PGMs");
        return;
    }
    const char* seed = std::getenv("ANTHESIS_VENATION_SEED");
    const Venation v = grown(seed ? std::strtoull(seed, nullptr, 10) : 1);
    const VeinMap& m = v.map;
    // The (s, t) square with the tip at the top.
    std::vector<float> square(m.value.size());
    for (int i = 0; i < m.height; ++i) {
        for (int j = 0; j < m.width; ++j) {
            square[static_cast<std::size_t>((m.height - 1 - i) * m.width + j)] = m.texel(i, j);
        }
    }
    const std::string base = std::string(dir) + "/venation";
    anthesis::testing::write_pgm(base + "-st.pgm", m.width, m.height, square);
    // The blade in its own proportions, 800 pixels long, tip at the top, outside grey.
    const HalfWidth w = default_outline();
    const int h = 800, wd = static_cast<int>(h * VenationParams{}.aspect) + 20;
    std::vector<float> blade(static_cast<std::size_t>(h * wd));
    for (int i = 0; i < h; ++i) {
        for (int j = 0; j < wd; ++j) {
            const Vec2 p(((j + 0.5) - wd / 2.0) / h, 1.0 - (i + 0.5) / h);
            blade[static_cast<std::size_t>(i * wd + j)] =
                std::fabs(p.x()) <= w(p.y()) ? value_at(m, w, p) : 0.08f;
        }
    }
    anthesis::testing::write_pgm(base + "-blade.pgm", wd, h, blade);
}
