#include "anthesis/bud_nesting.hpp"
#include "anthesis/florets.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/solid_mesh.hpp"
#include "anthesis/stamens.hpp"
#include "anthesis/stem.hpp"
#include "io/preset.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

// A named namespace: this file shares a unity file with tests/phyllotaxis.cpp and others.
namespace organs_test {

using anthesis::Floret;
using anthesis::FloretParams;
using anthesis::FloretStage;
using anthesis::Flower;
using anthesis::Parameters;
using anthesis::SolidMesh;
using anthesis::StemParams;
using anthesis::Vec3;

constexpr double kTurn = 6.283185307179586;

// The wave as MODEL.md §19.1 states it, written out again.
double opens_at(const FloretParams& p, int k, int n) {
    return p.start + (1.0 - std::sqrt(static_cast<double>(k) / n)) * p.duration;
}

// A flower of the default parameters at time t, grown kinematically (no physics: the seeds
// and the petals' bases are what the organs are built from, and they are the same).
Flower grown_at(const Parameters& params, double time) {
    return anthesis::grow_kinematic(params, anthesis::make_growth(params), time);
}

// Every normal unit, every coordinate finite, every triangle's indices in range, and each
// triangle (with any area) facing the way its vertices' normals do on the whole.
void check_mesh(const SolidMesh& mesh) {
    REQUIRE(mesh.normals.size() == mesh.vertices.size());
    REQUIRE((mesh.part.empty() || mesh.part.size() == mesh.vertices.size()));
    for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
        INFO("vertex " << k);
        REQUIRE(mesh.vertices[k].allFinite());
        REQUIRE(mesh.normals[k].allFinite());
        REQUIRE(std::fabs(mesh.normals[k].norm() - 1.0) < 1e-9);
    }
    int facing_away = 0;
    for (const auto& t : mesh.triangles) {
        for (const std::uint32_t v : t) {
            REQUIRE(v < mesh.vertices.size());
        }
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        const Vec3 face = (b - a).cross(c - a);
        if (face.norm() < 1e-12) {
            continue;
        }
        const Vec3 normals = mesh.normals[t[0]] + mesh.normals[t[1]] + mesh.normals[t[2]];
        if (face.dot(normals) <= 0.0) {
            ++facing_away;
        }
    }
    CHECK(facing_away == 0);
}

// Every edge of the mesh is shared by exactly two triangles, met in opposite directions:
// a closed surface, consistently wound.
bool closed(const SolidMesh& mesh) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (const auto& t : mesh.triangles) {
        for (int e = 0; e < 3; ++e) {
            edges.emplace_back(t[static_cast<std::size_t>(e)],
                               t[static_cast<std::size_t>((e + 1) % 3)]);
        }
    }
    // Vertices at one place (a seam's duplicates) count as one.
    auto key = [&](std::uint32_t v) {
        for (std::uint32_t w = 0; w < v; ++w) {
            if ((mesh.vertices[w] - mesh.vertices[v]).norm() < 1e-12) {
                return w;
            }
        }
        return v;
    };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed;
    for (const auto& [a, b] : edges) {
        keyed.emplace_back(key(a), key(b));
    }
    std::sort(keyed.begin(), keyed.end());
    for (const auto& [a, b] : keyed) {
        if (a == b) {
            continue;  // collapsed at a pole
        }
        const auto forward = std::equal_range(keyed.begin(), keyed.end(), std::pair{a, b});
        const auto back = std::equal_range(keyed.begin(), keyed.end(), std::pair{b, a});
        if (forward.second - forward.first != back.second - back.first) {
            return false;
        }
    }
    return true;
}

double radial(const Vec3& p) {
    return std::hypot(p.x(), p.y());
}

}  // namespace organs_test

using namespace organs_test;

TEST_CASE("organs: the floret wave matches its formula, counted floret by floret", "[organs]") {
    FloretParams p;  // start 4, duration 6, open for 3
    const int n = 150;
    for (const double t : {0.0, 3.99, 4.0, 5.0, 6.5, 8.0, 9.9, 10.0, 12.0, 12.99, 13.0, 20.0}) {
        INFO("t = " << t);
        int buds = 0, open = 0, spent = 0, want_buds = 0, want_open = 0, want_spent = 0;
        double outermost_bud = -1.0, innermost_other = 2.0;
        for (int k = 1; k <= n; ++k) {
            const double rho = std::sqrt(static_cast<double>(k) / n);
            const double at = opens_at(p, k, n);
            want_buds += t < at;
            want_open += at <= t && t < at + p.open_time;
            want_spent += t >= at + p.open_time;
            const FloretStage stage = anthesis::floret_stage(p, rho, t);
            const double o = anthesis::floret_openness(p, rho, t);
            CHECK(o >= 0.0);
            CHECK(o <= 2.0);
            // The openness says the stage.
            CHECK((stage == FloretStage::Bud) == (o < 0.5));
            CHECK((stage == FloretStage::Spent) == (o >= 1.5));
            buds += stage == FloretStage::Bud;
            open += stage == FloretStage::Open;
            spent += stage == FloretStage::Spent;
            if (stage == FloretStage::Bud) {
                outermost_bud = std::max(outermost_bud, rho);
            } else {
                innermost_other = std::min(innermost_other, rho);
            }
        }
        CHECK(buds == want_buds);
        CHECK(open == want_open);
        CHECK(spent == want_spent);
        // The buds are the innermost florets: the front moves inwards.
        CHECK(outermost_bud < innermost_other);
    }
    // Before the start all are buds; long after, all spent; at the start the rim opens.
    for (int k = 1; k <= n; ++k) {
        const double rho = std::sqrt(static_cast<double>(k) / n);
        CHECK(anthesis::floret_stage(p, rho, 3.999) == FloretStage::Bud);
        CHECK(anthesis::floret_stage(p, rho, 100.0) == FloretStage::Spent);
    }
    CHECK(anthesis::floret_stage(p, 1.0, 4.0) == FloretStage::Open);
}

TEST_CASE("organs: floret openness is smooth and goes 0, 1, 2 through the stages", "[organs]") {
    FloretParams p;
    p.start = 1.0;
    p.duration = 0.0;  // every floret at once
    p.open_time = 2.0;
    CHECK(anthesis::floret_openness(p, 0.3, 0.0) == 0.0);
    CHECK(anthesis::floret_openness(p, 0.3, 1.0) == 0.5);  // the moment it opens
    CHECK(anthesis::floret_openness(p, 0.3, 2.0) == 1.0);  // open
    CHECK(anthesis::floret_openness(p, 0.3, 3.0) == 1.5);  // the moment it is spent
    CHECK(anthesis::floret_openness(p, 0.3, 9.0) == 2.0);
    // No jumps: sampled finely, each step is small (the steepest part of a transition,
    // 1.5 per transition time, times the step).
    double last = 0.0;
    const double dt = 1e-3, w = anthesis::kFloretTransition * p.open_time;
    for (double t = 0.0; t < 5.0; t += dt) {
        const double o = anthesis::floret_openness(p, 0.3, t);
        CHECK(o >= last);
        CHECK(o - last <= 1.5 * dt / w + 1e-9);
        last = o;
    }
}

TEST_CASE("organs: florets stand on the seeds, upright on a flat head, tilted out on a cone",
          "[organs]") {
    Parameters params;
    params.centre[anthesis::CentreChannel::ConeHeight] = {0.0, 0.0, 1.0};  // flat
    Flower flat = grown_at(params, 12.0);
    const std::vector<Floret> f = anthesis::florets_of(flat, params.centre.florets);
    REQUIRE(f.size() == flat.seeds.size());
    const double n = static_cast<double>(flat.seeds.size());
    const double spacing = radial(flat.seeds.back().position) / std::sqrt(n);
    // A hexagon's circumradius for the spiral's area πD² a seed, √(2π/(3√3))·D: the least
    // radius; the cells' corners lie a little farther, up to about 1.5·D about the centre.
    const double hexagon = spacing * std::sqrt(kTurn / (3.0 * std::sqrt(3.0)));
    std::vector<double> radii;
    for (std::size_t i = 0; i < f.size(); ++i) {
        const double k = static_cast<double>(i + 1);
        CHECK(f[i].position == flat.seeds[i].position);
        CHECK(f[i].axis == Vec3::UnitZ());
        CHECK(f[i].radius >= hexagon * (1.0 - 1e-12));
        CHECK(f[i].radius <= 1.65 * spacing);
        CHECK(f[i].openness ==
              anthesis::floret_openness(params.centre.florets, std::sqrt(k / n), 12.0));
        radii.push_back(f[i].radius);
    }
    std::sort(radii.begin(), radii.end());
    CHECK(radii[radii.size() / 2] > 1.05 * hexagon);
    CHECK(radii[radii.size() / 2] < 1.25 * hexagon);
    // Each floret reaches past every point nearer its seed than any other (its cell), to
    // half a spacing inside the outermost seed: sampled.
    const double cut = spacing * (std::sqrt(n) - 0.5);
    for (int i = -60; i <= 60; ++i) {
        for (int j = -60; j <= 60; ++j) {
            const Vec3 x(cut * i / 60.0, cut * j / 60.0, 0.0);
            if (radial(x) > cut) {
                continue;
            }
            std::size_t nearest = 0;
            for (std::size_t k = 1; k < f.size(); ++k) {
                if (radial(x - f[k].position) < radial(x - f[nearest].position)) {
                    nearest = k;
                }
            }
            CHECK(radial(x - f[nearest].position) <= f[nearest].radius / anthesis::kFloretOverlap);
        }
    }

    params = Parameters{};  // the default head is a low cone
    params.centre[anthesis::CentreChannel::ConeHeight] = {0.01, 0.01, 1.0};
    const Flower cone = grown_at(params, 12.0);
    const std::vector<Floret> g = anthesis::florets_of(cone, params.centre.florets);
    REQUIRE(g.size() == cone.seeds.size());
    for (std::size_t i = 1; i < g.size(); ++i) {
        INFO("floret " << i + 1);
        const Vec3 out = Vec3(g[i].position.x(), g[i].position.y(), 0.0).normalized();
        CHECK(std::fabs(g[i].axis.norm() - 1.0) < 1e-12);
        CHECK(g[i].axis.z() > 0.0);
        CHECK(g[i].axis.dot(out) > 0.0);  // tilted outwards
        CHECK(std::fabs(g[i].axis.dot(out.cross(Vec3::UnitZ()))) < 1e-12);
        // Normal to the cone z(r) = h·(N + 1 − r²/D²): its slope −2hr/D².
        const double d = radial(cone.seeds.back().position) / std::sqrt(n);
        const double slope = 2.0 * 0.01 * radial(g[i].position) / (d * d);
        CHECK(g[i].axis.dot(out) / g[i].axis.z() == Approx(slope).epsilon(1e-9));
        // Farther out, steeper.
        if (radial(g[i].position) > radial(g[i - 1].position)) {
            CHECK(g[i].axis.z() < g[i - 1].axis.z());
        }
    }
}

// A head as seeds_at grows it is the same spiral at every frame, scaled by its spacing:
// its radii are worked out once per seed count and scaled; any other arrangement of seeds
// has its own cells worked out.
TEST_CASE("organs: the floret radii scale with the head, and other heads get their own",
          "[organs]") {
    Parameters params;
    params.centre.seeds = 300;
    const Flower early = grown_at(params, 4.0), late = grown_at(params, 12.0);
    auto spacing = [](const Flower& f) {
        return radial(f.seeds.back().position) / std::sqrt(static_cast<double>(f.seeds.size()));
    };
    auto direct = [&](const Flower& f) {  // the cells worked out from these seeds
        std::vector<anthesis::detail::Point2> xy;
        for (const anthesis::Seed& s : f.seeds) {
            xy.emplace_back(s.position.x() / spacing(f), s.position.y() / spacing(f));
        }
        std::vector<double> r = anthesis::detail::unit_floret_radii(xy);
        for (double& x : r) {
            x *= spacing(f);
        }
        return r;
    };
    REQUIRE(spacing(late) > 1.2 * spacing(early));
    const std::vector<double> a = anthesis::floret_flat_radii(early);
    const std::vector<double> b = anthesis::floret_flat_radii(late);
    const std::vector<double> da = direct(early), db = direct(late);
    REQUIRE(a.size() == 300);
    for (std::size_t i = 0; i < a.size(); ++i) {
        CHECK(a[i] == Approx(da[i]).epsilon(1e-9));
        CHECK(b[i] == Approx(db[i]).epsilon(1e-9));
        CHECK(b[i] / a[i] == Approx(spacing(late) / spacing(early)).epsilon(1e-9));
    }
    // Seed 100 moved a third of a spacing: not the spiral, so its cells are its own.
    Flower moved = late;
    moved.seeds[99].position.x() += spacing(late) / 3.0;
    const std::vector<double> c = anthesis::floret_flat_radii(moved);
    const std::vector<double> dc = direct(moved);
    int changed = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        CHECK(c[i] == Approx(dc[i]).epsilon(1e-9));
        changed += std::fabs(c[i] - b[i]) > 1e-6 * b[i] ? 1 : 0;
    }
    CHECK(changed >= 3);  // the moved seed and its neighbours
    CHECK(std::fabs(c[99] - b[99]) > 0.01 * b[99]);
}

TEST_CASE("organs: seen from above, the florets' mouths cover the disc", "[organs]") {
    for (const double cone : {0.0, 0.002, 0.008}) {
        for (const int seeds : {2, 5, 13, 20, 34, 40, 150, 800}) {
            INFO("cone " << cone << ", " << seeds << " seeds");
            Parameters params;
            params.centre.seeds = seeds;
            params.centre[anthesis::CentreChannel::ConeHeight] = {cone, cone, 1.0};
            const Flower flower = grown_at(params, 12.0);
            const std::vector<Floret> florets = anthesis::florets_of(flower, params.centre.florets);
            const double rim = radial(flower.seeds.back().position);
            // Each mouth, the circle of the floret's radius about its axis at its top,
            // seen from above: an ellipse, its short axis radial.
            auto covered = [&](double x, double y) {
                for (const Floret& f : florets) {
                    const Vec3 centre = f.position + f.radius * f.axis;
                    const double dx = x - centre.x(), dy = y - centre.y();
                    const double tilt = std::hypot(f.axis.x(), f.axis.y());
                    double along = 0.0, across = std::hypot(dx, dy);
                    if (tilt > 0.0) {
                        along = (dx * f.axis.x() + dy * f.axis.y()) / tilt;
                        across = (-dx * f.axis.y() + dy * f.axis.x()) / tilt;
                    }
                    const double a = along / (f.radius * f.axis.z()), b = across / f.radius;
                    if (a * a + b * b <= 1.0) {
                        return true;
                    }
                }
                return false;
            };
            int gaps = 0, samples = 0;
            const int steps = 120;
            for (int i = -steps; i <= steps; ++i) {
                for (int j = -steps; j <= steps; ++j) {
                    const double x = 0.9 * rim * i / steps, y = 0.9 * rim * j / steps;
                    if (std::hypot(x, y) >= 0.9 * rim) {
                        continue;
                    }
                    ++samples;
                    gaps += covered(x, y) ? 0 : 1;
                }
            }
            CHECK(samples > 40000);
            CHECK(gaps == 0);
        }
    }
}

TEST_CASE("organs: the floret mesh at each detail and stage", "[organs]") {
    for (int detail = 0; detail <= 3; ++detail) {
        INFO("detail " << detail);
        const SolidMesh finer = anthesis::floret_mesh(1.0, detail == 0 ? 0 : detail - 1);
        for (const double o : {0.0, 0.3, 0.5, 0.8, 1.0, 1.3, 1.5, 1.8, 2.0}) {
            INFO("openness " << o);
            const SolidMesh m = anthesis::floret_mesh(o, detail);
            check_mesh(m);
            CHECK(m.triangles.size() <= 150);
            // (Level 3, five sides, loses five more at the bud's closed tip.)
            CHECK(m.triangles.size() >= (detail == 3 ? 25u : 30u));
            // Parts: the tube and lobes, and some pollen.
            REQUIRE(m.part.size() == m.vertices.size());
            CHECK(std::count(m.part.begin(), m.part.end(), anthesis::kFloretPollen) >= 6);
            CHECK(std::count(m.part.begin(), m.part.end(), anthesis::kFloretBody) >= 20);
            for (const std::uint8_t part : m.part) {
                CHECK((part == anthesis::kFloretBody || part == anthesis::kFloretPollen));
            }
        }
        const SolidMesh open = anthesis::floret_mesh(1.0, detail);
        if (detail == 0) {
            CHECK(open.triangles.size() >= 60);
        } else {
            CHECK(open.triangles.size() < finer.triangles.size());
        }
    }
    auto reach = [](const SolidMesh& m) {
        double r = 0.0;
        for (const Vec3& v : m.vertices) {
            r = std::max(r, radial(v));
        }
        return r;
    };
    auto height = [](const SolidMesh& m) {
        double z = 0.0;
        for (const Vec3& v : m.vertices) {
            z = std::max(z, v.z());
        }
        return z;
    };
    for (int detail = 0; detail <= 3; ++detail) {
        INFO("detail " << detail);
        // Open (from 0.8): the lobes' tips at radius 1 (at level 3, five sides, the pentagon
        // about that circle).
        for (const double o : {0.8, 1.0, 1.2}) {
            CHECK(reach(anthesis::floret_mesh(o, detail)) ==
                  Approx(detail == 3 ? 1.0 / std::cos(anthesis::kPi / 5.0) : 1.0).epsilon(1e-9));
        }
        // The bud is closed: nothing beyond the tube, and its top a point on the axis.
        const SolidMesh bud = anthesis::floret_mesh(0.0, detail);
        CHECK(reach(bud) < 0.6);
        for (std::size_t k = 0; k < bud.vertices.size(); ++k) {
            if (bud.vertices[k].z() > height(bud) - 1e-9) {
                CHECK(radial(bud.vertices[k]) < 1e-9);
            }
        }
        // Spent: lower than open, and shrunk.
        const SolidMesh spent = anthesis::floret_mesh(2.0, detail);
        CHECK(height(spent) < height(anthesis::floret_mesh(1.0, detail)) - 0.1);
        CHECK(reach(spent) < 0.9);
        // The pollen stands above the open lobes, hidden in the bud.
        double pollen_top = 0.0, body_top = 0.0;
        const SolidMesh open = anthesis::floret_mesh(1.0, detail);
        for (std::size_t k = 0; k < open.vertices.size(); ++k) {
            (open.part[k] == anthesis::kFloretPollen ? pollen_top : body_top) =
                std::max(open.part[k] == anthesis::kFloretPollen ? pollen_top : body_top,
                         open.vertices[k].z());
        }
        CHECK(pollen_top > body_top);
        pollen_top = body_top = 0.0;
        for (std::size_t k = 0; k < bud.vertices.size(); ++k) {
            (bud.part[k] == anthesis::kFloretPollen ? pollen_top : body_top) =
                std::max(bud.part[k] == anthesis::kFloretPollen ? pollen_top : body_top,
                         bud.vertices[k].z());
        }
        CHECK(pollen_top < body_top);
    }
    // Deterministic, and out-of-range arguments clamped.
    const SolidMesh a = anthesis::floret_mesh(0.7, 0), b = anthesis::floret_mesh(0.7, 0);
    CHECK(a.vertices == b.vertices);
    CHECK(a.triangles == b.triangles);
    CHECK(anthesis::floret_mesh(-1.0, -3).vertices == anthesis::floret_mesh(0.0, 0).vertices);
    CHECK(anthesis::floret_mesh(5.0, 9).vertices ==
          anthesis::floret_mesh(2.0, anthesis::kFloretCapDetail).vertices);
}

// The cap a floret a pixel or two across is drawn as: one triangle facing up about the
// circle of the floret's widest ring, half way up to the floret's top, all of it the pollen's
// share.
TEST_CASE("organs: the floret cap spans the floret's width and height", "[organs]") {
    for (const double o : {0.0, 0.5, 1.0, 1.5, 2.0}) {
        INFO("openness " << o);
        const SolidMesh cap = anthesis::floret_mesh(o, anthesis::kFloretCapDetail);
        const SolidMesh two = anthesis::floret_mesh(o, 2);  // its lobes' tips on the circle
        check_mesh(cap);
        REQUIRE(cap.vertices.size() == 3);
        REQUIRE(cap.triangles.size() == 1);
        double top = 0.0, widest = 0.0, widest_z = 0.0;
        for (const Vec3& v : two.vertices) {
            top = std::max(top, v.z());
            if (radial(v) > widest) {
                widest = radial(v);
                widest_z = v.z();
            }
        }
        for (std::size_t k = 0; k < 3; ++k) {
            CHECK(cap.part[k] == anthesis::kFloretPollen);
            CHECK(cap.normals[k] == Vec3::UnitZ());
            CHECK(radial(cap.vertices[k]) == Approx(2.0 * widest).epsilon(1e-9));
            CHECK(cap.vertices[k].z() == Approx(0.5 * (top + widest_z)).epsilon(1e-9));
        }
        // Its inscribed circle is the ring's: the distance from the centre to each side.
        const auto& t = cap.triangles[0];
        for (int e = 0; e < 3; ++e) {
            const Vec3 a = cap.vertices[t[e]], b = cap.vertices[t[(e + 1) % 3]];
            const Vec3 d = (b - a).normalized();
            const Vec3 foot = a - a.dot(d) * d;  // the nearest point of the side's line to the axis
            CHECK(radial(foot) == Approx(widest).epsilon(1e-9));
        }
        const Vec3 n = (cap.vertices[t[1]] - cap.vertices[t[0]])
                           .cross(cap.vertices[t[2]] - cap.vertices[t[0]]);
        CHECK(n.z() > 0.0);  // facing up
        // The pollen's share: its column's of the disc (the shader gives the bud none).
        const double share = anthesis::floret_cap_pollen(o);
        CHECK(share >= 0.0);
        CHECK(share < 0.1);
    }
    const double open = anthesis::floret_cap_pollen(1.0);
    CHECK(open == Approx(anthesis::floret_pose(1.0).pollen_radius *
                         anthesis::floret_pose(1.0).pollen_radius)
                      .epsilon(1e-9));  // the lobes' tips at radius 1
}

TEST_CASE("organs: the floret basis turns +z onto the axis", "[organs]") {
    for (const Vec3& axis : {Vec3(0, 0, 1), Vec3(0.3, -0.2, 0.9).normalized(), Vec3(1, 0, 0),
                             Vec3(-0.95, 0.1, 0.2).normalized()}) {
        const Eigen::Matrix3d m = anthesis::floret_basis(axis);
        CHECK((m.col(2) - axis).norm() < 1e-12);
        CHECK((m.transpose() * m - Eigen::Matrix3d::Identity()).norm() < 1e-12);
        CHECK(m.determinant() == Approx(1.0));
    }
}

TEST_CASE("organs: the stem grows on its channel, leans by its bend and meets the head upright",
          "[organs]") {
    const Parameters params;
    const StemParams& stem = params.stem;
    for (const double t : {0.0, 1.0, 3.0, 12.0}) {
        INFO("t = " << t);
        const Flower flower = grown_at(params, t);
        const anthesis::StemCurve c = anthesis::stem_curve(flower, stem, t, params.seed);
        const double length =
            anthesis::GrowthFunction(stem.length.initial, stem.length.final_value, stem.length.rate)
                .at(t)
                .value;
        CHECK(c.length == Approx(length).epsilon(1e-12));
        // Its arc length, measured.
        double measured = 0.0;
        for (int i = 0; i < 2000; ++i) {
            measured +=
                (c.point(c.length * (i + 1) / 2000.0) - c.point(c.length * i / 2000.0)).norm();
        }
        CHECK(measured == Approx(length).epsilon(1e-6));
        // The top on the axis under the head, just under the seeds, going up vertically.
        CHECK(radial(c.top) == 0.0);
        CHECK(c.top.z() < 0.0);
        CHECK(c.top.z() > -radial(flower.seeds.back().position) - 0.5);
        CHECK((c.up(0.0) - Vec3::UnitZ()).norm() < 1e-12);
        const Vec3 just_below = c.point(1e-4);
        CHECK(radial(just_below - c.top) < 1e-6);
        // The foot below, leaning bend_deg from the vertical, the chord as an arc turning
        // by twice that gives it: L·(1 − cos 2β)/(2β) across, L·sin 2β/(2β) down.
        const Vec3 chord = c.foot() - c.top;
        const double beta = stem.bend_deg * anthesis::kPi / 180.0;
        CHECK(std::atan2(radial(chord), -chord.z()) == Approx(beta).epsilon(1e-9));
        CHECK(radial(chord) == Approx(length * (1.0 - std::cos(2 * beta)) / (2 * beta)));
        CHECK(-chord.z() == Approx(length * std::sin(2 * beta) / (2 * beta)));
        CHECK(Vec3(chord.x(), chord.y(), 0.0).normalized().dot(c.lean) == Approx(1.0));
        // Its mesh: closed, finite, its top ring at the top.
        const SolidMesh m = anthesis::stem_mesh(flower, stem, t, params.seed, 24, 10);
        check_mesh(m);
        CHECK(closed(m));
        CHECK(m.triangles.size() == std::size_t{2 * 24 * 10 + 2 * 10});
    }
    // The lean comes from the seed, the same for the same seed.
    const Flower flower = grown_at(params, 12.0);
    CHECK(anthesis::stem_lean(1) == anthesis::stem_lean(1));
    CHECK((anthesis::stem_lean(1) - anthesis::stem_lean(2)).norm() > 1e-3);
    CHECK(std::fabs(anthesis::stem_lean(7).norm() - 1.0) < 1e-12);
    CHECK(anthesis::stem_lean(7).z() == 0.0);
    CHECK(anthesis::stem_mesh(flower, stem, 12.0, 5, 16, 8).vertices ==
          anthesis::stem_mesh(flower, stem, 12.0, 5, 16, 8).vertices);
    // No bend: straight down; a right angle: the foot level with the top.
    StemParams straight = stem;
    straight.bend_deg = 0.0;
    const anthesis::StemCurve s = anthesis::stem_curve(flower, straight, 12.0, 1);
    CHECK(radial(s.foot() - s.top) < 1e-12);
    CHECK(s.top.z() - s.foot().z() == Approx(s.length));
    straight.bend_deg = 90.0;
    const anthesis::StemCurve r = anthesis::stem_curve(flower, straight, 12.0, 1);
    CHECK(std::fabs(r.foot().z() - r.top.z()) < 1e-9 * r.length);
    check_mesh(anthesis::stem_mesh(flower, straight, 12.0, 1, 12, 8));
    // The radius grows with the length, to `radius`, and flares at the top.
    CHECK(anthesis::stem_radius(stem, 0.0) < anthesis::stem_radius(stem, 3.0));
    CHECK(anthesis::stem_radius(stem, 3.0) < anthesis::stem_radius(stem, 12.0));
    CHECK(anthesis::stem_radius(stem, 100.0) == Approx(stem.radius));
    CHECK(anthesis::stem_radius(stem, 0.0) == Approx(stem.radius * (0.5 + 0.5 * 2.0 / 8.0)));
    const SolidMesh m = anthesis::stem_mesh(flower, stem, 12.0, params.seed, 40, 12);
    const anthesis::StemCurve c = anthesis::stem_curve(flower, stem, 12.0, params.seed);
    const double grown = anthesis::stem_radius(stem, 12.0);
    for (int j = 0; j < 12; ++j) {
        CHECK((m.vertices[static_cast<std::size_t>(j)] - c.foot()).norm() ==
              Approx(grown).epsilon(1e-9));
        CHECK((m.vertices[static_cast<std::size_t>(40 * 12 + j)] - c.top).norm() ==
              Approx(anthesis::kStemFlare * grown).epsilon(1e-9));
    }
    // A stem of no length is still drawable.
    StemParams none = stem;
    none.length = {0.0, 0.0, 0.0};
    check_mesh(anthesis::stem_mesh(flower, none, 1.0, 1, 4, 6));
}

TEST_CASE("organs: the receptacle closes the head's underside and grows with it", "[organs]") {
    const Parameters params;
    const Flower bud = grown_at(params, 0.0), open = grown_at(params, 12.0);
    double last_rim = 0.0;
    for (const Flower* f : {&bud, &open}) {
        const double neck = anthesis::kStemFlare * anthesis::stem_radius(params.stem, f->time);
        const anthesis::ReceptacleShape shape = anthesis::receptacle_shape(*f, neck);
        double reach = 0.0;  // the farthest any seed reaches from the axis
        for (const anthesis::Seed& seed : f->seeds) {
            reach = std::max(reach, radial(seed.position) + seed.radius);
        }
        CHECK(shape.rim_radius >= reach);
        CHECK(shape.rim_radius > radial(f->seeds.back().position));
        // The petals' bases stand on it.
        for (const auto& petal : f->petals) {
            CHECK(radial(petal.patch(0, 0)) <= shape.rim_radius + 1e-12);
        }
        const SolidMesh m = anthesis::receptacle_mesh(*f, params.stem, f->time, 8, 24);
        check_mesh(m);
        CHECK(closed(m));
        double mesh_rim = 0.0, top = -1e9, bottom = 1e9;
        for (const Vec3& v : m.vertices) {
            mesh_rim = std::max(mesh_rim, radial(v));
            top = std::max(top, v.z());
            bottom = std::min(bottom, v.z());
        }
        CHECK(mesh_rim >= reach);
        CHECK(mesh_rim > last_rim);  // grown
        last_rim = mesh_rim;
        // Under the seeds: no part of it above a seed's centre where the seed stands.
        for (const anthesis::Seed& s : f->seeds) {
            CHECK(shape.top(radial(s.position)) < s.position.z());
        }
        // The stem's top is the receptacle's neck.
        const anthesis::StemCurve c = anthesis::stem_curve(*f, params.stem, f->time, params.seed);
        CHECK(c.top.z() == Approx(bottom).margin(1e-12));
        CHECK(top <= f->seeds.front().position.z());
    }
    // With no seeds, a small knob under the petals' bases.
    Parameters bare;
    bare.centre.seeds = 0;
    const Flower knob = grown_at(bare, 12.0);
    REQUIRE(knob.seeds.empty());
    const SolidMesh m = anthesis::receptacle_mesh(knob, bare.stem, 12.0, 6, 16);
    check_mesh(m);
    CHECK(closed(m));
    for (const Vec3& v : m.vertices) {
        CHECK(v.z() <= 1e-12);
        CHECK(radial(v) < 2.0);
    }
    // And the same every time.
    CHECK(anthesis::receptacle_mesh(open, params.stem, 12.0, 8, 24).vertices ==
          anthesis::receptacle_mesh(open, params.stem, 12.0, 8, 24).vertices);
}

// The receptacle's top under the disc's florets, and on under the petals' bases, is its
// floor (kReceptacleFloor), drawn in the florets' shade; the rest, and all of a head with no
// seeds, is its green.
TEST_CASE("organs: the receptacle's floor is its top out to the seeds or the petals' bases",
          "[organs]") {
    Parameters params;
    for (const double t : {0.0, 12.0}) {
        INFO("t " << t);
        const Flower f = grown_at(params, t);
        const SolidMesh m = anthesis::receptacle_mesh(f, params.stem, t, 8, 24);
        REQUIRE(m.part.size() == m.vertices.size());
        const anthesis::ReceptacleShape shape = anthesis::receptacle_shape(
            f, anthesis::kStemFlare * anthesis::stem_radius(params.stem, t));
        // The floor's edge: the outermost seed, or the petals' bases beyond it.
        double ring = 0.0;
        for (const auto& petal : f.petals) {
            for (int j = 0; j < 4; ++j) {
                ring = std::max(ring, radial(petal.patch(0, j)));
            }
        }
        const double outer = std::max(radial(f.seeds.back().position), ring);
        CHECK(shape.floor == Approx(std::min(outer, shape.rim_radius)).epsilon(1e-12));
        int floor = 0, at_outer = 0;
        for (std::size_t k = 0; k < m.vertices.size(); ++k) {
            const Vec3& v = m.vertices[k];
            if (m.part[k] == anthesis::kReceptacleFloor) {
                ++floor;
                CHECK(radial(v) <= shape.floor * (1.0 + 1e-9));
                // On the top (its outermost ring at the rim's height).
                const bool rim = std::fabs(radial(v) - shape.rim_radius) < 1e-9;
                CHECK(v.z() == Approx(rim ? shape.rim_z : shape.top(radial(v))).margin(1e-9));
                at_outer += std::fabs(radial(v) - shape.floor) < 1e-9 * shape.floor ? 1 : 0;
            } else {
                CHECK(m.part[k] == 0);
                // Inside the floor's edge only the cup and the neck (below the top).
                if (radial(v) < shape.floor * (1.0 - 1e-9)) {
                    CHECK(v.z() < shape.top(radial(v)) - 1e-9);
                }
            }
        }
        CHECK(at_outer == 24);  // a ring at the floor's edge
        CHECK(floor > 24 * 3);
        // Split by part, the two halves hold every triangle once.
        const SolidMesh in = anthesis::triangles_of_part(m, anthesis::kReceptacleFloor);
        const SolidMesh out = anthesis::triangles_of_part(m, anthesis::kReceptacleFloor, false);
        CHECK(in.triangles.size() + out.triangles.size() == m.triangles.size());
        CHECK(in.triangles.size() >= 24 * 5);
        CHECK(in.vertices == m.vertices);
    }
    params.centre.seeds = 0;  // no head: no floor
    const Flower knob = grown_at(params, 12.0);
    const SolidMesh m = anthesis::receptacle_mesh(knob, params.stem, 12.0, 6, 16);
    CHECK(std::count(m.part.begin(), m.part.end(), anthesis::kReceptacleFloor) == 0);
    CHECK(anthesis::triangles_of_part(m, anthesis::kReceptacleFloor).triangles.empty());
}

TEST_CASE("organs: a rayed head's receptacle reaches under the rays' bases, below them",
          "[organs]") {
    // The skirt (stem.hpp kSkirt) of a head of 13 rays or more: out to 1.3 times the disc's
    // rim, falling away beyond the outermost seed, and under every ray, the drooping
    // rudbeckia's too, bud to open.
    for (const char* name : {"sunflower", "rudbeckia", "daisy-13"}) {
        const Parameters params =
            anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/" + name + ".json");
        for (double t : {0.0, 4.0, 12.0}) {
            INFO(name << " at " << t << " s");
            const Flower f = grown_at(params, t);
            const double neck = anthesis::kStemFlare * anthesis::stem_radius(params.stem, t);
            const anthesis::ReceptacleShape shape = anthesis::receptacle_shape(f, neck);
            double reach = 0.0;
            for (const anthesis::Seed& seed : f.seeds) {
                reach = std::max(reach, radial(seed.position) + seed.radius);
            }
            CHECK(shape.rim_radius >= anthesis::kSkirt * reach - 1e-12);
            CHECK(shape.fall >= anthesis::kSkirtFall);
            CHECK(shape.top(shape.rim_radius) < shape.top(shape.shoulder));
            // Every point of every ray over the skirt lies above its top.
            int over = 0;
            for (const auto& petal : f.petals) {
                if (petal.whorl != 0) {
                    continue;
                }
                for (int i = 0; i <= 16; ++i) {
                    for (int j = 0; j <= 8; ++j) {
                        const Vec3 q = petal.patch.evaluate(i / 16.0, j / 8.0);
                        const double r = radial(q);
                        if (r > shape.shoulder && r < shape.rim_radius) {
                            ++over;
                            CHECK(q.z() > shape.top(r));
                        }
                    }
                }
            }
            CHECK(over > 0);
        }
    }
    // A flower of few broad petals keeps its rim at the disc: no skirt to show between them.
    const Parameters five;
    const Flower f = grown_at(five, 12.0);
    const anthesis::ReceptacleShape shape = anthesis::receptacle_shape(f, 0.2);
    CHECK(shape.fall == 0.0);
    CHECK(shape.rim_radius < anthesis::kSkirt * shape.head.rim);
}

TEST_CASE("organs: stamens stand in their ring, lean out and lengthen as the flower opens",
          "[organs]") {
    Parameters p;
    p.physics.enabled = false;
    p.centre.seeds = 0;
    p.stamens.enabled = true;
    p.stamens.count = 80;
    const anthesis::FlowerGrowth g = anthesis::make_growth(p);
    const Flower bud = anthesis::grow_kinematic(p, g, 0.0);
    const Flower open = anthesis::grow_kinematic(p, g, (p.animation.frames - 1) * 0.05);
    const double ring = anthesis::petal_ring(open);
    REQUIRE(ring > 0.0);
    auto lean = [](const anthesis::Stamen& s) {
        const Vec3 d = s.tip - s.foot;
        return std::atan2(std::hypot(d.x(), d.y()), d.z());
    };
    const auto at_bud = anthesis::stamens_of(bud, p.stamens, p.seed);
    const auto at_open = anthesis::stamens_of(open, p.stamens, p.seed);
    REQUIRE(at_open.size() == 80);
    double bud_lean = 0.0, open_lean = 0.0, bud_length = 0.0, open_length = 0.0;
    for (std::size_t k = 0; k < at_open.size(); ++k) {
        const anthesis::Stamen& s = at_open[k];
        const double r = std::hypot(s.foot.x(), s.foot.y());
        CHECK(r >= p.stamens.inner * ring - 1e-9);  // in the ring between pistil and petals
        CHECK(r <= p.stamens.outer * ring + 1e-9);
        CHECK(s.foot.z() == 0.0);
        CHECK(s.tip.z() > s.foot.z());  // they rise
        // Leaning outwards: the tip further from the axis than the foot.
        CHECK(std::hypot(s.tip.x(), s.tip.y()) > r);
        bud_lean += lean(at_bud[k]);
        open_lean += lean(s);
        bud_length += (at_bud[k].tip - at_bud[k].foot).norm();
        open_length += (s.tip - s.foot).norm();
    }
    CHECK(open_lean > bud_lean + 0.25 * 80);  // radians, summed: they spread as it opens
    CHECK(open_length > 1.5 * bud_length);
    // The same seed the same stamens; the meshes: an anther and a closed pistil.
    const auto again = anthesis::stamens_of(open, p.stamens, p.seed);
    CHECK(again[7].tip == at_open[7].tip);
    const anthesis::StamenMeshes m = anthesis::stamen_meshes(open, p.stamens, p.seed);
    CHECK(closed(m.anthers));
    CHECK(closed(m.pistil));
    CHECK(m.filaments.triangles.size() == 80u * 4u * 5u * 2u);
    for (const Vec3& n : m.anthers.normals) {
        CHECK(std::abs(n.norm() - 1.0) < 1e-9);
    }
    // Versatile anthers (a lily's): each hinged at its middle across its filament's tip,
    // its long axis square to the filament; else along it, beyond the tip.
    anthesis::StamenParams hinged = p.stamens;
    hinged.versatile = true;
    const anthesis::StamenMeshes v = anthesis::stamen_meshes(open, hinged, p.seed);
    CHECK(closed(v.anthers));
    const std::size_t per = v.anthers.vertices.size() / at_open.size();
    const std::size_t per_along = m.anthers.vertices.size() / at_open.size();
    REQUIRE(per * at_open.size() == v.anthers.vertices.size());
    for (std::size_t k = 0; k < at_open.size(); ++k) {
        INFO("stamen " << k);
        const anthesis::Stamen& s = at_open[k];
        // Each anther's poles are its first and last vertex (add_ellipsoid).
        const Vec3 a = v.anthers.vertices[k * per], b = v.anthers.vertices[k * per + per - 1];
        const Vec3 axis = (b - a).normalized();
        CHECK(std::abs(axis.dot(s.direction)) < 1e-9);  // across the filament
        CHECK((b - a).norm() == Approx(2.0 * hinged.anther).epsilon(1e-9));
        const Vec3 middle = 0.5 * (a + b);
        CHECK((middle - s.tip).norm() == Approx(0.5 * hinged.anther).epsilon(1e-9));
        const Vec3 c = m.anthers.vertices[k * per_along];
        const Vec3 d = m.anthers.vertices[k * per_along + per_along - 1];
        CHECK(std::abs((d - c).normalized().dot(s.direction)) == Approx(1.0).epsilon(1e-9));
    }
    // Off: nothing drawn.
    p.stamens.enabled = false;
    CHECK(anthesis::stamen_meshes(open, p.stamens, p.seed).anthers.triangles.empty());
}
