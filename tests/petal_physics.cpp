#include "anthesis/petal_physics.hpp"
#include "io/preset.hpp"

#include <catch2/catch.hpp>

using anthesis::PetalChannel;
using anthesis::Vec3;

TEST_CASE("petal_physics: fig. 6.4, the tips trace the length growth curve") {
    // Length growth force only: no gravity, no opening, width and depth held.
    anthesis::Parameters p = anthesis::io::load_preset("");
    p.petal.count = 1;
    p.petal.growth[PetalChannel::Opening] = {0.0, 0.0, 0.0};
    p.petal.growth[PetalChannel::Width] = {1.0, 1.0, 0.0};
    p.petal.growth[PetalChannel::Curvature] = {1.0, 1.0, 0.0};
    const anthesis::FlowerGrowth growth(p);
    anthesis::NetParams net_params;
    net_params.gravity = Vec3::Zero();
    anthesis::PetalNet net =
        anthesis::PetalNet::from_patch(anthesis::make_flower(p).petals[0].patch, 1.0, net_params);
    const double frame = p.animation.interval;
    const int substeps = 4;
    const double h = frame / substeps;
    double tip_bud = 0;
    for (int j = 0; j < 4; ++j) {
        tip_bud = std::max(tip_bud, p.petal.control_points(3, j).z());
    }
    const double final_length = tip_bud * 1.6;
    double worst = 0;
    for (int f = 0; f < p.animation.frames; ++f) {
        const double t = f * frame;
        for (int s = 0; s < substeps; ++s) {
            anthesis::grow_step(net, net_params, p, growth, 0, t + s * h, h);
        }
        const double now = t + frame;
        // The tip row's mean distance from the base point, against the target's.
        const anthesis::PetalTargets target = anthesis::petal_targets(p, growth, 0, now);
        double got = 0, want = 0;
        for (int j = 0; j < 4; ++j) {
            got += (net.x[12 + j] - net.x[0]).norm() / 4;
            want += (target.position[12 + j] - target.position[0]).norm() / 4;
        }
        worst = std::max(worst, std::abs(got - want) / final_length);
    }
    INFO("worst deviation " << worst * 100 << "% of the final length");
    CHECK(worst < 0.02);
}
