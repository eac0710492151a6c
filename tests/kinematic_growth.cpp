#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "io/preset.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

using anthesis::Flower;
using anthesis::Parameters;
using anthesis::PetalChannel;
using anthesis::Simulation;
using anthesis::Vec3;

namespace {

Parameters default_params() {
    return anthesis::io::load_preset("");
}

double max_radius(const Flower& f) {
    double r = 0;
    for (const auto& petal : f.petals) {
        for (const Vec3& q : petal.patch.p) {
            r = std::max(r, std::hypot(q.x(), q.y()));
        }
    }
    return r;
}

}  // namespace

TEST_CASE("kinematic_growth: the tip row follows the length channel") {
    Parameters p = default_params();
    p.petal.growth[PetalChannel::Opening] = {0.0, 0.0, 0.0};  // stay upright
    const anthesis::FlowerGrowth growth = anthesis::make_growth(p);
    const anthesis::GrowthFunction length(1.0, 1.6, 1.2);
    double tip = 0;
    for (const Vec3& q : p.petal.control_points.p) {
        tip = std::max(tip, q.z());
    }
    for (double t : {0.0, 2.0, 5.0, 8.0, 12.0}) {
        const Flower f = anthesis::grow_kinematic(p, growth, t);
        for (const auto& petal : f.petals) {
            const double base_z = petal.patch(0, 0).z();
            const double nest = growth.nest_of(petal.index);  // the bud nested
            for (int j = 0; j < 4; ++j) {
                const double expected =
                    nest * (p.petal.control_points(3, j).z() + (length.at(t).value - 1.0) * tip);
                INFO("t " << t << ", petal " << petal.index << ", column " << j);
                CHECK(petal.patch(3, j).z() - base_z == Approx(expected).epsilon(1e-12));
                // Row 1 moves a third as far as the tip row.
                CHECK(petal.patch(1, j).z() - base_z ==
                      Approx(nest * (p.petal.control_points(1, j).z() +
                                     (length.at(t).value - 1.0) * tip / 3.0))
                          .epsilon(1e-12));
            }
            CHECK(petal.progress[0] == Approx(length.progress(t)));
        }
    }
}

TEST_CASE("kinematic_growth: the base row stays on the receptacle") {
    const Parameters p = default_params();
    Simulation sim(p);
    for (int frame : {0, 60, 120, 239}) {
        const Flower& f = sim.frame(frame);
        const double spacing = anthesis::GrowthFunction(0.05, 0.11, 1.1).at(f.time).value;
        const double ring = spacing * std::sqrt(p.centre.seeds + 1.0);
        const anthesis::ChannelParams& opening = p.petal.growth[PetalChannel::Opening];
        for (const auto& petal : f.petals) {
            // The bud's nesting fades as the petal opens (kinematic_growth.hpp nest_at).
            const double nest = sim.growth().nest_of(petal.index);
            const double progress =
                (petal.value[3] - opening.initial) / (opening.final_value - opening.initial);
            const double r = ring * (1.0 - (1.0 - nest) * (1.0 - progress));
            if (frame == 0 && petal.index > 0) {
                CHECK(nest < 1.0);  // the default bud is nested
            }
            for (int j = 0; j < 4; ++j) {
                const Vec3& b = petal.patch(0, j);
                CHECK(std::hypot(b.x(), b.y()) == Approx(r).epsilon(1e-12));
                CHECK(b.z() == Approx(anthesis::kPetalLift * petal.index).margin(1e-12));
            }
        }
    }
}

TEST_CASE("kinematic_growth: the bud's nesting fades as the petal opens") {
    using anthesis::nest_at;
    CHECK(nest_at(0.7, 0.0, 70.0, 0.0) == Approx(0.7));    // the bud
    CHECK(nest_at(0.7, 0.0, 70.0, 35.0) == Approx(0.85));  // half open
    CHECK(nest_at(0.7, 0.0, 70.0, 70.0) == Approx(1.0));   // open: full size
    CHECK(nest_at(0.7, 0.0, 70.0, 90.0) == Approx(1.0));   // beyond: clamped
    CHECK(nest_at(0.7, 0.0, 70.0, -5.0) == Approx(0.7));
    CHECK(nest_at(0.7, 70.0, 0.0, 35.0) == Approx(0.85));  // a closing flower
    CHECK(nest_at(0.7, 20.0, 20.0, 20.0) == Approx(0.7));  // no opening: stays nested
    // In the default flower the inner petals open to the outer ones' size: the last
    // frame's petal tips all stand within 2 % of the same distance from the axis.
    const Parameters p = default_params();
    Simulation sim(p);
    const Flower& bud = sim.frame(0);
    const Flower& open = sim.frame(sim.frame_count() - 1);
    auto tip_reach = [](const anthesis::PetalState& petal) {
        const Vec3& tip = petal.patch(3, 1);
        return std::hypot(tip.x(), tip.y(), tip.z());
    };
    CHECK(tip_reach(bud.petals.back()) < 0.9 * tip_reach(bud.petals.front()));
    for (const auto& petal : open.petals) {
        CHECK(tip_reach(petal) == Approx(tip_reach(open.petals.front())).epsilon(0.02));
    }
}

TEST_CASE("kinematic_growth: open petals reach farther from the axis than in the bud") {
    Simulation sim(default_params());
    const double bud = max_radius(sim.frame(0));
    const double open = max_radius(sim.frame(239));
    CHECK(open > 1.8 * bud);
    // In the bud the petals lean in over the centre: their tips are closer to the axis
    // than their widest points.
    const auto& petal = sim.frame(0).petals[0];
    const Vec3 tip = petal.patch(3, 1);
    const Vec3 base = petal.patch(0, 0);
    CHECK(std::hypot(tip.x(), tip.y()) < std::hypot(base.x(), base.y()) + 0.5);
}

TEST_CASE("kinematic_growth: no two petals share a base angle") {
    for (int n : {2, 3, 5, 7, 8, 13, 21, 34}) {
        Parameters p = default_params();
        p.petal.count = n;
        const Flower f = anthesis::make_flower(p);
        REQUIRE(f.petals.size() == static_cast<std::size_t>(n));
        std::set<long long> angles;
        for (const auto& petal : f.petals) {
            angles.insert(std::llround(petal.base_angle_deg * 1e4));
        }
        CHECK(angles.size() == static_cast<std::size_t>(n));
    }
}

TEST_CASE("kinematic_growth: the centre grows with its own channels") {
    Simulation sim(default_params());
    const Flower& bud = sim.frame(0);
    const Flower& open = sim.frame(239);
    REQUIRE(bud.seeds.size() == 150);
    const double fit = anthesis::head_fit(sim.parameters(), sim.growth(), 0.0);
    CHECK(bud.seeds[0].radius == Approx(0.04 * fit));  // the initial radius, brought in
    CHECK(open.seeds[0].radius >
          0.085 * anthesis::head_fit(sim.parameters(), sim.growth(), open.time));
    // r / √k is the spacing D; the centre seed is the highest (the cone).
    const double d = std::hypot(open.seeds[99].position.x(), open.seeds[99].position.y()) / 10.0;
    CHECK(std::hypot(open.seeds[24].position.x(), open.seeds[24].position.y()) / 5.0 ==
          Approx(d).epsilon(1e-12));
    CHECK(open.seeds[0].position.z() > open.seeds[149].position.z());
}

TEST_CASE("simulation: the timeline scrubs both ways and keeps computed frames") {
    Simulation sim(default_params());
    const Flower late = sim.frame(200);
    CHECK(sim.computed_frames() == 201);
    const Flower early = sim.frame(10);
    CHECK(sim.computed_frames() == 201);  // going back recomputes nothing
    Simulation fresh(default_params());
    CHECK(fresh.frame(10).petals[2].patch.p == early.petals[2].patch.p);
    CHECK(fresh.frame(200).petals[4].patch.p == late.petals[4].patch.p);
    CHECK(sim.frame(100000).frame == 239);  // clamped to the animation
}

TEST_CASE("simulation: a growth change at frame k re-computes from k and keeps the past") {
    Simulation sim(default_params());
    sim.frame(239);
    const Flower before_k = sim.frame(99);
    const Flower at_k = sim.frame(100);
    Parameters p = sim.parameters();
    p.petal.growth[PetalChannel::Length].final_value = 2.4;  // grow longer from frame 100
    p.petal.growth[PetalChannel::Length].rate = 1.5;
    CHECK(sim.update(p, 100) == 100);
    CHECK(sim.computed_frames() == 100);
    CHECK(sim.frame(99).petals[0].patch.p == before_k.petals[0].patch.p);
    // Continuous at k: the value at frame 100 is where the old function was.
    CHECK(sim.frame(100).petals[0].value[0] == Approx(at_k.petals[0].value[0]).epsilon(1e-9));
    CHECK(sim.frame(239).petals[0].value[0] > 2.2);

    // Structural changes (petal count) recompute from the start.
    p.petal.count = 8;
    CHECK(sim.update(p, 150) == 0);
    CHECK(sim.computed_frames() == 0);
    CHECK(sim.frame(0).petals.size() == 8);
}

TEST_CASE("petal_shape: the thesis's shapes") {
    using anthesis::PetalShape;
    const auto lanceolate = anthesis::petal_shape(PetalShape::Lanceolate);
    for (int j = 1; j < 4; ++j) {
        CHECK(lanceolate(3, j) == lanceolate(3, 0));  // merged tip: pointed
        CHECK(lanceolate(0, j) == lanceolate(0, 0));  // merged base
    }
    const auto ovate = anthesis::petal_shape(PetalShape::Ovate);
    CHECK(ovate(3, 0) != ovate(3, 1));  // a rounded tip of four points
    const auto asym = anthesis::petal_shape(PetalShape::Asymmetrical);
    CHECK(asym(3, 2) == ovate(3, 3));
    CHECK(asym(3, 3) == ovate(3, 2));
    // The diamond: the base and the heart's notch are the corners P00 and P33, and the
    // notch lies below the lobes' tops.
    const auto cordate = anthesis::petal_shape(PetalShape::Cordate);
    CHECK(cordate(0, 0).norm() == 0.0);
    CHECK(cordate.evaluate(1.0, 1.0).z() < cordate.evaluate(0.8, 1.0).z());
    const auto w = anthesis::growth_weights(PetalShape::Cordate);
    CHECK(w[0] == 0.0);
    CHECK(w[15] == 1.0);
    const auto spatulate = anthesis::petal_shape(PetalShape::Spatulate);
    CHECK(spatulate(2, 3).x() > 3 * spatulate(1, 3).x());  // narrow claw, broad blade
    for (const auto& [shape, name] : anthesis::kPetalShapeNames) {
        CHECK(anthesis::shape_from_name(name) == shape);
    }
}

namespace {

// The smallest distance from the axis of any petal's base row (its curve, sampled): the ring
// where the petals stand (a straight base row is tangent to it, a wrapped one lies on it).
double base_ring(const Flower& f) {
    double ring = 1e300;
    for (const auto& petal : f.petals) {
        for (int k = 0; k <= 16; ++k) {  // along the base row's curve (s = 0)
            const Vec3 q = petal.patch.evaluate(0.0, k / 16.0);
            ring = std::min(ring, std::hypot(q.x(), q.y()));
        }
    }
    return ring;
}

// How far the seed head reaches from the axis: its outermost sphere's far side.
double head_reach(const Flower& f) {
    double reach = 0;
    for (const anthesis::Seed& s : f.seeds) {
        reach = std::max(reach, std::hypot(s.position.x(), s.position.y()) + s.radius);
    }
    return reach;
}

}  // namespace

TEST_CASE("kinematic_growth: the seed head lies inside the ring where the petals stand") {
    // The spiral's seed N at D·√N, radius r, reaches past the petals' place N + 1 once r is
    // more than the spiral's step there, and the nested bud draws its inner petals in: the
    // head is scaled about the axis (positions and radii) to end kHeadGap inside the
    // innermost base, or kept as it is where it fits.
    for (const char* name : {"", "head-21", "sunflower", "rudbeckia"}) {
        INFO(name);
        const std::string path =
            *name == 0 ? std::string() : std::string(ANTHESIS_PRESET_DIR) + "/" + name + ".json";
        Parameters p = anthesis::io::load_preset(path, {"physics.enabled=false"});
        Simulation sim(p);
        bool fitted = false;
        for (int f : {0, 40, 80, 120, 160, 239}) {
            INFO("frame " << f);
            const Flower& fl = sim.frame(f);
            const double fit = anthesis::head_fit(p, sim.growth(), fl.time);
            const double plain_rim =
                sim.growth().centre[0].at(fl.time).value * std::sqrt(p.centre.seeds) +
                sim.growth().centre[2].at(fl.time).value;
            CHECK(head_reach(fl) == Approx(fit * plain_rim).epsilon(1e-9));
            CHECK(head_reach(fl) <= base_ring(fl) - anthesis::kHeadGap + 1e-9);
            if (fit < 1.0) {
                fitted = true;  // and brought in no further than it must
                CHECK(head_reach(fl) == Approx(base_ring(fl) - anthesis::kHeadGap).margin(2e-3));
            }
        }
        CHECK(fitted);
    }
    // A head that fits already is the spiral's own: 4 small seeds in the open flower.
    Simulation small(
        anthesis::io::load_preset("", {"centre.seeds=4", "centre.growth.seed_radius.initial=0.01",
                                       "centre.growth.seed_radius.final=0.01"}));
    const Flower& last = small.frame(small.frame_count() - 1);
    CHECK(anthesis::head_fit(small.parameters(), small.growth(), last.time) == 1.0);
    CHECK(last.seeds[0].radius == small.growth().centre[2].at(last.time).value);
}

TEST_CASE("kinematic_growth: seeded variation makes the open petals differ, not the bud") {
    Parameters p = default_params();
    p.physics.enabled = false;  // the growth model alone
    p.petal.count = 8;
    Parameters varied = p;
    varied.petal.variation = {0.2, 15.0, 20.0};
    const anthesis::FlowerGrowth growth = anthesis::make_growth(p);
    const double open_time = (p.animation.frames - 1) * p.animation.interval;
    // The bud is the shape's: the variation grows in as the petals open.
    const Flower bud = anthesis::grow_kinematic(p, growth, 0.0);
    const Flower bud_varied = anthesis::grow_kinematic(varied, growth, 0.0);
    for (std::size_t k = 0; k < bud.petals.size(); ++k) {
        for (std::size_t q = 0; q < 16; ++q) {
            CHECK((bud.petals[k].patch.p[q] - bud_varied.petals[k].patch.p[q]).norm() < 1e-12);
        }
    }
    auto lengths = [&](const Parameters& params) {
        const Flower f = anthesis::grow_kinematic(params, growth, open_time);
        std::vector<double> out;
        for (const auto& petal : f.petals) {
            out.push_back((petal.patch.p[15] + petal.patch.p[12] - 2.0 * petal.patch.p[0]).norm());
        }
        return out;
    };
    const std::vector<double> even = lengths(p), uneven = lengths(varied);
    const auto [lo, hi] = std::minmax_element(even.begin(), even.end());
    CHECK(*hi - *lo < 0.01 * *hi);  // without variation the petals differ only by the nest
    const auto [vlo, vhi] = std::minmax_element(uneven.begin(), uneven.end());
    INFO("open petal spans " << *vlo << " .. " << *vhi);
    CHECK(*vhi - *vlo > 0.05 * *vhi);
    // Each petal's own numbers: the same seed draws the same, another seed others.
    CHECK(lengths(varied) == uneven);
    Parameters reseeded = varied;
    reseeded.seed = varied.seed + 1;
    CHECK(lengths(reseeded) != uneven);
    // The quirks stay within what the preset allows.
    for (int k = 0; k < 50; ++k) {
        const anthesis::PetalQuirk q = anthesis::petal_quirk(varied, k);
        CHECK(std::abs(q.length - 1.0) <= 0.2);
        CHECK(std::abs(q.twist) <= anthesis::deg_to_rad(15.0));
        CHECK(q.droop >= 0.0);
        CHECK(q.droop <= anthesis::deg_to_rad(20.0));
    }
    // A change of variation is a change of structure: the flower is grown again.
    CHECK(anthesis::structure_differs(p, varied));
}
