// Growth as forces on the mass-spring net (MODEL.md §7, wilting and falling §9): every
// control point has a rest (target) position — the kinematic growth of the bud petal — and
// the springs' rest lengths follow the distances between targets, so growth is not
// stretching. The growth force on a mass is u·a_grow per channel, a_grow the second time
// derivative of its target as that channel alone grows, so each force points along its
// channel's direction (the thesis's fig. 6.3). The base is pinned to its moving targets on the
// receptacle and the points next to it are held by the hinge, which carries the opening
// angle. Gravity, the user's push and damping act too; at the end of the life-cycle the
// petal wilts, droops, detaches and falls to the ground.
//
// One header each: life_stage.hpp (wilting and falling), petal_targets.hpp (what the
// points are drawn to), petal_step.hpp (the net's steps and the frames made of them) and
// petal_forces.hpp (a frame's forces, worked out again for display).
#pragma once

#include "anthesis/life_stage.hpp"
#include "anthesis/petal_forces.hpp"
#include "anthesis/petal_step.hpp"
#include "anthesis/petal_targets.hpp"
