// Obstacles (spheres, turned boxes) as triangle meshes with outward normals, in scene
// coordinates: what the OBJ export writes and the renderer draws.
#pragma once

#include "anthesis/obstacle.hpp"
#include "anthesis/solid_mesh.hpp"

namespace anthesis::io {

using anthesis::SolidMesh;  // the library's (solid_mesh.hpp), which the organs use too

// A sphere as a UV sphere of `slices` × `stacks` quads; a box as six faces of two
// triangles each (four vertices per face, so its edges stay sharp).
SolidMesh obstacle_mesh(const Obstacle& obstacle, int slices = 32, int stacks = 16);

}  // namespace anthesis::io
