// The disc florets (MODEL.md §19.1–17.2): one small tubular flower on each seed of the head,
// opening in a wave from the rim inwards (bud, open with pollen, spent), packed so that
// seen from above they cover the disc; and the mesh of one floret, in its own frame, at any
// stage. Geometry only: the renderer instances floret_mesh() at each Floret.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/solid_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace anthesis {

// ---- the wave (§19.1) ---------------------------------------------------------------------

enum class FloretStage { Bud, Open, Spent };

// When the floret at normalised radius rho (0 at the centre, 1 at the rim) opens, s: the
// wave starts at the rim and reaches the centre `duration` later.
inline double floret_open_time(const FloretParams& params, double rho) {
    return params.start + (1.0 - std::clamp(rho, 0.0, 1.0)) * params.duration;
}

// Bud before it opens, Open for open_time, Spent after.
inline FloretStage floret_stage(const FloretParams& params, double rho, double time) {
    const double opens = floret_open_time(params, rho);
    if (time < opens) {
        return FloretStage::Bud;
    }
    if (time < opens + params.open_time) {
        return FloretStage::Open;
    }
    return FloretStage::Spent;
}

// Each change of stage takes this share of open_time, centred on the moment of the change.
inline constexpr double kFloretTransition = 0.15;

namespace detail {

// 0 below −½, 1 above ½, the smoothstep between.
inline double smooth_unit(double x) {
    const double u = std::clamp(x + 0.5, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
}

// 0 at a, 1 at b, the smoothstep between.
inline double smooth_between(double a, double b, double x) {
    const double u = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
}

}  // namespace detail

// 0 a closed bud, 1 fully open, 2 spent, continuous: each change of stage a smoothstep
// over kFloretTransition·open_time. It agrees with floret_stage() exactly: Bud where it is
// below ½, Open where it is below 1½, Spent from 1½.
inline double floret_openness(const FloretParams& params, double rho, double time) {
    const double opens = floret_open_time(params, rho);
    const double spent = opens + params.open_time;
    const double w = kFloretTransition * params.open_time;
    const double o =
        w > 0.0 ? detail::smooth_unit((time - opens) / w) + detail::smooth_unit((time - spent) / w)
                : (time >= opens ? 1.0 : 0.0) + (time >= spent ? 1.0 : 0.0);
    const FloretStage stage = floret_stage(params, rho, time);
    if (stage == FloretStage::Bud) {
        return std::min(o, std::nextafter(0.5, 0.0));
    }
    if (stage == FloretStage::Open) {
        return std::clamp(o, 0.5, std::nextafter(1.5, 0.0));
    }
    return std::max(o, 1.5);
}

// ---- the head the florets stand on ----------------------------------------------------------

// The seed head as its seeds give it (kinematic_growth.hpp seeds_at): seed k of N at
// radius D·√k and height h·(N + 1 − k), so the head's surface is z(r) = h·(N + 1 − r²/D²).
// D (the fitted spacing) comes from the outermost seed, r_N/√N, and h from the drop from
// seed 1 to seed N, so a Flower alone is enough.
struct HeadShape {
    int seeds = 0;
    double spacing = 0.0;       // D, cm
    double cone = 0.0;          // h, cm per seed
    double outer_radius = 0.0;  // seed N's distance from the axis, cm
    double seed_radius = 0.0;   // seed N's radius, cm
    double rim = 0.0;           // the farthest any seed reaches from the axis, cm

    // The surface's height at distance r from the axis.
    double height(double r) const {
        if (!(spacing > 0.0)) {
            return cone * seeds;
        }
        return cone * (seeds + 1.0 - r * r / (spacing * spacing));
    }
    // Its unit normal (upwards) above the point (x, y): tilted outwards on a cone.
    Vec3 normal(double x, double y) const {
        if (!(spacing > 0.0)) {
            return Vec3::UnitZ();
        }
        const double slope = 2.0 * cone / (spacing * spacing);  // −dz/dr over r
        return Vec3(slope * x, slope * y, 1.0).normalized();
    }
};

inline HeadShape head_shape(const Flower& flower) {
    HeadShape head;
    const std::vector<Seed>& seeds = flower.seeds;
    head.seeds = static_cast<int>(seeds.size());
    if (seeds.empty()) {
        return head;
    }
    const Seed& outer = seeds.back();
    head.outer_radius = std::hypot(outer.position.x(), outer.position.y());
    head.seed_radius = outer.radius;
    head.spacing = head.outer_radius / std::sqrt(static_cast<double>(head.seeds));
    head.cone =
        head.seeds > 1 ? (seeds.front().position.z() - outer.position.z()) / (head.seeds - 1) : 0.0;
    for (const Seed& s : seeds) {
        head.rim = std::max(head.rim, std::hypot(s.position.x(), s.position.y()) + s.radius);
    }
    return head;
}

// ---- packing (§19.2) ----------------------------------------------------------------------

struct Floret {
    Vec3 position;  // the seed's centre: the floret's foot, cm
    Vec3 axis;      // unit: the head's normal there
    double radius;  // cm: the floret's mouth radius and height (floret_mesh's unit)
    double openness;
};

// The circumradius of a regular hexagon of area π (in units of D): Vogel's spiral gives
// each seed an area πD², and hexagonal cells of that area would just tile the plane. No
// floret is smaller than that.
inline constexpr double kHexCellRadius = 1.0996361107912678;  // √(2π / (3√3))
// But the spiral's cells are not regular hexagons: their farthest corners lie 1.13 to
// 1.25·D from their seed in the bulk of the head, up to 1.47·D among the first seeds and
// more at the rim of a small head. So each floret reaches the farthest corner of its own
// cell (the points of the head nearer its seed than any other), and this much past it.
inline constexpr double kFloretOverlap = 1.05;

namespace detail {

using Point2 = Eigen::Vector2d;

// How far from seed i the farthest corner of its cell lies: the part of the disc of radius
// `clip` about the axis (as a circumscribed 32-gon) nearer to seed i than to any seed of
// `near`, clipped one half-plane at a time.
inline double cell_reach(const std::vector<Point2>& seeds, std::size_t i,
                         const std::vector<std::size_t>& near, double clip) {
    constexpr int kCorners = 32;
    std::vector<Point2> cell, next;
    const double outer = clip / std::cos(kPi / kCorners);
    for (int c = 0; c < kCorners; ++c) {
        const double a = 2.0 * kPi * c / kCorners;
        cell.emplace_back(outer * std::cos(a), outer * std::sin(a));
    }
    const Point2& p = seeds[i];
    for (const std::size_t j : near) {
        const Point2 d = seeds[j] - p;
        const double limit = 0.5 * d.squaredNorm();  // x nearer p: (x − p)·d ≤ |d|²/2
        if (j == i || limit == 0.0) {
            continue;
        }
        next.clear();
        for (std::size_t c = 0; c < cell.size(); ++c) {
            const Point2& a = cell[c];
            const Point2& b = cell[(c + 1) % cell.size()];
            const double fa = (a - p).dot(d) - limit, fb = (b - p).dot(d) - limit;
            if (fa <= 0.0) {
                next.push_back(a);
            }
            if ((fa < 0.0 && fb > 0.0) || (fa > 0.0 && fb < 0.0)) {
                next.push_back(a + fa / (fa - fb) * (b - a));
            }
        }
        cell.swap(next);
    }
    double reach = 0.0;
    for (const Point2& c : cell) {
        reach = std::max(reach, (c - p).norm());
    }
    return reach;
}

// Seed k's neighbours on Vogel's spiral lie along its parastichies, k ± a Fibonacci number;
// about the centre, where the spiral has not settled, every one of the first 34. A seed
// left out only makes a cell larger (a floret larger), never leaves a gap.
inline std::vector<std::size_t> spiral_neighbours(std::size_t i, std::size_t n) {
    std::vector<std::size_t> near;
    for (std::size_t a = 1, b = 2; a < n; std::swap(a, b), b += a) {
        if (i >= a) {
            near.push_back(i - a);
        }
        if (i + a < n) {
            near.push_back(i + a);
        }
    }
    if (i < 13) {
        for (std::size_t j = 0; j < std::min<std::size_t>(n, 34); ++j) {
            near.push_back(j);
        }
    }
    return near;
}

// Each seed's floret radius, in units of the spacing, on a flat head whose seeds `xy` are
// also in units of the spacing (seed N at √N): its cell's reach (detail::cell_reach) past
// by kFloretOverlap, and no less than the hexagon's. The cells are cut off half a spacing
// inside the outermost seed (but no further in than 0.9 of its radius): the spiral ends at
// seed N, so seeds a little inside it have no neighbours outwards, and cells reaching the
// outermost seed's circle made their florets 1.9·D wide; the outermost seeds' own florets
// cover that last half spacing.
inline std::vector<double> unit_floret_radii(const std::vector<Point2>& xy) {
    const double outer = xy.empty() ? 0.0 : xy.back().norm();
    const double clip = std::max(0.9 * outer, outer - 0.5);
    std::vector<double> radii(xy.size());
    for (std::size_t i = 0; i < xy.size(); ++i) {
        const double reach = cell_reach(xy, i, spiral_neighbours(i, xy.size()), clip);
        radii[i] = std::max(kHexCellRadius, kFloretOverlap * reach);
    }
    return radii;
}

// The seeds of a Vogel head of n seeds in units of the spacing, as seeds_at places them.
inline std::vector<Point2> unit_vogel_head(int n) {
    SpiralParams unit;
    unit.D = 1.0;
    std::vector<Point2> xy;
    xy.reserve(static_cast<std::size_t>(std::max(n, 0)));
    for (int k = 1; k <= n; ++k) {
        const Vec3 p = organ_position(SpiralModel::Vogel, k, unit);
        xy.emplace_back(p.x(), p.y());
    }
    return xy;
}

// Whether `xy`, over `spacing`, is the Vogel head `unit` within 1e-7 of a spacing.
inline bool is_scaled_head(const std::vector<Point2>& xy, double spacing,
                           const std::vector<Point2>& unit) {
    if (!(spacing > 0.0) || !std::isfinite(spacing) || xy.size() != unit.size()) {
        return false;
    }
    for (std::size_t i = 0; i < xy.size(); ++i) {
        if (!((xy[i] / spacing - unit[i]).squaredNorm() <= 1e-14)) {
            return false;
        }
    }
    return true;
}

// The unit radii of the Vogel head of n seeds, worked out once per thread and per seed
// count (the last kHeads counts kept): every frame of a growing head is the same spiral
// scaled by its spacing, so its florets' radii scale with it.
struct UnitHead {
    std::vector<Point2> seeds;
    std::vector<double> radii;
};
inline const UnitHead& unit_head(int n) {
    constexpr std::size_t kHeads = 4;
    thread_local std::vector<std::pair<int, UnitHead>> heads;
    for (auto& [count, head] : heads) {
        if (count == n) {
            return head;
        }
    }
    UnitHead head;
    head.seeds = unit_vogel_head(n);
    head.radii = unit_floret_radii(head.seeds);
    if (heads.size() == kHeads) {
        heads.erase(heads.begin());
    }
    heads.emplace_back(n, std::move(head));
    return heads.back().second;
}

}  // namespace detail

// Each seed's floret radius on a flat head (seen from above), cm: detail::unit_floret_radii
// of the seeds in units of the spacing D, times D. A head as seeds_at grows it is Vogel's
// spiral scaled by D at every frame, so its unit radii are worked out once per seed count
// (detail::unit_head) and the same for every frame; any other arrangement of seeds has its
// own cells worked out.
inline std::vector<double> floret_flat_radii(const Flower& flower) {
    const HeadShape head = head_shape(flower);
    std::vector<detail::Point2> xy;
    xy.reserve(flower.seeds.size());
    for (const Seed& s : flower.seeds) {
        xy.emplace_back(s.position.x(), s.position.y());
    }
    const int n = static_cast<int>(xy.size());
    const detail::UnitHead* vogel = &detail::unit_head(n);
    std::vector<double> radii;
    if (detail::is_scaled_head(xy, head.spacing, vogel->seeds)) {
        radii = vogel->radii;
    } else if (head.spacing > 0.0 && std::isfinite(head.spacing)) {
        for (detail::Point2& p : xy) {
            p /= head.spacing;
        }
        radii = detail::unit_floret_radii(xy);
    } else {
        return std::vector<double>(xy.size(), 0.0);
    }
    for (double& r : radii) {
        r *= head.spacing;
    }
    return radii;
}

// A floret's radius on `head` from its flat radius, its axis there `axis`. Tilted by θ,
// the mouth seen from above is an ellipse cos θ as wide radially: the radius is the flat
// one over cos θ. And the head's surface z = h·(N + 1 − r²/D²) curves, so the florets
// standing on it fan out: a mouth of radius R, R up its axis, lies R·sin θ = c·tan θ =
// c·2hr/D² further out (c its radius seen from above), in proportion to r, so seen from
// above the mouths' pattern is the seeds' scaled by 1 + 2hc/D². For c = flat·e to cover
// it, e = 1/(1 − 2h·flat/D²), kept within 1..2 (a bowl, h < 0, keeps the flat size).
inline double floret_radius(const HeadShape& head, double flat, const Vec3& axis) {
    double spread = 1.0;
    if (head.spacing > 0.0) {
        const double fan = 2.0 * head.cone * flat / (head.spacing * head.spacing);
        spread = fan < 0.5 ? std::max(1.0, 1.0 / (1.0 - fan)) : 2.0;
    }
    return flat * spread / std::max(axis.z(), 0.1);
}

// One floret per seed of the flower, in its order (k = 1..N), at the flower's time.
// `params.enabled` is the renderer's to read (florets or seed spheres); these are the
// florets either way.
inline std::vector<Floret> florets_of(const Flower& flower, const FloretParams& params) {
    const HeadShape head = head_shape(flower);
    const std::vector<double> flat = floret_flat_radii(flower);
    std::vector<Floret> out;
    out.reserve(flower.seeds.size());
    const double n = static_cast<double>(head.seeds);
    for (std::size_t i = 0; i < flower.seeds.size(); ++i) {
        const Seed& s = flower.seeds[i];
        const double k = static_cast<double>(i + 1);
        Floret f;
        f.position = s.position;
        f.axis = head.normal(s.position.x(), s.position.y());
        f.radius = floret_radius(head, flat[i], f.axis);
        f.openness = floret_openness(params, std::sqrt(k / n), flower.time);
        out.push_back(f);
    }
    return out;
}

// The floret's frame: columns x, y and its axis (z), right-handed, so that a vertex v of
// floret_mesh() lies at position + radius · basis · v.
inline Eigen::Matrix3d floret_basis(const Vec3& axis) {
    const Vec3 z = axis.normalized();
    const Vec3 helper = std::fabs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    const Vec3 y = z.cross(helper).normalized();
    const Vec3 x = y.cross(z);
    Eigen::Matrix3d m;
    m.col(0) = x;
    m.col(1) = y;
    m.col(2) = z;
    return m;
}

// ---- the mesh of one floret (§19.2) -------------------------------------------------------

// SolidMesh::part of a floret's vertices.
inline constexpr std::uint8_t kFloretBody = 0;    // tube and lobes
inline constexpr std::uint8_t kFloretPollen = 1;  // the style with its pollen
inline constexpr int kFloretLobes = 5;

// The floret's shape at one openness: a tube from its foot (radius base_radius at z = 0)
// to its throat (throat_radius at throat_height), then five lobes, each a circular arc in
// its half-plane through the axis starting at root_angle from the vertical (positive
// outwards) and turning by `turn` along its length; notch shortens the lobes towards the
// gaps between them (0: one closed dome). The pollen is a little column on the axis.
struct FloretPose {
    double base_radius, throat_radius, throat_height;
    double root_angle, turn, length, notch;
    double pollen_base, pollen_top, pollen_radius;
};

namespace detail {

// The radial and vertical reach of a lobe arc of length 1 from angle a turning by b.
inline std::array<double, 2> lobe_reach(double a, double b, double u) {
    if (std::fabs(b) < 1e-9) {
        return {u * std::sin(a), u * std::cos(a)};
    }
    return {(std::cos(a) - std::cos(a + b * u)) / b, (std::sin(a + b * u) - std::sin(a)) / b};
}

inline FloretPose floret_bud_pose() {
    FloretPose p{0.42, 0.45, 0.25, 0.0, -kPi / 3.0, 0.0, 0.0, 0.22, 0.6, 0.1};
    p.length = p.throat_radius / -lobe_reach(p.root_angle, p.turn, 1.0)[0];  // tips meet
    return p;
}

inline FloretPose floret_open_pose() {
    FloretPose p{0.5, 0.6, 0.7, kPi / 3.0, kPi / 6.0, 0.0, 0.45, 0.63, 0.98, 0.16};
    p.length = (1.0 - p.throat_radius) / lobe_reach(p.root_angle, p.turn, 1.0)[0];  // to r = 1
    return p;
}

inline FloretPose floret_spent_pose() {
    FloretPose p{0.45, 0.5, 0.55, deg_to_rad(95.0), deg_to_rad(100.0), 0.0, 0.45, 0.5, 0.62, 0.1};
    p.length = 0.55 * floret_open_pose().length;
    return p;
}

inline FloretPose lerp_pose(const FloretPose& a, const FloretPose& b, double t) {
    auto mix = [t](double x, double y) { return x + t * (y - x); };
    return {mix(a.base_radius, b.base_radius),
            mix(a.throat_radius, b.throat_radius),
            mix(a.throat_height, b.throat_height),
            mix(a.root_angle, b.root_angle),
            mix(a.turn, b.turn),
            mix(a.length, b.length),
            mix(a.notch, b.notch),
            mix(a.pollen_base, b.pollen_base),
            mix(a.pollen_top, b.pollen_top),
            mix(a.pollen_radius, b.pollen_radius)};
}

}  // namespace detail

// Fully open from openness 0.8 to 1.2; closed at 0 and spent at 2.
inline FloretPose floret_pose(double openness) {
    const double o = std::clamp(openness, 0.0, 2.0);
    const FloretPose opened = detail::lerp_pose(
        detail::floret_bud_pose(), detail::floret_open_pose(), detail::smooth_between(0.1, 0.8, o));
    return detail::lerp_pose(opened, detail::floret_spent_pose(),
                             detail::smooth_between(1.2, 1.9, o));
}

// The floret at `openness` (0..2) in its own frame: axis +z, foot at the origin, height
// about 1 and, open, the lobes' tips at radius 1 (Floret::radius is the unit). At
// lobes_detail 0 (the finest) 20 sides, two rings along each lobe, 145 triangles; at 1,
// 10 sides, 80; at 2, 10 sides and one ring, 50; at 3, 5 sides (each lobe's middle, the tips'
// pentagon about the circle) and one ring, 30 (a floret a few pixels across in a picture drawn
// while the view changes); at
// kFloretCapDetail, a cap of one triangle (floret_cap). Triangles that close to a point (the
// bud's tip) are left out. Normals point out of the floret (the lobes' outer face, which is
// underneath once they open): draw it two-sided, as the petals.
inline constexpr int kFloretCapDetail = 4;
inline SolidMesh floret_cap(double openness);
inline SolidMesh floret_mesh(double openness, int lobes_detail) {
    const int detail_level = std::clamp(lobes_detail, 0, kFloretCapDetail);
    if (detail_level == kFloretCapDetail) {
        return floret_cap(openness);
    }
    const FloretPose pose = floret_pose(openness);
    const int sides = detail_level == 0   ? 4 * kFloretLobes
                      : detail_level == 3 ? kFloretLobes
                                          : 2 * kFloretLobes;
    const int lobe_rings = detail_level >= 2 ? 1 : 2;
    SolidMesh mesh;
    auto e_r = [](double phi) { return Vec3(std::cos(phi), std::sin(phi), 0.0); };
    auto e_phi = [](double phi) { return Vec3(-std::sin(phi), std::cos(phi), 0.0); };
    const Vec3 e_z = Vec3::UnitZ();

    // The tube's wall: its normal in the (e_r, e_z) half-plane.
    const double tube_dr = pose.throat_radius - pose.base_radius;
    const std::array<double, 2> tube_n = [&] {
        const double len = std::hypot(pose.throat_height, tube_dr);
        return std::array<double, 2>{pose.throat_height / len, -tube_dr / len};
    }();
    // A lobe point at angle phi and fraction u of its length, and its normal.
    const double lobes = kFloretLobes;
    auto lobe = [&](double phi, double u, Vec3& normal) {
        const double s = std::sin(0.5 * lobes * phi), c = std::cos(0.5 * lobes * phi);
        const double g = std::fabs(s) * s * s;                 // 0 at a lobe's middle
        const double dg = 1.5 * lobes * s * std::fabs(s) * c;  // dg/dphi
        const double length = pose.length * (1.0 - pose.notch * g);
        const double dlength = -pose.length * pose.notch * dg;
        const std::array<double, 2> f = detail::lobe_reach(pose.root_angle, pose.turn, u);
        const double r = pose.throat_radius + length * f[0];
        const double z = pose.throat_height + length * f[1];
        const double beta = pose.root_angle + pose.turn * u;
        const Vec3 along_u = length * (std::sin(beta) * e_r(phi) + std::cos(beta) * e_z);
        const Vec3 along_phi = r * e_phi(phi) + dlength * (f[0] * e_r(phi) + f[1] * e_z);
        const Vec3 n = along_phi.cross(along_u);
        normal = n.norm() > 1e-12 ? Vec3(n.normalized())
                                  : Vec3(std::cos(beta) * e_r(phi) - std::sin(beta) * e_z);
        return Vec3(r * std::cos(phi), r * std::sin(phi), z);
    };

    // Rings: the foot, the throat (the lobes' root), then along the lobes.
    const int rings = 2 + lobe_rings;
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < sides; ++j) {
            const double phi = 2.0 * kPi * j / sides;
            if (i == 0) {
                mesh.add(pose.base_radius * e_r(phi), tube_n[0] * e_r(phi) + tube_n[1] * e_z);
                continue;
            }
            Vec3 normal;
            const Vec3 at = lobe(phi, static_cast<double>(i - 1) / lobe_rings, normal);
            if (i == 1) {  // shared by the tube and the lobe: the mean of the two
                normal = (normal + tube_n[0] * e_r(phi) + tube_n[1] * e_z).normalized();
            }
            // Five sides: the lobes' tips make a pentagon, which would leave the corners
            // between neighbouring florets' circles open (the receptacle showing through in
            // specks); out to the pentagon about the circle instead.
            const double out =
                detail_level == 3 && i == rings - 1 ? 1.0 / std::cos(kPi / sides) : 1.0;
            mesh.add(Vec3(out * at.x(), out * at.y(), at.z()), normal);
        }
    }
    auto area_of = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        return (mesh.vertices[b] - mesh.vertices[a])
            .cross(mesh.vertices[c] - mesh.vertices[a])
            .norm();
    };
    auto triangle = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (area_of(a, b, c) > 1e-12) {
            mesh.add_triangle(a, b, c);
        }
    };
    const auto n_sides = static_cast<std::uint32_t>(sides);
    for (std::uint32_t i = 0; i + 1 < static_cast<std::uint32_t>(rings); ++i) {
        for (std::uint32_t j = 0; j < n_sides; ++j) {
            const std::uint32_t a = i * n_sides + j, b = i * n_sides + (j + 1) % n_sides;
            const std::uint32_t c = a + n_sides, d = b + n_sides;
            triangle(a, b, c);
            triangle(b, d, c);
        }
    }

    // A plug in the throat, facing up, that the pollen stands on.
    const double plug_z = 0.92 * pose.throat_height;
    const std::uint32_t plug = mesh.add(Vec3(0.0, 0.0, plug_z), e_z);
    const int plug_sides = detail_level == 3 ? sides : sides / 2;
    for (int j = 0; j < plug_sides; ++j) {
        const double phi = 2.0 * kPi * j / plug_sides;
        mesh.add(0.97 * pose.throat_radius * e_r(phi) + plug_z * e_z, e_z);
    }
    for (int j = 0; j < plug_sides; ++j) {
        mesh.add_triangle(plug, plug + 1 + static_cast<std::uint32_t>(j),
                          plug + 1 + static_cast<std::uint32_t>((j + 1) % plug_sides));
    }

    // The style with its pollen: a five-sided column with a pointed top.
    const std::size_t pollen_first = mesh.vertices.size();
    const int column = 5;
    const bool shoulder = detail_level < 2;
    const double shoulder_z = pose.pollen_base + 0.65 * (pose.pollen_top - pose.pollen_base);
    const std::uint32_t first = static_cast<std::uint32_t>(pollen_first);
    for (int ring = 0; ring < (shoulder ? 2 : 1); ++ring) {
        for (int j = 0; j < column; ++j) {
            const double phi = 2.0 * kPi * (j + 0.5) / column;
            mesh.add(
                pose.pollen_radius * e_r(phi) + (ring == 0 ? pose.pollen_base : shoulder_z) * e_z,
                e_r(phi));
        }
    }
    const std::uint32_t apex = mesh.add(Vec3(0.0, 0.0, pose.pollen_top), e_z);
    const auto n_column = static_cast<std::uint32_t>(column);
    if (shoulder) {
        for (std::uint32_t j = 0; j < n_column; ++j) {
            const std::uint32_t a = first + j, b = first + (j + 1) % n_column;
            triangle(a, b, a + n_column);
            triangle(b, b + n_column, a + n_column);
        }
    }
    const std::uint32_t top_ring = shoulder ? first + n_column : first;
    for (std::uint32_t j = 0; j < n_column; ++j) {
        triangle(top_ring + j, top_ring + (j + 1) % n_column, apex);
    }
    mesh.set_part_from(pollen_first, kFloretPollen);
    return mesh;
}

// The floret as it shows when it is a pixel or two across: one triangle facing up, about the
// circle of its widest ring (the lobes' tips once open, the throat in the bud; so it covers
// what the floret covers, its corners where neighbours overlap anyway), half way up from that
// ring to the floret's top. A software rasteriser pays for each triangle however small, so a
// head of 5,000 florets drawn as pyramids of 5 triangles cost as much as its whole picture.
// Its vertices have `part` kFloretPollen: the renderer gives them floret_cap_pollen() of the
// pollen's colour.
inline SolidMesh floret_cap(double openness) {
    const SolidMesh full = floret_mesh(openness, 3);
    double top = 0.0;
    for (const Vec3& v : full.vertices) {
        top = std::max(top, v.z());
    }
    // Level 3's widest ring of the three (foot, throat, lobes' tips), 5 vertices each: the
    // tips once the lobes open, the throat in the bud, whose lobes close over the axis.
    const std::size_t sides = kFloretLobes;
    std::size_t widest = 0;
    for (std::size_t ring = 1; ring < 3; ++ring) {
        const Vec3& a = full.vertices[ring * sides];
        const Vec3& b = full.vertices[widest];
        if (std::hypot(a.x(), a.y()) >= std::hypot(b.x(), b.y())) {
            widest = ring * sides;
        }
    }
    const Vec3& ring = full.vertices[widest];
    // (Level 3's tips lie on the pentagon about their circle.)
    const double circle =
        std::hypot(ring.x(), ring.y()) * (widest == 2 * sides ? std::cos(kPi / sides) : 1.0);
    const double r = 2.0 * circle;  // the triangle's corners: twice its inscribed circle
    const double z = 0.5 * (ring.z() + top);
    SolidMesh cap;
    for (int j = 0; j < 3; ++j) {
        const double phi = kPi / 2.0 + 2.0 * kPi * j / 3.0;
        cap.add(Vec3(r * std::cos(phi), r * std::sin(phi), z), Vec3::UnitZ());
    }
    cap.add_triangle(0, 1, 2);
    cap.set_part_from(0, kFloretPollen);
    return cap;
}

// How much of its pollen's colour a cap takes, so that it shows as much of it as the floret
// does from above: its pollen column, of radius ρ, covers ρ²/R² of the disc its widest ring
// reaches (R).
inline double floret_cap_pollen(double openness) {
    const SolidMesh cap = floret_cap(openness);
    const double rim = 0.5 * std::hypot(cap.vertices[0].x(), cap.vertices[0].y());
    const double rho = floret_pose(openness).pollen_radius;
    return rim > 0.0 ? std::min(1.0, rho * rho / (rim * rim)) : 0.0;
}

}  // namespace anthesis
