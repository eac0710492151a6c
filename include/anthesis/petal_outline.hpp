// A petal's outline beyond its 4×4 silhouette (MODEL.md §20): a curve in the patch's
// (s, t) that trims the tip, and the tessellation that follows it. The patch keeps its 16
// control points (the physics, the growth and the hull hierarchy work on them as ever);
// the outline only says how far along s the petal reaches at each t, s_max(t) ≤ 1, and the
// mesh's rows are drawn in to it (forward_difference.hpp), so the edge is geometry, with
// no alpha staircase.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/detail/names.hpp"
#include "anthesis/phyllotaxis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace anthesis {

// Entire: the patch's own edge. Notched: one V notch in the middle of the tip (cosmos,
// phlox). Toothed: `teeth` rounded teeth with sharp sinuses between them (a daisy's ray
// ends in 2–3). Fringed: `teeth` pointed teeth, a zigzag (a carnation's, or a pink's).
enum class OutlineKind { Entire, Notched, Toothed, Fringed };

inline constexpr std::array<std::pair<OutlineKind, std::string_view>, 4> kOutlineNames{{
    {OutlineKind::Entire, "entire"},
    {OutlineKind::Notched, "notched"},
    {OutlineKind::Toothed, "toothed"},
    {OutlineKind::Fringed, "fringed"},
}};

inline std::string_view outline_name(OutlineKind kind) {
    return detail::name_in(kOutlineNames, kind, "entire");
}

inline std::optional<OutlineKind> outline_from_name(std::string_view name) {
    return detail::value_in(kOutlineNames, name);
}

// The deepest cut, as a share of the petal's length in s: beyond it the rows drawn in to
// the outline would fold back on themselves (outline_s stays monotonic up to 1/(p + 1)).
inline constexpr double kOutlineDepthMax = 0.25;
inline constexpr int kOutlineTeethMax = 40;

struct PetalOutline {
    OutlineKind kind = OutlineKind::Entire;
    int teeth = 3;        // toothed and fringed: how many teeth across the tip, 1..40
    double depth = 0.12;  // how deep the cut goes, a share of the length (s), 0..0.25
    bool operator==(const PetalOutline&) const = default;

    bool trims() const { return kind != OutlineKind::Entire && depth > 0.0; }
};

// How much of the length the outline cuts off at t, 0..depth: the tip reaches
// s_max(t) = 1 − outline_cut(t).
inline double outline_cut(const PetalOutline& o, double t) {
    t = std::clamp(t, 0.0, 1.0);
    switch (o.kind) {
        case OutlineKind::Notched: {
            // A V whose sides bow in a little, a fifth of the tip's width each side.
            const double x = std::max(0.0, 1.0 - std::abs(t - 0.5) / 0.2);
            return o.depth * std::pow(x, 1.5);
        }
        case OutlineKind::Toothed: {
            // 1 − |sin| is a rounded bump at each tooth's middle (0 there) and a kink, a
            // sharp sinus, between teeth; squared, the teeth are broad and the sinuses narrow.
            const double c = 1.0 - std::abs(std::sin(kPi * o.teeth * t));
            return o.depth * c * c;
        }
        case OutlineKind::Fringed: {
            // A triangle wave: pointed teeth, pointed sinuses.
            const double u = o.teeth * t;
            const double tri = 2.0 * std::abs(u - std::floor(u) - 0.5);  // 1 at sinuses
            return o.depth * tri;
        }
        case OutlineKind::Entire:
        default:
            return 0.0;
    }
}

// Row parameter s (0..1 from the base to the tip) drawn in to the outline at t: s − a·s⁴
// with a = outline_cut(t), so the base is left as it was, the tip row lands on
// s_max(t) = 1 − a, and the rows between follow the outline more closely the nearer the
// tip they are. Monotonic in s while a ≤ 1/4 (kOutlineDepthMax).
inline double outline_s(const PetalOutline& o, double s, double t) {
    const double a = outline_cut(o, t);
    const double s2 = s * s;
    return s - a * s2 * s2;
}

// The least cut over t in [t0, t1]: 0 where the interval holds a tooth's middle (or
// reaches past the notch); else the cut is monotonic between a tooth's middle and the
// next sinus, so the least is at an end. A region of the patch [s0, s1] × [t0, t1] lies
// wholly beyond the outline when s0 > 1 − outline_min_cut(t0, t1).
inline double outline_min_cut(const PetalOutline& o, double t0, double t1) {
    switch (o.kind) {
        case OutlineKind::Notched:
            if (t0 <= 0.3 || t1 >= 0.7) {
                return 0.0;
            }
            break;
        case OutlineKind::Toothed:
        case OutlineKind::Fringed: {
            // The first tooth middle (k + ½)/n at or after t0.
            const double k = std::ceil(o.teeth * t0 - 0.5);
            if ((k + 0.5) / o.teeth <= t1) {
                return 0.0;
            }
            break;
        }
        case OutlineKind::Entire:
        default:
            return 0.0;
    }
    return std::min(outline_cut(o, t0), outline_cut(o, t1));
}

// Whether (s, t) of the patch lies inside the outline (what is drawn).
inline bool inside_outline(const PetalOutline& o, double s, double t) {
    return s <= 1.0 - outline_cut(o, t) + 1e-12;
}

}  // namespace anthesis
