// A triangle mesh as an FCL bounding-volume model: FCL is the tests' independent oracle
// for the exact checkers.
#pragma once

#include "anthesis/triangle_mesh.hpp"

#include <fcl/geometry/bvh/BVH_model.h>

#include <memory>
#include <vector>

namespace anthesis::testing {

inline std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl_mesh(const TriangleMesh& m) {
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Vector3d> v;
    std::vector<fcl::Triangle> t;
    for (const Vec3& q : m.vertices) {
        v.emplace_back(q.x(), q.y(), q.z());
    }
    for (const auto& tri : m.triangles) {
        t.emplace_back(tri[0], tri[1], tri[2]);
    }
    bvh->beginModel();
    bvh->addSubModel(v, t);
    bvh->endModel();
    return bvh;
}

}  // namespace anthesis::testing
