// Petal collisions (MODEL.md §11), one header each:
//   hull_query.hpp           convex hulls of point sets: GJK overlap, MPR depth (libccd)
//   triangle_predicates.hpp  triangle–triangle intersection
//   triangle_mesh.hpp        a patch as forward-differenced triangles
//   exact_check.hpp          the exact checker: every triangle pair, by a box tree
//   hull_hierarchy.hpp       the hierarchy: hulls, de Casteljau subdivision, triangles
#pragma once

#include "anthesis/exact_check.hpp"
#include "anthesis/hull_hierarchy.hpp"
#include "anthesis/hull_query.hpp"
#include "anthesis/triangle_mesh.hpp"
#include "anthesis/triangle_predicates.hpp"
