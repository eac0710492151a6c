// A petal's veins (MODEL.md §17): open venation grown toward auxin sources by space
// colonisation (Runions et al. 2005), vein widths by the pipe model, and a texture of them
// over the patch's (s, t) square. One pattern is grown per petal shape, not per frame.
//
// The veins grow in a flat 2D blade with the petal's real proportions: x across the width,
// y along the length from the base (y = 0) to the tip (y = 1), lengths in units of the
// petal's length. The outline is a half-width profile w(y): the blade is |x| ≤ w(y).
// The blade grows about its base from initial_size to its full size, round for its length
// when young, gaining tissue at its margin (Runions's marginal growth; `stretch` mixes in
// uniform growth). Each step sources are added where there is room (Poisson-disc darts:
// at least the birth distance from every source and every vein node); every source pulls
// the vein node nearest to it; each pulled node grows one step toward the mean direction
// of its sources, turned a little toward the apex; and a source that a node comes within
// the kill distance of is removed. The midrib comes from the apex: one extra source below
// the growing tip pulls the midrib's leading node up the midline. The widths follow the
// pipe model, from the tips (the thinnest) to the root (the widest).
//
// Positions are kept in the full-grown blade's coordinates throughout: where the tissue
// stretches by str, a physical distance d measures d / str there.
//
// The texture maps the blade onto the patch's square as a Bezier petal's (s, t) covers it:
//     s = y,   t = 0.5 + x / (2·w(y)),
// so the midline is t = 0.5 and the margin t = 0 and 1 at every s (vein_st, vein_xy).
#pragma once

#include "anthesis/genetic_algorithm.hpp"  // unit_random: the library's uniform numbers

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis {

// The blade's half-width at y in [0, 1] (base to tip), in units of the petal's length.
using HalfWidth = std::function<double(double)>;

// The default outline, an ovate petal: w(y) = ½·aspect·sin(π·y)^0.8, widest (aspect / 2)
// at mid-length, 0 at the base and the tip; aspect = width / length.
inline HalfWidth ovate_half_width(double aspect) {
    return [aspect](double y) {
        if (!(y > 0.0 && y < 1.0)) {
            return 0.0;
        }
        return 0.5 * aspect * std::pow(std::sin(std::numbers::pi * y), 0.8);
    };
}

// Lengths are in units of the petal's length. The defaults give a straight midrib,
// secondaries leaving it all along and curving toward the tip, veins from near the base
// along the margins, and finer veins between them.
struct VenationParams {
    std::uint64_t seed = 1;        // every random choice comes from this
    double aspect = 0.35;          // the default outline's width / length, (0, 10]
    int sources = 1000;            // about how many sources the full-grown blade holds at
                                   // once: sets the birth distance √(0.7·area / sources)
                                   // (0.013 with the defaults)
    double kill_distance = 0.007;  // a source goes once a node is this near; < birth distance
    double step = 0.003;           // D: how far a vein tip grows per step; < kill distance
    double initial_size = 0.1;     // the blade's length, of its final, when the veins start
    double elongation = 0.5;       // 0..<1: the young blade is wider for its length; its
                                   // width is g^(1 − elongation) of its final at length g
    double stretch = 0.0;          // 0..1: how much of the growth stretches the tissue (1:
                                   // uniform growth) rather than adding to it at the margin
                                   // (0: Runions's marginal growth)
    int growth_steps = 400;        // steps over which the blade grows to full size
    int max_steps = 1000;          // at most, growth included; ends once the sources are gone
    int darts = 30;                // candidate sources thrown per growth step
    double apex_gap = 0.03;        // the midrib ends this far below the tip
    double midrib_bias = 0.95;     // 0..1: the apex's share of the midrib's direction
    double tip_bias = 0.8;         // every other vein turns toward the apex by this (a unit
                                   // vector's weight, beside its sources' unit one), fading
                                   // as it nears its source: secondaries curve tipward
    int smoothing = 4;             // passes that move each unbranched node halfway to the
                                   // mean of its two neighbours (0..100)
    double tip_width = 0.005;      // full width of the finest veins (those that end)
    double murray_exponent = 3.0;  // γ of the pipe model w_parent^γ = Σ w_child^γ, [1, 10]
    int texture_size = 256;        // the map is texture_size × texture_size texels
    double antialias = 1.5;        // texels: a vein narrower than this is spread to it
                                   // (fainter, the same ink), so none falls between texels
};

// One vein node; the segment from it to its parent is a piece of vein of this width.
struct VeinNode {
    Eigen::Vector2d position = Eigen::Vector2d::Zero();  // (x across, y along)
    int parent = -1;                                     // index; −1 for the root
    double width = 0.0;  // full width of the vein between this node and its parent
};

// The veins over the patch's (s, t) square: texel (i, j) is value[i·width + j], row i at
// s = (i + ½) / height (row 0 at the base), column j at t = (j + ½) / width. 1 on a vein's
// centreline, falling smoothly to 0 at its edge, 0 between veins.
struct VeinMap {
    int width = 0;   // texels along t
    int height = 0;  // texels along s
    std::vector<float> value;

    float texel(int i, int j) const {
        return value[static_cast<std::size_t>(i) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(j)];
    }

    // Bilinear between texel centres, clamped at the edges (a coordinate that is not
    // finite reads as 0); 0 for an empty map.
    float at(double s, double t) const {
        if (width <= 0 || height <= 0 ||
            value.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
            return 0.0f;
        }
        const auto axis = [](double u, int n, int& lo, int& hi, double& f) {
            const double x = std::clamp(u * n - 0.5, 0.0, static_cast<double>(n - 1));
            lo = std::min(static_cast<int>(x), n - 1);
            hi = std::min(lo + 1, n - 1);
            f = x - lo;
        };
        int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
        double fs = 0.0, ft = 0.0;
        axis(std::isfinite(s) ? s : 0.0, height, i0, i1, fs);
        axis(std::isfinite(t) ? t : 0.0, width, j0, j1, ft);
        const double a = texel(i0, j0) * (1.0 - ft) + texel(i0, j1) * ft;
        const double b = texel(i1, j0) * (1.0 - ft) + texel(i1, j1) * ft;
        return static_cast<float>(a * (1.0 - fs) + b * fs);
    }
};

// A petal's veins: the graph (parents before their children, the root first) and its map.
struct Venation {
    std::vector<VeinNode> nodes;
    VeinMap map;
};

// The mapping between the blade and the patch's square: s = y, t = 0.5 + x / (2·w(y)).
// Where the blade has no width (w(y) ≤ 0: the base and the tip) every x maps to t = 0.5.
inline Eigen::Vector2d vein_st(const Eigen::Vector2d& xy, const HalfWidth& half_width) {
    const double w = half_width(xy.y());
    const double t = w > 0.0 ? 0.5 + xy.x() / (2.0 * w) : 0.5;
    return {xy.y(), t};
}
inline Eigen::Vector2d vein_xy(const Eigen::Vector2d& st, const HalfWidth& half_width) {
    const double w = std::max(half_width(st.x()), 0.0);
    return {(2.0 * st.y() - 1.0) * w, st.x()};
}

namespace venation_detail {

using Vec2 = Eigen::Vector2d;

// A half-width the growth can trust: finite and ≥ 0 (anything else counts as no blade).
inline double blade_half_width(const HalfWidth& w, double y) {
    if (!(y >= 0.0 && y <= 1.0)) {
        return 0.0;
    }
    const double h = w(y);
    return std::isfinite(h) && h > 0.0 ? h : 0.0;
}

inline bool inside_blade(const HalfWidth& w, const Vec2& p) {
    return p.y() >= 0.0 && p.y() <= 1.0 && std::fabs(p.x()) <= blade_half_width(w, p.y());
}

// A uniform grid of point indices over a rectangle, for nearest-point queries.
class PointGrid {
  public:
    PointGrid(double x0, double x1, double y0, double y1, double cell)
        : x0_(x0), y0_(y0), cell_(cell) {
        nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell)));
        ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
        cells_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    }

    void insert(int id, const Vec2& p) { cells_[index(cx(p.x()), cy(p.y()))].push_back(id); }
    void clear() {
        for (auto& c : cells_) {
            c.clear();
        }
    }

    // The index of the point of `points` nearest to q (−1 if none), its squared distance
    // in d2. Searches rings of cells outward until no unvisited cell can hold a nearer one.
    int nearest(const std::vector<Vec2>& points, const Vec2& q, double& d2) const {
        const int qx = cx(q.x()), qy = cy(q.y());
        int best = -1;
        d2 = std::numeric_limits<double>::infinity();
        const int rings = std::max(nx_, ny_);
        for (int r = 0; r <= rings; ++r) {
            for (int j = qy - r; j <= qy + r; ++j) {
                if (j < 0 || j >= ny_) {
                    continue;
                }
                const bool edge = j == qy - r || j == qy + r;
                for (int i = qx - r; i <= qx + r; i += (edge || r == 0) ? 1 : 2 * r) {
                    if (i < 0 || i >= nx_) {
                        continue;
                    }
                    for (const int id : cells_[index(i, j)]) {
                        const double e = (points[static_cast<std::size_t>(id)] - q).squaredNorm();
                        if (e < d2) {
                            d2 = e;
                            best = id;
                        }
                    }
                }
            }
            const double reach = r * cell_;
            if (best >= 0 && d2 <= reach * reach) {
                break;
            }
        }
        return best;
    }

    // Whether some point lies within distance r of q (strictly).
    bool any_within(const std::vector<Vec2>& points, const Vec2& q, double r) const {
        const int i0 = cx(q.x() - r), i1 = cx(q.x() + r);
        const int j0 = cy(q.y() - r), j1 = cy(q.y() + r);
        for (int j = j0; j <= j1; ++j) {
            for (int i = i0; i <= i1; ++i) {
                for (const int id : cells_[index(i, j)]) {
                    if ((points[static_cast<std::size_t>(id)] - q).squaredNorm() < r * r) {
                        return true;
                    }
                }
            }
        }
        return false;
    }

  private:
    int cx(double x) const {
        return std::clamp(static_cast<int>(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
    }
    int cy(double y) const {
        return std::clamp(static_cast<int>(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
    }
    std::size_t index(int i, int j) const {
        return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
               static_cast<std::size_t>(i);
    }

    double x0_, y0_, cell_;
    int nx_ = 1, ny_ = 1;
    std::vector<std::vector<int>> cells_;
};

// The blade's widest half-width and its area, from 2048 samples of w.
struct BladeExtent {
    double max_half_width = 0.0;
    double area = 0.0;
};
inline BladeExtent blade_extent(const HalfWidth& w) {
    constexpr int n = 2048;
    BladeExtent e;
    for (int k = 0; k < n; ++k) {
        const double h = blade_half_width(w, (k + 0.5) / n);
        e.max_half_width = std::max(e.max_half_width, h);
        e.area += 2.0 * h / n;
    }
    return e;
}

inline void check_params(const VenationParams& p, double birth) {
    const auto fail = [](const std::string& what) {
        throw std::invalid_argument("venation: " + what);
    };
    if (!(p.aspect > 0.0 && p.aspect <= 10.0)) {
        fail("aspect must be in (0, 10]");
    }
    if (p.sources < 1 || p.darts < 1 || p.growth_steps < 0 || p.max_steps < 1) {
        fail("sources, darts and max_steps must be at least 1, growth_steps at least 0");
    }
    if (!(p.step > 0.0 && p.step < p.kill_distance)) {
        fail("step must be in (0, kill_distance)");
    }
    if (!(p.kill_distance < birth)) {
        fail("kill_distance must be less than the birth distance " + std::to_string(birth) +
             " (fewer sources, or a smaller kill distance)");
    }
    if (!(p.initial_size > 0.0 && p.initial_size <= 1.0)) {
        fail("initial_size must be in (0, 1]");
    }
    if (!(p.elongation >= 0.0 && p.elongation < 1.0) || !(p.stretch >= 0.0 && p.stretch <= 1.0)) {
        fail("elongation must be in [0, 1), stretch in [0, 1]");
    }
    if (p.smoothing < 0 || p.smoothing > 100) {
        fail("smoothing must be in 0..100");
    }
    if (!(p.apex_gap >= 0.0 && p.apex_gap < 1.0) ||
        !(p.midrib_bias >= 0.0 && p.midrib_bias <= 1.0)) {
        fail("apex_gap must be in [0, 1), midrib_bias in [0, 1]");
    }
    if (!(p.tip_width > 0.0 && p.tip_width < 1.0) ||
        !(p.murray_exponent >= 1.0 && p.murray_exponent <= 10.0)) {
        fail("tip_width must be in (0, 1), murray_exponent in [1, 10]");
    }
    if (p.texture_size < 2 || p.texture_size > 8192 || !(p.antialias > 0.0)) {
        fail("texture_size must be in 2..8192, antialias > 0");
    }
}

// A uniform point of the blade (rejection from its bounding box), or nothing after 64 tries.
inline bool random_blade_point(std::mt19937_64& rng, const HalfWidth& w, double wmax, Vec2& p) {
    for (int k = 0; k < 64; ++k) {
        p = Vec2((2.0 * unit_random(rng) - 1.0) * wmax, unit_random(rng));
        if (std::fabs(p.x()) < blade_half_width(w, p.y())) {
            return true;
        }
    }
    return false;
}

}  // namespace venation_detail

// The vein graph alone (widths 0): space colonisation in the growing blade. Nodes may
// come in any order here (stretched segments get their midpoints appended).
inline std::vector<VeinNode> grow_vein_graph(const VenationParams& params,
                                             const HalfWidth& half_width) {
    using venation_detail::Vec2;
    const venation_detail::BladeExtent blade = venation_detail::blade_extent(half_width);
    if (!(blade.max_half_width > 0.0)) {
        throw std::invalid_argument("venation: the outline has no width");
    }
    const double birth = std::sqrt(0.7 * blade.area / params.sources);
    venation_detail::check_params(params, birth);

    std::mt19937_64 rng(params.seed);
    const double wmax = blade.max_half_width;
    // Cells of about the birth distance, at most a million of them.
    const double cell = std::max({birth, 1e-3, std::sqrt(2.0 * wmax / 1e6)});
    venation_detail::PointGrid node_grid(-wmax, wmax, 0.0, 1.0, cell);
    venation_detail::PointGrid source_grid(-wmax, wmax, 0.0, 1.0, cell);

    std::vector<Vec2> nodes{Vec2(0.0, 0.0)};
    std::vector<int> parent{-1};
    node_grid.insert(0, nodes[0]);
    const auto add_node = [&](const Vec2& p, int up) {
        nodes.push_back(p);
        parent.push_back(up);
        node_grid.insert(static_cast<int>(nodes.size()) - 1, p);
        return static_cast<int>(nodes.size()) - 1;
    };

    std::vector<Vec2> sources;
    const Vec2 apex(0.0, 1.0 - params.apex_gap);
    bool apex_alive = params.apex_gap < 1.0 && params.midrib_bias > 0.0;
    int lead = 0;  // the midrib's leading node, while the apex pulls it

    std::vector<Vec2> pull;        // per node: Σ unit vectors toward its sources
    std::vector<int> nearest_src;  // per node: its nearest source (−1: none)
    std::vector<double> nearest_d2;
    std::vector<Vec2> kept;
    const double g0 = params.initial_size;
    // The blade at size dom: its outline scaled by dom, and within the full-grown one
    // (a young blade wider for its length would reach past the final outline near the
    // base, and nothing there ever moves back).
    const auto in_domain = [&](const Vec2& q, const Vec2& dom) {
        return venation_detail::inside_blade(half_width, Vec2(q.cwiseQuotient(dom))) &&
               venation_detail::inside_blade(half_width, q);
    };

    for (int k = 0; k < params.max_steps; ++k) {
        const bool growing = k < params.growth_steps;
        const double g =
            growing ? g0 + (1.0 - g0) * static_cast<double>(k) / params.growth_steps : 1.0;
        // The blade now: length g, width g^(1 − elongation) of its final. Of that growth
        // the tissue's stretching, str = g^stretch, moves what is already there; in the
        // full-grown blade's coordinates, where everything is kept, a physical length d
        // measures d / str and the blade reaches dom·outline, its tip tip.
        const double str = std::pow(g, params.stretch);
        const Vec2 dom = (Vec2(std::pow(g, 1.0 - params.elongation), g) / str).cwiseMin(1.0);
        const Vec2 tip(0.0, dom.y() * apex.y());

        // The tissue's stretching stretches the veins: a segment grown longer than two
        // steps gets a node at its middle, from which a branch can start.
        const std::size_t before = params.stretch > 0.0 ? nodes.size() : 0;
        for (std::size_t i = 1; i < before; ++i) {
            const int up = parent[i];
            if (str * (nodes[i] - nodes[static_cast<std::size_t>(up)]).norm() > 2.0 * params.step) {
                parent[i] = add_node(0.5 * (nodes[i] + nodes[static_cast<std::size_t>(up)]), up);
            }
        }

        // New sources where there is room, while the blade grows.
        if (growing) {
            const double r = birth / str;
            source_grid.clear();
            for (std::size_t i = 0; i < sources.size(); ++i) {
                source_grid.insert(static_cast<int>(i), sources[i]);
            }
            for (int m = 0; m < params.darts; ++m) {
                Vec2 p;
                if (!venation_detail::random_blade_point(rng, half_width, wmax, p)) {
                    continue;
                }
                p = p.cwiseProduct(dom);
                if (!venation_detail::inside_blade(half_width, p)) {
                    continue;
                }
                if (!source_grid.any_within(sources, p, r) && !node_grid.any_within(nodes, p, r)) {
                    sources.push_back(p);
                    source_grid.insert(static_cast<int>(sources.size()) - 1, p);
                }
            }
        }

        // Each source pulls its nearest node, or goes if that node has reached it.
        const double kill2 = (params.kill_distance / str) * (params.kill_distance / str);
        pull.assign(nodes.size(), Vec2::Zero());
        nearest_src.assign(nodes.size(), -1);
        nearest_d2.assign(nodes.size(), std::numeric_limits<double>::infinity());
        kept.clear();
        bool changed = false;
        for (const Vec2& s : sources) {
            double d2 = 0.0;
            const int n = node_grid.nearest(nodes, s, d2);
            if (d2 < kill2) {
                changed = true;
                continue;
            }
            const auto ni = static_cast<std::size_t>(n);
            pull[ni] += (s - nodes[ni]) / std::sqrt(d2);
            if (d2 < nearest_d2[ni]) {
                nearest_d2[ni] = d2;
                nearest_src[ni] = static_cast<int>(kept.size());
            }
            kept.push_back(s);
        }
        sources.swap(kept);

        // The apex pulls the midrib's leading node; once that has reached it, it waits
        // there while the blade grows, and stops when the blade is full-grown.
        Vec2 to_apex = Vec2::Zero();
        bool lead_waits = false;
        if (apex_alive) {
            const Vec2 offset = tip - nodes[static_cast<std::size_t>(lead)];
            if (offset.norm() > params.kill_distance / str) {
                to_apex = offset.normalized();
            } else if (growing) {
                lead_waits = true;
            } else {
                apex_alive = false;
                changed = true;
            }
        }

        // Every pulled node grows one step: toward the mean direction of its sources
        // (turned toward the apex by tip_bias; for the midrib's lead, mostly the apex's),
        // or, where that spot is taken or outside the blade, toward its nearest source
        // alone (which also breaks the tie of a node pulled evenly from opposite sides).
        const double reach = params.step / str;
        const std::size_t pulled = nodes.size();
        std::vector<Vec2> tries;
        for (std::size_t i = 0; i < pulled; ++i) {
            const bool is_lead = apex_alive && static_cast<int>(i) == lead;
            if ((nearest_src[i] < 0 && !is_lead) || (is_lead && lead_waits)) {
                continue;
            }
            const auto unit = [](const Vec2& d) {
                return d.norm() > 1e-9 ? Vec2(d.normalized()) : Vec2(Vec2::Zero());
            };
            Vec2 dir = unit(pull[i]);
            if (is_lead) {
                dir = (1.0 - params.midrib_bias) * dir + params.midrib_bias * to_apex;
            } else if (params.tip_bias > 0.0 && nodes[i].y() < tip.y()) {
                // Full near its own sources' reach (the birth distance), nothing at them:
                // a vein bends while it grows far, and meets its last source head on.
                const double fade = std::min(1.0, std::sqrt(nearest_d2[i]) * str / birth);
                dir += fade * params.tip_bias * (tip - nodes[i]).normalized();
            }
            tries.clear();
            tries.push_back(unit(dir));
            if (is_lead) {
                tries.push_back(to_apex);
            }
            if (nearest_src[i] >= 0) {
                tries.push_back(unit(sources[static_cast<std::size_t>(nearest_src[i])] - nodes[i]));
            }
            for (const Vec2& d : tries) {
                const Vec2 p = nodes[i] + reach * d;
                if (d.norm() > 0.5 && in_domain(p, dom) &&
                    !node_grid.any_within(nodes, p, 0.3 * reach)) {
                    const int added = add_node(p, static_cast<int>(i));
                    if (is_lead) {
                        lead = added;
                    }
                    changed = true;
                    break;
                }
            }
        }

        if (!growing && ((sources.empty() && !apex_alive) || !changed)) {
            break;
        }
    }

    // Smoothing: the steps toward single sources leave veins jagged; each unbranched node
    // moves halfway to the mean of its parent and its child (staying in the blade).
    std::vector<int> children(nodes.size(), 0), child(nodes.size(), -1);
    for (std::size_t i = 1; i < nodes.size(); ++i) {
        ++children[static_cast<std::size_t>(parent[i])];
        child[static_cast<std::size_t>(parent[i])] = static_cast<int>(i);
    }
    std::vector<Vec2> smoothed;
    for (int pass = 0; pass < params.smoothing; ++pass) {
        smoothed = nodes;
        for (std::size_t i = 1; i < nodes.size(); ++i) {
            if (children[i] != 1) {
                continue;
            }
            const Vec2 mean = 0.5 * (nodes[static_cast<std::size_t>(parent[i])] +
                                     nodes[static_cast<std::size_t>(child[i])]);
            const Vec2 p = 0.5 * (nodes[i] + mean);
            if (venation_detail::inside_blade(half_width, p)) {
                smoothed[i] = p;
            }
        }
        nodes.swap(smoothed);
    }

    std::vector<VeinNode> out(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        out[i].position = nodes[i];
        out[i].parent = parent[i];
    }
    return out;
}

// Pipe-model widths (Murray; da Vinci): a vein that ends has tip_width, and where veins
// join, w_parent^γ = Σ w_child^γ. Returns the nodes reordered breadth-first from the root,
// so every parent comes before its children.
inline std::vector<VeinNode> vein_widths(std::vector<VeinNode> nodes, double tip_width,
                                         double exponent) {
    const std::size_t n = nodes.size();
    std::vector<std::vector<int>> children(n);
    int root = -1;
    for (std::size_t i = 0; i < n; ++i) {
        if (nodes[i].parent < 0) {
            root = static_cast<int>(i);
        } else {
            children[static_cast<std::size_t>(nodes[i].parent)].push_back(static_cast<int>(i));
        }
    }
    if (root < 0) {
        return {};
    }
    std::vector<int> order{root};  // breadth-first
    for (std::size_t k = 0; k < order.size(); ++k) {
        for (const int c : children[static_cast<std::size_t>(order[k])]) {
            order.push_back(c);
        }
    }
    std::vector<double> power(n, 0.0);  // Σ w_child^γ, from the tips down
    for (std::size_t k = order.size(); k-- > 0;) {
        const auto i = static_cast<std::size_t>(order[k]);
        double sum = 0.0;
        for (const int c : children[i]) {
            sum += power[static_cast<std::size_t>(c)];
        }
        power[i] = children[i].empty() ? std::pow(tip_width, exponent) : sum;
    }
    std::vector<int> renumber(n, -1);
    for (std::size_t k = 0; k < order.size(); ++k) {
        renumber[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
    }
    std::vector<VeinNode> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        const VeinNode& v = nodes[static_cast<std::size_t>(order[k])];
        out[k].position = v.position;
        out[k].parent = v.parent < 0 ? -1 : renumber[static_cast<std::size_t>(v.parent)];
        out[k].width = std::pow(power[static_cast<std::size_t>(order[k])], 1.0 / exponent);
    }
    return out;
}

// The veins drawn into a size × size map over (s, t). Each segment is a smooth ridge
// (1 − u²)², u = distance from its centreline / its half-width, measured in the blade and
// scaled to texels by the mapping's local stretch across the segment; a ridge narrower
// than `antialias` texels is widened to it and lowered in proportion. Where veins meet,
// the larger value wins.
inline VeinMap rasterise_veins(const std::vector<VeinNode>& nodes, const HalfWidth& half_width,
                               int size, double antialias = 1.5) {
    using venation_detail::Vec2;
    VeinMap map;
    map.width = size;
    map.height = size;
    map.value.assign(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0.0f);
    const double W = size, H = size;
    std::vector<double> row_w(static_cast<std::size_t>(size));
    for (int i = 0; i < size; ++i) {
        row_w[static_cast<std::size_t>(i)] =
            venation_detail::blade_half_width(half_width, (i + 0.5) / H);
    }
    for (const VeinNode& v : nodes) {
        if (v.parent < 0) {
            continue;
        }
        const Vec2 a = nodes[static_cast<std::size_t>(v.parent)].position;
        const Vec2 b = v.position;
        const Vec2 ab = b - a;
        const double len2 = ab.squaredNorm();
        const double r = 0.5 * v.width;
        if (!(r > 0.0)) {
            continue;
        }
        // Texels per unit length across the segment, from the Jacobian J of
        // (x, y) ↦ (t·W, s·H) at its middle: a strip of width r maps to one of width
        // r·det J / |J e|, e its direction.
        const Vec2 m = 0.5 * (a + b);
        const double my = std::clamp(m.y(), 1e-3, 1.0 - 1e-3);
        const double wm = std::max(venation_detail::blade_half_width(half_width, my), 1e-6);
        const double h = 1e-4;
        const double dw = (venation_detail::blade_half_width(half_width, my + h) -
                           venation_detail::blade_half_width(half_width, my - h)) /
                          (2.0 * h);
        const Vec2 e = len2 > 0.0 ? Vec2(ab / std::sqrt(len2)) : Vec2(0.0, 1.0);
        const double du = W / (2.0 * wm) * (e.x() - m.x() * dw / wm * e.y());
        const double dv = H * e.y();
        const double stretch = (W * H / (2.0 * wm)) / std::max(std::hypot(du, dv), 1e-12);
        const double r_texels = r * stretch;
        const double radius = std::max(r, antialias / stretch);  // in the blade
        const auto peak = static_cast<float>(std::min(1.0, r_texels / antialias));

        const double y0 = std::min(a.y(), b.y()) - radius, y1 = std::max(a.y(), b.y()) + radius;
        const double x0 = std::min(a.x(), b.x()) - radius, x1 = std::max(a.x(), b.x()) + radius;
        const int i0 = std::max(0, static_cast<int>(std::floor(y0 * H - 0.5)));
        const int i1 = std::min(size - 1, static_cast<int>(std::ceil(y1 * H - 0.5)));
        for (int i = i0; i <= i1; ++i) {
            const double s = (i + 0.5) / H;
            const double ws = row_w[static_cast<std::size_t>(i)];
            if (!(ws > 0.0)) {
                continue;
            }
            const int j0 =
                std::max(0, static_cast<int>(std::floor((0.5 + x0 / (2.0 * ws)) * W - 0.5)));
            const int j1 =
                std::min(size - 1, static_cast<int>(std::ceil((0.5 + x1 / (2.0 * ws)) * W - 0.5)));
            float* row =
                map.value.data() + static_cast<std::size_t>(i) * static_cast<std::size_t>(size);
            for (int j = j0; j <= j1; ++j) {
                const Vec2 p(((j + 0.5) / W - 0.5) * 2.0 * ws, s);
                const double f = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
                const double u2 = (p - a - f * ab).squaredNorm() / (radius * radius);
                if (u2 < 1.0) {
                    const auto value = static_cast<float>((1.0 - u2) * (1.0 - u2)) * peak;
                    row[j] = std::max(row[j], value);
                }
            }
        }
    }
    return map;
}

// A petal's veins, grown in the outline half_width (empty: ovate_half_width(aspect)).
inline Venation grow_venation(const VenationParams& params, const HalfWidth& half_width = {}) {
    const HalfWidth w = half_width ? half_width : ovate_half_width(params.aspect);
    Venation v;
    v.nodes = vein_widths(grow_vein_graph(params, w), params.tip_width, params.murray_exponent);
    v.map = rasterise_veins(v.nodes, w, params.texture_size, params.antialias);
    return v;
}

}  // namespace anthesis
