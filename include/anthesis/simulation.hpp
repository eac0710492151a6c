// The animation: frame count and interval (the thesis's "Animation frames"), and the state
// of every frame computed so far, so the timeline scrubs both ways without recomputing.
// Changing a growth rate or final value at frame k re-computes from frame k, with each
// changed growth function continuing from where it was (THESIS.md ch. 5). With physics on
// (the default), each frame is integrated from the one before it; a change to the physics
// parameters at frame k also re-computes from frame k.
#pragma once

#include "anthesis/collision_avoidance.hpp"
#include "anthesis/petal_physics.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <optional>
#include <string>

namespace anthesis {

class Simulation {
  public:
    explicit Simulation(const Parameters& params) : params_(params), growth_(params) {}

    const Parameters& parameters() const { return params_; }
    int frame_count() const { return params_.animation.frames; }
    double time_of(int frame) const { return frame * params_.animation.interval; }
    // The growth functions as they stand, with every change made so far.
    const FlowerGrowth& growth() const { return growth_; }
    // Frames whose state is kept.
    int computed_frames() const { return static_cast<int>(frames_.size()); }

    // The flower at frame k (clamped to the animation), computing and keeping any frames
    // up to it that are not yet known. The reference stays valid while frames are added.
    // If the physics diverges (an explicit integrator at too coarse a step), computing
    // stops there: error() says why and frame() returns the last good frame.
    const Flower& frame(int k) {
        k = std::clamp(k, 0, frame_count() - 1);
        while (computed_frames() <= k && error_.empty()) {
            const int next = computed_frames();
            const Push* push = push_ ? &*push_ : nullptr;
            if (!params_.physics.enabled) {
                frames_.push_back(grow_kinematic(params_, growth_, time_of(next), next));
                if (params_.collision.enabled) {
                    detect_collisions(params_.collision, frames_.back());
                }
            } else if (next == 0) {
                frames_.push_back(physics_start(params_, growth_));
                if (params_.collision.enabled) {
                    detect_collisions(params_.collision, frames_.back());
                }
            } else {
                const bool avoid = params_.collision.enabled &&
                                   params_.collision.response != CollisionResponse::Detect;
                Flower f = avoid ? physics_frame_avoiding(params_, growth_, frames_.back(),
                                                          time_of(next), next, push)
                                 : physics_frame(params_, growth_, frames_.back(), time_of(next),
                                                 next, push);
                if (params_.collision.enabled && !avoid) {
                    detect_collisions(params_.collision, f);
                }
                if (!bounded(f)) {
                    char message[256];
                    std::snprintf(message, sizeof message,
                                  "the simulation diverged at frame %d (t = %g s): control "
                                  "points left every bound; use the implicit integrator, more "
                                  "substeps or softer springs",
                                  next, time_of(next));
                    error_ = message;
                    break;
                }
                frames_.push_back(std::move(f));
            }
        }
        return frames_[static_cast<std::size_t>(std::min(k, computed_frames() - 1))];
    }

    // Why frames stopped being computed; empty while all is well.
    const std::string& error() const { return error_; }

    // The user's push on one control point (THESIS.md ch. 6, human intervention): frames
    // computed from now on feel it, until it is cleared.
    void set_push(const std::optional<Push>& push) { push_ = push; }
    const std::optional<Push>& push() const { return push_; }

    // Lets frame k's nets settle for one frame's worth of steps with time held (the flower
    // paused while a point is dragged); frames after k are dropped, to be grown again from
    // the new state. Does nothing in the kinematic model.
    void relax(int k) {
        if (!params_.physics.enabled) {
            return;
        }
        const Flower& current = frame(k);
        k = current.frame;
        frames_[static_cast<std::size_t>(k)] = physics_relax(
            params_, growth_, current, params_.animation.interval, push_ ? &*push_ : nullptr);
        frames_.resize(static_cast<std::size_t>(k) + 1);
    }

    // New parameters, effective from frame k. Growth rates and final values change from
    // frame k on; anything else (the bud, petal and seed counts, initial values, the
    // interval, the seed) changes the flower from its start, so everything is recomputed.
    // The frame count only trims or extends. Returns the first frame that changed.
    int update(const Parameters& next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        int first_changed = frame_count();
        if (structure_differs(params_, next)) {
            growth_ = FlowerGrowth(next);
            frames_.clear();
            first_changed = 0;
        } else if (growth_.change(time_of(from_frame), params_, next) ||
                   params_.physics != next.physics || !(params_.collision == next.collision)) {
            frames_.resize(std::min(frames_.size(), static_cast<std::size_t>(from_frame)));
            first_changed = from_frame;
        }
        params_ = next;
        if (first_changed < frame_count()) {
            error_.clear();
        }
        if (computed_frames() > frame_count()) {
            frames_.resize(static_cast<std::size_t>(frame_count()));
        }
        return first_changed;
    }

    // Whether going from parameters a to b changes the flower from its start (the bud,
    // the counts, initial values, the interval, the seed), not only from a later frame.
    static bool structure_differs(const Parameters& a, const Parameters& b) {
        if (a.seed != b.seed || a.animation.interval != b.animation.interval ||
            a.petal.count != b.petal.count || a.petal.shape != b.petal.shape ||
            a.petal.nesting != b.petal.nesting || a.centre.seeds != b.centre.seeds ||
            a.physics.enabled != b.physics.enabled) {
            return true;
        }
        for (std::size_t k = 0; k < 16; ++k) {
            if (a.petal.control_points.p[k] != b.petal.control_points.p[k]) {
                return true;
            }
        }
        for (std::size_t c = 0; c < a.petal.growth.channels.size(); ++c) {
            if (a.petal.growth.channels[c].initial != b.petal.growth.channels[c].initial) {
                return true;
            }
        }
        for (std::size_t c = 0; c < a.centre.channels.size(); ++c) {
            if (a.centre.channels[c].initial != b.centre.channels[c].initial) {
                return true;
            }
        }
        return false;
    }

    // Every control point finite and within 100 m of the flower.
    static bool bounded(const Flower& f) {
        for (const PetalState& p : f.petals) {
            for (const Vec3& q : p.patch.p) {
                if (!q.allFinite() || q.norm() > 1e4) {
                    return false;
                }
            }
        }
        return true;
    }

  private:
    Parameters params_;
    FlowerGrowth growth_;
    // A deque: appending frames never moves those already computed, so a reference that
    // frame() returned stays valid until an update() drops that frame.
    std::deque<Flower> frames_;
    std::optional<Push> push_;
    std::string error_;
};

}  // namespace anthesis
