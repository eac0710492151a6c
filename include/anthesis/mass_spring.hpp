// The petal as a mass-spring net (MODEL.md §7): its 16 control points are masses joined
// by structural, shear and flexion springs of non-zero rest length. Forces: springs (Hooke,
// with damping along the spring), gravity, viscous damping and external forces on chosen
// points; the base row is pinned to the receptacle. Each spring force comes with its
// analytic Jacobians for the implicit integrator (implicit_euler.hpp).
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/parameters.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <vector>

namespace anthesis {

enum class SpringType { Structural, Shear, Flexion };

struct NetParams {
    SpringTypeParams structural{true, 400.0, 2.0};
    SpringTypeParams shear{true, 200.0, 1.0};
    SpringTypeParams flexion{true, 100.0, 0.5};
    Vec3 gravity{0.0, 0.0, -981.0};  // cm/s²
    double viscous_damping = 0.5;    // −c·v on every mass, per s (times its mass)
};

struct Spring {
    int a = 0, b = 0;  // mass indices, i·4 + j
    SpringType type = SpringType::Structural;
    double rest = 0.0;  // natural length, cm
    double stiffness = 0.0;
    double damping = 0.0;
};

// The 16 masses of one petal, with its springs.
struct PetalNet {
    static constexpr int kPoints = kPatchPoints;
    // Every vector starts at zero: `{}` leaves Eigen's uninitialised, and a goal left so
    // (NaN bits) made a goal stiffness of 0 times it NaN.
    std::array<Vec3, kPoints> x = zero_points();  // positions, cm
    std::array<Vec3, kPoints> v = zero_points();  // velocities, cm/s
    std::array<double, kPoints> mass{};
    std::array<Vec3, kPoints> external =
        zero_points();                   // forces pushed onto chosen points (the user, collisions)
    std::array<bool, kPoints> pinned{};  // the base row: held on the receptacle
    // Zero-length springs pulling a point towards a moving goal: the petal's attachment
    // holding the points next to the base at their targets, and the user's drag.
    std::array<Vec3, kPoints> goal = zero_points();
    std::array<double, kPoints> goal_stiffness{};  // dyn/cm; 0 = no goal
    std::vector<Spring> springs;

    static constexpr int index(int i, int j) { return i * 4 + j; }

    // A net over a patch's control points: rest lengths from those points, the base row
    // pinned, `petal_mass` shared evenly, as in the thesis (the simulation's petals weight the
    // inner points instead: point_masses(), MODEL.md §7.1).
    static PetalNet from_patch(const BezierPatch& patch, double petal_mass,
                               const NetParams& params) {
        std::array<double, kPoints> mass{};
        std::array<bool, kPoints> pinned{};
        for (std::size_t k = 0; k < kPoints; ++k) {
            mass[k] = petal_mass / kPoints;
            pinned[k] = k < 4;
        }
        return from_points(patch.p, mass, pinned, params);
    }

    // A net over any 16 points with the given masses and pinned points; rest lengths from
    // the points, and only the spring types `params` enables.
    static PetalNet from_points(const std::array<Vec3, kPoints>& points,
                                const std::array<double, kPoints>& mass,
                                const std::array<bool, kPoints>& pinned, const NetParams& params) {
        PetalNet net;
        net.x = points;
        net.mass = mass;
        net.pinned = pinned;
        for (std::size_t k = 0; k < kPoints; ++k) {
            net.v[k].setZero();
            net.external[k].setZero();
            net.goal[k].setZero();
        }
        net.springs = springs_of(params);
        net.set_rest_lengths(points);
        return net;
    }

    // The springs of the thesis's fig. 6.1 that `params` enables, with rest length 0.
    static std::vector<Spring> springs_of(const NetParams& params) {
        std::vector<Spring> springs;
        auto add = [&](int a, int b, SpringType type, const SpringTypeParams& p) {
            if (p.enabled) {
                springs.push_back({a, b, type, 0.0, p.stiffness, p.damping});
            }
        };
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                if (i + 1 < 4) {
                    add(index(i, j), index(i + 1, j), SpringType::Structural, params.structural);
                }
                if (j + 1 < 4) {
                    add(index(i, j), index(i, j + 1), SpringType::Structural, params.structural);
                }
                if (i + 1 < 4 && j + 1 < 4) {
                    add(index(i, j), index(i + 1, j + 1), SpringType::Shear, params.shear);
                    add(index(i + 1, j), index(i, j + 1), SpringType::Shear, params.shear);
                }
                if (i + 2 < 4) {
                    add(index(i, j), index(i + 2, j), SpringType::Flexion, params.flexion);
                }
                if (j + 2 < 4) {
                    add(index(i, j), index(i, j + 2), SpringType::Flexion, params.flexion);
                }
            }
        }
        return springs;
    }

    // Every spring's natural length becomes its length between these points (growth
    // changes the rest shape; it does not stretch the petal).
    void set_rest_lengths(const std::array<Vec3, kPoints>& points) {
        for (Spring& s : springs) {
            s.rest = (points[static_cast<std::size_t>(s.a)] - points[static_cast<std::size_t>(s.b)])
                         .norm();
        }
    }

    double kinetic_energy() const {
        double e = 0.0;
        for (std::size_t k = 0; k < kPoints; ++k) {
            e += 0.5 * mass[k] * v[k].squaredNorm();
        }
        return e;
    }

    // Elastic energy of the springs and goal springs.
    double elastic_energy() const {
        double e = 0.0;
        for (const Spring& s : springs) {
            const double len =
                (x[static_cast<std::size_t>(s.b)] - x[static_cast<std::size_t>(s.a)]).norm();
            e += 0.5 * s.stiffness * (len - s.rest) * (len - s.rest);
        }
        for (std::size_t k = 0; k < kPoints; ++k) {
            e += 0.5 * goal_stiffness[k] * (goal[k] - x[k]).squaredNorm();
        }
        return e;
    }

    // The largest spring strain |L|/L0 − 1 (the stretch read-out).
    double max_strain() const {
        double worst = 0.0;
        for (const Spring& s : springs) {
            if (s.rest > 0.0) {
                const double len =
                    (x[static_cast<std::size_t>(s.b)] - x[static_cast<std::size_t>(s.a)]).norm();
                worst = std::max(worst, len / s.rest - 1.0);
            }
        }
        return worst;
    }
};

// The force on mass a from one spring (the force on b is its negative) and the 3×3
// Jacobian blocks ∂f_a/∂x_a (= −∂f_a/∂x_b) and ∂f_a/∂v_a (= −∂f_a/∂v_b).
struct SpringForce {
    Vec3 force = Vec3::Zero();
    Eigen::Matrix3d dfdx = Eigen::Matrix3d::Zero();           // exact (elastic part)
    Eigen::Matrix3d dfdx_definite = Eigen::Matrix3d::Zero();  // what the integrator uses
    Eigen::Matrix3d dfdv = Eigen::Matrix3d::Zero();
};

// Hooke's law along L = x_b − x_a: f_a = k·(|L| − L0)·L̂ + c·((v_b − v_a)·L̂)·L̂. Its exact
// ∂f/∂x has a transverse part k·(1 − L0/|L|)·(I − L̂L̂ᵀ) that turns indefinite when a
// spring is compressed (|L| < L0); `dfdx_definite` clamps that factor at zero, as Choi &
// Ko (2002) advise, so the implicit system stays positive definite. The damping term's
// dependence on x is left out of ∂f/∂x, as Baraff & Witkin do. A spring of zero length has
// no direction: its force is zero unless its rest length is zero too (then f = k·L).
inline SpringForce spring_force(const Spring& s, const Vec3& xa, const Vec3& xb, const Vec3& va,
                                const Vec3& vb) {
    SpringForce out;
    const Vec3 d = xb - xa;
    const double len = d.norm();
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    if (len < 1e-300) {
        if (s.rest == 0.0) {
            out.dfdx = out.dfdx_definite = -s.stiffness * I;
        }
        return out;
    }
    const Vec3 u = d / len;
    const Eigen::Matrix3d uu = u * u.transpose();
    const double stretch_speed = (vb - va).dot(u);
    out.force = s.stiffness * (len - s.rest) * u + s.damping * stretch_speed * u;
    const double transverse = 1.0 - s.rest / len;
    // f_a depends on x_a through d = x_b − x_a, hence the minus signs.
    const Eigen::Matrix3d across = I - uu;
    out.dfdx_definite = -s.stiffness * (uu + std::max(0.0, transverse) * across);
    // Stretched (the usual case) the two are one; only compressed does the exact one differ.
    out.dfdx = transverse >= 0.0 ? out.dfdx_definite : -s.stiffness * (uu + transverse * across);
    out.dfdv = -s.damping * uu;
    return out;
}

}  // namespace anthesis
