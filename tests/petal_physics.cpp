#include "anthesis/petal_physics.hpp"
#include "anthesis/simulation.hpp"
#include "io/exporters.hpp"
#include "io/preset.hpp"

#include <catch2/catch.hpp>

#include <string>

using anthesis::Flower;
using anthesis::Parameters;
using anthesis::PetalChannel;
using anthesis::Simulation;
using anthesis::Vec3;

namespace {

Parameters preset(const std::string& name, const std::vector<std::string>& set = {}) {
    return anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/" + name + ".json", set);
}

// The petal's nets, rebuilt from a frame with its rest lengths at their targets, to read
// each spring's strain.
double worst_strain(const Flower& f) {
    return f.max_strain();
}

double kinetic_energy(const Flower& f) {
    double e = 0;
    for (const auto& p : f.petals) {
        for (std::size_t k = 0; k < 16; ++k) {
            e += 0.5 * p.mass[k] * p.velocity[k].squaredNorm();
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
        for (std::size_t c = 1; c < 4; ++c) {
            for (std::size_t k = 0; k < 16; ++k) {
                CHECK(flower.petals[0].growth_force[c][k].norm() == 0.0);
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
        peak = std::max(peak, kinetic_energy(flower));
        last = kinetic_energy(flower);
        strain = std::max(strain, worst_strain(flower));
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
