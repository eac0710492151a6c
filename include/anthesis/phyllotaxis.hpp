// Spiral phyllotaxis: where the seeds of the flower head and the bases of the petals sit
// (MODEL.md §3).
//
// Organ k (k = 1, 2, …) sits at the angle θ_k = k·α about the flower's axis +z, α being the
// divergence angle (the golden angle unless told otherwise); the models differ in how the
// radius r_k and the height z_k grow with k. The adopted model for the head is FlowerHead,
// θ = k·α, r = D·√k, z = h·k: Vogel's planar sunflower head lifted into a cone centre.
// The petals continue the same spiral after the last seed, separated by the Fibonacci
// fraction of a turn that matches their count. Lengths are centimetres, angles degrees
// unless a name says radians.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis {

// φ = (1 + √5)/2, written out because std::sqrt is not constexpr in C++20; this literal is
// the double nearest to φ.
inline constexpr double kGoldenRatio = 1.6180339887498948482045868343656381;

// 360°·(2 − φ) = 180°·(3 − √5) ≈ 137.50776405003785°, the angle that divides the full turn
// in the golden ratio. Written as the correctly rounded literal rather than computed:
// 180·(3 − std::sqrt(5)) happens to round to the same double, but the radian variant
// π·(3 − √5) computed in doubles is one ulp off, so both are spelt out.
inline constexpr double golden_angle_deg() {
    return 137.50776405003785464634873962837;
}

// The golden angle in radians, 2π·(2 − φ) ≈ 2.3999632297286535.
inline constexpr double golden_angle_rad() {
    return 2.3999632297286533222315555066336;
}

inline constexpr double kPi = 3.14159265358979323846264338327950288;

inline constexpr double deg_to_rad(double deg) {
    return deg * (kPi / 180.0);
}

// An angle in degrees reduced to [0, 360). std::fmod is exact, so reducing before taking
// sin/cos keeps the full precision of a large k·α.
inline double wrap_deg(double deg) {
    double w = std::fmod(deg, 360.0);
    if (w < 0.0) {
        w += 360.0;
    }
    return w >= 360.0 ? 0.0 : w;  // −tiny + 360 may round up to 360
}

// The thesis's spirals (MODEL.md §3.1). All turn by θ_k = k·divergence about +z; they differ in
// r_k and z_k (see SpiralParams for the constants).
enum class SpiralModel {
    Vogel,        // r = D·√k, z = 0 (the planar sunflower head)
    Fermat,       // r = C·√k, z = 0 (equal area per turn)
    Archimedes,   // r = C·k, z = 0 (looks twice as sparse as Vogel)
    Equiangular,  // r = C^k, z = 0 (logarithmic: constant angle with the radius)
    Cylindrical,  // r = cylinder_radius, z = h·k (pine cone, pineapple)
    FlowerHead,   // r = D·√k, z = h·k (the adopted model: a head with a cone centre)
};

struct SpiralParams {
    // Degrees turned from one organ to the next.
    double divergence_deg = golden_angle_deg();
    // C (cm): Archimedes r = C·k, Fermat r = C·√k. Equiangular uses the same field as a
    // pure ratio, r = C^k: C > 1 grows outwards, C < 1 shrinks towards the centre, and the
    // default C = 1 keeps every organ on the unit circle.
    double C = 1.0;
    // D (cm): seed spacing of the head, Vogel and FlowerHead r = D·√k.
    double D = 0.1;
    // h (cm per organ): cone height, FlowerHead and Cylindrical z = h·k; 0 is a flat head.
    double h = 0.0;
    // Radius (cm) of the Cylindrical model, the same for every organ.
    double cylinder_radius = 1.0;
};

namespace detail {

inline void require_organ_index(int k) {
    if (k < 1) {
        throw std::invalid_argument("phyllotaxis: organ index k must be >= 1, got " +
                                    std::to_string(k));
    }
}

inline void require_count(int n, const char* what) {
    if (n < 1) {
        throw std::invalid_argument(std::string("phyllotaxis: ") + what + " must be >= 1, got " +
                                    std::to_string(n));
    }
}

}  // namespace detail

// θ_k = k·divergence in degrees, NOT wrapped: successive organs differ by exactly one
// divergence, and callers compare angles mod 360 (wrap_deg) where they need to.
// Throws std::invalid_argument for k < 1.
inline double organ_angle_deg(int k, const SpiralParams& params) {
    detail::require_organ_index(k);
    return k * params.divergence_deg;
}

// r_k (cm) of organ k under the given model. Throws std::invalid_argument for k < 1.
inline double organ_radius(SpiralModel model, int k, const SpiralParams& params) {
    detail::require_organ_index(k);
    const double kd = k;
    switch (model) {
        case SpiralModel::Vogel:
        case SpiralModel::FlowerHead:
            return params.D * std::sqrt(kd);
        case SpiralModel::Fermat:
            return params.C * std::sqrt(kd);
        case SpiralModel::Archimedes:
            return params.C * kd;
        case SpiralModel::Equiangular:
            return std::pow(params.C, kd);
        case SpiralModel::Cylindrical:
            return params.cylinder_radius;
    }
    throw std::invalid_argument("phyllotaxis: unknown spiral model");
}

// z_k (cm) of organ k: h·k for the models that rise (FlowerHead, Cylindrical), else 0.
inline double organ_height(SpiralModel model, int k, const SpiralParams& params) {
    detail::require_organ_index(k);
    switch (model) {
        case SpiralModel::FlowerHead:
        case SpiralModel::Cylindrical:
            return params.h * k;
        case SpiralModel::Vogel:
        case SpiralModel::Fermat:
        case SpiralModel::Archimedes:
        case SpiralModel::Equiangular:
            return 0.0;
    }
    throw std::invalid_argument("phyllotaxis: unknown spiral model");
}

// (r·cos θ, r·sin θ, z) of organ k, in cm. Throws std::invalid_argument for k < 1.
inline Vec3 organ_position(SpiralModel model, int k, const SpiralParams& params) {
    const double theta = deg_to_rad(wrap_deg(organ_angle_deg(k, params)));
    const double r = organ_radius(model, k, params);
    return {r * std::cos(theta), r * std::sin(theta), organ_height(model, k, params)};
}

// The seeds of the head, k = 1..seed_count, by the adopted FlowerHead model. Throws
// std::invalid_argument for a negative count; zero seeds give an empty head.
inline std::vector<Vec3> seed_positions(int seed_count, const SpiralParams& head) {
    if (seed_count < 0) {
        throw std::invalid_argument("phyllotaxis: seed count must be >= 0, got " +
                                    std::to_string(seed_count));
    }
    std::vector<Vec3> seeds;
    seeds.reserve(static_cast<std::size_t>(seed_count));
    for (int k = 1; k <= seed_count; ++k) {
        seeds.push_back(organ_position(SpiralModel::FlowerHead, k, head));
    }
    return seeds;
}

// True when n is a Fibonacci number 1, 2, 3, 5, 8, 13, …; false for n < 1, which is no
// organ count (0 = F_0 is deliberately not counted).
inline bool is_fibonacci(int n) {
    if (n < 1) {
        return false;
    }
    long long a = 1, b = 2;  // F_2, F_3; long long so the step past INT_MAX cannot overflow
    if (n == 1) {
        return true;
    }
    while (b < n) {
        const long long next = a + b;
        a = b;
        b = next;
    }
    return b == n;
}

// A fraction of a full turn.
struct DivergenceFraction {
    int numerator;
    int denominator;
};

// For a Fibonacci petal count F_m the thesis's fraction F_{m−2}/F_m of a turn between
// successive petals: 1 → 0/1, 2 → 1/2, 3 → 1/3, 5 → 2/5, 8 → 3/8, 13 → 5/13, … (the
// numerator and denominator are coprime, so the n petals take n distinct angles). Empty
// for a count that is not a Fibonacci number. Throws std::invalid_argument for n < 1.
inline std::optional<DivergenceFraction> petal_fraction(int n) {
    detail::require_count(n, "petal count");
    if (n == 1) {
        return DivergenceFraction{0, 1};  // F_0/F_2: a lone petal does not turn
    }
    long long f0 = 0, f1 = 1, f2 = 1;  // F_{m−2}, F_{m−1}, F_m with m = 2
    while (f2 < n) {
        f0 = f1;
        f1 = f2;
        f2 = f0 + f1;
    }
    if (f2 != n) {
        return std::nullopt;
    }
    return DivergenceFraction{static_cast<int>(f0), static_cast<int>(f2)};
}

// Degrees between successive petals. A Fibonacci count F_m gets 360°·F_{m−2}/F_m
// (2 → 180°, 3 → 120°, 5 → 144° rather than 72°, 8 → 135°, 13 → ≈138°28', 21 → ≈137°9',
// 34 → ≈137°39'), 1 petal gets 0. Any other count gets the golden angle itself, the limit
// of those fractions: its multiples never return to a starting angle, so the petals are
// unevenly spaced and the flower is asymmetrical, as the thesis says of 7 petals.
// Throws std::invalid_argument for n < 1.
inline double petal_divergence_deg(int petal_count) {
    if (const auto f = petal_fraction(petal_count)) {
        return 360.0 * f->numerator / f->denominator;
    }
    return golden_angle_deg();
}

// One petal's base on the receptacle with its local frame.
struct PetalBase {
    int index;               // 0-based petal index, which is also its priority order
    int phyllotactic_index;  // N + 1 + index for N seeds: the spiral continues past the head
    double angle_deg;        // θ about +z, not wrapped (θ_{N+1} + index·petal divergence)
    Vec3 origin;             // base point, cm
    Vec3 e_len;              // along the petal: +z, as the bud petal stands up
    Vec3 e_wid;              // across: tangent of the receptacle circle, (−sin θ, cos θ, 0)
    Vec3 e_dep;              // e_len × e_wid = (−cos θ, −sin θ, 0), towards the axis
};

// The petal bases of a flower with seed_count seeds on the given FlowerHead. The first
// petal sits where seed N + 1 would (θ = (N+1)·α, r = D·√(N+1), z = h·(N+1)); petal p is
// turned on by p·petal_divergence_deg(petal_count), pulled in to r·(1 − inset·p/n) and
// lifted to z + lift·p (cm), so later petals lie slightly inside and above earlier ones
// and their overlaps agree with the priority order (MODEL.md §3.5; the simulation itself
// passes inset 0, §3.4). Since p < n, inset < 1 keeps every radius above zero. Throws
// std::invalid_argument for petal_count < 1, seed_count < 0, inset outside [0, 1) or a
// negative lift.
inline void check_petal_bases(int petal_count, int seed_count, double inset, double lift) {
    detail::require_count(petal_count, "petal count");
    if (seed_count < 0) {
        throw std::invalid_argument("phyllotaxis: seed count must be >= 0, got " +
                                    std::to_string(seed_count));
    }
    if (!(inset >= 0.0 && inset < 1.0)) {
        throw std::invalid_argument("phyllotaxis: petal inset must lie in [0, 1)");
    }
    if (!(lift >= 0.0)) {
        throw std::invalid_argument("phyllotaxis: petal lift must be >= 0");
    }
}

// Petal p's base alone (petal_bases()[p], unchecked): what one petal's targets need,
// without placing all the others.
inline PetalBase petal_base(int p, int petal_count, int seed_count, const SpiralParams& head,
                            double inset = 0.04, double lift = 0.02) {
    const int first = seed_count + 1;
    PetalBase b;
    b.index = p;
    b.phyllotactic_index = first + p;
    b.angle_deg = organ_angle_deg(first, head) + p * petal_divergence_deg(petal_count);
    const double theta = deg_to_rad(wrap_deg(b.angle_deg));
    const double c = std::cos(theta), s = std::sin(theta);
    const double r =
        organ_radius(SpiralModel::FlowerHead, first, head) * (1.0 - inset * p / petal_count);
    b.origin = Vec3(r * c, r * s, organ_height(SpiralModel::FlowerHead, first, head) + lift * p);
    b.e_len = Vec3::UnitZ();
    b.e_wid = Vec3(-s, c, 0.0);
    b.e_dep = b.e_len.cross(b.e_wid);
    return b;
}

inline std::vector<PetalBase> petal_bases(int petal_count, int seed_count, const SpiralParams& head,
                                          double inset = 0.04, double lift = 0.02) {
    check_petal_bases(petal_count, seed_count, inset, lift);
    std::vector<PetalBase> bases;
    bases.reserve(static_cast<std::size_t>(petal_count));
    for (int p = 0; p < petal_count; ++p) {
        bases.push_back(petal_base(p, petal_count, seed_count, head, inset, lift));
    }
    return bases;
}

// A point given in the petal's local coordinates (x across the width along e_wid, y in
// depth along e_dep, z along the length along e_len; cm) placed in the world.
inline Vec3 to_world(const PetalBase& base, const Vec3& local) {
    return base.origin + local.x() * base.e_wid + local.y() * base.e_dep + local.z() * base.e_len;
}

}  // namespace anthesis
