#include "anthesis/petal_physics.hpp"
#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "io/exporters.hpp"
#include "io/preset.hpp"
#include "support/presets.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

using anthesis::Flower;
using anthesis::Parameters;
using anthesis::PetalChannel;
using anthesis::Simulation;
using anthesis::Vec3;
using anthesis::testing::preset;

namespace {

double kinetic_energy(const Simulation& sim, const Flower& f) {
    double e = 0;
    for (const auto& p : f.petals) {
        const auto mass = anthesis::point_masses(sim.parameters(), sim.growth(), p);
        for (std::size_t k = 0; k < 16; ++k) {
            e += 0.5 * mass[k] * p.velocity[k].squaredNorm();
        }
    }
    return e;
}

}  // namespace

TEST_CASE("petal_physics: fig. 6.4, the tips trace the length growth curve") {
    // Length growth force only, no gravity: the tip row's distance from the base follows
    // the length curve (the kinematic target) within 2% of the final length at every frame.
    const Parameters p = preset("fig-6-4");
    REQUIRE(p.physics.enabled);
    REQUIRE(p.physics.gravity.norm() == 0.0);
    Simulation sim(p);
    const double final_length =
        3.45 * p.petal.growth[PetalChannel::Length].final_value;  // bud tip at 3.45 cm
    double worst = 0, grown = 0;
    for (int f = 0; f < sim.frame_count(); ++f) {
        const Flower& flower = sim.frame(f);
        const auto target = anthesis::petal_targets(p, sim.growth(), 0, flower.time);
        double got = 0, want = 0;
        for (int j = 0; j < 4; ++j) {
            got += (flower.petals[0].patch.p[12 + j] - flower.petals[0].patch.p[0]).norm() / 4;
            want += (target.position[12 + j] - target.position[0]).norm() / 4;
        }
        worst = std::max(worst, std::abs(got - want) / final_length);
        grown = want;
        // Only the length force acts, and it points along the petal, not across it.
        const auto force = anthesis::growth_forces(p, sim.growth(), 0, flower.petals[0]);
        for (std::size_t c = 1; c < 4; ++c) {
            for (std::size_t k = 0; k < 16; ++k) {
                CHECK(force[c][k].norm() == 0.0);
            }
        }
    }
    INFO("worst deviation " << worst * 100 << "% of the final length");
    CHECK(grown > 1.5 * 3.45);  // it did grow
    CHECK(worst < 0.02);
}

TEST_CASE("petal_physics: fig. 6.5, gravity alone: the centre sags, the edges lag, no stretch") {
    const Parameters p = preset("fig-6-5");
    Simulation sim(p);
    const Flower start = sim.frame(0);
    double peak = 0, last = 0, strain = 0;
    for (int f = 1; f < sim.frame_count(); ++f) {
        const Flower& flower = sim.frame(f);
        peak = std::max(peak, kinetic_energy(sim, flower));
        last = kinetic_energy(sim, flower);
        strain = std::max(strain, flower.max_strain());
    }
    const Flower& end = sim.frame(sim.frame_count() - 1);
    auto drop = [&](int k) {
        return start.petals[0].patch.p[static_cast<std::size_t>(k)].z() -
               end.petals[0].patch.p[static_cast<std::size_t>(k)].z();
    };
    // Middle columns (j = 1, 2) against the side edges (j = 0, 3), rows 2 and 3.
    const double middle = (drop(9) + drop(10) + drop(13) + drop(14)) / 4;
    const double edges = (drop(8) + drop(11) + drop(12) + drop(15)) / 4;
    INFO("middle drops " << middle << " cm, edges " << edges << " cm; peak KE " << peak << ", last "
                         << last << "; worst strain " << strain);
    CHECK(middle > 0.05);   // gravity pulled it down
    CHECK(middle > edges);  // and the edges lag behind the centre
    CHECK(strain <= p.physics.stretch_limit + 1e-3);
    CHECK(last < 1e-6 * peak);  // it came to rest
}

TEST_CASE("petal_physics: fig. 6.3, each growth force points along its channel's direction") {
    // The default flower, half-way open: width pushes along e_wid, across the petal;
    // length along the (opened) petal and curvature along its depth, both square to e_wid
    // and to each other; opening turns the petal about the hinge e_wid.
    const Parameters p = preset("default");
    Simulation sim(p);
    const Flower& f = sim.frame(60);
    const auto base = anthesis::petal_bases_at(p, sim.growth(), f.time)[0];
    const auto force = anthesis::growth_forces(p, sim.growth(), 0, f.petals[0]);
    int checked = 0;
    for (std::size_t k = 4; k < 16; ++k) {
        const Vec3 len = force[0][k], wid = force[1][k], curv = force[2][k], open = force[3][k];
        if (wid.norm() > 1e-9) {
            CHECK(wid.normalized().cross(base.e_wid).norm() < 1e-6);
            ++checked;
        }
        if (len.norm() > 1e-9) {
            CHECK(std::abs(len.normalized().dot(base.e_wid)) < 1e-6);
            if (curv.norm() > 1e-9) {
                // Second differences of the targets: the curvature force is small (the
                // default bud's depth shrinks only to 0.9), so its direction carries
                // rounding of a few 1e-6.
                CHECK(std::abs(len.normalized().dot(curv.normalized())) < 1e-5);
            }
        }
        CHECK(std::abs(open.dot(base.e_wid)) <= 1e-6 * std::max(open.norm(), 1.0));
        CHECK(std::abs(curv.dot(base.e_wid)) <= 1e-6 * std::max(curv.norm(), 1.0));
    }
    CHECK(checked >= 8);
    // u·a_grow: the forces scale with the point's mass.
    const auto mass = anthesis::point_masses(p, sim.growth(), f.petals[0]);
    CHECK(mass[5] > mass[4]);  // inner points weigh more (mass bias)
}

TEST_CASE("petal_physics: the same preset gives bit-identical states on two runs") {
    for (const char* name : {"default", "life-cycle"}) {
        const Parameters p = preset(name);
        Simulation a(p), b(p);
        for (int f = 0; f < a.frame_count(); f += 7) {
            INFO(name << " frame " << f);
            REQUIRE(anthesis::io::state_text(a.frame(f), p, a.growth()) ==
                    anthesis::io::state_text(b.frame(f), p, b.growth()));
        }
    }
}

TEST_CASE("petal_physics: the kinematic model stays selectable and matches ch. 4.5 exactly") {
    const Parameters p = preset("default", {"physics.enabled=false"});
    Simulation sim(p);
    const anthesis::FlowerGrowth growth = anthesis::make_growth(p);
    for (int f : {0, 50, 239}) {
        const Flower& got = sim.frame(f);
        const Flower want = anthesis::grow_kinematic(p, growth, sim.time_of(f), f);
        CHECK_FALSE(got.physics);
        for (std::size_t q = 0; q < got.petals.size(); ++q) {
            CHECK(got.petals[q].patch.p == want.petals[q].patch.p);
        }
    }
}

TEST_CASE("petal_physics: gravity helps the petals open") {
    // With gravity the opened petal's tip hangs lower than its target; without, it follows.
    const Parameters with = preset("default");
    const Parameters without = preset("default", {"physics.gravity=[0,0,0]"});
    Simulation a(with), b(without);
    const int last = a.frame_count() - 1;
    const auto target = anthesis::petal_targets(with, a.growth(), 0, a.time_of(last));
    const double tip_target = target.position[13].z();
    CHECK(a.frame(last).petals[0].patch.p[13].z() < tip_target - 0.2);
    CHECK(b.frame(last).petals[0].patch.p[13].z() == Approx(tip_target).margin(0.05));
}

TEST_CASE("petal_physics: a wilted petal ends below its open position") {
    const Parameters p = preset("life-cycle", {"physics.fall.enabled=false"});
    REQUIRE(p.physics.wilt.enabled);
    Simulation sim(p);
    const int open = static_cast<int>(p.physics.wilt.age / p.animation.interval);
    auto tip_height = [](const Flower& f, std::size_t q) {
        double z = 0;
        for (std::size_t j = 12; j < 16; ++j) {
            z += f.petals[q].patch.p[j].z() / 4;
        }
        return z;
    };
    const Flower at_open = sim.frame(open);
    const Flower& end = sim.frame(sim.frame_count() - 1);
    for (std::size_t q = 0; q < end.petals.size(); ++q) {
        INFO("petal " << q << ": tip at " << tip_height(at_open, q) << " cm when open, "
                      << tip_height(end, q) << " cm wilted");
        CHECK(tip_height(end, q) < tip_height(at_open, q) - 1.0);
        CHECK_FALSE(end.petals[q].detached);
    }
}

TEST_CASE("petal_physics: fallen petals end at rest on the ground plane, not through it") {
    const Parameters p = preset("life-cycle");
    REQUIRE(p.physics.fall.enabled);
    Simulation sim(p);
    const double ground = p.physics.fall.ground;
    double peak = 0;
    for (int f = 0; f < sim.frame_count(); ++f) {
        peak = std::max(peak, kinetic_energy(sim, sim.frame(f)));
    }
    const Flower& end = sim.frame(sim.frame_count() - 1);
    CHECK(kinetic_energy(sim, end) < 1e-6 * peak);
    for (const auto& petal : end.petals) {
        CHECK(petal.detached);
        int on_ground = 0;
        for (const Vec3& q : petal.patch.p) {
            CHECK(q.z() >= ground - 1e-9);
            on_ground += q.z() < ground + 1e-3;
        }
        CHECK(on_ground >= 8);  // lying on it
    }
    // The surface too (the convex-hull property): every tessellated vertex is above.
    const anthesis::FlowerMesh mesh = anthesis::tessellate(end, 16);
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
        CHECK(mesh.vertices[v * anthesis::kFloatsPerVertex + 2] >= ground - 1e-4);
    }
}

TEST_CASE("petal_physics: a pushed point gives way, and the petal grows on after release") {
    const Parameters p = preset("default");
    Simulation pushed(p), free(p);
    const int k = 120;
    const Vec3 start = pushed.frame(k).petals[0].patch.p[14];
    const Vec3 target = start + Vec3(0, 0, 1.5);
    pushed.set_push(anthesis::Push{0, 14, target});
    for (int n = 0; n < 30; ++n) {
        pushed.relax(k);
    }
    CHECK(pushed.computed_frames() == k + 1);  // later frames will be grown again
    const Vec3 moved = pushed.frame(k).petals[0].patch.p[14];
    INFO("moved from " << start.transpose() << " to " << moved.transpose());
    CHECK((moved - start).z() > 0.5);
    CHECK(anthesis::push_force(&*pushed.push(), 0, pushed.frame(k).petals[0])[14].norm() > 0);
    CHECK(pushed.frame(k).petals[0].patch.p[0] == free.frame(k).petals[0].patch.p[0]);
    pushed.set_push(std::nullopt);
    const int later = k + 80;
    const double gap =
        (pushed.frame(later).petals[0].patch.p[14] - free.frame(later).petals[0].patch.p[14])
            .norm();
    CHECK(gap < 0.05);  // it went back to growing as if never pushed
    CHECK(pushed.frame(later).petals[0].strain <= p.physics.stretch_limit + 1e-3);
}

TEST_CASE("petal_physics: a physics change at frame k re-simulates from k only") {
    const Parameters p = preset("default");
    Simulation sim(p);
    const Flower before_50 = sim.frame(50);
    const Flower before_200 = sim.frame(200);
    Parameters q = p;
    q.physics.gravity = Vec3(0, 0, -3000);
    CHECK(sim.update(q, 100) == 100);
    CHECK(sim.frame(50).petals[0].patch.p == before_50.petals[0].patch.p);
    CHECK(sim.frame(200).petals[0].patch.p[13].z() < before_200.petals[0].patch.p[13].z() - 0.1);
}

TEST_CASE("petal_physics: explicit Euler on stiff springs diverges, and the simulation says so") {
    // The integrator is a choice; the symplectic one at one step per frame on stiff springs
    // shows why implicit is the default. Computing stops at the last good frame.
    const Parameters p = preset(
        "default", {"physics.integrator=symplectic", "physics.springs.structural.stiffness=1000000",
                    "physics.stretch_limit=0", "physics.substeps=1"});
    Simulation sim(p);
    const Flower& last = sim.frame(sim.frame_count() - 1);
    CHECK_THAT(sim.error(), Catch::StartsWith("the simulation diverged at frame ") &&
                                Catch::Contains("use the implicit integrator"));
    CHECK(sim.computed_frames() < 40);
    CHECK(last.frame == sim.computed_frames() - 1);
    for (const Vec3& q : last.petals[0].patch.p) {
        CHECK(q.allFinite());
    }
    // Back to the implicit integrator: the error clears and the flower grows to the end.
    Parameters q = p;
    q.physics.integrator = anthesis::Integrator::Implicit;
    sim.update(q, 0);
    CHECK(sim.frame(sim.frame_count() - 1).frame == sim.frame_count() - 1);
    CHECK(sim.error().empty());
}

TEST_CASE("petal_physics: every bud shape opens outwards under gravity, unstretched") {
    for (const auto& [shape, name] : anthesis::kPetalShapeNames) {
        if (shape == anthesis::PetalShape::User) {
            continue;
        }
        Parameters p = preset("default");
        p.petal.shape = shape;
        p.petal.control_points = anthesis::petal_shape(shape);
        Simulation sim(p);
        const Flower& f = sim.frame(sim.frame_count() - 1);
        for (const auto& petal : f.petals) {
            const Vec3 base = petal.patch.p[0];
            const Vec3 tip = petal.patch.p[15];  // the tip (P33 also in the diamond)
            INFO(name << " petal " << petal.index << ": base r " << base.head<2>().norm()
                      << ", tip r " << tip.head<2>().norm());
            CHECK(tip.head<2>().norm() > base.head<2>().norm() + 1.0);
            CHECK(petal.strain <= p.physics.stretch_limit + 1e-3);
        }
    }
}

TEST_CASE(
    "petal_physics: held growth is made up at the catch-up rate, and the trials' tables "
    "step the same clocks") {
    Parameters p = preset("default", {"collision.enabled=true"});
    Simulation sim(p);
    const anthesis::FlowerGrowth& growth = sim.growth();
    const Flower& start = sim.frame(60);
    const int steps = 4;
    const double h = p.animation.interval / steps;
    std::vector<std::uint8_t> hold(64, 1), free(64, 1);
    hold[5 * 4 + 3] = 0;  // point 5's opening held, its other channels and points free
    hold[9 * 4 + 0] = 0;  // and point 9's length
    for (const double rate : {0.0, 0.5, 1.0, 3.0}) {
        INFO("catch-up " << rate);
        p.collision.catch_up = rate;
        anthesis::PetalState s = start.petals[0];
        REQUIRE(s.lag.empty());
        anthesis::advance_petal(p, growth, 0, s, start.time, h, steps, nullptr, false, &hold);
        anthesis::PointLag lag = anthesis::lag_of(s);
        CHECK(lag[5][3] == Approx(steps * h).epsilon(1e-12));  // a held clock stands still
        CHECK(lag[9][0] == Approx(steps * h).epsilon(1e-12));
        CHECK(lag[5][0] == 0.0);
        // Free again: each step takes rate·h off, never below 0.
        const double t1 = start.time + steps * h;
        anthesis::PetalState once = s;
        anthesis::advance_petal(p, growth, 0, once, t1, h, steps, nullptr, false, &free);
        lag = anthesis::lag_of(once);
        const double expect = std::max(0.0, steps * h - rate * steps * h);
        CHECK(lag[5][3] == Approx(expect).margin(1e-12));
        CHECK(lag[9][0] == Approx(expect).margin(1e-12));
        if (expect == 0.0) {
            CHECK(once.lag.empty());  // all caught up: nothing kept
        }
        // The GA's trials read their targets from a table made once per frame; stepping
        // with it must give the state stepped without it, bit for bit, for any choice.
        for (const auto* genome : {&hold, &free}) {
            anthesis::TrialTargets table(p, growth, 0, anthesis::lag_of(s), t1, h, steps);
            anthesis::PetalState a = s, b = s;
            anthesis::advance_petal(p, growth, 0, a, t1, h, steps, nullptr, false, genome);
            anthesis::advance_petal(p, growth, 0, b, t1, h, steps, nullptr, false, genome, nullptr,
                                    &table);
            for (std::size_t k = 0; k < 16; ++k) {
                CHECK(a.patch.p[k] == b.patch.p[k]);
            }
            CHECK(a.lag == b.lag);
        }
    }
    // One step held, one free at rate 1: caught up within that step.
    p.collision.catch_up = 1.0;
    anthesis::PetalState s = start.petals[0];
    anthesis::advance_petal(p, growth, 0, s, start.time, h, 1, nullptr, false, &hold);
    anthesis::advance_petal(p, growth, 0, s, start.time + h, h, 1, nullptr, false, &free);
    CHECK(s.lag.empty());
}
