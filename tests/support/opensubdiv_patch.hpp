// An independent evaluator of a bicubic Bezier patch through OpenSubdiv's Bfr.
//
// Each row and then each column of Bezier points b0..b3 becomes B-spline points
//   d0 = 6b0 − 7b1 + 2b2, d1 = 2b1 − b2, d2 = 2b2 − b1, d3 = 2b1 − 7b2 + 6b3,
// laid out as a 4×4-vertex, 3×3-face Catmull–Clark mesh whose centre face (index 4) is a
// regular patch: its limit surface is the Bezier patch, with u along a row (our t) and v
// across rows (our s).
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <array>
#include <memory>
#include <stdexcept>
#include <vector>

namespace anthesis::testing {

inline std::array<Vec3, 16> bezier_to_bspline(const BezierPatch& patch) {
    auto convert = [](const Vec3& b0, const Vec3& b1, const Vec3& b2, const Vec3& b3) {
        return std::array<Vec3, 4>{6 * b0 - 7 * b1 + 2 * b2, 2 * b1 - b2, 2 * b2 - b1,
                                   2 * b1 - 7 * b2 + 6 * b3};
    };
    std::array<Vec3, 16> rows;
    for (int i = 0; i < 4; ++i) {
        auto d = convert(patch(i, 0), patch(i, 1), patch(i, 2), patch(i, 3));
        for (int j = 0; j < 4; ++j) {
            rows[static_cast<std::size_t>(i * 4 + j)] = d[static_cast<std::size_t>(j)];
        }
    }
    std::array<Vec3, 16> out;
    for (int j = 0; j < 4; ++j) {
        auto d =
            convert(rows[static_cast<std::size_t>(j)], rows[static_cast<std::size_t>(4 + j)],
                    rows[static_cast<std::size_t>(8 + j)], rows[static_cast<std::size_t>(12 + j)]);
        for (int i = 0; i < 4; ++i) {
            out[static_cast<std::size_t>(i * 4 + j)] = d[static_cast<std::size_t>(i)];
        }
    }
    return out;
}

class OpenSubdivPatch {
  public:
    explicit OpenSubdivPatch(const BezierPatch& patch) {
        using namespace OpenSubdiv;
        int verts_per_face[9];
        int face_verts[36];
        for (int f = 0; f < 9; ++f) {
            const int r = f / 3, c = f % 3;
            verts_per_face[f] = 4;
            const int v0 = r * 4 + c;
            face_verts[f * 4 + 0] = v0;
            face_verts[f * 4 + 1] = v0 + 1;
            face_verts[f * 4 + 2] = v0 + 5;
            face_verts[f * 4 + 3] = v0 + 4;
        }
        Far::TopologyDescriptor desc;
        desc.numVertices = 16;
        desc.numFaces = 9;
        desc.numVertsPerFace = verts_per_face;
        desc.vertIndicesPerFace = face_verts;
        Sdc::Options sdc;
        sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
        using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
        refiner_.reset(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
        if (!refiner_) {
            throw std::runtime_error("OpenSubdiv: cannot build the 4x4 control mesh");
        }
        Bfr::RefinerSurfaceFactory<> factory(*refiner_);
        if (!factory.InitVertexSurface(4, &surface_) || !surface_.IsRegular()) {
            throw std::runtime_error("OpenSubdiv: the centre face is not a regular patch");
        }
        const auto bspline = bezier_to_bspline(patch);
        std::vector<double> mesh_points(16 * 3);
        for (int k = 0; k < 16; ++k) {
            for (int a = 0; a < 3; ++a) {
                mesh_points[static_cast<std::size_t>(k * 3 + a)] =
                    bspline[static_cast<std::size_t>(k)][a];
            }
        }
        patch_points_.resize(static_cast<std::size_t>(surface_.GetNumPatchPoints()) * 3);
        surface_.PreparePatchPoints(mesh_points.data(), 3, patch_points_.data(), 3);
    }

    // Position and partial derivatives at Bezier parameters (s, t).
    void evaluate(double s, double t, Vec3& position, Vec3& ds, Vec3& dt) const {
        const double uv[2] = {t, s};
        double p[3], du[3], dv[3];
        surface_.Evaluate(uv, patch_points_.data(), 3, p, du, dv);
        position = Vec3(p[0], p[1], p[2]);
        dt = Vec3(du[0], du[1], du[2]);
        ds = Vec3(dv[0], dv[1], dv[2]);
    }

    Vec3 evaluate(double s, double t) const {
        Vec3 p, a, b;
        evaluate(s, t, p, a, b);
        return p;
    }

  private:
    std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> refiner_;
    OpenSubdiv::Bfr::Surface<double> surface_;
    std::vector<double> patch_points_;
};

}  // namespace anthesis::testing
