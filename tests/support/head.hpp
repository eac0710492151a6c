// How deep the petals go into the flower's head at one frame: into a seed (a sphere), or
// under the receptacle (the plane z = 0 inside the rim of the seeds, down to a depth as
// great as the rim's radius). Each petal on the flower (not one that has fallen) sampled
// 24×24; cm, 0 when none enters.
#pragma once

#include "anthesis/flower.hpp"

#include <algorithm>
#include <cmath>

namespace anthesis::testing {

inline double deepest_into_head(const Flower& f) {
    double rim = 0.0, top = 0.0;
    for (const Seed& s : f.seeds) {
        rim = std::max(rim, std::hypot(s.position.x(), s.position.y()) + s.radius);
        top = std::max(top, s.position.z() + s.radius);
    }
    double deepest = 0.0;
    for (const auto& petal : f.petals) {
        if (petal.detached) {
            continue;
        }
        for (int i = 0; i <= 24; ++i) {
            for (int j = 0; j <= 24; ++j) {
                const Vec3 x = petal.patch.evaluate(i / 24.0, j / 24.0);
                if (std::hypot(x.x(), x.y()) >= rim || x.z() > top || x.z() < -rim) {
                    continue;  // beyond the head
                }
                deepest = std::max(deepest, -x.z());
                for (const Seed& s : f.seeds) {
                    deepest = std::max(deepest, s.radius - (x - s.position).norm());
                }
            }
        }
    }
    return deepest;
}

}  // namespace anthesis::testing
