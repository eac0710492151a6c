// Kinematic growth (the thesis's early model, MODEL.md §5): the growth functions move
// the control points directly, with no physics. Every petal has five channels — length,
// width, curvature, opening, mass — and the centre three — spacing D, cone height h, seed
// radius. The bud's pose is drawn here; it is found by bud_nesting.hpp (make_growth).
#pragma once

#include "anthesis/detail/random.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/phyllotaxis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace anthesis {

// A petal's place in the bud (nest_bud): its scale about the receptacle's centre, and its
// lean, degrees added to its opening. Both fade as the petal opens: the scale by nest_at,
// the lean likewise (bud_opening), so the open flower is the same with or without them.
// Its wrap, 0..1, bends it across its width around the flower's axis (each row onto the
// circle about the axis through the row's middle, the cup across the width flattened),
// so that nested petals lie on concentric arcs however far they overlap; it fades too.
// Its narrowing, 0..1, takes that share off its width (a dense bud's petals are rolled
// up), fading late (unroll_at).
struct BudPose {
    double scale = 1.0;
    double lean = 0.0;
    double wrap = 0.0;
    double narrow = 0.0;

    BudPose() = default;
    BudPose(double scale_, double lean_ = 0.0, double wrap_ = 0.0,  // NOLINT: from a scale
            double narrow_ = 0.0)
        : scale(scale_), lean(lean_), wrap(wrap_), narrow(narrow_) {}
};

// How far an opening channel with these end values has come at the angle `opening`,
// 0..1 (0 for a channel that does not move): what the bud's pose fades with.
inline double opening_progress(double initial, double final, double opening) {
    return final == initial ? 0.0 : std::clamp((opening - initial) / (final - initial), 0.0, 1.0);
}

// The opening a petal is drawn at for an opening channel value `opening`: the value plus
// the bud's lean, faded as nest_at fades the scale (the lean times 1 − progress).
inline double bud_opening(double lean, double initial, double final, double opening) {
    if (lean == 0.0) {
        return opening;
    }
    return opening + lean * (1.0 - opening_progress(initial, final, opening));
}

// The parameters of a flower's sepal whorl (MODEL.md §6.6): the flower's, with its `petal`
// the sepals (SepalParams is a PetalParams) and its placement from theirs, so that every
// per-petal function (petal_point, targets, a petal's steps, collision avoidance) serves
// the sepals unchanged. The sepals persist: they neither wilt nor fall.
inline Parameters sepal_whorl(const Parameters& params) {
    Parameters s = params;
    s.petal = params.sepals;
    s.sepals.enabled = false;
    s.placement.turn_deg =
        params.sepals.turn * petal_divergence_deg(std::max(1, params.petal.count));
    s.placement.outset = params.sepals.outset;
    s.placement.drop = params.sepals.drop;
    s.physics.wilt.enabled = false;
    s.physics.fall.enabled = false;
    return s;
}

// The growth functions of one flower. A parameter change at time t continues each changed
// channel from its value at t (GrowthFunction::change), so the past is kept.
struct FlowerGrowth {
    std::array<GrowthFunction, 5> petal;
    std::array<GrowthFunction, 3> centre;
    // Per petal in priority order, the scale about the receptacle's centre that nests the
    // bud and the lean (degrees added to the bud's opening) that keeps its tip from
    // crossing the axis (bud_nesting.hpp); empty: every petal at scale 1, lean 0.
    std::vector<double> nest, lean, wrap;
    double narrow = 0.0;  // every petal's (BudPose::narrow)
    // The sepal whorl's growth functions and bud pose, with the flower's centre (one entry
    // where the sepals are enabled, else none): what sepal_whorl()'s parameters grow with.
    std::vector<FlowerGrowth> sepals;
    // Every organ's bud held to its shape until it opens (petal_step.hpp bud_hold), not only
    // a wrapped one's: the sepal whorl's.
    bool hold_bud = false;

    double nest_of(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < nest.size()
                   ? nest[static_cast<std::size_t>(index)]
                   : 1.0;
    }
    double lean_of(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < lean.size()
                   ? lean[static_cast<std::size_t>(index)]
                   : 0.0;
    }
    double wrap_of(int index) const {
        return index >= 0 && static_cast<std::size_t>(index) < wrap.size()
                   ? wrap[static_cast<std::size_t>(index)]
                   : 0.0;
    }
    // The bud as the preset's shape alone gives it: no pose (tests, comparisons).
    void clear_pose() {
        nest.clear();
        lean.clear();
        wrap.clear();
        narrow = 0.0;
    }
    // All of them, as petal_point() takes them.
    BudPose bud_of(int index) const {
        return {nest_of(index), lean_of(index), wrap_of(index), narrow};
    }

    FlowerGrowth() = default;
    // The growth functions of `params` alone, with no pose (every petal at scale 1, lean
    // 0): what the bud is nested from. A flower's growth, its bud nested, is make_growth()
    // (bud_nesting.hpp).
    static FlowerGrowth unposed(const Parameters& params) {
        FlowerGrowth g;
        for (std::size_t c = 0; c < g.petal.size(); ++c) {
            const ChannelParams& ch = params.petal.growth.channels[c];
            g.petal[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
        }
        for (std::size_t c = 0; c < g.centre.size(); ++c) {
            const ChannelParams& ch = params.centre.channels[c];
            g.centre[c] = GrowthFunction(ch.initial, ch.final_value, ch.rate);
        }
        return g;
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
        if (!sepals.empty()) {
            changed = sepals.front().change(t, sepal_whorl(old_params), sepal_whorl(new_params)) ||
                      changed;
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
    return 1.0 - (1.0 - nest) * (1.0 - opening_progress(initial, final, opening));
}

// The share of its width a petal rolled narrower in the bud (BudPose::narrow) has at an
// opening angle `opening`: 1 − narrow·(1 − progress²). It unrolls late, as a rolled petal
// does once it has left the bud: widening early, a dense bud's petals pressed into each
// other's room while they still stood together (a sunflower's 34 rays held back to 0.74
// of their growth).
inline double unroll_at(double narrow, double initial, double final, double opening) {
    const double progress = opening_progress(initial, final, opening);
    return 1.0 - narrow * (1.0 - progress * progress);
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
// A whorl's base moved by its placement (Parameters::placement: none for the petals):
// turned about the axis, out and down.
inline PetalBase placed_base(PetalBase b, const WhorlPlacement& at) {
    if (at == WhorlPlacement{}) {
        return b;
    }
    b.angle_deg += at.turn_deg;
    const double theta = deg_to_rad(wrap_deg(b.angle_deg));
    const double c = std::cos(theta), s = std::sin(theta);
    const double r = std::hypot(b.origin.x(), b.origin.y()) + at.outset;
    b.origin = Vec3(r * c, r * s, b.origin.z() - at.drop);
    b.e_wid = Vec3(-s, c, 0.0);
    b.e_dep = b.e_len.cross(b.e_wid);
    return b;
}

inline std::vector<PetalBase> petal_bases_at(const Parameters& params, const FlowerGrowth& growth,
                                             double time) {
    SpiralParams head;
    head.D = growth.centre[0].at(time).value;
    head.h = 0.0;
    std::vector<PetalBase> bases =
        petal_bases(params.petal.count, params.centre.seeds, head, 0.0, kPetalLift);
    for (PetalBase& b : bases) {
        b = placed_base(b, params.placement);
    }
    return bases;
}

// Petal `petal`'s base alone at time t (petal_bases_at()[petal]).
inline PetalBase petal_base_at(const Parameters& params, const FlowerGrowth& growth,
                               std::size_t petal, double time) {
    SpiralParams head;
    head.D = growth.centre[0].at(time).value;
    head.h = 0.0;
    return placed_base(petal_base(static_cast<int>(petal), params.petal.count, params.centre.seeds,
                                  head, 0.0, kPetalLift),
                       params.placement);
}

// A petal's 16 control points in world coordinates for channel values `v`: the bud petal
// with each point grown by its row's weight in length, width and depth (`depth_scale`
// flattens the cup further, as wilting does), then turned about its hinge at the base by
// the opening angle — positive tips it outwards, away from the axis; negative leans it in
// over the centre.
// Per control point, its own channel values: in the collision-avoiding model each point
// grows on its own clock (MODEL.md §5.5).
using PointValues = std::array<ShapeValues, kPatchPoints>;

// One petal's own variation (PetalVariation), drawn from the preset's seed and the petal's
// index: its growth in length times `length`, and at full opening its tip twisted by
// `twist` and bent out by `droop` (radians).
struct PetalQuirk {
    double length = 1.0;
    double twist = 0.0;
    double droop = 0.0;
};

inline PetalQuirk petal_quirk(const Parameters& params, int petal) {
    const PetalVariation& v = params.petal.variation;
    if (v == PetalVariation{}) {
        return {};
    }
    auto draw = [&](std::uint64_t salt) {  // uniform in [−1, 1)
        const std::uint64_t key =
            params.seed ^ (0x50455441ULL * (static_cast<std::uint64_t>(petal) + 1) + salt);
        return 2.0 * detail::unit_double(detail::splitmix(key)) - 1.0;
    };
    return {1.0 + v.length * draw(0x4C454E47ULL), deg_to_rad(v.twist_deg * draw(0x54574953ULL)),
            deg_to_rad(v.droop_deg * 0.5 * (1.0 + draw(0x44524F4FULL)))};
}

// What placing a petal's points needs of the parameters, worked out once: the growth
// weights of the shape and the bud's tip height.
struct PetalPointContext {
    std::array<double, kPatchPoints> weights{};
    double tip_length = 0.0;
    std::array<double, 4> row_depth{};  // each row's mean depth (y), for the bud's wrap

    explicit PetalPointContext(const Parameters& params)
        : weights(growth_weights(params.petal.shape)) {
        const auto& p = params.petal.control_points.p;
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            tip_length = std::max(tip_length, p[k].z());
            row_depth[k / 4] += 0.25 * p[k].y();
        }
    }
};

// Point k of petal_points() alone, with cos and sin of its opening angle (in radians, from
// bud_opening() of v[Opening] in degrees) given: points that share an angle share them.
inline Vec3 petal_point(const Parameters& params, const PetalPointContext& context,
                        const PetalBase& base, std::size_t k, const ShapeValues& vk,
                        double cos_open, double sin_open, double depth_scale, BudPose bud) {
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
    const double opening = vk[static_cast<std::size_t>(PetalChannel::Opening)];
    const double width_scale =
        unroll_at(bud.narrow, open_channel.initial, open_channel.final_value, opening);
    const PetalQuirk quirk = petal_quirk(params, base.index);
    Vec3 grown(q.x() * (1.0 + w * relative(PetalChannel::Width)) * width_scale,
               q.y() * (1.0 + w * relative(PetalChannel::Curvature)) * depth_scale,
               q.z() + w * relative(PetalChannel::Length) * quirk.length * context.tip_length);
    if (quirk.twist != 0.0 || quirk.droop != 0.0) {
        // Grown in with the opening, more towards the tip (the row's weight): a twist
        // about the midline (the local z axis), then a bend about the base's width axis
        // in the opening's sense (outwards).
        const double progress =
            opening_progress(open_channel.initial, open_channel.final_value, opening);
        const double twist = quirk.twist * w * progress, droop = quirk.droop * w * progress;
        const double ct = std::cos(twist), st = std::sin(twist);
        grown = Vec3(ct * grown.x() - st * grown.y(), st * grown.x() + ct * grown.y(), grown.z());
        const double cd = std::cos(droop), sd = std::sin(droop);
        grown = Vec3(grown.x(), cd * grown.y() - sd * grown.z(), cd * grown.z() + sd * grown.y());
    }
    const double scale =
        nest_at(bud.scale, open_channel.initial, open_channel.final_value, opening);
    Vec3 at = to_world(open, grown);
    if (bud.wrap != 0.0) {
        // Wrapped: the row's middle at the row's mean depth, and the row bent onto the
        // circle about the axis through it, its ends at their width over the distance from
        // the axis (no less than half the base's) as angles, its inner points where a cubic
        // follows that arc (4/3·tan(θ/4) along the end tangents).
        const double wrap =
            1.0 - nest_at(1.0 - bud.wrap, open_channel.initial, open_channel.final_value, opening);
        const std::size_t row = k / 4, col = k % 4;
        const double depth = grown.y() == 0.0 || q.y() == 0.0
                                 ? context.row_depth[row]
                                 : context.row_depth[row] * grown.y() / q.y();
        const Vec3 middle = to_world(open, Vec3(0.0, depth, grown.z()));
        const double radius = std::hypot(middle.x(), middle.y());
        const double d = std::max(radius, 0.5 * std::hypot(base.origin.x(), base.origin.y()));
        auto width_of = [&](std::size_t kk) {
            return params.petal.control_points.p[kk].x() *
                   (1.0 + context.weights[kk] * relative(PetalChannel::Width)) * width_scale;
        };
        const double phi_a = d > 0.0 ? width_of(4 * row) / d : 0.0;
        const double phi_b = d > 0.0 ? width_of(4 * row + 3) / d : 0.0;
        auto turned = [&](double phi, const Vec3& v) {
            const double c = std::cos(phi), sn = std::sin(phi);
            return Vec3(c * v.x() - sn * v.y(), sn * v.x() + c * v.y(), v.z());
        };
        const Vec3 along = radius > 0.0 ? Vec3(-middle.y(), middle.x(), 0.0) : Vec3::Zero();
        const double reach = 4.0 / 3.0 * std::tan(0.25 * (phi_b - phi_a));
        Vec3 wrapped;
        if (col == 0 || col == 1) {
            wrapped = turned(phi_a, middle) + (col == 1 ? reach : 0.0) * turned(phi_a, along);
        } else {
            wrapped = turned(phi_b, middle) - (col == 2 ? reach : 0.0) * turned(phi_b, along);
        }
        at = (1.0 - wrap) * at + wrap * wrapped;
    }
    return scale * (at - lift) + lift;
}

// The opening, in degrees, that petal_point() draws for channel values `vk`.
inline double drawn_opening(const Parameters& params, const ShapeValues& vk, BudPose bud) {
    const ChannelParams& open = params.petal.growth[PetalChannel::Opening];
    return bud_opening(bud.lean, open.initial, open.final_value,
                       vk[static_cast<std::size_t>(PetalChannel::Opening)]);
}

inline Vec3 petal_point(const Parameters& params, const PetalPointContext& context,
                        const PetalBase& base, std::size_t k, const ShapeValues& vk,
                        double depth_scale = 1.0, BudPose bud = {}) {
    const double opening = deg_to_rad(drawn_opening(params, vk, bud));
    return petal_point(params, context, base, k, vk, std::cos(opening), std::sin(opening),
                       depth_scale, bud);
}

inline std::array<Vec3, kPatchPoints> petal_points(const Parameters& params, const PetalBase& base,
                                                   const PointValues& v, double depth_scale = 1.0,
                                                   BudPose bud = {}) {
    const PetalPointContext context(params);
    std::array<Vec3, kPatchPoints> out;
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        out[k] = petal_point(params, context, base, k, v[k], depth_scale, bud);
    }
    return out;
}

// Every point with the same channel values.
inline std::array<Vec3, kPatchPoints> petal_points(const Parameters& params, const PetalBase& base,
                                                   const ShapeValues& v, double depth_scale = 1.0,
                                                   BudPose bud = {}) {
    PointValues all;
    all.fill(v);
    return petal_points(params, base, all, depth_scale, bud);
}

// How much the seed head is scaled about the axis at time t so that it lies inside the ring
// where the petals stand: the spiral's seed N at D·√N reaches a radius r further out, past
// the petals' place N + 1 once the seeds are larger than the spiral's step there, and the
// nested bud draws its inner petals' bases in towards the axis (nest_at). The head's rim
// (D·√N + r) is brought to the innermost base less kHeadGap; 1 where it is inside already.
inline constexpr double kHeadGap = 0.01;  // cm between the head's rim and the petals' bases
inline double head_fit(const Parameters& params, const FlowerGrowth& growth, double time) {
    const int n_seeds = params.centre.seeds;
    if (n_seeds <= 0 || params.petal.count <= 0) {
        return 1.0;
    }
    const double rim = growth.centre[0].at(time).value * std::sqrt(static_cast<double>(n_seeds)) +
                       growth.centre[2].at(time).value;
    if (rim <= 0.0) {
        return 1.0;
    }
    const ChannelParams& open = params.petal.growth[PetalChannel::Opening];
    const double opening =
        growth.petal[static_cast<std::size_t>(PetalChannel::Opening)].at(time).value;
    double ring = std::numeric_limits<double>::infinity();
    const std::vector<PetalBase> bases = petal_bases_at(params, growth, time);
    for (std::size_t i = 0; i < bases.size(); ++i) {
        const double nest =
            nest_at(growth.nest_of(static_cast<int>(i)), open.initial, open.final_value, opening);
        ring = std::min(ring, nest * std::hypot(bases[i].origin.x(), bases[i].origin.y()));
    }
    return std::clamp((ring - kHeadGap) / rim, 0.0, 1.0);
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
    const double fit = head_fit(params, growth, time);
    std::vector<Seed> seeds;
    seeds.reserve(static_cast<std::size_t>(n_seeds));
    for (int k = 1; k <= n_seeds; ++k) {
        Vec3 p = organ_position(SpiralModel::Vogel, k, head);
        p.z() = cone * (n_seeds + 1 - k);
        seeds.push_back({Vec3(fit * p.x(), fit * p.y(), p.z()), fit * seed_radius});
    }
    return seeds;
}

// Whether a flower grows a sepal whorl: enabled, and its growth functions made for it
// (make_growth gives them; FlowerGrowth::unposed alone does not).
inline bool has_sepals(const Parameters& params, const FlowerGrowth& growth) {
    return params.sepals.enabled && !growth.sepals.empty();
}

// One whorl of a flower's frame (0 the petals, 1 the sepals) as a flower of its own: its
// organs indexed from 0 as their whorl's parameters know them, the pairs of them found
// colliding likewise (pairs across the whorls are left out: they are found again).
inline Flower whorl_of(const Flower& f, int whorl) {
    Flower out = f;
    out.petals.clear();
    out.collisions.clear();
    int first = -1;
    for (std::size_t q = 0; q < f.petals.size(); ++q) {
        if (f.petals[q].whorl == whorl) {
            if (first < 0) {
                first = static_cast<int>(q);
            }
            out.petals.push_back(f.petals[q]);
            out.petals.back().index = static_cast<int>(out.petals.size()) - 1;
            out.petals.back().whorl = 0;
        }
    }
    const int n = static_cast<int>(out.petals.size());
    for (const auto& [a, b] : f.collisions) {
        if (a >= first && a < first + n && b >= first && b < first + n) {
            out.collisions.emplace_back(a - first, b - first);
        }
    }
    return out;
}

// A flower's petals and its sepals (MODEL.md §6.6) as one frame: the petals first, then the
// sepals, marked whorl 1 and indexed after the petals, their collisions likewise; the
// seeds, time and the rest are the petals' frame's, the costs the sum of both.
inline Flower join_whorls(Flower petals, const Flower& sepals) {
    const int n = static_cast<int>(petals.petals.size());
    for (const PetalState& s : sepals.petals) {
        petals.petals.push_back(s);
        petals.petals.back().whorl = 1;
        petals.petals.back().index = n + s.index;
    }
    for (const auto& [a, b] : sepals.collisions) {
        petals.collisions.emplace_back(n + a, n + b);
    }
    Flower::Cost& c = petals.cost;
    const Flower::Cost& d = sepals.cost;
    c.simulate_ms += d.simulate_ms;
    c.avoid_ms += d.avoid_ms;
    c.query_ms += d.query_ms;
    c.trial_ms += d.trial_ms;
    c.pair_tests += d.pair_tests;
    c.hull_tests += d.hull_tests;
    c.triangle_tests += d.triangle_tests;
    c.trials += d.trials;
    c.kept += d.kept;
    return petals;
}

// The kinematic flower at time t: its petals and, where it has them, its sepals.
inline Flower grow_kinematic(const Parameters& params, const FlowerGrowth& growth, double time,
                             int frame = 0);

inline Flower grow_whorl_kinematic(const Parameters& params, const FlowerGrowth& growth,
                                   double time, int frame) {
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
        petal.patch.p = petal_points(params, b, shape, 1.0, growth.bud_of(b.index));
        petal.outline = params.petal.outline;
        petal.progress = progress;
        petal.value = value;
        flower.petals.push_back(petal);
    }
    return flower;
}

inline Flower grow_kinematic(const Parameters& params, const FlowerGrowth& growth, double time,
                             int frame) {
    Flower flower = grow_whorl_kinematic(params, growth, time, frame);
    if (has_sepals(params, growth)) {
        flower = join_whorls(
            std::move(flower),
            grow_whorl_kinematic(sepal_whorl(params), growth.sepals.front(), time, frame));
    }
    return flower;
}

}  // namespace anthesis
