// The forces on the masses of a scene frame, for drawing (a frame keeps no forces: they
// are worked out again from its states).
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/petal_physics.hpp"
#include "anthesis/scene_simulation.hpp"
#include "anthesis/scene_types.hpp"

#include <cstddef>
#include <optional>
#include <vector>

namespace anthesis {

// Every flower's flower_forces() at `frame` (a frame of `sim`), in flower order: the
// order of merged()'s petals. Each with the flower's parameters and growth functions as
// they are now, and the user's push as it is now on the flower it is on, as a flower
// alone draws them with its Simulation's.
inline std::vector<PetalForces> scene_forces(const SceneSimulation& sim, const SceneFrame& frame) {
    const std::optional<ScenePush>& push = sim.push();
    std::vector<PetalForces> all;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        const Push* mine = push && push->flower == i ? &push->push : nullptr;
        const std::vector<PetalForces> one =
            flower_forces(sim.flower_parameters(i), sim.growth(i), frame.flowers[i], mine);
        all.insert(all.end(), one.begin(), one.end());
    }
    return all;
}

// The same at scene frame k (computing it if need be).
inline std::vector<PetalForces> scene_forces(SceneSimulation& sim, int k) {
    return scene_forces(sim, sim.frame(k));
}

}  // namespace anthesis
