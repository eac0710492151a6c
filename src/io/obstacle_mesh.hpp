// Obstacles (spheres, turned boxes) as triangle meshes with outward normals, in scene
// coordinates: what the OBJ export writes and the renderer draws.
#pragma once

#include "anthesis/obstacle.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace anthesis::io {

struct SolidMesh {
    std::vector<Vec3> vertices;
    std::vector<Vec3> normals;                            // one per vertex, unit, outwards
    std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
};

// A sphere as a UV sphere of `slices` × `stacks` quads; a box as six faces of two
// triangles each (four vertices per face, so its edges stay sharp).
SolidMesh obstacle_mesh(const Obstacle& obstacle, int slices = 32, int stacks = 16);

}  // namespace anthesis::io
