// The forces of a frame of the physics model, worked out again for display: the renderer's
// arrows and the state file.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_step.hpp"
#include "anthesis/petal_targets.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace anthesis {

// A frame keeps no masses or forces (they were most of its memory: MODEL.md §14.1); these
// work out, from what advance_petal left in a petal's state (the time of its last step,
// whether time was held, its lags, its genome, whether it fell), what its last step applied.
// They use the parameters and growth functions as they are now: for a frame kept from before a
// change of the physics parameters (Simulation::update keeps the frames before the change),
// the forces are those the new parameters give. Frame 0 of the physics model, which no step
// made, has the masses at t = 0 and no growth force, as before.

// Each point's mass at the petal's last step.
inline std::array<double, kPatchPoints> point_masses(const Parameters& params,
                                                     const FlowerGrowth& growth,
                                                     const PetalState& state) {
    return point_masses(growth.petal[4].at(state.step_time).value, params.physics.mass_bias);
}

// The growth force u·a_grow of each channel on each point at the petal's last step: zero in
// the kinematic model, for a fallen petal, for a channel whose growth force is switched off
// (PhysicsParams::growth_forces), for a point whose channel the genome held, and while time
// is held (a frame physics_relax settled: its net only answers the forces on it).
inline std::array<std::array<Vec3, kPatchPoints>, 4> growth_forces(const Parameters& params,
                                                                   const FlowerGrowth& growth,
                                                                   std::size_t petal,
                                                                   const PetalState& state) {
    std::array<std::array<Vec3, kPatchPoints>, 4> force{zero_points(), zero_points(), zero_points(),
                                                        zero_points()};
    const PhysicsParams& phys = params.physics;
    const bool any = phys.growth_forces[0] || phys.growth_forces[1] || phys.growth_forces[2] ||
                     phys.growth_forces[3];
    if (!phys.enabled || !any || state.detached || state.time_held) {
        return force;
    }
    const PointLag lag = lag_of(state);
    const PetalTargets target =
        petal_targets(params, growth, petal, state.step_time, kTargetStep, &lag);
    const std::array<double, kPatchPoints> mass = point_masses(params, growth, state);
    const bool gated = state.genome.size() == kGenomeBits;
    for (std::size_t c = 0; c < 4; ++c) {
        if (!phys.growth_forces[c]) {
            continue;
        }
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            if (gated && state.genome[k * kGenomeChannels + c] == 0) {
                continue;
            }
            force[c][k] = mass[k] * target.acceleration[c][k];
        }
    }
    return force;
}

// The user's push on petal `petal` as its last step left it: the pull of the spring towards
// the push's target on the pushed point, zero elsewhere (and with no push, or on another
// petal). The push is the one the frame was computed with, which only its caller knows
// (the app and the tool pass the Simulation's push as it is now: it is the current frame's,
// since setting or clearing a push re-settles that frame). It pulls on the point where the
// frame has it: where collision avoidance held a point in place (hold_in_place), that is
// where the frame began, not where the net's step had taken it.
inline std::array<Vec3, kPatchPoints> push_force(const Push* push, std::size_t petal,
                                                 const PetalState& state) {
    std::array<Vec3, kPatchPoints> force = zero_points();
    if (push != nullptr && push->petal == static_cast<int>(petal) && push->point >= 0 &&
        push->point < kPatchPoints) {
        const std::size_t k = static_cast<std::size_t>(push->point);
        force[k] = push->stiffness * (push->target - state.patch.p[k]);
    }
    return force;
}

// All of them for every petal of a frame (what the renderer's arrows and the state file
// show); all zero for a kinematic frame.
inline std::vector<PetalForces> flower_forces(const Parameters& params, const FlowerGrowth& growth,
                                              const Flower& flower, const Push* push = nullptr) {
    std::vector<PetalForces> out(flower.petals.size());
    if (!flower.physics) {
        return out;
    }
    // A sepal (whorl 1, after the petals) by its whorl's parameters and its index there;
    // the push names it by its index in the flower.
    const bool sepals = has_sepals(params, growth);
    const Parameters sepal_params = sepals ? sepal_whorl(params) : Parameters{};
    std::size_t first_sepal = flower.petals.size();
    for (std::size_t p = 0; p < flower.petals.size(); ++p) {
        const PetalState& state = flower.petals[p];
        const bool sepal = sepals && state.whorl == 1;
        first_sepal = sepal ? std::min(first_sepal, p) : first_sepal;
        const Parameters& at = sepal ? sepal_params : params;
        const FlowerGrowth& g = sepal ? growth.sepals.front() : growth;
        const std::size_t local = sepal ? p - first_sepal : p;
        out[p].mass = point_masses(at, g, state);
        out[p].growth = growth_forces(at, g, local, state);
        out[p].push = push_force(push, p, state);
    }
    return out;
}

}  // namespace anthesis
