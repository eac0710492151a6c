// Growth as forces on the mass-spring net (THESIS.md ch. 6, DESIGN.md "The model"): every
// control point has a rest (target) position — the kinematic growth of the bud petal — and
// the springs' rest lengths follow the distances between targets, so growth is not
// stretching. The growth force on a mass is u·a_grow, a_grow the second derivative of its
// target; the base row is pinned to its (moving) targets on the receptacle.
#pragma once

#include "anthesis/implicit_euler.hpp"
#include "anthesis/kinematic_growth.hpp"

#include <array>

namespace anthesis {

// Targets of one petal's 16 points at time t, and their first and second time
// derivatives by central differences of the closed-form kinematic growth.
struct PetalTargets {
    std::array<Vec3, 16> position{}, velocity{}, acceleration{};
};

inline PetalTargets petal_targets(const Parameters& params, const FlowerGrowth& growth, int petal,
                                  double t, double dt = 1e-3) {
    const Flower before = grow_kinematic(params, growth, std::max(0.0, t - dt));
    const Flower now = grow_kinematic(params, growth, t);
    const Flower after = grow_kinematic(params, growth, t + dt);
    const double back = t - std::max(0.0, t - dt);  // one-sided at t = 0
    PetalTargets out;
    const auto p = static_cast<std::size_t>(petal);
    for (std::size_t k = 0; k < 16; ++k) {
        const Vec3& a = before.petals[p].patch.p[k];
        const Vec3& b = now.petals[p].patch.p[k];
        const Vec3& c = after.petals[p].patch.p[k];
        out.position[k] = b;
        out.velocity[k] = (c - a) / (dt + back);
        out.acceleration[k] = back > 0 ? Vec3((c - 2.0 * b + a) / (dt * dt)) : Vec3::Zero();
    }
    return out;
}

// Which of the channels' growth forces act (the fig. 6.4 and 6.5 experiments switch them).
struct GrowthForceParams {
    bool enabled = true;
};

// One implicit step of a petal's net from t to t + h towards its growing targets.
inline void grow_step(PetalNet& net, const NetParams& net_params, const Parameters& params,
                      const FlowerGrowth& growth, int petal, double t, double h,
                      const GrowthForceParams& force = {}) {
    const PetalTargets target = petal_targets(params, growth, petal, t + h);
    for (Spring& s : net.springs) {
        s.rest = (target.position[static_cast<std::size_t>(s.a)] -
                  target.position[static_cast<std::size_t>(s.b)])
                     .norm();
    }
    for (std::size_t k = 0; k < 16; ++k) {
        net.external[k] = force.enabled ? Vec3(net.mass[k] * target.acceleration[k]) : Vec3::Zero();
    }
    implicit_euler_step(net, net_params, h);
    for (std::size_t k = 0; k < 16; ++k) {
        if (net.pinned[k]) {  // the base row rides on the growing receptacle
            net.x[k] = target.position[k];
            net.v[k] = target.velocity[k];
        }
    }
}

}  // namespace anthesis
