#include "anthesis/forward_difference.hpp"
#include "anthesis/petal_shape.hpp"
#include "support/assert_near.hpp"
#include "support/patches.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using anthesis::BezierPatch;
using anthesis::Vec3;

namespace {

double angle_between(const Vec3& a, const Vec3& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

TEST_CASE("forward_difference: surface equals direct evaluation at 4, 64 and 512 steps") {
    std::mt19937_64 rng(21);
    for (int steps : {4, 64, 512}) {
        const int patches = steps == 512 ? 4 : 24;
        for (int k = 0; k < patches; ++k) {
            // Far from the origin too: error must scale with the patch, not its position.
            const BezierPatch p = anthesis::testing::random_patch(
                rng, k % 2 == 0 ? Vec3::Zero() : Vec3(2.0, -3.0, 1.5));
            const double diameter = p.diameter();
            const auto samples = anthesis::tessellate_double(p, steps, steps);
            std::vector<float> vbo(anthesis::vertex_count(steps, steps) *
                                   anthesis::kFloatsPerVertex);
            anthesis::tessellate(p, steps, steps, vbo.data());
            double max_double = 0, max_float = 0, max_angle = 0;
            for (int i = 0; i <= steps; ++i) {
                for (int j = 0; j <= steps; ++j) {
                    const double s = static_cast<double>(i) / steps;
                    const double t = static_cast<double>(j) / steps;
                    const std::size_t idx = static_cast<std::size_t>(i) * (steps + 1) + j;
                    const Vec3 direct = p.evaluate(s, t);
                    max_double = std::max(max_double, (samples.positions[idx] - direct).norm());
                    const float* v = vbo.data() + idx * anthesis::kFloatsPerVertex;
                    max_float = std::max(max_float, (Vec3(v[0], v[1], v[2]) - direct).norm());
                    // Normals, away from degenerate spots (where |ds × dt| is tiny).
                    const Vec3 cross = p.derivative_s(s, t).cross(p.derivative_t(s, t));
                    if (cross.norm() > 1e-3 * diameter * diameter) {
                        max_angle = std::max(
                            max_angle, angle_between(samples.normals[idx], cross.normalized()));
                        max_angle =
                            std::max(max_angle, angle_between(Vec3(v[3], v[4], v[5]).cast<double>(),
                                                              cross.normalized()));
                    }
                    REQUIRE(v[6] == Approx(s).margin(1e-7));
                    REQUIRE(v[7] == Approx(t).margin(1e-7));
                }
            }
            INFO("steps " << steps << ", patch " << k << ", diameter " << diameter);
            CHECK(max_double <= 1e-12 * diameter);
            CHECK(max_float <= 2e-6 * diameter);
            CHECK(max_angle <= 1e-5);
        }
    }
}

TEST_CASE("forward_difference: error does not grow with the step count") {
    std::mt19937_64 rng(22);
    const BezierPatch p = anthesis::testing::random_patch(rng, Vec3(5, 5, 5));
    auto max_error = [&](int steps) {
        const auto samples = anthesis::tessellate_double(p, 1, steps);
        double e = 0;
        for (int j = 0; j <= steps; ++j) {
            e = std::max(e, (samples.positions[static_cast<std::size_t>(steps + 1 + j)] -
                             p.evaluate(1.0, static_cast<double>(j) / steps))
                                .norm());
        }
        return e;
    };
    // Restarting the tables every kRestart samples bounds the error by a constant.
    CHECK(max_error(512) <= 64 * std::numeric_limits<double>::epsilon() * 20.0);
}

TEST_CASE("forward_difference: curve equals de Casteljau, tangents its derivative") {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int steps : {1, 3, 64, 512}) {
        std::array<Vec3, 4> c;
        for (Vec3& q : c) {
            q = Vec3(u(rng), u(rng), u(rng));
        }
        std::vector<Vec3> pos, tan;
        anthesis::forward_difference_curve(c, steps, pos, &tan);
        REQUIRE(pos.size() == static_cast<std::size_t>(steps + 1));
        for (int i = 0; i <= steps; ++i) {
            const double t = static_cast<double>(i) / steps;
            anthesis::testing::assert_near(pos[static_cast<std::size_t>(i)],
                                           BezierPatch::de_casteljau_curve(c, t), 1e-13,
                                           "curve point");
            const Vec3 d = 3 * ((1 - t) * (1 - t) * (c[1] - c[0]) +
                                2 * (1 - t) * t * (c[2] - c[1]) + t * t * (c[3] - c[2]));
            anthesis::testing::assert_near(tan[static_cast<std::size_t>(i)], d, 1e-12,
                                           "curve tangent");
        }
    }
}

TEST_CASE("forward_difference: merged base row gives finite unit normals") {
    const BezierPatch p = anthesis::testing::lanceolate_base_patch();
    const auto samples = anthesis::tessellate_double(p, 16, 16);
    for (const Vec3& n : samples.normals) {
        REQUIRE(std::isfinite(n.x()));
        REQUIRE(std::isfinite(n.y()));
        REQUIRE(std::isfinite(n.z()));
        REQUIRE(n.norm() == Approx(1.0).epsilon(1e-9));
    }
    // At the merged base the normal is the limit from inside the patch, the same one the
    // patch itself gives there.
    for (int j = 0; j <= 16; ++j) {
        const double t = j / 16.0;
        CHECK(angle_between(samples.normals[static_cast<std::size_t>(j)], p.normal(0.0, t)) < 1e-9);
        CHECK(angle_between(samples.normals[static_cast<std::size_t>(j)],
                            p.normal(1e-6, std::clamp(t, 1e-6, 1 - 1e-6))) < 1e-4);
    }
}

TEST_CASE("forward_difference: step counts outside 1..512 are refused") {
    const BezierPatch p = anthesis::testing::lanceolate_base_patch();
    CHECK_THROWS_WITH(anthesis::tessellate(p, 0, 4), Catch::Contains("1..512"));
    CHECK_THROWS_AS(anthesis::tessellate(p, 4, 513), std::out_of_range);
    const auto mesh = anthesis::tessellate(p, 1, 1);
    CHECK(mesh.vertex_count() == 4);
    CHECK(mesh.indices.size() == 6);
}

TEST_CASE("forward_difference: triangles wind counter-clockwise about the normal") {
    std::mt19937_64 rng(24);
    const BezierPatch p = anthesis::testing::random_patch(rng);
    const auto mesh = anthesis::tessellate(p, 32, 32);
    int agree = 0, total = 0;
    for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
        auto at = [&](std::uint32_t i) {
            const float* v = mesh.vertices.data() + i * anthesis::kFloatsPerVertex;
            return Vec3(v[0], v[1], v[2]);
        };
        const float* n = mesh.vertices.data() + mesh.indices[k] * anthesis::kFloatsPerVertex + 3;
        const Vec3 a = at(mesh.indices[k]), b = at(mesh.indices[k + 1]),
                   c = at(mesh.indices[k + 2]);
        const Vec3 face = (b - a).cross(c - a);
        if (face.norm() > 1e-9) {
            ++total;
            agree += face.dot(Vec3(n[0], n[1], n[2])) > 0 ? 1 : 0;
        }
    }
    CHECK(agree >= total * 99 / 100);
}

namespace {

// The float VBO of `tessellate` against the scalar double walk it replaces, vertex by vertex.
void check_against_scalar(const BezierPatch& p, int steps_s, int steps_t,
                          void (*path)(const BezierPatch&, int, int, float*), const char* name) {
    const std::size_t floats =
        anthesis::vertex_count(steps_s, steps_t) * anthesis::kFloatsPerVertex;
    std::vector<float> expected(floats), got(floats, std::nanf(""));
    anthesis::detail::tessellate_scalar(p, steps_s, steps_t, expected.data());
    path(p, steps_s, steps_t, got.data());
    const double diameter = p.diameter();
    double max_position = 0, max_normal = 0, max_unit = 0;
    int merged = 0;
    for (std::size_t v = 0; v < floats; v += anthesis::kFloatsPerVertex) {
        const float* e = expected.data() + v;
        const float* g = got.data() + v;
        // s and t are the same floats; positions within a float rounding of the patch size.
        REQUIRE(g[6] == e[6]);
        REQUIRE(g[7] == e[7]);
        const Vec3 pe(e[0], e[1], e[2]), pg(g[0], g[1], g[2]);
        max_position = std::max(max_position, (pg - pe).norm() / (pe.norm() + diameter));
        const Vec3 ne(e[3], e[4], e[5]), ng(g[3], g[4], g[5]);
        REQUIRE(std::isfinite(ng.x()));
        REQUIRE(std::isfinite(ng.y()));
        REQUIRE(std::isfinite(ng.z()));
        max_unit = std::max(max_unit, std::abs(ng.norm() - 1.0));
        // Normals agree wherever the cross product is not close to vanishing; where it
        // vanishes (merged rows) both take the limit normal from the same derivatives.
        const std::size_t index = v / anthesis::kFloatsPerVertex;
        const double s = static_cast<double>(index / (steps_t + 1)) / steps_s;
        const double t = static_cast<double>(index % (steps_t + 1)) / steps_t;
        const double cross = p.derivative_s(s, t).cross(p.derivative_t(s, t)).norm();
        if (cross > 1e-6 * diameter * diameter || cross <= p.degenerate_threshold()) {
            max_normal = std::max(max_normal, (ng - ne).norm());
        }
        merged += cross <= p.degenerate_threshold() ? 1 : 0;
    }
    INFO(name << ": steps " << steps_s << " x " << steps_t << ", diameter " << diameter
              << ", merged vertices " << merged);
    CHECK(max_position <= 4 * std::numeric_limits<float>::epsilon());
    CHECK(max_normal <= 2e-6);
    CHECK(max_unit <= 1e-6);
}

}  // namespace

TEST_CASE("forward_difference: the SIMD paths equal the scalar walk at odd step counts") {
    std::mt19937_64 rng(25);
    std::vector<BezierPatch> patches;
    patches.reserve(8);  // (GCC 12's -Warray-bounds misreads the growth from one patch)
    patches.push_back(anthesis::testing::lanceolate_base_patch());
    BezierPatch tip = anthesis::testing::lanceolate_base_patch();  // merged base and tip
    for (int j = 0; j < 4; ++j) {
        tip(3, j) = Vec3(0.1, 0.2, 3.2);
    }
    patches.push_back(tip);
    BezierPatch column = anthesis::testing::random_patch(rng, Vec3(2.0, -3.0, 1.5));
    for (int i = 0; i < 4; ++i) {
        column(i, 0) = column(0, 0);  // a collapsed column: ∂P/∂s ≡ 0 along t = 0
    }
    patches.push_back(column);
    patches.push_back(anthesis::testing::random_patch(rng));
    patches.push_back(anthesis::testing::random_petal(rng, 40.0));
    BezierPatch tiny_patch = anthesis::testing::random_patch(rng);  // the scalar walk's range
    for (Vec3& q : tiny_patch.p) {
        q *= 1e-4;
    }
    patches.push_back(tiny_patch);

    std::vector<std::pair<void (*)(const BezierPatch&, int, int, float*), const char*>> paths = {
        {[](const BezierPatch& p, int s, int t, float* out) { anthesis::tessellate(p, s, t, out); },
         "tessellate"}};
#if ANTHESIS_FD_AVX2
    if (anthesis::detail::has_avx2_fma()) {
        paths.emplace_back(&anthesis::detail::tessellate_avx2, "avx2");
    }
    if (anthesis::detail::has_avx512()) {
        paths.emplace_back(&anthesis::detail::tessellate_avx512, "avx512");
    }
#endif
    const std::pair<int, int> steps[] = {{1, 1},   {3, 7},   {7, 3},   {9, 9},
                                         {63, 65}, {65, 63}, {16, 16}, {64, 64},
                                         {1, 511}, {511, 2}, {5, 512}, {256, 129}};
    for (const auto& [path, name] : paths) {
        for (const BezierPatch& p : patches) {
            for (const auto& [ss, st] : steps) {
                check_against_scalar(p, ss, st, path, name);
            }
        }
    }
}

TEST_CASE("forward_difference: an outline draws the tip row in to the cut, on the patch") {
    using anthesis::OutlineKind;
    using anthesis::PetalOutline;
    const BezierPatch patch = anthesis::petal_shape(anthesis::PetalShape::Ligulate);
    const int steps = 32;
    const std::size_t count = anthesis::vertex_count(steps, steps);
    // Entire: the forward-differencing walk itself, byte for byte.
    std::vector<float> plain(count * anthesis::kFloatsPerVertex),
        same(count * anthesis::kFloatsPerVertex);
    anthesis::tessellate(patch, steps, steps, plain.data());
    anthesis::tessellate(patch, PetalOutline{}, steps, steps, same.data());
    CHECK(plain == same);
    for (const auto& [kind, name] : anthesis::kOutlineNames) {
        if (kind == OutlineKind::Entire) {
            continue;
        }
        INFO(name);
        const PetalOutline o{kind, 4, anthesis::kOutlineDepthMax};
        std::vector<float> v(count * anthesis::kFloatsPerVertex);
        anthesis::tessellate(patch, o, steps, steps, v.data());
        double deepest = 0.0;
        for (int i = 0; i <= steps; ++i) {
            for (int j = 0; j <= steps; ++j) {
                const float* q = v.data() + (i * (steps + 1) + j) * anthesis::kFloatsPerVertex;
                const double s = q[6], t = q[7];
                // On the patch at its own (s, t), inside the outline, unit normal.
                const Vec3 at = patch.evaluate(s, t);
                CHECK((Vec3(q[0], q[1], q[2]) - at).norm() < 1e-5);
                CHECK(anthesis::inside_outline(o, s - 1e-6, t));  // (stored as float)
                CHECK(std::abs(Vec3(q[3], q[4], q[5]).norm() - 1.0) < 1e-5);
                CHECK(t == Approx(static_cast<double>(j) / steps));
                if (i == steps) {  // the tip row lies on the cut
                    CHECK(s == Approx(1.0 - anthesis::outline_cut(o, t)).margin(1e-6));
                    deepest = std::max(deepest, 1.0 - s);
                } else {  // rows stay in order along s: no fold even at the deepest cut
                    const float* up = q + (steps + 1) * anthesis::kFloatsPerVertex;
                    CHECK(up[6] > q[6]);
                }
                if (i == 0) {
                    CHECK(s == 0.0);  // the base is left where it was
                }
            }
        }
        // The cut reaches its depth somewhere across the tip (a sinus or the notch).
        CHECK(deepest > 0.8 * o.depth);
    }
    // The notch is deepest in the middle and leaves the shoulders whole; teeth alternate.
    const PetalOutline notch{OutlineKind::Notched, 3, 0.2};
    CHECK(anthesis::outline_cut(notch, 0.5) == Approx(0.2));
    CHECK(anthesis::outline_cut(notch, 0.25) == 0.0);
    const PetalOutline teeth{OutlineKind::Toothed, 3, 0.2};
    CHECK(anthesis::outline_cut(teeth, 1.0 / 6.0) == Approx(0.0).margin(1e-12));  // a tooth
    CHECK(anthesis::outline_cut(teeth, 1.0 / 3.0) == Approx(0.2));                // a sinus
    const PetalOutline fringe{OutlineKind::Fringed, 10, 0.2};
    CHECK(anthesis::outline_cut(fringe, 0.05) == Approx(0.0).margin(1e-12));
    CHECK(anthesis::outline_cut(fringe, 0.1) == Approx(0.2));
    for (const auto& [kind, name] : anthesis::kOutlineNames) {
        CHECK(anthesis::outline_from_name(name) == kind);
        CHECK(anthesis::outline_name(kind) == name);
    }
}
