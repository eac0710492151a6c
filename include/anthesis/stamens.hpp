// Stamens and the pistil (MODEL.md §19.5): for flowers that are not composite heads, a
// ring of filaments, each carrying an anther, round a central pistil. Drawing only, like
// the stem: the petals and the seeds do not depend on them. Each stamen stands where the
// golden angle puts it in a ring between the pistil and the petals' bases, rises from the
// receptacle and leans outwards as the petals open, and its filament lengthens with the
// opening; its lean is drawn from the preset's seed.
#pragma once

#include "anthesis/detail/random.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/solid_mesh.hpp"
#include "anthesis/stem.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace anthesis {

// One stamen: where its filament stands, its tip (where the anther sits) and the way it
// points there.
struct Stamen {
    Vec3 foot = Vec3::Zero();
    Vec3 bend = Vec3::Zero();  // the filament's middle control point (a quadratic curve)
    Vec3 tip = Vec3::Zero();
    Vec3 direction = Vec3::UnitZ();  // of the filament at its tip
};

// How far the flower has opened, 0..1: its petals' mean opening progress (the sepals'
// whorl left out).
inline double opening_of(const Flower& flower) {
    double sum = 0.0;
    int n = 0;
    for (const PetalState& p : flower.petals) {
        if (p.whorl == 0) {
            sum += p.progress[static_cast<std::size_t>(PetalChannel::Opening)];
            ++n;
        }
    }
    return n == 0 ? 1.0 : std::clamp(sum / n, 0.0, 1.0);
}

// The ring where the petals stand: the least distance from the axis of any petal's base
// row (its middle, where a straight strap base is nearest).
inline double petal_ring(const Flower& flower) {
    double ring = 0.0;
    bool any = false;
    for (const PetalState& p : flower.petals) {
        if (p.whorl != 0) {
            continue;  // the sepals stand outside
        }
        const Vec3 base = p.patch.evaluate(0.0, 0.5);
        const double r = std::hypot(base.x(), base.y());
        ring = any ? std::min(ring, r) : r;
        any = true;
    }
    return ring;
}

// The stamens of `flower` as `params` places them, in phyllotactic order.
inline std::vector<Stamen> stamens_of(const Flower& flower, const StamenParams& params,
                                      std::uint64_t seed) {
    std::vector<Stamen> out;
    if (!params.enabled || params.count <= 0) {
        return out;
    }
    const double ring = std::max(petal_ring(flower), 1e-3);
    const double open = opening_of(flower);
    // The filaments lengthen from 40% to their full length as the flower opens, and lean
    // out from nearly upright to `spread` (the outer ones most).
    const double length = params.length * (0.4 + 0.6 * open);
    const double inner = params.inner * ring, outer = params.outer * ring;
    out.reserve(static_cast<std::size_t>(params.count));
    for (int k = 0; k < params.count; ++k) {
        const double u = (k + 0.5) / params.count;
        const double r = inner + (outer - inner) * std::sqrt(u);
        const double theta = deg_to_rad(golden_angle_deg()) * k;
        const Vec3 radial(std::cos(theta), std::sin(theta), 0.0);
        const double jitter =
            detail::unit_double(detail::splitmix(seed ^ (0x5354414DULL * (k + 1ULL))));
        const double lean = deg_to_rad(params.spread_deg) * open * (0.55 + 0.45 * std::sqrt(u)) *
                            (0.8 + 0.4 * jitter);
        const double l = length * (0.85 + 0.3 * jitter);
        Stamen s;
        s.foot = r * radial;
        s.direction = std::cos(lean) * Vec3::UnitZ() + std::sin(lean) * radial;
        // A filament that rises upright from the receptacle and bends out towards its tip.
        s.bend = s.foot + 0.5 * l * Vec3::UnitZ();
        s.tip = s.bend + 0.5 * l * s.direction;
        out.push_back(s);
    }
    return out;
}

namespace detail {

// A ring of `sides` vertices of radius r about `centre`, normal to `axis`.
inline void add_ring(SolidMesh& mesh, const Vec3& centre, const Vec3& axis, double r, int sides,
                     const Vec3& normal_tilt = Vec3::Zero()) {
    const Vec3 a = axis.normalized();
    const Vec3 helper = std::abs(a.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
    const Vec3 e1 = a.cross(helper).normalized(), e2 = a.cross(e1);
    for (int j = 0; j < sides; ++j) {
        const double psi = 2.0 * kPi * j / sides;
        const Vec3 out = std::cos(psi) * e1 + std::sin(psi) * e2;
        mesh.add(centre + r * out, (out + normal_tilt).normalized());
    }
}

// An ellipsoid about `centre`, its long half-axis `half_length` along `axis`, its round
// one `radius`: `rings` rings between the poles.
inline void add_ellipsoid(SolidMesh& mesh, const Vec3& centre, const Vec3& axis, double half_length,
                          double radius, int rings, int sides) {
    const Vec3 a = axis.normalized();
    const std::uint32_t south = mesh.add(centre - half_length * a, -a);
    const auto ring0 = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int i = 1; i < rings; ++i) {
        const double phi = kPi * i / rings;
        // The ellipsoid's normal: the ring's outward direction tilted by −cot φ · r/h.
        add_ring(mesh, centre - half_length * std::cos(phi) * a, a, radius * std::sin(phi), sides,
                 -std::cos(phi) / std::sin(phi) * (radius / half_length) * a);
    }
    const std::uint32_t north = mesh.add(centre + half_length * a, a);
    join_rings(mesh, ring0, rings - 1, sides);
    fan(mesh, south, ring0, sides, false);
    fan(mesh, north, ring0 + static_cast<std::uint32_t>((rings - 2) * sides), sides, true);
}

}  // namespace detail

// The stamens' filaments as thin tubes (`sides` round, `segments` along each quadratic
// curve), their anthers as ellipsoids, and the pistil: a style rising from the centre to a
// stigma knob. Three meshes, as they are coloured apart.
struct StamenMeshes {
    SolidMesh filaments, anthers, pistil;
};

inline StamenMeshes stamen_meshes(const Flower& flower, const StamenParams& params,
                                  std::uint64_t seed, int segments = 4, int sides = 5) {
    StamenMeshes out;
    if (!params.enabled) {
        return out;
    }
    const std::vector<Stamen> stamens = stamens_of(flower, params, seed);
    const double radius = params.filament;
    for (const Stamen& s : stamens) {
        const auto first = static_cast<std::uint32_t>(out.filaments.vertices.size());
        for (int i = 0; i <= segments; ++i) {
            const double u = static_cast<double>(i) / segments;
            const Vec3 at = (1 - u) * (1 - u) * s.foot + 2 * u * (1 - u) * s.bend + u * u * s.tip;
            const Vec3 along = 2 * (1 - u) * (s.bend - s.foot) + 2 * u * (s.tip - s.bend);
            detail::add_ring(out.filaments, at, along, radius * (1.0 - 0.4 * u), sides);
        }
        detail::join_rings(out.filaments, first, segments + 1, sides);
        if (params.versatile) {
            // Hinged at its middle across the tip: along the ring's tangent there, made
            // square to the filament, its side resting on the tip.
            const Vec3 tangent = Vec3::UnitZ().cross(Vec3(s.tip.x(), s.tip.y(), 0.0));
            Vec3 across = tangent - tangent.dot(s.direction) * s.direction;
            if (!(across.norm() > 1e-9)) {
                across = s.direction.unitOrthogonal();
            }
            detail::add_ellipsoid(out.anthers, s.tip + 0.5 * params.anther * s.direction,
                                  across.normalized(), params.anther, 0.45 * params.anther, 6, 6);
        } else {
            detail::add_ellipsoid(out.anthers, s.tip + 0.8 * params.anther * s.direction,
                                  s.direction, params.anther, 0.55 * params.anther, 4, 6);
        }
    }
    if (params.pistil > 0.0) {
        // The style: a column from the receptacle, and the stigma on it.
        const double open = opening_of(flower);
        const double height = params.pistil * (0.5 + 0.5 * open);
        // Slender when tall (a lily's style), stout when short (an anemone's).
        const double style =
            std::max(0.6 * radius, std::min(0.12 * params.pistil, 0.04 + 0.02 * params.pistil));
        const auto first = static_cast<std::uint32_t>(out.pistil.vertices.size());
        for (int i = 0; i <= 2; ++i) {
            detail::add_ring(out.pistil, Vec3(0, 0, height * i / 2.0), Vec3::UnitZ(), style, 10);
        }
        detail::join_rings(out.pistil, first, 3, 10);
        const std::uint32_t bottom = out.pistil.add(Vec3::Zero(), -Vec3::UnitZ());
        detail::fan(out.pistil, bottom, first, 10, false);
        const std::uint32_t top = out.pistil.add(Vec3(0, 0, height), Vec3::UnitZ());
        detail::fan(out.pistil, top, first + 20, 10, true);
        const double knob = std::max(1.8 * style, 0.25 * std::min(params.pistil, 0.8));
        detail::add_ellipsoid(out.pistil, Vec3(0, 0, height + 0.5 * knob), Vec3::UnitZ(),
                              0.6 * knob, knob, 6, 12);
    }
    return out;
}

}  // namespace anthesis
