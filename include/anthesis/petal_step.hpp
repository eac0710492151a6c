// One petal's steps on the mass-spring net (the physics model): its masses, the points the
// receptacle and the hinge hold, the user's push, the ground; advance_petal, and the frames
// of the physics model made of its steps. What a step is drawn to is petal_targets.hpp.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/implicit_euler.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/life_stage.hpp"
#include "anthesis/mass_spring.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_shape.hpp"
#include "anthesis/petal_targets.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace anthesis {

// The petal's mass shared over its points: the four inner points weigh (1 + bias) times
// the twelve on the border. Never below 1 µg, so the implicit system stays definite.
inline std::array<double, kPatchPoints> point_masses(double petal_mass, double bias) {
    std::array<double, kPatchPoints> m{};
    const double total_weight = kPatchPoints + 4.0 * bias;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            const bool inner = i >= 1 && i <= 2 && j >= 1 && j <= 2;
            m[static_cast<std::size_t>(i * 4 + j)] =
                std::max(1e-6, petal_mass * (inner ? 1.0 + bias : 1.0) / total_weight);
        }
    }
    return m;
}

// Which points the receptacle holds (those that do not grow: the base row, or the corner
// P00 of a cordate petal) and which the hinge holds: those up to a third of the way to
// the tip (row 1; in the diamond arrangement P01, P10, P02, P11, P20).
struct PetalSupport {
    std::array<bool, kPatchPoints> pinned{};
    std::array<bool, kPatchPoints> hinge{};
};

inline PetalSupport petal_support(PetalShape shape) {
    const std::array<double, kPatchPoints> w = growth_weights(shape);
    PetalSupport s;
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        s.pinned[k] = w[k] == 0.0;
        s.hinge[k] = w[k] > 0.0 && w[k] <= 1.0 / 3.0 + 1e-12;
    }
    return s;
}

// The user's intervention: a point pulled towards `target` by a spring of `stiffness`.
struct Push {
    int petal = 0;
    int point = 0;
    Vec3 target = Vec3::Zero();
    double stiffness = 3000.0;  // dyn/cm
};

inline NetParams net_params(const PhysicsParams& p, double stiffness_scale) {
    NetParams n;
    n.structural = p.structural;
    n.shear = p.shear;
    n.flexion = p.flexion;
    for (SpringTypeParams* s : {&n.structural, &n.shear, &n.flexion}) {
        s->stiffness *= stiffness_scale;
    }
    n.gravity = p.gravity;
    n.viscous_damping = p.damping;
    return n;
}

// The ground plane: no free point it holds below it (GroundPlane::holds: those that began
// the step on or above it); a point that reaches it stops falling and loses `friction` of
// its sliding speed. A pinned point (a base on the receptacle) is the receptacle's to
// move, not the ground's.
inline void rest_on_ground(PetalNet& net, const GroundPlane& ground, double friction) {
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        if (net.x[k].z() <= ground.height && ground.holds[k] && !net.pinned[k]) {
            net.x[k].z() = ground.height;
            net.v[k].z() = std::max(0.0, net.v[k].z());
            net.v[k].x() *= 1.0 - friction;
            net.v[k].y() *= 1.0 - friction;
        }
    }
}

// How firmly an imbricate bud (bud_nesting.hpp imbricate_bud) holds a petal's points
// to its shape: (1 − opening progress)², by the petal's slowest opening clock, 0 for a bud
// that is not imbricate. The nested petals lie a few hundredths of a centimetre apart, and
// a wrapped petal left to the net alone sags several tenths under its weight in the first
// frames, into the petals around it; held (as a real bud's sepals and neighbours hold it)
// it opens out of the bud first. Each point is drawn to its target by a goal spring of
// this share of the hinge's stiffness.
// A sepal whorl (FlowerGrowth::hold_bud) holds its bud so too: a sepal closed over the
// petals' bud leans in over them, and the net alone would let it tip inwards.
inline double bud_hold(const FlowerGrowth& growth, std::size_t petal, double t,
                       const PointLag& lag) {
    if (growth.wrap_of(static_cast<int>(petal)) == 0.0 && !growth.hold_bud) {
        return 0.0;
    }
    constexpr std::size_t kOpen = static_cast<std::size_t>(PetalChannel::Opening);
    double most_lag = 0.0;
    for (const auto& l : lag) {
        most_lag = std::max(most_lag, l[kOpen]);
    }
    const double open = 1.0 - growth.petal[kOpen].progress(std::max(0.0, t - most_lag));
    return open * open;
}

// Advances one petal's state by `steps` steps of h from time t0. `frozen` holds time (and
// so growth) at t0: the net only answers the forces on it, as while the user drags a point
// of a paused flower.
// `genome` (4 bits per point: length, width, curvature, opening; 0 holds that point's
// growth in that channel for these steps and drops its growth force) comes from collision
// avoidance, `extra` forces from the penalty response.
inline void advance_petal(const Parameters& params, const FlowerGrowth& growth, std::size_t petal,
                          PetalState& state, double t0, double h, int steps, const Push* push,
                          bool frozen = false, const std::vector<std::uint8_t>* genome = nullptr,
                          const std::array<Vec3, kPatchPoints>* extra = nullptr,
                          TrialTargets* trial_targets = nullptr) {
    if (trial_targets != nullptr &&
        (frozen || !trial_targets->matches(petal, lag_of(state), t0, h, steps))) {
        trial_targets = nullptr;  // made for another petal, start or step: not these targets
    }
    const PhysicsParams& phys = params.physics;
    const int order = static_cast<int>(petal);
    const PetalSupport support = petal_support(params.petal.shape);
    PointLag lag = lag_of(state);  // kept back in the state, sparse, after the steps
    PetalNet net;
    net.x = state.patch.p;
    net.v = state.velocity;
    net.springs = PetalNet::springs_of(net_params(phys, 1.0));
    const std::size_t pushed = push != nullptr && push->petal == order
                                   ? static_cast<std::size_t>(push->point)
                                   : std::size_t{kPatchPoints};
    // A fallen petal keeps its last shape.
    std::optional<std::array<Vec3, kPatchPoints>> fallen_rest;
    // A held channel stops moving its point at once: the velocity its growth gave the point
    // is taken away (otherwise the net's momentum would carry the point on).
    if (genome != nullptr && genome->size() == kGenomeBits && !frozen &&
        !life_stage(phys, order, t0).detached && t0 > 0.0) {
        std::optional<PetalTargets> computed;
        if (trial_targets == nullptr) {
            computed = petal_targets(params, growth, petal, t0, kTargetStep, &lag);
        }
        const PetalTargets& now = computed ? *computed : trial_targets->start();
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            for (std::size_t c = 0; c < 4; ++c) {
                if ((*genome)[k * kGenomeChannels + c] == 0 && !support.pinned[k]) {
                    net.v[k] -= now.channel_velocity[c][k];
                }
            }
        }
    }
    for (int n = 0; n < steps; ++n) {
        const double t = frozen ? t0 : t0 + (n + 1) * h;
        const LifeStage stage = life_stage(phys, order, t);
        NetParams np = net_params(phys, stage.stiffness);
        for (Spring& s : net.springs) {
            const SpringTypeParams& type = s.type == SpringType::Structural ? np.structural
                                           : s.type == SpringType::Shear    ? np.shear
                                                                            : np.flexion;
            s.stiffness = type.stiffness;
            s.damping = type.damping;
        }
        net.mass = point_masses(growth.petal[4].at(t).value, phys.mass_bias);
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            net.external[k].setZero();
            net.goal_stiffness[k] = 0.0;
            net.goal[k] = net.x[k];
            net.pinned[k] = false;
        }
        std::array<Vec3, kPatchPoints> rest_shape;  // the points the rest lengths are taken from
        if (stage.detached) {
            if (!fallen_rest) {
                fallen_rest = petal_targets(params, growth, petal, fall_time(phys, order)).position;
            }
            net.set_rest_lengths(*fallen_rest);
            rest_shape = *fallen_rest;
            np.viscous_damping = phys.fall.drag;
        } else {
            const bool gated = genome != nullptr && genome->size() == kGenomeBits;
            if (!frozen) {  // held points' clocks stand still for this step, free ones catch up
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    for (std::size_t c = 0; c < 4; ++c) {
                        lag[k][c] =
                            stepped_lag(lag[k][c], gated && (*genome)[k * kGenomeChannels + c] == 0,
                                        h, params.collision.catch_up);
                    }
                }
            }
            const double closed = bud_hold(growth, petal, t, lag);
            PetalTargets target;
            if (trial_targets != nullptr) {
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    unsigned held = 0;
                    for (std::size_t c = 0; c < 4 && gated; ++c) {
                        held |= (*genome)[k * kGenomeChannels + c] == 0 ? 1U << c : 0U;
                    }
                    set_point_target(target, k, trial_targets->at(n, k, held));
                }
            } else {
                target = petal_targets(params, growth, petal, t, kTargetStep, &lag);
            }
            net.set_rest_lengths(target.position);
            rest_shape = target.position;
            for (std::size_t c = 0; c < 4; ++c) {
                if (!phys.growth_forces[c] || frozen) {
                    continue;
                }
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    if (gated && (*genome)[k * kGenomeChannels + c] == 0) {
                        continue;
                    }
                    // (growth_forces() works the same force out again for the frame.)
                    net.external[k] += net.mass[k] * target.acceleration[c][k];
                }
            }
            if (extra != nullptr) {
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    net.external[k] += (*extra)[k];
                }
            }
            for (std::size_t k = 0; k < kPatchPoints; ++k) {
                if (support.pinned[k]) {  // the base rides on the growing receptacle
                    net.pinned[k] = true;
                    net.x[k] = target.position[k];
                } else if (support.hinge[k] && phys.hinge > 0.0) {
                    net.goal[k] = target.position[k];
                    net.goal_stiffness[k] = phys.hinge * stage.stiffness;
                } else if (closed > 0.0 && phys.hinge > 0.0) {
                    // An imbricate bud holds its shape until it opens (bud_hold).
                    net.goal[k] = target.position[k];
                    net.goal_stiffness[k] = phys.hinge * stage.stiffness * closed;
                }
            }
            for (std::size_t k = 0; k < kPatchPoints; ++k) {
                if (net.pinned[k]) {
                    net.v[k] = frozen ? Vec3::Zero() : target.velocity[k];
                }
            }
        }
        // Two goal springs make one between them.
        if (pushed < kPatchPoints && !net.pinned[pushed]) {
            const double k0 = net.goal_stiffness[pushed], k1 = push->stiffness;
            net.goal[pushed] = (k0 * net.goal[pushed] + k1 * push->target) / (k0 + k1);
            net.goal_stiffness[pushed] = k0 + k1;
        }
        const std::array<Vec3, kPatchPoints> pinned_v = net.v;
        const GroundPlane ground = GroundPlane::under(net, phys.fall.ground);
        if (phys.integrator == Integrator::Implicit) {
            implicit_euler_step(net, np, h);
        } else {
            symplectic_euler_step(net, np, h);
        }
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            if (net.pinned[k]) {
                net.v[k] = pinned_v[k];
            }
        }
        // The ground first, then Provot's limit, which keeps the ground too (and wins over
        // it where a base below the ground leaves no way to keep both).
        if (phys.fall.enabled) {
            rest_on_ground(net, ground, phys.fall.friction);
        }
        if (phys.stretch_limit > 0.0) {
            limit_stretch(net, phys.stretch_limit, rest_shape,
                          phys.fall.enabled ? &ground : nullptr);
        }
        state.detached = stage.detached;
        state.step_time = t;
        state.time_held = frozen;
    }
    state.patch.p = net.x;
    state.velocity = net.v;
    state.strain = net.max_strain();
    set_lag(state, lag);
}

// Provot's limit on a petal's state once collision avoidance has put some of its points
// back where the frame found them (`held`): those stay, as do a growing petal's pinned
// base points, and the others are drawn in until no spring is longer than (1 + τ)·L0, the
// rest lengths those of the petal's last step (its targets at its step time, with its
// lags, or where it fell). (limit_stretch's last resort draws towards the targets, which
// the held points are not at: there the limit holds as far as the passes take it, and
// collision avoidance holds more points.) Returns whether a spring is still past the
// limit, and sets `over` (if given) to the points at the ends of such springs.
inline bool limit_held_points(const Parameters& params, const FlowerGrowth& growth,
                              std::size_t petal, PetalState& state,
                              const std::array<bool, kPatchPoints>& held,
                              std::array<bool, kPatchPoints>* over = nullptr) {
    const PhysicsParams& phys = params.physics;
    if (over != nullptr) {
        over->fill(false);
    }
    if (!phys.enabled || phys.stretch_limit <= 0.0) {
        return false;
    }
    const int order = static_cast<int>(petal);
    const PointLag lag = lag_of(state);
    const std::array<Vec3, kPatchPoints> rest =
        state.detached
            ? petal_targets(params, growth, petal, fall_time(phys, order)).position
            : petal_targets(params, growth, petal, state.step_time, kTargetStep, &lag).position;
    const PetalSupport support = petal_support(params.petal.shape);
    PetalNet net;
    net.springs = PetalNet::springs_of(net_params(phys, 1.0));
    net.set_rest_lengths(rest);
    net.x = state.patch.p;
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        net.pinned[k] = held[k] || (support.pinned[k] && !state.detached);
    }
    // (The points are where a step left them: on or above it.)
    const GroundPlane ground = GroundPlane::under(net, phys.fall.ground);
    limit_stretch(net, phys.stretch_limit, rest, phys.fall.enabled ? &ground : nullptr);
    state.patch.p = net.x;
    state.strain = net.max_strain();
    bool stretched = false;
    for (const Spring& s : net.springs) {
        const auto a = static_cast<std::size_t>(s.a), b = static_cast<std::size_t>(s.b);
        if ((net.x[b] - net.x[a]).norm() > (1.0 + phys.stretch_limit) * s.rest) {
            stretched = true;
            if (over != nullptr) {
                (*over)[a] = (*over)[b] = true;
            }
        }
    }
    return stretched;
}

// The flower at frame 0 of the physics model: the bud, at rest on its targets.
inline Flower physics_start(const Parameters& params, const FlowerGrowth& growth) {
    Flower flower = grow_kinematic(params, growth, 0.0, 0);
    flower.physics = true;
    flower.gravity = params.physics.gravity;
    const Parameters sepals = has_sepals(params, growth) ? sepal_whorl(params) : Parameters{};
    for (PetalState& petal : flower.petals) {  // each by its whorl's parameters and index
        const bool sepal = petal.whorl == 1;
        const std::size_t local =
            static_cast<std::size_t>(sepal ? petal.index - params.petal.count : petal.index);
        petal.velocity = sepal ? petal_targets(sepals, growth.sepals.front(), local, 0.0).velocity
                               : petal_targets(params, growth, local, 0.0).velocity;
    }
    return flower;
}

// Frame `frame` at time t1 set up from the frame before it, before any petal moves: the
// centre (seeds, kinematic) at t1, each petal's progress and values at t1.
inline Flower next_frame(const Parameters& params, const FlowerGrowth& growth,
                         const Flower& previous, double t1, int frame) {
    Flower flower;
    flower.frame = frame;
    flower.time = t1;
    flower.physics = true;
    flower.gravity = params.physics.gravity;
    flower.seeds = seeds_at(params, growth, t1);
    flower.petals = previous.petals;
    for (PetalState& petal : flower.petals) {
        for (std::size_t c = 0; c < 5; ++c) {
            petal.progress[c] = growth.petal[c].progress(t1);
            petal.value[c] = growth.petal[c].at(t1).value;
        }
    }
    return flower;
}

// Frame `frame` at time t1 from the frame before it: `substeps` steps of the net of every
// petal; the centre (seeds) stays kinematic.
inline Flower physics_frame(const Parameters& params, const FlowerGrowth& growth,
                            const Flower& previous, double t1, int frame,
                            const Push* push = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    Flower flower = next_frame(params, growth, previous, t1, frame);
    const int steps = std::max(1, params.physics.substeps);
    const double h = (t1 - previous.time) / steps;
    for (std::size_t p = 0; p < flower.petals.size(); ++p) {
        PetalState& petal = flower.petals[p];
        // No collision avoidance here: nothing of it carries over from an earlier frame.
        petal.genome.clear();
        petal.ga_best.clear();
        petal.ga_mean.clear();
        petal.colliding.fill(false);
        advance_petal(params, growth, p, petal, previous.time, h, steps, push);
    }
    flower.cost.simulate_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return flower;
}

// The same frame after one frame's worth of steps with time held: the net settling under
// the user's push (and coming back once it is released).
inline Flower physics_relax(const Parameters& params, const FlowerGrowth& growth,
                            const Flower& current, double frame_interval, const Push* push) {
    Flower flower = current;
    const int steps = std::max(1, params.physics.substeps);
    const double h = frame_interval / steps;
    for (std::size_t p = 0; p < flower.petals.size(); ++p) {
        advance_petal(params, growth, p, flower.petals[p], current.time, h, steps, push, true);
    }
    return flower;
}

}  // namespace anthesis
