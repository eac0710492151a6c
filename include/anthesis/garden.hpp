// A garden: the flowers of a scene placed from a seed, on a grid, at random or on Vogel's
// spiral, each a copy of one flower with its own turn, scale, delay and seed.
#pragma once

#include "anthesis/phyllotaxis.hpp"
#include "anthesis/scene_types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace anthesis {

enum class GardenLayout { Grid, Random, Phyllotaxis };

struct GardenParams {
    GardenLayout layout = GardenLayout::Grid;
    int count = 9;                      // flowers
    double spacing = 7.0;               // cm between neighbours (grid, phyllotaxis), or the least
                                        // distance between two flowers (random)
    double width = 30.0, depth = 30.0;  // random: the area, centred on the origin, cm
    double scale_min = 1.0, scale_max = 1.0;  // each flower's scale, drawn uniformly
    double delay_max = 0.0;                   // each flower's delay, drawn from [0, delay_max] s
    double dome = 0.0;  // phyllotaxis: the head's height at its centre over its rim, cm
    bool turn = true;   // each flower turned about +z at random
    std::uint64_t seed = 1;
};

// The flowers of a garden, each a copy of `flower` with its own placement, scale, delay
// and seed. Random placement throws darts (at most 1000 per flower) and returns fewer
// flowers when the area is full; the caller reports it.
inline std::vector<SceneFlower> garden(const GardenParams& g, const SceneFlower& flower) {
    std::mt19937_64 rng(g.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<SceneFlower> out;
    auto add = [&](const Vec3& at, double yaw) {
        SceneFlower f = flower;
        f.placement.offset = at;
        f.placement.yaw_deg = g.turn ? yaw : 0.0;
        f.placement.scale = g.scale_min + (g.scale_max - g.scale_min) * unit(rng);
        f.delay = g.delay_max * unit(rng);
        f.params.seed = flower.params.seed + 7919 * (out.size() + 1);
        out.push_back(std::move(f));
    };
    if (g.layout == GardenLayout::Grid) {
        const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(g.count))));
        const int rows = (g.count + columns - 1) / columns;
        for (int k = 0; k < g.count; ++k) {
            const int r = k / columns, c = k % columns;
            add(Vec3((c - 0.5 * (columns - 1)) * g.spacing, (r - 0.5 * (rows - 1)) * g.spacing, 0),
                360.0 * unit(rng));
        }
    } else if (g.layout == GardenLayout::Random) {
        for (int k = 0; k < g.count; ++k) {
            for (int tries = 0; tries < 1000; ++tries) {
                const Vec3 at((unit(rng) - 0.5) * g.width, (unit(rng) - 0.5) * g.depth, 0);
                bool clear = true;
                for (const SceneFlower& f : out) {
                    clear = clear && (f.placement.offset - at).norm() >= g.spacing;
                }
                if (clear) {
                    add(at, 360.0 * unit(rng));
                    break;
                }
            }
        }
    } else {
        // Vogel's spiral (MODEL.md §3.1, §13.4) with the flowers as its florets: r = c·√k,
        // θ = k·137.5°; on a dome, the centre stands higher.
        const double rim = g.spacing * std::sqrt(std::max(1, g.count));
        for (int k = 0; k < g.count; ++k) {
            const double r = g.spacing * std::sqrt(k + 0.5);
            const double theta = deg_to_rad(golden_angle_deg()) * k;
            const double z = g.dome * (1.0 - (r * r) / (rim * rim));
            add(Vec3(r * std::cos(theta), r * std::sin(theta), z), golden_angle_deg() * k);
        }
    }
    return out;
}

}  // namespace anthesis
