// A patch as triangles: its forward-differenced samples, two triangles a grid cell. What
// the exact checker (exact_check.hpp), the hierarchy's leaves (hull_hierarchy.hpp) and
// the obstacles (obstacle.hpp) test.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/surface_walk.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace anthesis {

struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
};

// A patch forward-differenced at steps × steps, two triangles per cell.
inline TriangleMesh patch_mesh(const BezierPatch& patch, int steps) {
    TriangleMesh mesh;
    mesh.vertices = tessellate_double(patch, steps, steps).positions;
    const int row = steps + 1;
    for (int i = 0; i < steps; ++i) {
        for (int j = 0; j < steps; ++j) {
            const int v00 = i * row + j, v10 = v00 + row, v01 = v00 + 1, v11 = v10 + 1;
            mesh.triangles.push_back({v00, v10, v01});
            mesh.triangles.push_back({v10, v11, v01});
        }
    }
    // Cells collapsed at a merged row (the petal's base) give zero-area triangles: drop
    // them, they are points or segments already on their neighbours.
    std::erase_if(mesh.triangles, [&](const std::array<int, 3>& t) {
        const Vec3 &a = mesh.vertices[static_cast<std::size_t>(t[0])],
                   &b = mesh.vertices[static_cast<std::size_t>(t[1])],
                   &c = mesh.vertices[static_cast<std::size_t>(t[2])];
        return (b - a).cross(c - a).norm() <= 1e-14 * (1.0 + (b - a).squaredNorm());
    });
    return mesh;
}

}  // namespace anthesis
