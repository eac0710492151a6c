// A petal's life cycle in the physics model: at the end of it the petal wilts (its springs
// soften and its cup flattens), then detaches and falls, the petals in phyllotactic order.
#pragma once

#include "anthesis/parameters.hpp"

#include <cmath>

namespace anthesis {

// How far through its life a petal is at time t: what is left of its springs' stiffness
// and of its cup's depth, and whether it has fallen off. `order` is its phyllotactic
// order (0 first), which staggers the falls.
struct LifeStage {
    double stiffness = 1.0;
    double depth = 1.0;
    bool detached = false;
};

inline double decline(double t, double start, double rate, double floor) {
    return t <= start ? 1.0 : floor + (1.0 - floor) * std::exp(-rate * (t - start));
}

inline double fall_time(const PhysicsParams& p, int order) {
    return p.fall.age + p.fall.stagger * order;
}

inline LifeStage life_stage(const PhysicsParams& p, int order, double t) {
    LifeStage stage;
    if (p.wilt.enabled) {
        stage.stiffness = decline(t, p.wilt.age, p.wilt.rate, p.wilt.stiffness);
        stage.depth = decline(t, p.wilt.age, p.wilt.rate, p.wilt.curvature);
    }
    stage.detached = p.fall.enabled && t >= fall_time(p, order);
    return stage;
}

}  // namespace anthesis
