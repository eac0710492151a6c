// A whole flower tessellated for the renderer and the exporters: every petal's float
// vertices (forward_difference.hpp), each drawn in to its outline (petal_outline.hpp), in
// one vertex and index buffer.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/forward_difference.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace anthesis {

// Every petal tessellated into one vertex and index buffer (one draw call), with where
// each petal's vertices and triangles start, so exporters can write one group per petal.
struct FlowerMesh {
    int steps = 0;
    std::vector<float> vertices;         // kFloatsPerVertex per vertex
    std::vector<std::uint32_t> indices;  // triangles
    std::vector<std::size_t> petal_first_vertex;
    std::vector<std::size_t> petal_first_index;

    std::size_t vertex_count() const { return vertices.size() / kFloatsPerVertex; }
};

inline FlowerMesh tessellate(const Flower& flower, int steps) {
    check_steps(steps, "tessellate (flower)");
    FlowerMesh mesh;
    mesh.steps = steps;
    const std::size_t per_petal = vertex_count(steps, steps);
    mesh.vertices.resize(per_petal * kFloatsPerVertex * flower.petals.size());
    mesh.indices.reserve(static_cast<std::size_t>(steps) * steps * 6 * flower.petals.size());
    mesh.petal_first_vertex.reserve(flower.petals.size());
    mesh.petal_first_index.reserve(flower.petals.size());
    for (std::size_t k = 0; k < flower.petals.size(); ++k) {
        mesh.petal_first_vertex.push_back(k * per_petal);
        mesh.petal_first_index.push_back(mesh.indices.size());
        tessellate(flower.petals[k].patch, flower.petals[k].outline, steps, steps,
                   mesh.vertices.data() + k * per_petal * kFloatsPerVertex);
        append_grid_indices(steps, steps, static_cast<std::uint32_t>(k * per_petal), mesh.indices);
    }
    return mesh;
}

}  // namespace anthesis
