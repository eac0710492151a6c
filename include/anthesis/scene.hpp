// Scenes: several flowers, obstacles and the ground. One header each: what a scene is
// (scene_types.hpp), gardens placed from a seed (garden.hpp) and the simulation
// (scene_simulation.hpp).
#pragma once

#include "anthesis/garden.hpp"
#include "anthesis/scene_simulation.hpp"
#include "anthesis/scene_types.hpp"
