// A petal's spots (MODEL.md §20.4): seeded dark marks over the inner face, as a lily's
// tepals carry them, as a map over the patch's (s, t) square like the veins' (venation.hpp),
// so that the renderer and POV-Ray lay them on the petal the same way.
//
// The spots are placed in the flat blade the veins grow in (x across, y along, lengths in
// units of the petal's length; |x| ≤ w(y)), so they are round on the petal rather than on
// the square: darts at uniform positions between `from` and `to` of the length and within
// `spread` of the half-width, each kept with a chance that falls from 1 at `from` to 0.15 at
// `to` and towards the spread's edge (the marks thin out towards the tip and the margins),
// and no nearer to an earlier spot than 1.25 times the sum of their radii, times 1 + 1.5·q̄
// (q̄ the two spots' mean share of the way along the band: sparser towards the tip). A spot's
// radius is size·(0.45 + 0.55·u) (u uniform), shrinking to 60 % of that towards `to`, and
// it is 1.35 times as long along the petal as across. The map is 1 inside a spot, falling
// smoothly to 0 at its edge over 30 % of its radius.
#pragma once

#include "anthesis/detail/random.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/venation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis {

// One spot in the blade: its centre (x across, y along) and its radius across.
struct PetalSpot {
    double x = 0.0, y = 0.0, radius = 0.0;
};

inline constexpr double kSpotElongation = 1.35;  // a spot's length along the petal / across

// The spots' centres and radii, the same for the same seed. Throws std::invalid_argument
// for a count below 0, a size or extent out of its range (parameter_ranges.hpp) or from
// not below to.
inline std::vector<PetalSpot> place_spots(const PetalSpots& p, const HalfWidth& half_width,
                                          std::uint64_t seed) {
    if (p.count < 0 || !(p.size > 0.0 && p.size <= 0.1) || !(p.from >= 0.0 && p.to <= 1.0) ||
        !(p.from < p.to) || !(p.spread >= 0.0 && p.spread <= 1.0)) {
        throw std::invalid_argument(
            "petal spots: need count >= 0, size in (0, 0.1], 0 <= from < to <= 1 and spread in "
            "[0, 1]");
    }
    std::vector<PetalSpot> spots;
    if (p.count == 0 || p.spread == 0.0) {
        return spots;
    }
    std::uint64_t state = detail::splitmix(seed ^ 0x53504F5453ULL);  // "SPOTS"
    auto uniform = [&state] {
        state = detail::splitmix(state);
        return detail::unit_double(state);
    };
    const int darts = 40 * p.count;
    for (int k = 0; k < darts && static_cast<int>(spots.size()) < p.count; ++k) {
        const double along = uniform(), across = 2.0 * uniform() - 1.0, keep = uniform();
        const double size_draw = uniform();
        const double y = p.from + along * (p.to - p.from);
        const double w = half_width(y);
        if (!(std::isfinite(w) && w > 0.0)) {
            continue;
        }
        const double edge = std::abs(across);
        const double chance = (1.0 - 0.85 * along) * (1.0 - 0.7 * edge * edge);
        if (keep >= chance) {
            continue;
        }
        PetalSpot s;
        s.radius = p.size * (0.45 + 0.55 * size_draw) * (1.0 - 0.4 * along);
        s.x = across * p.spread * std::max(0.0, w - s.radius);
        s.y = y;
        // Further apart towards the tip, so that they thin out there even where the darts
        // have filled the band.
        const bool clear = std::none_of(spots.begin(), spots.end(), [&](const PetalSpot& o) {
            const double dx = s.x - o.x, dy = (s.y - o.y) / kSpotElongation;
            const double q = 0.5 * (along + (o.y - p.from) / (p.to - p.from));
            return std::hypot(dx, dy) < 1.25 * (s.radius + o.radius) * (1.0 + 1.5 * q);
        });
        if (clear) {
            spots.push_back(s);
        }
    }
    return spots;
}

// The spots as a map over the square, width × height texels laid out as VeinMap's (row i at
// s = (i + ½)/height, column j at t = (j + ½)/width). Throws std::invalid_argument for a size
// below 1 texel a side, or as place_spots().
inline VeinMap spot_map(const PetalSpots& p, const HalfWidth& half_width, std::uint64_t seed,
                        int width, int height) {
    if (width < 1 || height < 1) {
        throw std::invalid_argument("petal spots: the map needs at least 1 x 1 texels, got " +
                                    std::to_string(width) + " x " + std::to_string(height));
    }
    VeinMap map;
    map.width = width;
    map.height = height;
    map.value.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
    for (const PetalSpot& s : place_spots(p, half_width, seed)) {
        const double reach = kSpotElongation * s.radius;
        const int i0 = std::max(0, static_cast<int>(std::floor((s.y - reach) * height)));
        const int i1 = std::min(height - 1, static_cast<int>(std::ceil((s.y + reach) * height)));
        for (int i = i0; i <= i1; ++i) {
            const double y = (i + 0.5) / height;
            const double w = half_width(y);
            if (!(std::isfinite(w) && w > 0.0)) {
                continue;
            }
            // Columns that can hold the spot: t = ½ + x / (2·w) for x within a radius.
            const double t0 = 0.5 + (s.x - s.radius) / (2.0 * w);
            const double t1 = 0.5 + (s.x + s.radius) / (2.0 * w);
            const int j0 = std::max(0, static_cast<int>(std::floor(t0 * width)));
            const int j1 = std::min(width - 1, static_cast<int>(std::ceil(t1 * width)));
            for (int j = j0; j <= j1; ++j) {
                const double x = (2.0 * ((j + 0.5) / width) - 1.0) * w;
                const double d = std::hypot((x - s.x) / s.radius, (y - s.y) / reach);
                const double edge = std::clamp((1.0 - d) / 0.3, 0.0, 1.0);
                const float v = static_cast<float>(edge * edge * (3.0 - 2.0 * edge));
                float& texel = map.value[static_cast<std::size_t>(i) * width + j];
                texel = std::max(texel, v);
            }
        }
    }
    return map;
}

}  // namespace anthesis
