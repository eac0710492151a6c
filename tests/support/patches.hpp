// Patches for tests and benchmarks: seeded random ones and the built-in default petal.
#pragma once

#include "anthesis/bezier_patch.hpp"

#include <random>

namespace anthesis::testing {

// Control points uniformly in [-1, 1]³, offset by `offset`.
inline BezierPatch random_patch(std::mt19937_64& rng, const Vec3& offset = Vec3::Zero()) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    BezierPatch patch;
    for (Vec3& q : patch.p) {
        q = Vec3(u(rng), u(rng), u(rng)) + offset;
    }
    return patch;
}

// The shape of the default bud petal: merged base row, rounded tip, cupped.
inline BezierPatch lanceolate_base_patch() {
    BezierPatch p;
    const double xs[4] = {-1.0, -0.35, 0.35, 1.0};
    for (int j = 0; j < 4; ++j) {
        p(0, j) = Vec3(0, 0, 0);
        p(1, j) = Vec3(0.9 * xs[j], j == 0 || j == 3 ? 0.35 : -0.15, 0.9);
        p(2, j) = Vec3(1.15 * xs[j], j == 0 || j == 3 ? 0.5 : -0.1, 2.3);
        p(3, j) = Vec3(0.55 * xs[j], 0.1, j == 0 || j == 3 ? 3.0 : 3.45);
    }
    return p;
}

// A petal-sized patch, randomly bent, turned and placed within `spread` of the origin.
inline BezierPatch random_petal(std::mt19937_64& rng, double spread) {
    std::uniform_real_distribution<double> u(-1, 1);
    BezierPatch p;
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(3.2 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()))
            .toRotationMatrix();
    const Vec3 at(spread * u(rng), spread * u(rng), spread * u(rng));
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            const Vec3 local((j - 1.5) * 0.6, 0.4 * u(rng), i * 1.0 + 0.2 * u(rng));
            p(i, j) = turn * local + at;
        }
    }
    return p;
}

}  // namespace anthesis::testing
