// A triangle mesh with a normal per vertex, ready to draw: what the obstacles (src/io's
// obstacle_mesh), the florets (florets.hpp), the stem and the receptacle (stem.hpp) are
// handed to the renderer and the exporters as. TriangleMesh (triangle_mesh.hpp) is the
// collision tests' bare one.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace anthesis {

struct SolidMesh {
    std::vector<Vec3> vertices;
    std::vector<Vec3> normals;                            // one per vertex, unit, outwards
    std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from outside
    // Per vertex, which part of the organ it belongs to, for its colour: empty where the
    // mesh is all one part (0). A floret's: kFloretBody, kFloretPollen (florets.hpp); the
    // receptacle's: kReceptacleFloor under the disc (stem.hpp).
    std::vector<std::uint8_t> part;

    std::uint32_t add(const Vec3& position, const Vec3& normal) {
        vertices.push_back(position);
        normals.push_back(normal);
        if (!part.empty()) {
            part.push_back(0);
        }
        return static_cast<std::uint32_t>(vertices.size() - 1);
    }
    // The part of every vertex from `first` on (the earlier ones 0 where none had one).
    void set_part_from(std::size_t first, std::uint8_t value) {
        part.resize(vertices.size(), 0);
        for (std::size_t k = first; k < part.size(); ++k) {
            part[k] = value;
        }
    }
    void add_triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        triangles.push_back({a, b, c});
    }
};

// The triangles of `mesh` whose three vertices all have part `value` (`of` true), or the
// others (false), with every vertex kept: one part of an organ to colour on its own.
inline SolidMesh triangles_of_part(const SolidMesh& mesh, std::uint8_t value, bool of = true) {
    SolidMesh out = mesh;
    out.triangles.clear();
    for (const auto& t : mesh.triangles) {
        bool all = true;
        for (const std::uint32_t i : t) {
            all = all && (i < mesh.part.size() ? mesh.part[i] : 0) == value;
        }
        if (all == of) {
            out.triangles.push_back(t);
        }
    }
    return out;
}

}  // namespace anthesis
