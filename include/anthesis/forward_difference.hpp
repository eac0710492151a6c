// Tessellation of Bezier patches into the renderer's float vertices (MODEL.md §2.6):
// the forward-differencing walk of surface_walk.hpp, in the VBO layout.
//
// The float VBO path (tessellate) runs the same walk on several rows at once, one row per
// SIMD lane: four with AVX2 + FMA, eight with AVX-512F, chosen at run time (the binary
// stays baseline x86-64; elsewhere it is the scalar walk). Each lane's tables are its own
// row's, in double, at step δ, restarted every kRestart additions; the cross product is in
// double too, only its normalisation in float. Lanes whose cross product is tiny (merged
// rows and columns) take the scalar limit normal. The SIMD paths are
// detail/tessellate_simd.hpp.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/detail/tessellate_simd.hpp"
#include "anthesis/petal_outline.hpp"
#include "anthesis/surface_walk.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace anthesis {

// Interleaved float vertices for one VBO (kFloatsPerVertex per vertex); `out` must hold
// vertex_count(steps_s, steps_t) · kFloatsPerVertex floats.
inline void tessellate(const BezierPatch& patch, int steps_s, int steps_t, float* out) {
#if ANTHESIS_FD_AVX2
    if (detail::has_avx512()) {
        detail::tessellate_avx512(patch, steps_s, steps_t, out);
        return;
    }
    if (detail::has_avx2_fma()) {
        detail::tessellate_avx2(patch, steps_s, steps_t, out);
        return;
    }
#endif
    detail::tessellate_scalar(patch, steps_s, steps_t, out);
}

// One patch's float vertices (kFloatsPerVertex each, the forward-differencing layout and
// order: i along s, j along t) with every row drawn in to the outline; (s, t) in the
// vertex are the patch's own parameters at the point, so the colour map and the veins
// stay on the petal. An entire outline is the forward-differencing walk itself.
inline void tessellate(const BezierPatch& patch, const PetalOutline& outline, int steps_s,
                       int steps_t, float* out) {
    if (!outline.trims()) {
        tessellate(patch, steps_s, steps_t, out);
        return;
    }
    checked_vertex_count(steps_s, steps_t, "tessellate (outline)");
    std::size_t index = 0;
    for (int i = 0; i <= steps_s; ++i) {
        for (int j = 0; j <= steps_t; ++j, ++index) {
            const double t = static_cast<double>(j) / steps_t;
            const double s = outline_s(outline, static_cast<double>(i) / steps_s, t);
            store_vertex(out + index * kFloatsPerVertex, patch.evaluate_de_casteljau(s, t).position,
                         patch.normal(s, t), s, t);
        }
    }
}

// Two triangles per grid cell, counter-clockwise seen from the side ∂P/∂s × ∂P/∂t points to.
inline void append_grid_indices(int steps_s, int steps_t, std::uint32_t base,
                                std::vector<std::uint32_t>& out) {
    const std::uint32_t row = static_cast<std::uint32_t>(steps_t) + 1;
    // Grown geometrically: reserving just enough on every call would copy the whole list
    // once per patch appended (quadratic in the petal count).
    const std::size_t needed = out.size() + static_cast<std::size_t>(steps_s) * steps_t * 6;
    if (out.capacity() < needed) {
        out.reserve(std::max(needed, 2 * out.capacity()));
    }
    for (int i = 0; i < steps_s; ++i) {
        for (int j = 0; j < steps_t; ++j) {
            const std::uint32_t v00 = base + static_cast<std::uint32_t>(i) * row + j;
            const std::uint32_t v10 = v00 + row, v01 = v00 + 1, v11 = v10 + 1;
            out.insert(out.end(), {v00, v10, v01, v10, v11, v01});
        }
    }
}

// A tessellated patch ready for the GPU.
struct PatchMesh {
    int steps_s = 0;
    int steps_t = 0;
    std::vector<float> vertices;         // kFloatsPerVertex per vertex
    std::vector<std::uint32_t> indices;  // triangles

    std::size_t vertex_count() const { return vertices.size() / kFloatsPerVertex; }
};

inline PatchMesh tessellate(const BezierPatch& patch, int steps_s, int steps_t) {
    PatchMesh mesh{steps_s, steps_t, {}, {}};
    mesh.vertices.resize(checked_vertex_count(steps_s, steps_t, "tessellate") * kFloatsPerVertex);
    tessellate(patch, steps_s, steps_t, mesh.vertices.data());
    append_grid_indices(steps_s, steps_t, 0, mesh.indices);
    return mesh;
}

}  // namespace anthesis
