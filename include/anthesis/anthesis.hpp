// Umbrella header of the Anthesis simulation library (header-only, no OpenGL, no files).
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/forward_difference.hpp"
#include "anthesis/growth_function.hpp"
#include "anthesis/implicit_euler.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/mass_spring.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_physics.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/phyllotaxis.hpp"
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/state_hash.hpp"
