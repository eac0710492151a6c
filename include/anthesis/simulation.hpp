// The animation: frame count and interval (the thesis's "Animation frames"), and the state
// of every frame computed so far, so the timeline scrubs both ways without recomputing.
// Changing a growth rate or final value at frame k re-computes from frame k, with each
// changed growth function continuing from where it was (MODEL.md §4.4, §14.2). With physics on
// (the default), each frame is integrated from the one before it; a change to the physics
// parameters at frame k also re-computes from frame k.
//
// animation.history bounds how many frames are kept (0: all, the default), by the rules of
// frame_history.hpp: a dropped frame asked for again is recomputed from the nearest kept
// frame before it, with the parameters, growth functions and push it was first computed
// with, the same state bit for bit as with every frame kept. A scene of one flower at the
// identity placement with no delay (scene_simulation.hpp) gives the same states.
#pragma once

#include "anthesis/bud_nesting.hpp"
#include "anthesis/collision_avoidance.hpp"
#include "anthesis/frame_history.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_physics.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

namespace anthesis {

// Why a simulation stopped at frame k (time t): its physics diverged. `flower`, in a scene
// of several, names the flower whose control points left every bound (−1: the only one).
inline std::string divergence_message(int frame, double time, int flower = -1) {
    char at[64];
    std::snprintf(at, sizeof at, "%d (t = %g s)", frame, time);
    // (appended piece by piece: GCC 12 warns falsely on "…" + to_string)
    std::string message = "the simulation diverged at frame ";
    message += at;
    message += ": ";
    if (flower >= 0) {
        message += "flower ";
        message += std::to_string(flower);
        message += "'s ";
    }
    message +=
        "control points left every bound; use the implicit integrator, more substeps "
        "or softer springs";
    return message;
}

// Every control point finite and within 100 m of the flower.
inline bool within_bounds(const Flower& f) {
    for (const PetalState& p : f.petals) {
        for (const Vec3& q : p.patch.p) {
            if (!q.allFinite() || q.norm() > 1e4) {
                return false;
            }
        }
    }
    return true;
}

// Frame `frame`, at time t, of a flower with parameters `params` and growth functions
// `growth`: from the frame before it (`previous`; nullptr for the bud), under the user's
// push (nullptr: none), against `env` (a scene's other flowers, obstacles and ground in
// the flower's own frame; nullptr: nothing). Where collision detection is on, the frame
// holds the collisions found (by the avoidance, or detected after the step). A step that
// leaves every bound sets `error`; the frame is then not to be kept. The one rule for a
// flower's frames: Simulation's and each flower's of a scene.
inline Flower whorl_frame(const Parameters& params, const FlowerGrowth& growth, int frame, double t,
                          const Flower* previous, const Push* push, std::string& error,
                          const Environment* env = nullptr) {
    Flower f;
    if (!params.physics.enabled) {
        f = grow_kinematic(params, growth, t, frame);
    } else if (previous == nullptr) {
        f = physics_start(params, growth);
    } else {
        const bool avoid =
            params.collision.enabled && params.collision.response != CollisionResponse::Detect;
        f = avoid ? physics_frame_avoiding(params, growth, *previous, t, frame, push, env)
                  : physics_frame(params, growth, *previous, t, frame, push);
        if (!within_bounds(f)) {
            error = divergence_message(frame, t);
            return f;
        }
        if (avoid) {
            return f;  // the avoidance found the collisions
        }
    }
    if (params.collision.enabled) {
        detect_collisions(params.collision, f, env);
    }
    return f;
}

// The push on a flower's sepal whorl as that whorl knows it (its sepal `first` places into
// the flower: the petal count), or nullptr where it is on a petal or there is none; and on
// the petals, nullptr where it is on a sepal.
inline std::optional<Push> sepal_push(const Push* push, int first) {
    if (push == nullptr || push->petal < first) {
        return std::nullopt;
    }
    Push p = *push;
    p.petal -= first;
    return p;
}
inline const Push* petal_push(const Push* push, int first) {
    return push != nullptr && push->petal < first ? push : nullptr;
}

// Which petals meet which sepals in a joined frame (join_whorls), among those whose points
// were found colliding: added to its collisions (petal, sepal) by their indices in it.
inline void add_whorl_contacts(const CollisionParams& cp, Flower& f) {
    const HierarchyParams hp{cp.depth, cp.leaf_steps, cp.clearance, false};
    auto touched = [](const PetalState& p) {
        return std::any_of(p.colliding.begin(), p.colliding.end(), [](bool b) { return b; });
    };
    for (std::size_t a = 0; a < f.petals.size(); ++a) {
        if (f.petals[a].whorl != 0 || !touched(f.petals[a])) {
            continue;
        }
        for (std::size_t b = 0; b < f.petals.size(); ++b) {
            if (f.petals[b].whorl != 1 || !touched(f.petals[b]) ||
                !f.petals[a].patch.bounds().intersects(f.petals[b].patch.bounds())) {
                continue;
            }
            if (patch_collision(f.petals[a].patch, f.petals[b].patch, hp).collide) {
                f.collisions.emplace_back(static_cast<int>(a), static_cast<int>(b));
            }
        }
    }
}

// The environment `env` (or none) with one whorl's patches added, owned by flower −1 and
// their indices in the joined frame from `first`.
inline Environment with_whorl(const Environment* env, const Flower& whorl, int first) {
    Environment out = env != nullptr ? *env : Environment{};
    for (const PetalState& p : whorl.petals) {
        out.add_patch(p.patch, -1, first + p.index);
    }
    return out;
}

// The frame of a flower with sepals (MODEL.md §6.6): the petals stepped first, against the
// sepals where they were (and `env`), then the sepals against the petals' new states, and
// the two joined (join_whorls). Without sepals, the petals alone (whorl_frame).
inline Flower flower_frame(const Parameters& params, const FlowerGrowth& growth, int frame,
                           double t, const Flower* previous, const Push* push, std::string& error,
                           const Environment* env = nullptr) {
    if (!has_sepals(params, growth)) {
        return whorl_frame(params, growth, frame, t, previous, push, error, env);
    }
    const Parameters sepal_params = sepal_whorl(params);
    const FlowerGrowth& sepal_growth = growth.sepals.front();
    const int n = params.petal.count;
    const bool detect = params.collision.enabled;
    if (!params.physics.enabled || previous == nullptr) {
        // The kinematic model and the bud: both whorls at once, then detection over all.
        Flower f = params.physics.enabled ? physics_start(params, growth)
                                          : grow_kinematic(params, growth, t, frame);
        if (detect) {
            detect_collisions(params.collision, f, env);
        }
        return f;
    }
    const bool avoid = detect && params.collision.response != CollisionResponse::Detect;
    const Flower petals_before = whorl_of(*previous, 0), sepals_before = whorl_of(*previous, 1);
    const std::optional<Push> on_sepal = sepal_push(push, n);
    const Push* on_petal = petal_push(push, n);
    Flower f;
    if (avoid) {
        const Environment around_petals = with_whorl(env, sepals_before, n);
        Flower petals = physics_frame_avoiding(params, growth, petals_before, t, frame, on_petal,
                                               &around_petals);
        const Environment around_sepals = with_whorl(env, petals, 0);
        Flower sepals = physics_frame_avoiding(sepal_params, sepal_growth, sepals_before, t, frame,
                                               on_sepal ? &*on_sepal : nullptr, &around_sepals);
        f = join_whorls(std::move(petals), sepals);
        add_whorl_contacts(params.collision, f);
    } else {
        f = join_whorls(physics_frame(params, growth, petals_before, t, frame, on_petal),
                        physics_frame(sepal_params, sepal_growth, sepals_before, t, frame,
                                      on_sepal ? &*on_sepal : nullptr));
    }
    if (!within_bounds(f)) {
        error = divergence_message(frame, t);
        return f;
    }
    if (detect && !avoid) {
        detect_collisions(params.collision, f, env);
    }
    return f;
}

// The same frame after one frame's worth of steps with time held (physics_relax), each
// whorl by its own parameters, the push on the one it names.
inline Flower flower_relax(const Parameters& params, const FlowerGrowth& growth,
                           const Flower& current, double frame_interval, const Push* push) {
    if (!has_sepals(params, growth)) {
        return physics_relax(params, growth, current, frame_interval, push);
    }
    const int n = params.petal.count;
    const std::optional<Push> on_sepal = sepal_push(push, n);
    Flower f = join_whorls(
        physics_relax(params, growth, whorl_of(current, 0), frame_interval, petal_push(push, n)),
        physics_relax(sepal_whorl(params), growth.sepals.front(), whorl_of(current, 1),
                      frame_interval, on_sepal ? &*on_sepal : nullptr));
    f.collisions = current.collisions;
    return f;
}

class Simulation {
  public:
    explicit Simulation(const Parameters& params)
        : history_(Setting{params, make_growth(params)}) {}

    const Parameters& parameters() const { return history_.now().params; }
    int frame_count() const { return parameters().animation.frames; }
    double time_of(int frame) const { return frame * parameters().animation.interval; }
    // The growth functions as they stand, with every change made so far.
    const FlowerGrowth& growth() const { return history_.now().growth; }
    // Frames computed so far, in a row from the bud: one more than the latest frame
    // computed. Each of them is kept or, with a bounded history, recomputed when asked for.
    int computed_frames() const { return history_.computed(); }
    // Frames whose state is held: computed_frames(), or fewer with animation.history.
    int kept_frames() const { return history_.kept(); }
    bool is_kept(int k) const { return history_.is_kept(k); }
    // The bytes the kept frames hold (each frame's own size and its vectors' capacity).
    std::size_t history_bytes() const {
        std::size_t bytes = 0;
        for (const auto& [k, f] : history_.frames()) {
            bytes += frame_bytes(f);
        }
        return bytes;
    }
    static std::size_t frame_bytes(const Flower& f) {
        std::size_t bytes = sizeof(Flower) + f.petals.capacity() * sizeof(PetalState) +
                            f.seeds.capacity() * sizeof(Seed) +
                            f.collisions.capacity() * sizeof(std::pair<int, int>);
        for (const PetalState& p : f.petals) {
            bytes += p.lag.capacity() * sizeof(p.lag[0]) + p.genome.capacity() +
                     (p.ga_best.capacity() + p.ga_mean.capacity()) * sizeof(double);
        }
        return bytes;
    }

    // The flower at frame k (clamped to the animation), computing any frames up to it that
    // are not yet known, or recomputing it from the nearest kept frame before it (with the
    // parameters and the push it had; a new one with them as they are now). The
    // reference stays valid while frames are added, until that frame is dropped (an
    // update(), or with animation.history once that many other frames were computed).
    // If the physics diverges (an explicit integrator at too coarse a step), computing
    // stops there: error() says why and frame() returns the last good frame.
    const Flower& frame(int k) {
        return history_.frame(k, frame_count(), parameters().animation.history,
                              [&](int next, const Setting& at, const Push* push,
                                  const Flower* previous, std::string& error) {
                                  return flower_frame(at.params, at.growth, next, time_of(next),
                                                      previous, push, error);
                              });
    }

    // Why frames stopped being computed; empty while all is well.
    const std::string& error() const { return history_.error(); }

    // The user's push on one control point (human intervention, MODEL.md §10): frames
    // computed from now on feel it, until it is cleared.
    void set_push(const std::optional<Push>& push) { history_.set_push(push); }
    const std::optional<Push>& push() const { return history_.push(); }

    // Lets frame k's nets settle for one frame's worth of steps with time held (the flower
    // paused while a point is dragged); frames after k are dropped, to be grown again from
    // the new state, and frame k is never dropped to keep the history's bound. Does
    // nothing in the kinematic model.
    void relax(int k) {
        const Setting& now = history_.now();
        if (!now.params.physics.enabled) {
            return;
        }
        const Flower& current = frame(k);
        const std::optional<Push>& push = history_.push();
        history_.settle(current.frame,
                        flower_relax(now.params, now.growth, current, now.params.animation.interval,
                                     push ? &*push : nullptr));
    }

    // New parameters, effective from frame k. Growth rates and final values change from
    // frame k on; anything else (the bud, petal and seed counts, initial values, the
    // interval, the seed) changes the flower from its start, so everything is recomputed.
    // The frame count only trims or extends, the history only bounds. Returns the first
    // frame that changed.
    // The frames before k stay as they were computed: with a bounded history, one of them
    // dropped is recomputed with the parameters, growth functions and push it was first
    // computed with (frame_history.hpp), so a bounded history gives the frames an
    // unbounded one does.
    int update(const Parameters& next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        int first_changed = frame_count();
        const Setting& was = history_.now();
        if (structure_differs(was.params, next)) {
            history_.restart(Setting{next, make_growth(next)});
            first_changed = 0;
        } else {
            Setting after{next, was.growth};
            if (after.growth.change(time_of(from_frame), was.params, next) ||
                was.params.physics != next.physics || !(was.params.collision == next.collision)) {
                first_changed = history_.change_from(from_frame, std::move(after));
            } else {
                history_.now() = std::move(after);  // nothing any frame is computed from
            }
        }
        if (first_changed < frame_count()) {
            history_.clear_error();
        }
        if (computed_frames() > frame_count()) {
            history_.drop_from(frame_count());
        }
        history_.drop_beyond(parameters().animation.history, from_frame);
        return first_changed;
    }

    // Every control point finite and within 100 m of the flower.
    static bool bounded(const Flower& f) { return within_bounds(f); }

  private:
    // What frames are computed with: the parameters and the growth functions.
    struct Setting {
        Parameters params;
        FlowerGrowth growth;
    };

    FrameHistory<Flower, Setting, Push> history_;
};

}  // namespace anthesis
