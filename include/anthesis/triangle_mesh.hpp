// A patch as triangles: its forward-differenced samples, two triangles a grid cell (drawn
// in to its outline where one trims it). What
// the exact checker (exact_check.hpp), the hierarchy's leaves (hull_hierarchy.hpp) and
// the obstacles (obstacle.hpp) test.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/petal_outline.hpp"
#include "anthesis/surface_walk.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace anthesis {

struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> triangles;
};

// A patch forward-differenced at steps × steps, two triangles per cell. With an outline
// that trims it, the samples beyond the outline are drawn back along s onto it and the
// triangles wholly beyond it dropped — what the hierarchy's leaves do (hull_hierarchy.hpp),
// so at 32 steps the exact checker and the hierarchy at depth 3 with 4-step leaves test
// the same triangles.
inline TriangleMesh patch_mesh(const BezierPatch& patch, int steps,
                               const PetalOutline& outline = {}) {
    TriangleMesh mesh;
    mesh.vertices = tessellate_double(patch, steps, steps).positions;
    std::vector<bool> beyond;
    if (outline.trims()) {
        beyond.assign(mesh.vertices.size(), false);
        for (int i = 0; i <= steps; ++i) {
            for (int j = 0; j <= steps; ++j) {
                const double s = static_cast<double>(i) / steps, t = static_cast<double>(j) / steps;
                const double reach = 1.0 - outline_cut(outline, t);
                if (s > reach) {
                    const auto k = static_cast<std::size_t>(i * (steps + 1) + j);
                    beyond[k] = true;
                    mesh.vertices[k] = patch.evaluate_de_casteljau(reach, t).position;
                }
            }
        }
    }
    const int row = steps + 1;
    for (int i = 0; i < steps; ++i) {
        for (int j = 0; j < steps; ++j) {
            const int v00 = i * row + j, v10 = v00 + row, v01 = v00 + 1, v11 = v10 + 1;
            mesh.triangles.push_back({v00, v10, v01});
            mesh.triangles.push_back({v10, v11, v01});
        }
    }
    if (!beyond.empty()) {
        std::erase_if(mesh.triangles, [&](const std::array<int, 3>& t) {
            return beyond[static_cast<std::size_t>(t[0])] &&
                   beyond[static_cast<std::size_t>(t[1])] && beyond[static_cast<std::size_t>(t[2])];
        });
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
