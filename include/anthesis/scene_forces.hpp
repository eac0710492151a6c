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

// Every flower's flower_forces() at `frame`, in flower order (the order of merged()'s
// petals): flower i with runs[i] and growth[i], and the user's push on the flower it is on.
inline std::vector<PetalForces> scene_forces(const std::vector<Parameters>& runs,
                                             const std::vector<FlowerGrowth>& growth,
                                             const std::optional<ScenePush>& push,
                                             const SceneFrame& frame) {
    std::vector<PetalForces> all;
    for (std::size_t i = 0; i < frame.flowers.size() && i < runs.size(); ++i) {
        const Push* mine = push && push->flower == i ? &push->push : nullptr;
        const std::vector<PetalForces> one =
            flower_forces(runs[i], growth[i], frame.flowers[i], mine);
        all.insert(all.end(), one.begin(), one.end());
    }
    return all;
}

// The same with a simulation's flowers' parameters and growth functions as they are now,
// and its push as it is now, as a flower alone draws them with its Simulation's.
inline std::vector<PetalForces> scene_forces(const SceneSimulation& sim, const SceneFrame& frame) {
    std::vector<Parameters> runs;
    std::vector<FlowerGrowth> growth;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        runs.push_back(sim.flower_parameters(i));
        growth.push_back(sim.growth(i));
    }
    return scene_forces(runs, growth, sim.push(), frame);
}

// The same at scene frame k (computing it if need be).
inline std::vector<PetalForces> scene_forces(SceneSimulation& sim, int k) {
    return scene_forces(sim, sim.frame(k));
}

}  // namespace anthesis
