// Scenes: several flowers, obstacles and the ground. One header each: what a scene is
// (scene_types.hpp), gardens placed from a seed (garden.hpp), the simulation
// (scene_simulation.hpp) and the forces drawn on a frame (scene_forces.hpp).
#pragma once

#include "anthesis/garden.hpp"
#include "anthesis/scene_forces.hpp"
#include "anthesis/scene_simulation.hpp"
#include "anthesis/scene_types.hpp"
