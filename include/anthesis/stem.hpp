// The stem and the receptacle (MODEL.md §19.3): the stem a tube along a circular arc from
// its foot up to the receptacle's neck, which it meets vertically; the receptacle a solid
// of revolution under the head, a cup from the neck out to the rim where the petals stand,
// closed on top by a surface just below the seeds. Both are computed from a frame's seeds
// and petals, so they grow with the flower. Geometry only, deterministic.
#pragma once

#include "anthesis/detail/random.hpp"
#include "anthesis/florets.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/solid_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

namespace anthesis {

// ---- the stem's size ------------------------------------------------------------------------

// Its length at time t (cm): the logistic channel of StemParams::length, as the petals'.
inline double stem_length(const StemParams& params, double time) {
    const ChannelParams& c = params.length;
    return std::max(0.0, GrowthFunction(c.initial, c.final_value, c.rate).at(time).value);
}

// Its radius at time t (cm): `radius` once grown to its final length, half of it while
// short, in proportion between.
inline double stem_radius(const StemParams& params, double time) {
    const double final_length = params.length.final_value;
    const double grown =
        final_length > 0.0 ? std::min(1.0, stem_length(params, time) / final_length) : 1.0;
    return params.radius * (0.5 + 0.5 * grown);
}

// The stem is this much thicker at its top, where it meets the receptacle (its neck),
// over the last few radii.
inline constexpr double kStemFlare = 1.3;
inline constexpr double kStemFlareRadii = 6.0;

// ---- the receptacle's shape -----------------------------------------------------------------

// A rayed head's (seeds and at least kSkirtRays petals) receptacle reaches this many times the
// disc's rim (or the rays' ring) from the axis, its top falling away beyond the outermost seed by
// kSkirtFall per cm, or 1.25 times as steeply as the steepest ray leaves its base (at most
// kSkirtSteepest).
// The receptacle's top under the disc's florets (SolidMesh::part): the floor between the
// florets, drawn in their shadow's colour; the rest (part 0) is the receptacle's green.
inline constexpr std::uint8_t kReceptacleFloor = 1;
inline constexpr int kSkirtRays = 13;  // a head with at least so many rays (a composite's)
inline constexpr double kSkirt = 1.3;
inline constexpr double kSkirtFall = 0.35;
inline constexpr double kSkirtSteepest = 3.0;

// The receptacle in the (r, z) half-plane: its neck (where the stem joins, at the bottom),
// the cup rising to the rim, a rounded lip, and the top surface inwards to the axis.
struct ReceptacleShape {
    HeadShape head;
    double neck_radius = 0.0;  // cm, the stem's top
    double bottom_z = 0.0;     // the neck's height: the stem's top is (0, 0, bottom_z)
    double rim_radius = 0.0;   // cm: the cup's widest, under the petals' bases
    double rim_z = 0.0;        // the top surface's height at the rim
    double lip = 0.0;          // the rim's thickness
    double depth = 0.0;        // the cup's, from the lip's underside to the neck
    double lower = 0.0;        // how far the top surface lies below the seeds' centres
    // A head's rim beyond the disc (its skirt): the top falls away by `fall` per cm from
    // `shoulder` (the outermost seed's distance) out to the rim.
    double shoulder = 0.0;
    double fall = 0.0;
    // The floor's edge (kReceptacleFloor): the top from here in lies between the disc's
    // florets, or under the petals' bases beyond them; 0 with no seeds.
    double floor = 0.0;

    // The top surface's height at distance r from the axis: the head's cone (flat beyond
    // the outermost seed) a little below the seeds; with no seeds, a low dome under the
    // petals' bases.
    double top(double r) const {
        if (head.seeds == 0) {
            const double x = std::min(1.0, r / rim_radius);
            return rim_z + 0.25 * rim_radius * (1.0 - x * x);
        }
        const double z = head.height(std::min(r, head.outer_radius)) - lower -
                         fall * std::max(0.0, r - shoulder);
        return std::max(z, bottom_z + 0.5 * depth);
    }
};

// The shape under `flower` for a stem whose top radius is neck_radius (cm).
inline ReceptacleShape receptacle_shape(const Flower& flower, double neck_radius) {
    ReceptacleShape s;
    s.head = head_shape(flower);
    s.neck_radius = neck_radius;
    double petal_ring = 0.0;
    int rays = 0;
    for (const PetalState& petal : flower.petals) {
        if (petal.detached) {
            continue;
        }
        rays += petal.whorl == 0 ? 1 : 0;
        for (int j = 0; j < 4; ++j) {
            const Vec3& q = petal.patch(0, j);
            petal_ring = std::max(petal_ring, std::hypot(q.x(), q.y()));
        }
    }
    s.rim_radius = std::max({1.03 * s.head.rim, petal_ring, 1.6 * neck_radius});
    const bool rayed = s.head.seeds > 0 && rays >= kSkirtRays;
    if (rayed) {
        // A head with rays: the receptacle reaches out under the rays' bases, falling away
        // beneath them — the rim that carries the rays and the inner bracts — so that no
        // ground shows between the rays' narrow bases next to the disc (MODEL.md §19.3).
        s.rim_radius = std::max(s.rim_radius, kSkirt * std::max(s.head.rim, petal_ring));
        s.shoulder = s.head.outer_radius;
        s.fall = kSkirtFall;
        for (const PetalState& petal : flower.petals) {  // steeper under drooping rays
            if (petal.detached || petal.whorl != 0) {
                continue;
            }
            const Vec3 base = 0.5 * (petal.patch(0, 1) + petal.patch(0, 2));
            const Vec3 next = 0.5 * (petal.patch(1, 1) + petal.patch(1, 2));
            const double out = std::hypot(next.x(), next.y()) - std::hypot(base.x(), base.y());
            if (out > 1e-6) {
                s.fall = std::max(s.fall, 1.25 * (base.z() - next.z()) / out);
            }
        }
        s.fall = std::min(s.fall, kSkirtSteepest);
    }
    if (s.head.seeds > 0) {
        s.floor = std::max(s.head.outer_radius, std::min(petal_ring, s.rim_radius));
    }
    s.lip = 0.04 * s.rim_radius;
    s.depth = 0.3 * s.rim_radius + 0.5 * neck_radius;
    if (s.head.seeds == 0) {
        s.rim_z = -0.25 * s.rim_radius;  // the knob's top at the petals' bases (z = 0)
    } else {
        s.lower = 0.1 * s.head.seed_radius;
        s.rim_z = std::min(0.0, s.head.height(s.head.outer_radius) - s.lower) -
                  s.fall * std::max(0.0, s.rim_radius - s.shoulder);
    }
    s.bottom_z = s.rim_z - s.lip - s.depth;
    return s;
}

// ---- the stem's curve -----------------------------------------------------------------------

// The stem's centre line: a circular arc of the stem's length, vertical at its top (the
// receptacle's neck) and turning by twice the bend towards `lean` on its way down, so that
// the chord from the top to the foot leans `bend_deg` from the vertical.
struct StemCurve {
    Vec3 top = Vec3::Zero();
    Vec3 lean = Vec3::UnitX();  // unit, horizontal: the way the foot is moved
    double length = 0.0;        // cm, along the arc
    double turn = 0.0;          // radians from the top's tangent to the foot's

    // The angle of the tangent from the downward vertical at arc length s from the top.
    double angle(double s) const { return length > 0.0 ? turn * s / length : 0.0; }
    // The point at arc length s from the top, 0..length.
    Vec3 point(double s) const {
        const double k = length > 0.0 ? turn / length : 0.0;
        if (std::fabs(k * length) < 1e-9) {
            return top - s * Vec3::UnitZ();
        }
        return top - std::sin(k * s) / k * Vec3::UnitZ() + (1.0 - std::cos(k * s)) / k * lean;
    }
    // The unit tangent at s, pointing up the stem (at the top, +z).
    Vec3 up(double s) const {
        const double a = angle(s);
        return std::cos(a) * Vec3::UnitZ() - std::sin(a) * lean;
    }
    Vec3 foot() const { return point(length); }
};

// The way the stem's foot leans, drawn from the preset's seed: a unit horizontal vector.
inline Vec3 stem_lean(std::uint64_t seed) {
    const double u = detail::unit_double(detail::splitmix(seed ^ 0x5354454D4C45414EULL));
    const double a = 2.0 * kPi * u;
    return Vec3(std::cos(a), std::sin(a), 0.0);
}

// The stem of `flower` at time t (its Flower::time, or a scene's local time).
inline StemCurve stem_curve(const Flower& flower, const StemParams& params, double time,
                            std::uint64_t seed) {
    StemCurve c;
    const double neck = kStemFlare * stem_radius(params, time);
    c.top = Vec3(0.0, 0.0, receptacle_shape(flower, neck).bottom_z);
    c.lean = stem_lean(seed);
    c.length = stem_length(params, time);
    c.turn = 2.0 * deg_to_rad(std::clamp(params.bend_deg, 0.0, 90.0));
    return c;
}

// ---- meshes ---------------------------------------------------------------------------------

namespace detail {

// Rings of `sides` vertices each (ring i's vertex j at first + i·sides + j) joined into
// quads, two triangles each, facing along (the way j goes round) × (the way i advances):
// out of the solid when j turns counter-clockwise about the way the rings advance.
inline void join_rings(SolidMesh& mesh, std::uint32_t first, int rings, int sides) {
    const auto n = static_cast<std::uint32_t>(sides);
    for (std::uint32_t i = 0; i + 1 < static_cast<std::uint32_t>(rings); ++i) {
        for (std::uint32_t j = 0; j < n; ++j) {
            const std::uint32_t a = first + i * n + j, b = first + i * n + (j + 1) % n;
            mesh.add_triangle(a, b, a + n);
            mesh.add_triangle(b, b + n, a + n);
        }
    }
}

// A fan from `centre` to the ring at `ring`: facing the way the rings advance when
// `forward`, against it otherwise.
inline void fan(SolidMesh& mesh, std::uint32_t centre, std::uint32_t ring, int sides,
                bool forward) {
    const auto n = static_cast<std::uint32_t>(sides);
    for (std::uint32_t j = 0; j < n; ++j) {
        const std::uint32_t a = ring + j, b = ring + (j + 1) % n;
        if (forward) {
            mesh.add_triangle(a, b, centre);
        } else {
            mesh.add_triangle(centre, b, a);
        }
    }
}

}  // namespace detail

// The stem as a tube of `rings` segments along its curve and `sides` around, from the foot
// up to the receptacle's neck, its ends closed. Its radius is stem_radius(), flaring to
// kStemFlare times that over the top kStemFlareRadii radii. `params.enabled` is the
// renderer's to read. `seed` is the preset's (Parameters::seed): it turns the lean.
inline SolidMesh stem_mesh(const Flower& flower, const StemParams& params, double time,
                           std::uint64_t seed, int rings, int sides) {
    rings = std::max(rings, 1);
    sides = std::max(sides, 3);
    const StemCurve curve = stem_curve(flower, params, time, seed);
    const double radius = stem_radius(params, time);
    const double flare_length = std::max(1e-9, std::min(curve.length, kStemFlareRadii * radius));
    const Vec3 side = Vec3::UnitZ().cross(curve.lean);  // normal to the arc's plane
    SolidMesh mesh;
    for (int i = 0; i <= rings; ++i) {
        const double s = curve.length * (1.0 - static_cast<double>(i) / rings);  // foot first
        const double x = std::clamp(1.0 - s / flare_length, 0.0, 1.0);
        const double flare = x * x * (3.0 - 2.0 * x);
        const double r = radius * (1.0 + (kStemFlare - 1.0) * flare);
        // dr along the stem upwards, for the normal's tilt.
        const double dx = s < flare_length ? 1.0 / flare_length : 0.0;
        const double dr = radius * (kStemFlare - 1.0) * 6.0 * x * (1.0 - x) * dx;
        const Vec3 centre = curve.point(s), up = curve.up(s);
        const Vec3 across = side.cross(up);  // across × side = up
        for (int j = 0; j < sides; ++j) {
            const double psi = 2.0 * kPi * j / sides;
            const Vec3 out = std::cos(psi) * across + std::sin(psi) * side;
            mesh.add(centre + r * out, (out - dr * up).normalized());
        }
    }
    detail::join_rings(mesh, 0, rings + 1, sides);
    const auto n = static_cast<std::uint32_t>(sides);
    const std::uint32_t foot = mesh.add(curve.point(curve.length), -curve.up(curve.length));
    const std::uint32_t foot_ring = static_cast<std::uint32_t>(mesh.vertices.size());
    for (std::uint32_t j = 0; j < n; ++j) {
        const Vec3 at = mesh.vertices[j];  // a copy: add() grows the vector
        mesh.add(at, -curve.up(curve.length));
    }
    detail::fan(mesh, foot, foot_ring, sides, false);
    const std::uint32_t top = mesh.add(curve.top, Vec3::UnitZ());
    const std::uint32_t top_ring = static_cast<std::uint32_t>(mesh.vertices.size());
    const std::uint32_t last = static_cast<std::uint32_t>(rings) * n;
    for (std::uint32_t j = 0; j < n; ++j) {
        const Vec3 at = mesh.vertices[last + j];
        mesh.add(at, Vec3::UnitZ());
    }
    detail::fan(mesh, top, top_ring, sides, true);
    return mesh;
}

// The receptacle under `flower`, its neck meeting the stem of `params` at time t: a
// surface of revolution of `sides` sides, `rings` segments up the cup and as many across
// the top (and one more at the floor's edge), closed at both poles. Under a head's seeds and
// out to its petals' bases its top is the floor (`part` kReceptacleFloor), the rest part 0.
inline SolidMesh receptacle_mesh(const Flower& flower, const StemParams& params, double time,
                                 int rings, int sides) {
    rings = std::max(rings, 2);
    sides = std::max(sides, 3);
    const ReceptacleShape shape = receptacle_shape(flower, kStemFlare * stem_radius(params, time));
    // The profile, from the neck up the cup, round the lip and in across the top, as
    // (r, z) with the normal (n_r, n_z) of each point.
    struct ProfilePoint {
        double r, z, nr, nz;
    };
    std::vector<ProfilePoint> profile;
    const double neck = shape.neck_radius, rim = shape.rim_radius;
    const double cup_top = shape.rim_z - shape.lip;
    for (int i = 0; i <= rings; ++i) {  // a quarter ellipse: vertical at the neck
        const double a = 0.5 * kPi * i / rings;
        const double dr = (rim - neck) * std::sin(a), dz = (cup_top - shape.bottom_z) * std::cos(a);
        const double len = std::hypot(dr, dz);
        profile.push_back({neck + (rim - neck) * (1.0 - std::cos(a)),
                           shape.bottom_z + (cup_top - shape.bottom_z) * std::sin(a), dz / len,
                           -dr / len});
    }
    const double half = 0.5 * shape.lip;
    for (int i = 1; i <= 3; ++i) {  // the lip: a half circle outwards, from below to above
        const double a = -0.5 * kPi + kPi * i / 4.0;
        profile.push_back({rim + half * std::cos(a), cup_top + half + half * std::sin(a),
                           std::cos(a), std::sin(a)});
    }
    // The top, from the rim inwards (the axis is a pole), with a ring at the floor's edge:
    // the disc's florets stand inside it, on the floor (kReceptacleFloor), which runs on
    // under the petals' bases where they stand beyond the outermost seed.
    std::vector<double> radii;
    for (int i = 0; i < rings; ++i) {
        radii.push_back(rim * (1.0 - static_cast<double>(i) / rings));
    }
    const double disc = shape.floor;
    if (disc > 0.0 && disc < rim) {
        radii.push_back(disc);
        std::sort(radii.begin(), radii.end(), std::greater<>());
        radii.erase(std::unique(radii.begin(), radii.end(),
                                [&](double a, double b) { return a - b < 1e-6 * rim; }),
                    radii.end());
    }
    const std::size_t first_top = profile.size();
    for (std::size_t i = 0; i < radii.size(); ++i) {
        const double r = radii[i];
        const double h = 1e-4 * rim;
        const double slope =
            (shape.top(r + h) - shape.top(std::max(0.0, r - h))) / (r + h - std::max(0.0, r - h));
        const double len = std::hypot(1.0, slope);
        profile.push_back({r, i == 0 ? shape.rim_z : shape.top(r), -slope / len, 1.0 / len});
    }

    SolidMesh mesh;
    auto e_r = [](double phi) { return Vec3(std::cos(phi), std::sin(phi), 0.0); };
    // The neck's disc (facing down), then the profile's rings, then the top's pole.
    const std::uint32_t bottom = mesh.add(Vec3(0.0, 0.0, shape.bottom_z), -Vec3::UnitZ());
    for (int j = 0; j < sides; ++j) {
        const double phi = 2.0 * kPi * j / sides;
        mesh.add(neck * e_r(phi) + shape.bottom_z * Vec3::UnitZ(), -Vec3::UnitZ());
    }
    detail::fan(mesh, bottom, bottom + 1, sides, false);
    const std::uint32_t first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (const ProfilePoint& p : profile) {
        for (int j = 0; j < sides; ++j) {
            const double phi = 2.0 * kPi * j / sides;
            mesh.add(p.r * e_r(phi) + p.z * Vec3::UnitZ(),
                     Vec3(p.nr * e_r(phi) + p.nz * Vec3::UnitZ()).normalized());
        }
    }
    const int n_rings = static_cast<int>(profile.size());
    detail::join_rings(mesh, first, n_rings, sides);
    const std::uint32_t pole = mesh.add(Vec3(0.0, 0.0, shape.top(0.0)), Vec3::UnitZ());
    detail::fan(mesh, pole, first + static_cast<std::uint32_t>((n_rings - 1) * sides), sides, true);
    if (disc > 0.0) {  // the floor: the top's rings from the outermost seed in, and the pole
        mesh.part.assign(mesh.vertices.size(), 0);
        for (std::size_t i = first_top; i < profile.size(); ++i) {
            if (profile[i].r <= disc * (1.0 + 1e-9)) {
                for (int j = 0; j < sides; ++j) {
                    mesh.part[first + i * static_cast<std::size_t>(sides) +
                              static_cast<std::size_t>(j)] = kReceptacleFloor;
                }
            }
        }
        mesh.part[pole] = kReceptacleFloor;
    }
    return mesh;
}

}  // namespace anthesis
