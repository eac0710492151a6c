// Time integration of a PetalNet (MODEL.md §8; the thesis's eqs. 6.5–6.7): the linearised
// backward Euler of Baraff & Witkin 1998,
//     (M − h·∂f/∂v − h²·∂f/∂x)·Δv = h·(f + h·∂f/∂x·v),   v += Δv,   x += h·v,
// one dense system over the free (unpinned) masses, solved with Eigen's LDLT; symplectic
// explicit Euler for comparison; and Provot's (1995) limit on the deformation rate: no
// spring ends a step longer than (1 + τ) times its rest length.
#pragma once

#include "anthesis/mass_spring.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <vector>

namespace anthesis {

// Every force on every mass: springs, gravity, viscous damping, external. With `springs`,
// each spring's force (and Jacobians) is also kept there, in the order of net.springs.
inline std::array<Vec3, PetalNet::kPoints> net_forces(const PetalNet& net, const NetParams& p,
                                                      std::vector<SpringForce>* springs = nullptr) {
    std::array<Vec3, PetalNet::kPoints> f{};
    for (int k = 0; k < PetalNet::kPoints; ++k) {
        const auto i = static_cast<std::size_t>(k);
        f[i] = net.mass[i] * (p.gravity - p.viscous_damping * net.v[i]) + net.external[i] +
               net.goal_stiffness[i] * (net.goal[i] - net.x[i]);
    }
    if (springs != nullptr) {
        springs->clear();
    }
    for (const Spring& s : net.springs) {
        const auto a = static_cast<std::size_t>(s.a), b = static_cast<std::size_t>(s.b);
        const SpringForce sf = spring_force(s, net.x[a], net.x[b], net.v[a], net.v[b]);
        f[a] += sf.force;
        f[b] -= sf.force;
        if (springs != nullptr) {
            springs->push_back(sf);
        }
    }
    return f;
}

inline void implicit_euler_step(PetalNet& net, const NetParams& p, double h) {
    std::array<int, PetalNet::kPoints> slot{};
    int n = 0;
    for (int k = 0; k < PetalNet::kPoints; ++k) {
        slot[static_cast<std::size_t>(k)] = net.pinned[static_cast<std::size_t>(k)] ? -1 : n++;
    }
    if (n == 0) {
        return;
    }
    // Each spring evaluated once a step, for the forces and for the system (per thread: a
    // step allocates nothing once warm).
    thread_local std::vector<SpringForce> spring_forces;
    // At most 48 unknowns: stored in place, no heap (the same LDLT, the same arithmetic).
    constexpr int kMax = 3 * PetalNet::kPoints;
    using System =
        Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMax, kMax>;
    using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMax, 1>;
    System A = System::Zero(3 * n, 3 * n);
    Vector rhs = Vector::Zero(3 * n);
    const auto f = net_forces(net, p, &spring_forces);
    for (int k = 0; k < PetalNet::kPoints; ++k) {
        const int r = slot[static_cast<std::size_t>(k)];
        if (r < 0) {
            continue;
        }
        const auto i = static_cast<std::size_t>(k);
        const double m = net.mass[i], kg = net.goal_stiffness[i];
        // M − h·∂f/∂v − h²·∂f/∂x for the viscous term −c·m·v and the goal spring −kg·x.
        A.block<3, 3>(3 * r, 3 * r) +=
            (m + h * p.viscous_damping * m + h * h * kg) * Eigen::Matrix3d::Identity();
        rhs.segment<3>(3 * r) += h * f[i] - h * h * kg * net.v[i];
    }
    for (std::size_t j = 0; j < net.springs.size(); ++j) {
        const Spring& s = net.springs[j];
        const auto a = static_cast<std::size_t>(s.a), b = static_cast<std::size_t>(s.b);
        const SpringForce& sf = spring_forces[j];
        const Eigen::Matrix3d& dfdx = sf.dfdx_definite;
        const Eigen::Matrix3d block = -h * sf.dfdv - h * h * dfdx;  // for (a, a) and (b, b)
        const int ra = slot[a], rb = slot[b];
        // h²·∂f/∂x·v: f_a's Jacobian times (v_a − v_b), f_b's the opposite.
        const Vec3 dv_rel = net.v[a] - net.v[b];
        if (ra >= 0) {
            A.block<3, 3>(3 * ra, 3 * ra) += block;
            rhs.segment<3>(3 * ra) += h * h * (dfdx * dv_rel);
        }
        if (rb >= 0) {
            A.block<3, 3>(3 * rb, 3 * rb) += block;
            rhs.segment<3>(3 * rb) -= h * h * (dfdx * dv_rel);
        }
        if (ra >= 0 && rb >= 0) {
            A.block<3, 3>(3 * ra, 3 * rb) -= block;
            A.block<3, 3>(3 * rb, 3 * ra) -= block;
        }
    }
    const Vector dv = A.ldlt().solve(rhs);
    for (int k = 0; k < PetalNet::kPoints; ++k) {
        const auto i = static_cast<std::size_t>(k);
        const int r = slot[i];
        if (r < 0) {
            net.v[i].setZero();
            continue;
        }
        net.v[i] += dv.segment<3>(3 * r);
        net.x[i] += h * net.v[i];
    }
}

// Symplectic (semi-implicit) Euler: v += h·f/m, then x += h·v. Cheap; unstable once
// h exceeds about 2·√(m/k).
inline void symplectic_euler_step(PetalNet& net, const NetParams& p, double h) {
    const auto f = net_forces(net, p);
    for (int k = 0; k < PetalNet::kPoints; ++k) {
        const auto i = static_cast<std::size_t>(k);
        if (net.pinned[i]) {
            net.v[i].setZero();
            continue;
        }
        net.v[i] += h * f[i] / net.mass[i];
        net.x[i] += h * net.v[i];
    }
}

// Provot's deformation-rate limit, as a guarantee: no spring ends the step longer than
// (1 + τ)·L0. First Provot's passes (Gauss–Seidel): a spring longer than the limit is
// pulled back to it, both ends halfway, or the free end all the way where the other is
// pinned; with `ground`, a free point it holds (GroundPlane::holds) below the plane is then
// lifted onto it.
// Each is the projection onto a convex set (a spring's limit is a ball in the difference
// of its ends, the ground a half-space), so the passes close in on a state that keeps them
// all where one exists; they stop when a pass changes nothing. A fixed number of passes
// does not always get there: a coarse step, or a petal held by one corner under a heavy
// load, can leave springs several times (1 + τ) long after a dozen (found by the property
// test, tests/properties.cpp). So, should kPasses not suffice, the free points are drawn
// towards `rest_shape` (the points whose distances are the rest lengths), all by the one
// factor s that brings the worst spring within its limit: each spring's length is then at
// most L0 + s·|Δd| ≤ (1 + τ)·L0. With no pinned point (a fallen petal) the shape is first
// moved onto the petal (their centroids made one) and, with a ground, above it, so the
// petal is not pulled back to where it fell from; with a pinned point it stays, for the
// pinned points are at their rest positions. Where the ground and a pinned base cannot
// both be kept (a base below the ground), the springs win.
// Returns the largest strain left.
struct GroundPlane {
    double height = 0.0;
    // The points it holds: those that were not below it when the step began. A point below
    // it (a flower under a ground set above it) passes under: lifting it would throw it up
    // by as far as it lay below, and the springs would turn that into speed.
    std::array<bool, PetalNet::kPoints> holds{};

    // The plane at `height` under the net as it stands: it holds the points on or above it.
    static GroundPlane under(const PetalNet& net, double height) {
        GroundPlane g;
        g.height = height;
        for (std::size_t k = 0; k < g.holds.size(); ++k) {
            g.holds[k] = net.x[k].z() >= height;
        }
        return g;
    }
};
inline double limit_stretch(PetalNet& net, double tau,
                            const std::array<Vec3, PetalNet::kPoints>& rest_shape,
                            const GroundPlane* ground = nullptr) {
    constexpr int kPasses = 24;
    bool changed = true;
    for (int it = 0; it < kPasses && changed; ++it) {
        changed = false;
        for (const Spring& s : net.springs) {
            const auto a = static_cast<std::size_t>(s.a), b = static_cast<std::size_t>(s.b);
            const Vec3 d = net.x[b] - net.x[a];
            const double len = d.norm(), limit = (1.0 + tau) * s.rest;
            if (len <= limit || len == 0.0) {
                continue;
            }
            const Vec3 excess = d * (1.0 - limit / len);
            if (net.pinned[a] && net.pinned[b]) {
                continue;
            }
            if (net.pinned[a]) {
                net.x[b] -= excess;
            } else if (net.pinned[b]) {
                net.x[a] += excess;
            } else {
                net.x[a] += 0.5 * excess;
                net.x[b] -= 0.5 * excess;
            }
            changed = true;
        }
        for (std::size_t k = 0; ground != nullptr && k < net.x.size(); ++k) {
            if (!net.pinned[k] && ground->holds[k] && net.x[k].z() < ground->height) {
                net.x[k].z() = ground->height;
                changed = true;
            }
        }
    }
    if (changed) {
        bool any_pinned = false;
        Vec3 offset = Vec3::Zero();
        for (std::size_t k = 0; k < net.x.size(); ++k) {
            any_pinned = any_pinned || net.pinned[k];
            offset += (net.x[k] - rest_shape[k]) / static_cast<double>(net.x.size());
        }
        if (any_pinned) {
            offset.setZero();
        } else if (ground != nullptr && std::all_of(ground->holds.begin(), ground->holds.end(),
                                                    [](bool b) { return b; })) {
            double lowest = rest_shape[0].z() + offset.z();
            for (const Vec3& r : rest_shape) {
                lowest = std::min(lowest, r.z() + offset.z());
            }
            offset.z() += std::max(0.0, ground->height - lowest);
        }
        double scale = 1.0;
        for (const Spring& s : net.springs) {
            const auto a = static_cast<std::size_t>(s.a), b = static_cast<std::size_t>(s.b);
            const Vec3 d = net.x[b] - net.x[a];
            if (d.norm() <= (1.0 + tau) * s.rest || (net.pinned[a] && net.pinned[b])) {
                continue;
            }
            const double apart = (d - (rest_shape[b] - rest_shape[a])).norm();
            scale = std::min(scale, tau * s.rest / apart);
        }
        for (std::size_t k = 0; k < net.x.size(); ++k) {
            if (!net.pinned[k]) {
                const Vec3 r = rest_shape[k] + offset;
                net.x[k] = r + scale * (net.x[k] - r);
            }
        }
    }
    return net.max_strain();
}

}  // namespace anthesis
