// The bud (MODEL.md §6.1–6.3): frame 0 must start with no two petals intersecting, so a
// flower's growth functions come with the bud settled once (make_growth): nested by scale
// (nest_bud) where that leaves it clear, else built as the imbricate bud (imbricate_bud).
// The pose found (FlowerGrowth::nest, lean, wrap, narrow) is drawn, and faded as the petals
// open, by kinematic_growth.hpp, which needs no collision detection; finding it does.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/exact_check.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/hull_hierarchy.hpp"
#include "anthesis/hull_query.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace anthesis {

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

// The sepals close over the petals' bud (MODEL.md §6.6): the sepal whorl, nested among
// itself by its own rule (make_growth of sepal_whorl()), is scaled up about the receptacle's
// centre as a whole, by the least factor at which no sepal meets a petal of the bud
// (`petal_bud`): never less than what keeps every sepal's base kSepalGap outside the
// petals' bases (else an inner sepal of an imbricate whorl would stand under the head), then
// scanned 0.01 at a time up to kMostSepalScale, bisected to 0.001, and kBudRoom further out
// where that is clear too. Where no scale clears the whorl standing as drawn (petals that
// start open lean out past it), it leans out as well, in 3° steps up to 90°, at the least
// lean at which some scale clears it. Scale and lean fade as each sepal opens (nest_at,
// bud_opening), as a petal's pose does. Returns the factor; where nothing clears, the
// floor and no lean, and avoidance is left to part them.
inline constexpr double kMostSepalScale = 2.0;
inline constexpr double kSepalGap = 0.01;  // cm between the petals' bases and the sepals'

inline double fit_sepals(const Parameters& sepal_params, FlowerGrowth& sepals,
                         const Flower& petal_bud) {
    const auto bases = petal_bases_at(sepal_params, sepals, 0.0);
    const ShapeValues bud = shape_values(sepals, 0.0);
    BudPlacement petals;
    double ring = 0.0;  // the petals' bases' reach from the axis
    for (const PetalState& p : petal_bud.petals) {
        petals.place(p.patch);
        for (std::size_t j = 0; j < 4; ++j) {
            ring = std::max(ring, std::hypot(p.patch.p[j].x(), p.patch.p[j].y()));
        }
    }
    double floor = 1.0;
    for (std::size_t k = 0; k < bases.size(); ++k) {
        const double r = sepals.nest_of(static_cast<int>(k)) *
                         std::hypot(bases[k].origin.x(), bases[k].origin.y());
        if (r > 0.0) {
            floor = std::max(floor, (ring + kSepalGap) / r);
        }
    }
    // (The sepals among themselves are their whorl's own bud's: scaled together, they
    // keep it.)
    auto clear_at = [&](double c, double lean) {
        for (std::size_t k = 0; k < bases.size(); ++k) {
            BudPose pose = sepals.bud_of(static_cast<int>(k));
            pose.scale *= c;
            pose.lean += lean;
            BezierPatch patch;
            patch.p = petal_points(sepal_params, bases[k], bud, 1.0, pose);
            if (!petals.clear(patch)) {
                return false;
            }
        }
        return true;
    };
    constexpr double kScan = 0.01, kCoarse = 0.05, kFine = 0.001, kLeanStep = 3.0;
    constexpr double kMostLean = 90.0;
    // The least lean at which some scale clears the whorl (scales kCoarse apart).
    double lean = 0.0;
    bool any = false;
    for (int step = 0; !any && step * kLeanStep <= kMostLean; ++step) {
        lean = step * kLeanStep;
        for (double c = floor; !any && c <= kMostSepalScale + 1e-9; c += kCoarse) {
            any = clear_at(c, lean);
        }
    }
    if (!any) {
        lean = 0.0;
    }
    double c = floor;
    if (any && !clear_at(c, lean)) {
        double met = c;
        while (c < kMostSepalScale && !clear_at(c += kScan, lean)) {
            met = c;
        }
        if (c >= kMostSepalScale) {
            c = kMostSepalScale;
        } else {
            double lo = met;  // meets at lo, clear at c
            while (c - lo > kFine) {
                const double mid = 0.5 * (lo + c);
                (clear_at(mid, lean) ? c : lo) = mid;
            }
            if (clear_at(c + kBudRoom, lean)) {
                c += kBudRoom;
            }
        }
    }
    if (sepals.nest.size() < bases.size()) {
        sepals.nest.resize(bases.size(), 1.0);
    }
    if (sepals.lean.size() < bases.size()) {
        sepals.lean.resize(bases.size(), 0.0);
    }
    for (std::size_t k = 0; k < bases.size(); ++k) {
        sepals.nest[k] *= c;
        sepals.lean[k] += lean;
    }
    return c;
}

// The growth functions of `params`, and the bud nested: the preset's nesting where it
// gives a clear bud (or the bud is clear as it stands), else the imbricate bud; and where
// the flower has sepals, theirs, closed over the petals' bud (fit_sepals).
inline FlowerGrowth make_growth(const Parameters& params) {
    FlowerGrowth growth = FlowerGrowth::unposed(params);
    growth.nest = nest_bud(params, growth);
    if (!bud_clear(params, growth, growth.nest, {})) {
        BudNesting b = imbricate_bud(params, growth);
        growth.nest = std::move(b.scale);
        growth.lean = std::move(b.lean);
        growth.wrap = std::move(b.wrap);
        growth.narrow = b.narrow;
    }
    if (params.sepals.enabled) {
        const Parameters sepal_params = sepal_whorl(params);
        FlowerGrowth sepals = make_growth(sepal_params);
        sepals.hold_bud = true;
        fit_sepals(sepal_params, sepals, grow_kinematic(params, growth, 0.0, 0));
        growth.sepals.push_back(std::move(sepals));
    }
    return growth;
}

// The bud: the flower at time 0.
inline Flower make_flower(const Parameters& params) {
    return grow_kinematic(params, make_growth(params), 0.0, 0);
}

}  // namespace anthesis
