#include "io/obstacle_mesh.hpp"

#include <cmath>

namespace anthesis::io {

SolidMesh obstacle_mesh(const Obstacle& obstacle, int slices, int stacks) {
    SolidMesh mesh;
    if (obstacle.shape == ObstacleShape::Sphere) {
        const double pi = 3.14159265358979323846;
        for (int i = 0; i <= stacks; ++i) {
            const double phi = pi * i / stacks;  // from the north pole
            for (int j = 0; j <= slices; ++j) {
                const double theta = 2.0 * pi * j / slices;
                const Vec3 n(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta),
                             std::cos(phi));
                mesh.vertices.push_back(obstacle.centre + obstacle.radius * n);
                mesh.normals.push_back(n);
            }
        }
        const auto row = static_cast<std::uint32_t>(slices + 1);
        for (int i = 0; i < stacks; ++i) {
            for (int j = 0; j < slices; ++j) {
                const std::uint32_t a = static_cast<std::uint32_t>(i) * row +
                                        static_cast<std::uint32_t>(j),
                                    b = a + row, c = a + 1, d = b + 1;
                if (i > 0) {  // the pole rows' quads are single triangles
                    mesh.triangles.push_back({a, b, c});
                }
                if (i + 1 < stacks) {
                    mesh.triangles.push_back({c, b, d});
                }
            }
        }
        return mesh;
    }
    const Eigen::Matrix3d r = obstacle.rotation();
    for (int axis = 0; axis < 3; ++axis) {
        for (const double side : {-1.0, 1.0}) {
            // The face's normal along ±axis, and two in-face axes u, v with u × v = normal.
            Vec3 n = Vec3::Zero(), u = Vec3::Zero(), v = Vec3::Zero();
            n[axis] = side;
            u[(axis + 1) % 3] = 1.0;
            v[(axis + 2) % 3] = side;
            const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
            for (const auto& [a, b] : {std::pair{-1.0, -1.0}, std::pair{1.0, -1.0},
                                       std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}}) {
                const Vec3 local = n + a * u + b * v;
                mesh.vertices.push_back(obstacle.centre + r * local.cwiseProduct(obstacle.half));
                mesh.normals.push_back(r * n);
            }
            mesh.triangles.push_back({first, first + 1, first + 2});
            mesh.triangles.push_back({first, first + 2, first + 3});
        }
    }
    return mesh;
}

}  // namespace anthesis::io
