// The flower as the simulation hands it to the renderer and the exporters: its petals as
// Bezier patches in world coordinates. For now one petal, the preset's bud petal, with its
// base at the origin; phyllotactic placement of many petals builds on this.
#pragma once

#include "anthesis/forward_difference.hpp"
#include "anthesis/parameters.hpp"

#include <vector>

namespace anthesis {

struct PetalState {
    int index = 0;
    double base_angle_deg = 0.0;  // the base's angle about the flower axis (+z)
    BezierPatch patch;            // world coordinates, row 0 at the base
};

struct Flower {
    int frame = 0;
    double time = 0.0;
    std::vector<PetalState> petals;

    // The control points' box of every petal: by the convex-hull property it holds the
    // whole flower.
    Box3 bounds() const {
        Box3 box;
        for (const PetalState& petal : petals) {
            box.extend(petal.patch.bounds());
        }
        return box;
    }
};

inline Flower make_flower(const Parameters& params) {
    Flower flower;
    PetalState petal;
    petal.index = 0;
    petal.base_angle_deg = 0.0;
    petal.patch = params.petal.control_points;
    flower.petals.push_back(petal);
    return flower;
}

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
    for (std::size_t k = 0; k < flower.petals.size(); ++k) {
        mesh.petal_first_vertex.push_back(k * per_petal);
        mesh.petal_first_index.push_back(mesh.indices.size());
        tessellate(flower.petals[k].patch, steps, steps,
                   mesh.vertices.data() + k * per_petal * kFloatsPerVertex);
        append_grid_indices(steps, steps, static_cast<std::uint32_t>(k * per_petal), mesh.indices);
    }
    return mesh;
}

}  // namespace anthesis
