// Bud petal shapes (MODEL.md §2.2; the thesis's figs. 4.2–4.10), in the petal's local frame:
// x across the width, y the depth (towards the flower axis: the cupped side), z along the
// length, base at the origin; centimetres.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/detail/names.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace anthesis {

enum class PetalShape { User, Ovate, Lanceolate, Cordate, Spatulate, Asymmetrical, Ligulate };

inline constexpr std::array<std::pair<PetalShape, std::string_view>, 7> kPetalShapeNames{{
    {PetalShape::User, "user"},
    {PetalShape::Ovate, "ovate"},
    {PetalShape::Lanceolate, "lanceolate"},
    {PetalShape::Cordate, "cordate"},
    {PetalShape::Spatulate, "spatulate"},
    {PetalShape::Asymmetrical, "asymmetrical"},
    {PetalShape::Ligulate, "ligulate"},
}};

inline std::string_view shape_name(PetalShape shape) {
    return detail::name_in(kPetalShapeNames, shape, "user");
}

inline std::optional<PetalShape> shape_from_name(std::string_view name) {
    return detail::value_in(kPetalShapeNames, name);
}

namespace detail {

// Rows from the base: half-widths at the four columns' x (outer, inner), depth of the edge
// and middle columns, height of the edge and middle columns.
struct RowSpec {
    double outer, inner;      // x of columns 3 and 2 (columns 0 and 1 mirror them)
    double edge_y, middle_y;  // depth of the outer and inner columns
    double edge_z, middle_z;  // height of the outer and inner columns
};

inline BezierPatch symmetric_patch(const std::array<RowSpec, 4>& rows) {
    BezierPatch p;
    for (int i = 0; i < 4; ++i) {
        const RowSpec& r = rows[static_cast<std::size_t>(i)];
        p(i, 0) = Vec3(-r.outer, r.edge_y, r.edge_z);
        p(i, 1) = Vec3(-r.inner, r.middle_y, r.middle_z);
        p(i, 2) = Vec3(r.inner, r.middle_y, r.middle_z);
        p(i, 3) = Vec3(r.outer, r.edge_y, r.edge_z);
    }
    return p;
}

}  // namespace detail

// The control points of a named shape. User has none of its own: it returns the ovate
// default, which the user then edits.
inline BezierPatch petal_shape(PetalShape shape) {
    using detail::RowSpec;
    const RowSpec base{0, 0, 0, 0, 0, 0};  // the four base points merged on the receptacle
    switch (shape) {
        case PetalShape::Lanceolate:  // narrow, merged tip: a pointed petal
            return detail::symmetric_patch({base, RowSpec{0.55, 0.22, 0.45, -0.2, 0.9, 1.0},
                                            RowSpec{0.6, 0.25, 0.5, -0.15, 2.3, 2.5},
                                            RowSpec{0, 0, 0.25, 0.25, 3.8, 3.8}});
        case PetalShape::Ligulate:
            // A composite head's ray (a ligule): a strap whose base is not merged but a
            // short straight row as wide as the ray's share of the ring, so that neighbours
            // overlap at the rim of the disc; near-parallel sides and a broad, slightly
            // rounded tip that an outline can notch or tooth.
            return detail::symmetric_patch({RowSpec{0.3, 0.12, 0.0, 0.0, 0.0, 0.0},
                                            RowSpec{0.55, 0.22, 0.3, -0.12, 1.2, 1.25},
                                            RowSpec{0.6, 0.24, 0.3, -0.1, 2.6, 2.65},
                                            RowSpec{0.4, 0.16, 0.15, 0.1, 3.7, 3.85}});
        case PetalShape::Spatulate:  // a narrow claw widening into a broad, rounded blade
            return detail::symmetric_patch({base, RowSpec{0.25, 0.1, 0.2, -0.05, 1.1, 1.2},
                                            RowSpec{1.4, 0.55, 0.9, -0.25, 2.6, 2.8},
                                            RowSpec{0.8, 0.35, 0.6, 0.05, 3.4, 3.7}});
        case PetalShape::Cordate: {
            // The diamond arrangement (fig. 4.10): two groups of four control points run down
            // the left and right sides and meet as corner points at the base (P00) and at the
            // notch of the heart (P33); P03 and P30 are the widest points of the two lobes.
            BezierPatch p;
            const double notch = 2.9;
            // Left side: P00 (base) → P03 (left lobe) along row 0, then up column 3 to P33.
            p(0, 0) = Vec3(0.0, 0.0, 0.0);
            p(0, 1) = Vec3(-0.7, 0.35, 0.5);
            p(0, 2) = Vec3(-1.3, 0.6, 1.3);
            p(0, 3) = Vec3(-1.25, 0.55, 2.4);
            p(1, 3) = Vec3(-1.0, 0.45, 3.4);
            p(2, 3) = Vec3(-0.35, 0.15, 3.5);
            p(3, 3) = Vec3(0.0, 0.05, notch);
            // Right side: mirror images, P00 → P30 down column 0, then along row 3 to P33.
            for (int k = 1; k < 4; ++k) {
                const Vec3 left_low = p(0, k);
                p(k, 0) = Vec3(-left_low.x(), left_low.y(), left_low.z());
            }
            for (int k = 0; k < 3; ++k) {
                const Vec3 left_high = p(k, 3);
                p(3, k) = Vec3(-left_high.x(), left_high.y(), left_high.z());
            }
            // Inner points pull the body: mirror-symmetric about x = 0, cupped.
            p(1, 1) = Vec3(0.0, -0.25, 1.2);
            p(2, 2) = Vec3(0.0, -0.2, 2.6);
            p(1, 2) = Vec3(-0.55, -0.1, 2.3);
            p(2, 1) = Vec3(0.55, -0.1, 2.3);
            return p;
        }
        case PetalShape::Asymmetrical: {  // the ovate petal with two top points exchanged
            BezierPatch p = petal_shape(PetalShape::Ovate);
            std::swap(p(3, 2), p(3, 3));
            return p;
        }
        case PetalShape::User:
        case PetalShape::Ovate:
        default:  // merged base, a rounded tip of four points, edges curled forward
            return detail::symmetric_patch({base, RowSpec{0.85, 0.35, 0.7, -0.3, 0.9, 1.0},
                                            RowSpec{1.1, 0.45, 0.9, -0.25, 2.2, 2.4},
                                            RowSpec{0.55, 0.25, 0.55, 0.1, 3.0, 3.45}});
    }
}

// How much of the tip's growth each control point takes (MODEL.md §2.3: the tip row 1,
// then 2/3, 1/3, and the base row 0, which stays on the receptacle). In the diamond
// arrangement the base is the corner P00 and the tip the corner P33, so the weight is the
// index distance from P00: (i + j)/6.
inline std::array<double, kPatchPoints> growth_weights(PetalShape shape) {
    std::array<double, kPatchPoints> w{};
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            w[static_cast<std::size_t>(i * 4 + j)] =
                shape == PetalShape::Cordate ? (i + j) / 6.0 : i / 3.0;
        }
    }
    return w;
}

}  // namespace anthesis
