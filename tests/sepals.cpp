// The sepal whorl (MODEL.md §6.6): sepals, or a composite head's involucral bracts, placed
// outside the petals, closed over the bud at frame 0, opening first, and avoided by the
// petals as the petals avoid each other.
#include "anthesis/bud_nesting.hpp"
#include "anthesis/collision.hpp"
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/state_hash.hpp"
#include "io/exporters.hpp"
#include "io/preset.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using anthesis::Flower;
using anthesis::Parameters;
using anthesis::PetalState;
using anthesis::Simulation;
using anthesis::Vec3;
using anthesis::testing::preset;

namespace {

// The default flower with its five sepals.
Parameters with_sepals(std::vector<std::string> set = {}) {
    set.insert(set.begin(), "sepals.enabled=true");
    return preset("default", set);
}

// The species presets, which grow involucral bracts.
const std::vector<std::string> kSpecies{"daisy-13", "rudbeckia", "head-21", "sunflower"};

double radius(const Vec3& q) {
    return std::hypot(q.x(), q.y());
}

// A whorl's mean opening: the angle of base-to-tip from the flower's axis, degrees.
double opening_deg(const Flower& f, int whorl) {
    double sum = 0;
    int n = 0;
    for (const PetalState& p : f.petals) {
        if (p.whorl == whorl) {
            const Vec3 d = p.patch.p[13] - p.patch.p[0];
            sum += std::atan2(d.head<2>().norm(), d.z()) * 180.0 / M_PI;
            ++n;
        }
    }
    return n > 0 ? sum / n : 0.0;
}

// The pairs of the exact checker that are a petal and a sepal.
int petal_sepal_pairs(const Flower& f) {
    int n = 0;
    for (const auto& [a, b] : anthesis::exact_collisions(f)) {
        n += f.petals[static_cast<std::size_t>(a)].whorl !=
                     f.petals[static_cast<std::size_t>(b)].whorl
                 ? 1
                 : 0;
    }
    return n;
}

// The bud closed: every sepal's tip (its tip row's mean) above the ring where the petals'
// bud is widest and nearer the axis than that ring, and the sepals' tips on average at
// least 80% of the way up the petals' bud.
void check_closed(const Flower& bud) {
    double widest = 0.0, at = 0.0, top = 0.0;
    for (const PetalState& p : bud.petals) {
        if (p.whorl != 0) {
            continue;
        }
        for (int i = 0; i <= 16; ++i) {
            for (int j = 0; j <= 16; ++j) {
                const Vec3 q = p.patch.evaluate(i / 16.0, j / 16.0);
                if (radius(q) > widest) {
                    widest = radius(q);
                    at = q.z();
                }
                top = std::max(top, q.z());
            }
        }
    }
    double tips = 0.0;
    int sepals = 0;
    for (const PetalState& p : bud.petals) {
        if (p.whorl != 1) {
            continue;
        }
        const Vec3 tip = 0.25 * (p.patch.p[12] + p.patch.p[13] + p.patch.p[14] + p.patch.p[15]);
        INFO("sepal " << p.index << ": tip at r " << radius(tip) << ", z " << tip.z()
                      << "; the petals' widest ring r " << widest << " at z " << at);
        CHECK(tip.z() > at);
        CHECK(radius(tip) < widest);
        tips += tip.z();
        ++sepals;
    }
    REQUIRE(sepals > 0);
    INFO("sepal tips at z " << tips / sepals << " on average; the petals' top " << top);
    CHECK(tips / sepals >= 0.8 * top);
}

}  // namespace

TEST_CASE("sepals: a whorl after the petals, between them and outside their ring") {
    const Parameters p = with_sepals();
    REQUIRE(p.sepals.count == 5);
    Simulation sim(p);
    const Flower& bud = sim.frame(0);
    REQUIRE(bud.petals.size() == 10);
    const double divergence = anthesis::petal_divergence_deg(p.petal.count);
    for (std::size_t q = 0; q < bud.petals.size(); ++q) {
        CHECK(bud.petals[q].index == static_cast<int>(q));
        CHECK(bud.petals[q].whorl == (q < 5 ? 0 : 1));
    }
    // Sepal k half a divergence on from petal k: half way between two successive petals.
    for (std::size_t k = 0; k < 5; ++k) {
        const double turn =
            std::remainder(bud.petals[5 + k].base_angle_deg - bud.petals[k].base_angle_deg, 360.0);
        CHECK(turn == Approx(0.5 * divergence).margin(1e-9));
    }
    // Open, their bases stand outset out and below the petals' ring.
    const Flower& open = sim.frame(p.animation.frames - 1);
    for (std::size_t k = 0; k < 5; ++k) {
        const Vec3 &petal = open.petals[k].patch.p[0], &sepal = open.petals[5 + k].patch.p[0];
        INFO("sepal " << k);
        CHECK(radius(sepal) - radius(petal) == Approx(p.sepals.outset).margin(0.01));
        CHECK(sepal.z() < petal.z() - 0.5 * p.sepals.drop);
    }
    // Off, the flower is the petals alone, the same as without the section.
    Simulation without(preset("default"));
    CHECK(without.frame(10).petals.size() == 5);
    CHECK(anthesis::state_hash(without.frame(10)) ==
          anthesis::state_hash(Simulation(with_sepals({"sepals.enabled=false"})).frame(10)));
}

TEST_CASE("sepals: the bud is closed over the petals, and no sepal meets a petal") {
    {
        INFO("default, with sepals");
        const Flower bud = Simulation(with_sepals()).frame(0);
        CHECK(anthesis::exact_collisions(bud).empty());
        check_closed(bud);
    }
    for (const std::string& name : kSpecies) {
        INFO(name);
        const Parameters p = preset(name, {"collision.enabled=true"});
        REQUIRE(p.sepals.enabled);
        Simulation sim(p);
        const Flower& bud = sim.frame(0);
        CHECK(bud.petals.size() == static_cast<std::size_t>(p.petal.count + p.sepals.count));
        CHECK(anthesis::exact_collisions(bud).empty());
        CHECK(bud.collisions.empty());  // nor does the hierarchy find any contact
        check_closed(bud);
    }
}

TEST_CASE("sepals: they open before the petals") {
    for (const std::string& name : {std::string("default"), std::string("daisy-13")}) {
        INFO(name);
        const Parameters p = name == "default" ? with_sepals() : preset(name);
        Simulation sim(p);
        const int last = p.animation.frames - 1;
        const double petals_open = opening_deg(sim.frame(last), 0);
        const double sepals_open = opening_deg(sim.frame(last), 1);
        int petals_at = -1, sepals_at = -1;
        for (int f = 0; f <= last; ++f) {
            if (sepals_at < 0 && opening_deg(sim.frame(f), 1) >= 0.8 * sepals_open) {
                sepals_at = f;
            }
            if (petals_at < 0 && opening_deg(sim.frame(f), 0) >= 0.8 * petals_open) {
                petals_at = f;
            }
        }
        INFO("80% of the opening: sepals at frame " << sepals_at << " (of " << sepals_open
                                                    << " deg), petals at " << petals_at << " (of "
                                                    << petals_open << " deg)");
        CHECK(sepals_at >= 0);
        CHECK(sepals_at + 10 < petals_at);
        CHECK(sepals_open > 90.0);  // bent back under the petals
    }
}

TEST_CASE("sepals: with avoidance on, no petal crosses a sepal over the whole animation") {
    const Parameters p = with_sepals({"collision.enabled=true"});
    Simulation sim(p);
    int crossing = 0, petal_sepal = 0;
    // Every frame checked in Release; under the sanitizers (20-60 times slower) every 3rd,
    // and the detecting run's first 100 frames.
    const int every = anthesis::testing::sample_size(1, 3);
    for (int f = 0; f < sim.frame_count(); f += every) {
        crossing += anthesis::exact_collisions(sim.frame(f)).empty() ? 0 : 1;
        petal_sepal += petal_sepal_pairs(sim.frame(f));
    }
    CHECK(crossing == 0);
    CHECK(petal_sepal == 0);
    // Without it, in the same flower, their nets alone: detection still names any pair by
    // the flower's indices.
    Simulation loose(with_sepals({"collision.enabled=true", "collision.response=\"detect\""}));
    const int detecting = anthesis::testing::sample_size(loose.frame_count(), 100);
    for (int f = 0; f < detecting; f += 20) {
        for (const auto& [a, b] : loose.frame(f).collisions) {
            CHECK(a >= 0);
            CHECK(b < 10);
        }
    }
}

TEST_CASE("sepals: a push and a relaxed frame reach a sepal by its index in the flower") {
    Simulation sim(with_sepals()), free(with_sepals());
    const Flower before = sim.frame(150);
    anthesis::Push push;
    push.petal = 7;  // sepal 2
    push.point = 13;
    push.target = before.petals[7].patch.p[13] + Vec3(0.5, 0.0, 0.0);
    sim.set_push(push);
    // Open (no longer held in the bud), both settle with time held, one under the push.
    for (int n = 0; n < 30; ++n) {
        sim.relax(150);
        free.relax(150);
    }
    const Flower& after = sim.frame(150);
    const Flower& unpushed = free.frame(150);
    const double moved = (after.petals[7].patch.p[13] - unpushed.petals[7].patch.p[13]).norm();
    INFO("the pushed sepal's tip moved " << moved << " cm");
    CHECK(moved > 0.1);
    for (std::size_t q = 0; q < 10; ++q) {  // the petals and the other sepals are not pushed
        if (q != 7) {
            CHECK(after.petals[q].patch.p == unpushed.petals[q].patch.p);
        }
    }
    const std::vector<anthesis::PetalForces> forces =
        anthesis::flower_forces(sim.parameters(), sim.growth(), after, &push);
    REQUIRE(forces.size() == 10);
    CHECK(forces[7].push[13].norm() > 0.0);
    CHECK(forces[2].push[13].norm() == 0.0);
    CHECK(forces[7].mass[5] > 0.0);
}

TEST_CASE("sepals: a change of the sepals' growth restarts or continues the flower") {
    const Parameters p = with_sepals();
    Parameters rate = p, bud = p;
    rate.sepals.growth.channels[3].rate = 2.5;      // from a frame on
    bud.sepals.growth.channels[3].initial = -10.0;  // the bud itself
    CHECK_FALSE(anthesis::structure_differs(p, rate));
    CHECK(anthesis::structure_differs(p, bud));
    Parameters count = p;
    count.sepals.count = 8;
    CHECK(anthesis::structure_differs(p, count));
    Simulation sim(p);
    const Flower before = sim.frame(60);
    CHECK(sim.update(rate, 40) == 40);
    const Flower& after = sim.frame(60);
    CHECK(after.petals[7].patch.p[13] != before.petals[7].patch.p[13]);
    CHECK(after.petals[2].patch.p[13] == before.petals[2].patch.p[13]);  // petals as they were
}

TEST_CASE("sepals: the preset section round-trips and bad values name their key", "[preset]") {
    const Parameters p = preset("sunflower");
    REQUIRE(p.sepals.enabled);
    CHECK(p.sepals.count == 21);
    CHECK(p.sepals.shape == anthesis::PetalShape::Lanceolate);
    CHECK(p.sepals.control_points.p == anthesis::lanceolate_bract().p);
    const nlohmann::json doc = anthesis::io::parameters_to_json(p);
    const Parameters q = anthesis::io::parameters_from_json(doc, "round trip");
    CHECK(q.sepals.enabled == p.sepals.enabled);
    CHECK(q.sepals.count == p.sepals.count);
    CHECK(q.sepals.turn == p.sepals.turn);
    CHECK(q.sepals.outset == p.sepals.outset);
    CHECK(q.sepals.drop == p.sepals.drop);
    CHECK(q.sepals.control_points.p == p.sepals.control_points.p);
    for (std::size_t c = 0; c < 5; ++c) {
        CHECK(q.sepals.growth.channels[c] == p.sepals.growth.channels[c]);
    }
    CHECK_FALSE(anthesis::structure_differs(p, q));
    // The figures' presets have none.
    for (const char* fig : {"fig-4-11", "fig-6-4", "fig-7-4", "fig-7-5", "life-cycle"}) {
        CHECK_FALSE(preset(fig).sepals.enabled);
    }
    const std::vector<std::pair<std::string, std::string>> bad{
        {"sepals.count=0", "'sepals.count': expected an integer in 1..89, got 0"},
        {"sepals.shape=\"round\"", "'sepals.shape': expected one of user, ovate"},
        {"sepals.turn=2", "'sepals.turn': expected a number in [-1, 1], got 2"},
        {"sepals.outset=-1", "'sepals.outset': expected a number in [0, 5], got -1"},
        {"sepals.drop=9", "'sepals.drop': expected a number in [0, 5], got 9"},
        {"sepals.enabled=1", "'sepals.enabled': expected true or false, got 1"},
        {"sepals.growth.opening.final=200",
         "'sepals.growth.opening.final': expected a number in [-90, 180], got 200"},
        {"sepals.nesting=0.9", "'sepals.nesting': expected a number in [0, 0.5], got 0.9"},
    };
    for (const auto& [set, message] : bad) {
        INFO(set);
        CHECK_THROWS_WITH(anthesis::io::load_preset("", {set}), Catch::Contains(message));
    }
    nlohmann::json unknown = anthesis::io::parameters_to_json(Parameters{});
    unknown["sepals"]["colour"] = "green";
    CHECK_THROWS_WITH(anthesis::io::parameters_from_json(unknown, "test.json"),
                      Catch::Contains("'sepals.colour': unknown key"));
}

TEST_CASE("sepals: the state file marks them, after the petals") {
    Simulation sim(with_sepals());
    const nlohmann::json state =
        anthesis::io::state_json(sim.frame(20), sim.parameters(), sim.growth());
    REQUIRE(state["petals"].size() == 10);
    CHECK_FALSE(state["petals"][4].contains("whorl"));
    CHECK(state["petals"][5]["whorl"] == "sepal");
    CHECK(state["petals"][9]["index"] == 9);
}

TEST_CASE("sepals: a scene's flower grows them as the flower alone does") {
    anthesis::SceneParams scene;
    scene.frames = 30;
    scene.interval = 0.05;
    anthesis::SceneFlower f;
    f.params = with_sepals({"animation.frames=30"});
    scene.flowers.push_back(f);
    anthesis::SceneSimulation s(scene);
    Simulation alone(f.params);
    for (int k : {0, 10, 29}) {
        INFO("frame " << k);
        CHECK(anthesis::state_hash(s.frame(k).flowers[0]) == anthesis::state_hash(alone.frame(k)));
    }
}
