// Kinematic growth (the thesis's early model, MODEL.md §5): the growth functions move
// the control points directly, with no physics. Every petal has five channels — length,
// width, curvature, opening, mass — and the centre three — spacing D, cone height h, seed
// radius.
#pragma once

#include "anthesis/exact_check.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/hull_hierarchy.hpp"
#include "anthesis/hull_query.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/triangle_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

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

// The growth functions of one flower. A parameter change at time t continues each changed
// channel from its value at t (GrowthFunction::change), so the past is kept.
struct FlowerGrowth {
    std::array<GrowthFunction, 5> petal;
    std::array<GrowthFunction, 3> centre;
    // Per petal in priority order, the scale about the receptacle's centre that nests the
    // bud and the lean (degrees added to the bud's opening) that keeps its tip from
    // crossing the axis (nest_bud); empty: every petal at scale 1, lean 0.
    std::vector<double> nest, lean, wrap;
    double narrow = 0.0;  // every petal's (BudPose::narrow)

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
// grows on its own clock (MODEL.md §5.5).
using PointValues = std::array<ShapeValues, kPatchPoints>;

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
    const Vec3 grown(q.x() * (1.0 + w * relative(PetalChannel::Width)) * width_scale,
                     q.y() * (1.0 + w * relative(PetalChannel::Curvature)) * depth_scale,
                     q.z() + w * relative(PetalChannel::Length) * context.tip_length);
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
        petal.patch.p = petal_points(params, b, shape, 1.0, growth.bud_of(b.index));
        petal.progress = progress;
        petal.value = value;
        flower.petals.push_back(petal);
    }
    return flower;
}

// The exact checker's steps per side in nest_bud: coarser than kExactCheckSteps, the
// resolution every preset's nested bud was found clear at (a finer one would nest some
// buds differently).
inline constexpr int kNestSteps = 24;

// Nests the bud in priority order (MODEL.md §6.1–6.2: the bud must start free of
// intersections): each petal is scaled about the receptacle's centre, at least
// `petals.nesting` smaller than the one before it and further, in steps of that size, until
// it meets none of the earlier petals (the exact checker at kNestSteps). Scales stop at 0.2;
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
            tree.emplace(patch_mesh(patch, kNestSteps));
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
                    hulls_overlap(e.patch.p.data(), kPatchPoints, candidate.patch.p.data(),
                                  kPatchPoints) &&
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

// A bud's petals as placed one by one in priority order, each tested against those placed
// before it: by their boxes, then by the hierarchy (hull_hierarchy.hpp: the hulls of ever
// smaller sub-patches, then the triangles of the leaves, at the exact checker's
// resolution of kBudSteps), the search stopping at the first point found meeting.
inline constexpr int kBudSteps = kExactCheckSteps;  // the hierarchy's: depth 3, 4-step leaves

class BudPlacement {
  public:
    // `gap` > 0: patches closer than that (cm) meet too.
    explicit BudPlacement(double gap = 0.0) : gap_(gap) {}

    // How many placed petals `patch` meets (counting stops at `most`); each one's index
    // in the order placed is added to `which` when given.
    int meets(const BezierPatch& patch, int most = 1 << 30, std::vector<int>* which = nullptr) {
        candidate_.reset(patch);
        candidate_box_ = patch.bounds();
        const HierarchyParams hp{3, kBudSteps / 8, gap_, false, true, 1};
        const Box3 grown(candidate_box_.min() - Vec3::Constant(gap_),
                         candidate_box_.max() + Vec3::Constant(gap_));
        int met = 0;
        for (std::size_t q = 0; q < placed_.size() && met < most; ++q) {
            if (boxes_[q].intersects(grown) &&
                patch_collision(placed_[q], candidate_, hp).collide) {
                ++met;
                if (which != nullptr) {
                    which->push_back(static_cast<int>(q));
                }
            }
        }
        return met;
    }
    bool clear(const BezierPatch& patch) { return meets(patch, 1) == 0; }
    void place(const BezierPatch& patch) {
        placed_.emplace_back(patch);
        boxes_.push_back(patch.bounds());
    }

  private:
    double gap_;
    std::vector<PatchTree> placed_;
    std::vector<Box3> boxes_;
    PatchTree candidate_;
    Box3 candidate_box_;
};

// Whether the bud with these poses has no two petals meeting (BudPlacement).
inline bool bud_clear(const Parameters& params, const FlowerGrowth& growth,
                      const std::vector<double>& scale, const std::vector<double>& lean) {
    const auto bases = petal_bases_at(params, growth, 0.0);
    const ShapeValues bud = shape_values(growth, 0.0);
    BudPlacement placed;
    for (std::size_t k = 0; k < bases.size(); ++k) {
        BezierPatch patch;
        patch.p =
            petal_points(params, bases[k], bud, 1.0,
                         {k < scale.size() ? scale[k] : 1.0, k < lean.size() ? lean[k] : 0.0});
        if (!placed.clear(patch)) {
            return false;
        }
        placed.place(patch);
    }
    return true;
}

// The least lean (degrees, a whole number, at most `most`) at which every control point
// of the bud petal lies at least `margin` out from the axis on its own side: the petal
// then leans in over the centre as far as it can without its tip crossing the axis.
inline double axis_lean(const Parameters& params, const PetalBase& base, const ShapeValues& bud,
                        double margin, double most) {
    const Vec3 out(base.origin.x(), base.origin.y(), 0.0);
    const Vec3 u = out.norm() > 0.0 ? Vec3(out.normalized()) : Vec3::UnitX();
    for (double lean = 0.0; lean < most; lean += 1.0) {
        const auto points = petal_points(params, base, bud, 1.0, {1.0, lean});
        bool off = true;
        for (const Vec3& q : points) {
            off = off && q.x() * u.x() + q.y() * u.y() >= margin;
        }
        if (off) {
            return lean;
        }
    }
    return most;
}

// The bud made clear of intersections for any petal count, shape and opening (README,
// "The bud"): an imbricate bud, each petal decided in priority order against the ones
// before it. A petal whose tip would cross the axis leans out (axis_lean) until it stays
// a little way off it. It is never larger than an earlier petal on its side of the axis
// (their angular spans overlap), so it lies inside that one, never outside: a petal
// outside an earlier one would have to pass through it to open. A petal that then meets
// none of the earlier ones stays as it is;
// one that does goes inside them, like a shingle: scaled about the receptacle's centre
// below the smallest scale of those it meets, as far as it must to meet none (scanned
// 0.01 at a time, refined by bisection to 0.001), keeping kBudGap from them. Where that
// would take it below 0.6 it leans out a little further (3° steps) and tries again, and
// then down to a scale of 0.2. A petal that no pose clears takes the one meeting the
// fewest earlier petals, and collision avoidance separates them.
struct BudNesting {
    std::vector<double> scale, lean, wrap;
    double narrow = 0.0;
};

// How many layers deep the petals of a bud overlap about the axis at full width: the
// count times the widest angle a row spans, over a full turn.
inline double bud_layers(const Parameters& params, const FlowerGrowth& growth) {
    if (params.petal.count <= 0) {
        return 0.0;
    }
    const PetalBase base = petal_base_at(params, growth, 0, 0.0);
    const auto points = petal_points(params, base, shape_values(growth, 0.0));
    double widest = 0.0;
    for (std::size_t row = 0; row < 4; ++row) {
        double lo = 0.0, hi = 0.0;
        const Vec3& m = points[4 * row];
        const double a0 = std::atan2(m.y(), m.x());
        for (std::size_t col = 0; col < 4; ++col) {
            const Vec3& q = points[4 * row + col];
            double a = std::atan2(q.y(), q.x()) - a0;
            a = std::remainder(a, 2.0 * M_PI);
            lo = std::min(lo, a);
            hi = std::max(hi, a);
        }
        widest = std::max(widest, hi - lo);
    }
    return params.petal.count * widest / (2.0 * M_PI);
}

// The angles about the axis a patch spans, from its control points (whose hull holds the
// surface): the middle and half the width, radians; a half width of π or more spans all.
struct AngularSpan {
    double middle = 0.0, half = 0.0;

    bool overlaps(const AngularSpan& o) const {
        return std::abs(std::remainder(middle - o.middle, 2.0 * M_PI)) < half + o.half;
    }
};

inline AngularSpan angular_span(const BezierPatch& patch, double about) {
    double lo = 0.0, hi = 0.0;
    for (const Vec3& q : patch.p) {
        if (std::hypot(q.x(), q.y()) < 1e-9) {
            return {about, M_PI};  // a point on the axis: every side
        }
        const double a = std::remainder(std::atan2(q.y(), q.x()) - about, 2.0 * M_PI);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
    }
    return {about + 0.5 * (lo + hi), 0.5 * (hi - lo)};
}

inline constexpr double kBudGap = 0.0;    // cm between the bud's nested petals
inline constexpr double kBudRoom = 0.02;  // of the scale, further in than clear

inline BudNesting imbricate_bud(const Parameters& params, const FlowerGrowth& growth) {
    const int n = params.petal.count;
    const auto count = static_cast<std::size_t>(std::max(0, n));
    BudNesting out{std::vector<double>(count, 1.0), std::vector<double>(count, 0.0),
                   std::vector<double>(count, 0.0)};
    const auto bases = petal_bases_at(params, growth, 0.0);
    const ShapeValues bud = shape_values(growth, 0.0);
    const ChannelParams& open = params.petal.growth[PetalChannel::Opening];
    // Lean no further than the petal's final opening or upright-and-then-some.
    const double most_lean = std::max(0.0, std::max(open.final_value, 90.0) - open.initial);
    constexpr double kMargin = 0.08;  // of the base's distance from the axis
    constexpr double kScan = 0.01, kFine = 0.001, kLeanStep = 3.0;
    constexpr int kLeanSteps = 10;
    // A bud more than kMostLayers deep rolls its petals up to that many.
    constexpr double kMostLayers = 10.0;
    const double layers = bud_layers(params, growth);
    out.narrow = layers > kMostLayers ? 1.0 - kMostLayers / layers : 0.0;
    BudPlacement placed(kBudGap);
    std::vector<AngularSpan> spans;  // of the petals placed
    for (std::size_t k = 0; k < bases.size(); ++k) {
        const double r = std::hypot(bases[k].origin.x(), bases[k].origin.y());
        const double lean0 = axis_lean(params, bases[k], bud, kMargin * r, most_lean);
        auto patch_at = [&](double scale, double lean, double wrap) {
            BezierPatch patch;
            patch.p = petal_points(params, bases[k], bud, 1.0, {scale, lean, wrap, out.narrow});
            return patch;
        };
        // Inside every earlier petal on its side of the axis, never outside one: a petal
        // that stood outside an earlier one (a clear pose, leaning out past its tips) would
        // have to pass through it to open. Scaling about the centre keeps the angles.
        const double about = deg_to_rad(bases[k].angle_deg);
        const AngularSpan span = angular_span(patch_at(1.0, lean0, 1.0), about);
        double cap = 1.0;
        for (std::size_t q = 0; q < spans.size(); ++q) {
            if (span.overlaps(spans[q])) {
                cap = std::min(cap, out.scale[q] - kFine);
            }
        }
        struct Pose {
            double scale, lean, wrap;
            int met;
        };
        std::optional<Pose> found;
        Pose fewest{cap, lean0, 1.0, 1 << 30};
        auto try_pose = [&](double c, double lean) {
            const int met = placed.meets(patch_at(c, lean, 1.0));
            if (met < fewest.met) {
                fewest = {c, lean, 1.0, met};
            }
            return met == 0;
        };
        for (double floor : {0.6, 0.2}) {
            for (int j = 0; j <= kLeanSteps && !found; ++j) {
                const double lean = std::min(most_lean, lean0 + kLeanStep * j);
                std::vector<int> over;
                if (cap >= floor && placed.meets(patch_at(cap, lean, 1.0), 1 << 30, &over) == 0) {
                    found = Pose{cap, lean, 1.0, 0};
                    break;
                }
                double top = cap;  // inside every petal it meets there
                for (int q : over) {
                    top = std::min(top, out.scale[static_cast<std::size_t>(q)] - kFine);
                }
                double met_at = top + kFine;  // the smallest scale known to meet a petal
                for (double c = top; c >= floor - 1e-12; c -= kScan) {
                    if (try_pose(c, lean)) {
                        double lo = c;
                        while (met_at - lo > kFine && met_at <= top) {
                            const double mid = 0.5 * (lo + met_at);
                            (try_pose(mid, lean) ? lo : met_at) = mid;
                        }
                        // Then kBudRoom further in, where that is clear too: room
                        // for the first frames' small moves.
                        if (lo - kBudRoom >= floor && try_pose(lo - kBudRoom, lean)) {
                            lo -= kBudRoom;
                        }
                        found = Pose{lo, lean, 1.0, 0};
                        break;
                    }
                    met_at = c;
                }
                if (lean >= most_lean) {
                    break;
                }
            }
            if (found) {
                break;
            }
        }
        const Pose pose = found ? *found : fewest;
        out.scale[k] = pose.scale;
        out.lean[k] = pose.lean;
        out.wrap[k] = pose.wrap;
        const BezierPatch posed = patch_at(pose.scale, pose.lean, pose.wrap);
        placed.place(posed);
        spans.push_back(angular_span(posed, about));
    }
    return out;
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
    // The preset's nesting where it gives a clear bud (or the bud is clear as it stands),
    // else the imbricate bud.
    nest = nest_bud(params, *this);
    if (!bud_clear(params, *this, nest, {})) {
        BudNesting b = imbricate_bud(params, *this);
        nest = std::move(b.scale);
        lean = std::move(b.lean);
        wrap = std::move(b.wrap);
        narrow = b.narrow;
    }
}

// The bud: the flower at time 0.
inline Flower make_flower(const Parameters& params) {
    return grow_kinematic(params, FlowerGrowth(params), 0.0, 0);
}

}  // namespace anthesis
