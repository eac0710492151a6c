// Kinematic growth (THESIS.md ch. 4.5, the thesis's early model): the growth functions move
// the control points directly, with no physics. Every petal has five channels — length,
// width, curvature, opening, mass — and the centre three — spacing D, cone height h, seed
// radius.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/phyllotaxis.hpp"

#include <array>
#include <cmath>

namespace anthesis {

// The growth functions of one flower. A parameter change at time t continues each changed
// channel from its value at t (GrowthFunction::change), so the past is kept.
struct FlowerGrowth {
    std::array<GrowthFunction, 5> petal;
    std::array<GrowthFunction, 3> centre;

    FlowerGrowth() = default;
    explicit FlowerGrowth(const Parameters& params) {
        for (std::size_t c = 0; c < petal.size(); ++c) {
            const ChannelParams& ch = params.petal.growth.channels[c];
            petal[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
        }
        for (std::size_t c = 0; c < centre.size(); ++c) {
            const ChannelParams& ch = params.centre.channels[c];
            centre[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
        }
    }

    // Applies new final values and rates from time t on; returns whether anything changed.
    bool change(double t, const Parameters& old_params, const Parameters& new_params) {
        bool changed = false;
        auto apply = [&](GrowthFunction& g, const ChannelParams& a, const ChannelParams& b) {
            if (a.final_value != b.final_value || a.rate != b.rate) {
                g.change(t, b.final_value, b.rate);
                changed = true;
            }
        };
        for (std::size_t c = 0; c < petal.size(); ++c) {
            apply(petal[c], old_params.petal.growth.channels[c],
                  new_params.petal.growth.channels[c]);
        }
        for (std::size_t c = 0; c < centre.size(); ++c) {
            apply(centre[c], old_params.centre.channels[c], new_params.centre.channels[c]);
        }
        return changed;
    }
};

// How far in (inset, a fraction of the receptacle radius over all petals) and up (lift, cm)
// later petals sit, so overlaps agree with the priority order.
inline constexpr double kPetalInset = 0.04;
inline constexpr double kPetalLift = 0.02;

// The receptacle ring where the petals stand is the plane z = 0; the seed head rises from
// it to a cone of height h·N at the centre (seed k at z = h·(N + 1 − k)), so a larger h
// gives a cone flower such as Rudbeckia.
inline Flower grow_kinematic(const Parameters& params, const FlowerGrowth& growth, double time,
                             int frame = 0) {
    Flower flower;
    flower.frame = frame;
    flower.time = time;

    const double spacing = growth.centre[0].at(time).value;
    const double cone = growth.centre[1].at(time).value;
    const double seed_radius = growth.centre[2].at(time).value;
    const int n_seeds = params.centre.seeds;
    SpiralParams head;
    head.D = spacing;
    head.h = 0.0;
    flower.seeds.reserve(static_cast<std::size_t>(n_seeds));
    for (int k = 1; k <= n_seeds; ++k) {
        Vec3 p = organ_position(SpiralModel::Vogel, k, head);
        p.z() = cone * (n_seeds + 1 - k);
        flower.seeds.push_back({p, seed_radius});
    }

    std::array<GrowthSample, 5> sample;
    std::array<double, 5> progress{};
    for (std::size_t c = 0; c < sample.size(); ++c) {
        sample[c] = growth.petal[c].at(time);
        progress[c] = growth.petal[c].progress(time);
    }
    const PetalGrowthParams& g = params.petal.growth;
    auto relative = [&](PetalChannel c) {  // factor now over factor in the bud, minus one
        const double initial = g[c].initial;
        return initial == 0.0 ? 0.0 : sample[static_cast<std::size_t>(c)].value / initial - 1.0;
    };
    const double grow_length = relative(PetalChannel::Length);
    const double grow_width = relative(PetalChannel::Width);
    const double grow_depth = relative(PetalChannel::Curvature);
    const double opening =
        deg_to_rad(sample[static_cast<std::size_t>(PetalChannel::Opening)].value);

    // The bud petal in its own frame, and the length of its tip above the base.
    const BezierPatch& bud = params.petal.control_points;
    double tip_length = 0.0;
    for (const Vec3& q : bud.p) {
        tip_length = std::max(tip_length, q.z());
    }
    const std::array<double, 16> weights = growth_weights(params.petal.shape);
    BezierPatch grown;
    for (std::size_t k = 0; k < 16; ++k) {
        const double w = weights[k];
        const Vec3& q = bud.p[k];
        grown.p[k] = Vec3(q.x() * (1.0 + w * grow_width), q.y() * (1.0 + w * grow_depth),
                          q.z() + w * grow_length * tip_length);
    }

    const auto bases = petal_bases(params.petal.count, n_seeds, head, kPetalInset, kPetalLift);
    flower.petals.reserve(bases.size());
    for (const PetalBase& b : bases) {
        // Opening turns the petal about its hinge (e_wid) at the base: positive angles tip
        // it outwards, away from the axis; negative ones lean it in over the centre.
        PetalBase open = b;
        const Vec3 outward = -b.e_dep;
        open.e_len = std::cos(opening) * b.e_len + std::sin(opening) * outward;
        open.e_dep = open.e_len.cross(open.e_wid);
        PetalState petal;
        petal.index = b.index;
        petal.base_angle_deg = wrap_deg(b.angle_deg);
        for (std::size_t k = 0; k < 16; ++k) {
            petal.patch.p[k] = to_world(open, grown.p[k]);
        }
        petal.progress = progress;
        for (std::size_t c = 0; c < 5; ++c) {
            petal.value[c] = sample[c].value;
        }
        flower.petals.push_back(petal);
    }
    return flower;
}

// The bud: the flower at time 0.
inline Flower make_flower(const Parameters& params) {
    return grow_kinematic(params, FlowerGrowth(params), 0.0, 0);
}

}  // namespace anthesis
