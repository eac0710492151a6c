// Kinematic growth (THESIS.md ch. 4.5, the thesis's early model): the growth functions move
// the control points directly, with no physics. Every petal has five channels — length,
// width, curvature, opening, mass — and the centre three — spacing D, cone height h, seed
// radius.
#pragma once

#include "anthesis/collision.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/phyllotaxis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace anthesis {

// The growth functions of one flower. A parameter change at time t continues each changed
// channel from its value at t (GrowthFunction::change), so the past is kept.
struct FlowerGrowth {
    std::array<GrowthFunction, 5> petal;
    std::array<GrowthFunction, 3> centre;
    // Per petal in priority order, the scale about the receptacle's centre that nests the
    // bud (nest_bud); empty: every petal at 1.
    std::vector<double> nest;

    double nest_of(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < nest.size()
                   ? nest[static_cast<std::size_t>(index)]
                   : 1.0;
    }

    FlowerGrowth() = default;
    // The growth functions of `params`, and the bud nested (nest_bud, below).
    explicit FlowerGrowth(const Parameters& params);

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

// How far up (cm) each later petal's base sits, so overlaps agree with the priority order;
// how far in is the nesting (FlowerGrowth::nest).
inline constexpr double kPetalLift = 0.02;

// The bud's nesting scale `nest` (FlowerGrowth::nest) fades as the petal opens: at an
// opening angle `opening` between the channel's `initial` and `final` values the point is
// scaled by 1 − (1 − nest)·(1 − progress), so the nested inner petals of the bud grow back
// to full size as they open out of it (README, "Bud nesting fades"). A channel that does not
// move keeps the bud's scale.
inline double nest_at(double nest, double initial, double final, double opening) {
    if (nest == 1.0 || final == initial) {
        return nest;
    }
    const double progress = std::clamp((opening - initial) / (final - initial), 0.0, 1.0);
    return 1.0 - (1.0 - nest) * (1.0 - progress);
}

// The values of a petal's length, width, curvature and opening channels at one moment
// (the mass channel does not shape it).
using ShapeValues = std::array<double, 4>;

inline ShapeValues shape_values(const FlowerGrowth& growth, double time) {
    ShapeValues v{};
    for (std::size_t c = 0; c < v.size(); ++c) {
        v[c] = growth.petal[c].at(time).value;
    }
    return v;
}

// Where the petals stand at time t: after the last seed of a head whose spacing D has
// grown to its value at t.
inline std::vector<PetalBase> petal_bases_at(const Parameters& params, const FlowerGrowth& growth,
                                             double time) {
    SpiralParams head;
    head.D = growth.centre[0].at(time).value;
    head.h = 0.0;
    return petal_bases(params.petal.count, params.centre.seeds, head, 0.0, kPetalLift);
}

// Petal `petal`'s base alone at time t (petal_bases_at()[petal]).
inline PetalBase petal_base_at(const Parameters& params, const FlowerGrowth& growth,
                               std::size_t petal, double time) {
    SpiralParams head;
    head.D = growth.centre[0].at(time).value;
    head.h = 0.0;
    return petal_base(static_cast<int>(petal), params.petal.count, params.centre.seeds, head, 0.0,
                      kPetalLift);
}

// A petal's 16 control points in world coordinates for channel values `v`: the bud petal
// with each point grown by its row's weight in length, width and depth (`depth_scale`
// flattens the cup further, as wilting does), then turned about its hinge at the base by
// the opening angle — positive tips it outwards, away from the axis; negative leans it in
// over the centre.
// Per control point, its own channel values: in the collision-avoiding model each point
// grows on its own clock (DESIGN.md "Per-point growth state").
using PointValues = std::array<ShapeValues, 16>;

// What placing a petal's points needs of the parameters, worked out once: the growth
// weights of the shape and the bud's tip height.
struct PetalPointContext {
    std::array<double, 16> weights{};
    double tip_length = 0.0;

    explicit PetalPointContext(const Parameters& params)
        : weights(growth_weights(params.petal.shape)) {
        for (const Vec3& q : params.petal.control_points.p) {
            tip_length = std::max(tip_length, q.z());
        }
    }
};

// Point k of petal_points() alone, with cos and sin of its opening angle (in radians, from
// v[Opening] in degrees) given: points that share an angle share them.
inline Vec3 petal_point(const Parameters& params, const PetalPointContext& context,
                        const PetalBase& base, std::size_t k, const ShapeValues& vk,
                        double cos_open, double sin_open, double depth_scale, double nest) {
    const PetalGrowthParams& g = params.petal.growth;
    auto relative = [&](PetalChannel c) {  // now over bud, less 1
        const double initial = g[c].initial;
        return initial == 0.0 ? 0.0 : vk[static_cast<std::size_t>(c)] / initial - 1.0;
    };
    // Nested: scaled about the receptacle's centre (the origin); the lift is kept.
    const Vec3 lift(0.0, 0.0, base.origin.z());
    const ChannelParams& open_channel = g[PetalChannel::Opening];
    PetalBase open = base;
    open.e_len = cos_open * base.e_len - sin_open * base.e_dep;
    open.e_dep = open.e_len.cross(open.e_wid);
    const double w = context.weights[k];
    const Vec3& q = params.petal.control_points.p[k];
    const Vec3 grown(q.x() * (1.0 + w * relative(PetalChannel::Width)),
                     q.y() * (1.0 + w * relative(PetalChannel::Curvature)) * depth_scale,
                     q.z() + w * relative(PetalChannel::Length) * context.tip_length);
    const double scale = nest_at(nest, open_channel.initial, open_channel.final_value,
                                 vk[static_cast<std::size_t>(PetalChannel::Opening)]);
    return scale * (to_world(open, grown) - lift) + lift;
}

inline Vec3 petal_point(const Parameters& params, const PetalPointContext& context,
                        const PetalBase& base, std::size_t k, const ShapeValues& vk,
                        double depth_scale = 1.0, double nest = 1.0) {
    const double opening = deg_to_rad(vk[static_cast<std::size_t>(PetalChannel::Opening)]);
    return petal_point(params, context, base, k, vk, std::cos(opening), std::sin(opening),
                       depth_scale, nest);
}

inline std::array<Vec3, 16> petal_points(const Parameters& params, const PetalBase& base,
                                         const PointValues& v, double depth_scale = 1.0,
                                         double nest = 1.0) {
    const PetalPointContext context(params);
    std::array<Vec3, 16> out;
    for (std::size_t k = 0; k < 16; ++k) {
        out[k] = petal_point(params, context, base, k, v[k], depth_scale, nest);
    }
    return out;
}

// Every point with the same channel values.
inline std::array<Vec3, 16> petal_points(const Parameters& params, const PetalBase& base,
                                         const ShapeValues& v, double depth_scale = 1.0,
                                         double nest = 1.0) {
    PointValues all;
    all.fill(v);
    return petal_points(params, base, all, depth_scale, nest);
}

// The receptacle ring where the petals stand is the plane z = 0; the seed head rises from
// it to a cone of height h·N at the centre (seed k at z = h·(N + 1 − k)), so a larger h
// gives a cone flower such as Rudbeckia.
inline std::vector<Seed> seeds_at(const Parameters& params, const FlowerGrowth& growth,
                                  double time) {
    const double cone = growth.centre[1].at(time).value;
    const double seed_radius = growth.centre[2].at(time).value;
    const int n_seeds = params.centre.seeds;
    SpiralParams head;
    head.D = growth.centre[0].at(time).value;
    head.h = 0.0;
    std::vector<Seed> seeds;
    seeds.reserve(static_cast<std::size_t>(n_seeds));
    for (int k = 1; k <= n_seeds; ++k) {
        Vec3 p = organ_position(SpiralModel::Vogel, k, head);
        p.z() = cone * (n_seeds + 1 - k);
        seeds.push_back({p, seed_radius});
    }
    return seeds;
}

inline Flower grow_kinematic(const Parameters& params, const FlowerGrowth& growth, double time,
                             int frame = 0) {
    Flower flower;
    flower.frame = frame;
    flower.time = time;
    flower.seeds = seeds_at(params, growth, time);

    std::array<double, 5> progress{}, value{};
    for (std::size_t c = 0; c < progress.size(); ++c) {
        progress[c] = growth.petal[c].progress(time);
        value[c] = growth.petal[c].at(time).value;
    }
    const ShapeValues shape = shape_values(growth, time);
    const auto bases = petal_bases_at(params, growth, time);
    flower.petals.reserve(bases.size());
    for (const PetalBase& b : bases) {
        PetalState petal;
        petal.index = b.index;
        petal.base_angle_deg = wrap_deg(b.angle_deg);
        petal.patch.p = petal_points(params, b, shape, 1.0, growth.nest_of(b.index));
        petal.progress = progress;
        petal.value = value;
        flower.petals.push_back(petal);
    }
    return flower;
}

// Nests the bud in priority order (THESIS.md ch. 7: the bud must start free of
// intersections): each petal is scaled about the receptacle's centre, at least
// `petals.nesting` smaller than the one before it and further, in steps of that size, until
// it meets none of the earlier petals (the exact checker at 24 steps). Scales stop at 0.2;
// a bud that cannot be nested by then is left as it is there.
// A candidate is tested against an earlier petal by their boxes, then the hulls of their
// control nets (apart hulls hold apart surfaces), and only then by the exact checker, each
// petal's triangle tree built the first time it is needed. Steps finer than 0.01 are
// scanned 0.01 at a time, and the first clear scale found is refined by bisection on the
// grid of the step between it and the last that met a petal: a smaller petal nests deeper,
// so where the meeting ends in between is where the step-by-step scan would stop, at a
// cost of tens of candidates instead of up to 0.8 / step.
inline std::vector<double> nest_bud(const Parameters& params, const FlowerGrowth& growth) {
    const int n = params.petal.count;
    std::vector<double> scale(static_cast<std::size_t>(std::max(0, n)), 1.0);
    const double step = params.petal.nesting;
    if (n <= 1 || step <= 0.0) {
        return scale;
    }
    const auto bases = petal_bases_at(params, growth, 0.0);
    const ShapeValues bud = shape_values(growth, 0.0);
    struct Placed {
        BezierPatch patch;
        Box3 box;
        std::optional<TriangleTree> tree;
    };
    std::vector<Placed> placed;
    auto tree_of = [](std::optional<TriangleTree>& tree, const BezierPatch& patch) {
        if (!tree) {
            tree.emplace(patch_mesh(patch, 24));
        }
        return &*tree;
    };
    constexpr double kSmallest = 0.2, kCoarse = 0.01;
    for (int k = 0; k < n; ++k) {
        const auto uk = static_cast<std::size_t>(k);
        Placed candidate;
        auto clear_at = [&](double c) {
            candidate.patch.p = petal_points(params, bases[uk], bud, 1.0, c);
            candidate.box = candidate.patch.bounds();
            candidate.tree.reset();
            for (Placed& e : placed) {
                if (e.box.intersects(candidate.box) &&
                    hulls_overlap(e.patch.p.data(), 16, candidate.patch.p.data(), 16) &&
                    tree_of(candidate.tree, candidate.patch)
                        ->intersects(*tree_of(e.tree, e.patch))) {
                    return false;
                }
            }
            return true;
        };
        double c = k == 0 ? 1.0 : std::max(kSmallest, scale[uk - 1] - step);
        if (step >= kCoarse || k == 0) {
            while (!clear_at(c) && c > kSmallest) {
                c = std::max(kSmallest, c - step);
            }
        } else {
            const double c0 = c;
            const auto stride = static_cast<long>(std::ceil(kCoarse / step));
            auto at = [&](long m) {
                return std::max(kSmallest, c0 - static_cast<double>(m) * step);
            };
            long m = 0, met = -1;  // met: the last grid index found meeting a petal
            bool clear = clear_at(at(m));
            while (!clear && at(m) > kSmallest) {
                met = m;
                m += stride;
                clear = clear_at(at(m));
            }
            if (clear && met >= 0) {
                while (m - met > 1) {
                    const long mid = met + (m - met) / 2;
                    (clear_at(at(mid)) ? m : met) = mid;
                }
            }
            c = at(m);
            clear_at(c);  // the candidate left as the one placed
        }
        scale[uk] = c;
        placed.push_back(std::move(candidate));
    }
    return scale;
}

inline FlowerGrowth::FlowerGrowth(const Parameters& params) {
    for (std::size_t c = 0; c < petal.size(); ++c) {
        const ChannelParams& ch = params.petal.growth.channels[c];
        petal[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
    }
    for (std::size_t c = 0; c < centre.size(); ++c) {
        const ChannelParams& ch = params.centre.channels[c];
        centre[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
    }
    nest = nest_bud(params, *this);
}

// The bud: the flower at time 0.
inline Flower make_flower(const Parameters& params) {
    return grow_kinematic(params, FlowerGrowth(params), 0.0, 0);
}

}  // namespace anthesis
