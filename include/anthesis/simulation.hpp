// The animation: frame count and interval (the thesis's "Animation frames"), and the state
// of every frame computed so far, so the timeline scrubs both ways without recomputing.
// Changing a growth rate or final value at frame k re-computes from frame k, with each
// changed growth function continuing from where it was (THESIS.md ch. 5). With physics on
// (the default), each frame is integrated from the one before it; a change to the physics
// parameters at frame k also re-computes from frame k.
//
// animation.history bounds how many frames are kept (0: all, the default): beyond it, the
// kept frame farthest from the one just computed is dropped (never the bud, frame 0, nor a
// frame relax() settled), and a dropped frame asked for again is recomputed from the
// nearest kept frame before it, with the parameters, growth functions and push it was
// first computed with (an update() keeps those of the frames before it): the same state,
// bit for bit, as with every frame kept (the computation is deterministic; the GA's random
// numbers come from the seed and the frame).
#pragma once

#include "anthesis/collision_avoidance.hpp"
#include "anthesis/petal_physics.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace anthesis {

// A bounded frame history (Simulation, SceneSimulation): drops the kept frames farthest
// from frame `near` until no more than `bound` are kept (0: no bound), never the bud
// (frame 0), `near` itself or a frame `pinned` holds.
template <typename Frame, typename Pinned>
void drop_farthest(std::map<int, Frame>& frames, int bound, int near, const Pinned& pinned) {
    const auto most = static_cast<std::size_t>(std::max(0, bound));
    auto droppable = [&](int frame) { return frame != 0 && frame != near && !pinned(frame); };
    while (most > 0 && frames.size() > most) {
        // The farthest is the first droppable frame from one end or the other.
        auto low = frames.begin();
        while (low != frames.end() && !droppable(low->first)) {
            ++low;
        }
        if (low == frames.end()) {
            return;
        }
        auto high = std::prev(frames.end());
        while (!droppable(high->first)) {
            --high;
        }
        frames.erase(std::abs(high->first - near) > std::abs(low->first - near) ? high : low);
    }
}

// A frame lookup in a frame history (Simulation, SceneSimulation): frame k clamped to the
// frames there are, and after an error to those computed.
inline int frame_to_show(int k, int count, bool failed, int computed) {
    k = std::clamp(k, 0, count - 1);
    return failed ? std::min(k, computed - 1) : k;
}
// The first frame to compute on the way to frame k, which is not kept: the one after the
// last kept frame before it.
template <typename Frame>
int first_missing(const std::map<int, Frame>& frames, int k) {
    const auto after = frames.lower_bound(k);
    return after == frames.begin() ? 0 : std::prev(after)->first + 1;
}

class Simulation {
  public:
    explicit Simulation(const Parameters& params) : params_(params), growth_(params) {}

    const Parameters& parameters() const { return params_; }
    int frame_count() const { return params_.animation.frames; }
    double time_of(int frame) const { return frame * params_.animation.interval; }
    // The growth functions as they stand, with every change made so far.
    const FlowerGrowth& growth() const { return growth_; }
    // Frames computed so far, in a row from the bud: one more than the latest frame
    // computed. Each of them is kept or, with a bounded history, recomputed when asked for.
    int computed_frames() const { return computed_; }
    // Frames whose state is held: computed_frames(), or fewer with animation.history.
    int kept_frames() const { return static_cast<int>(frames_.size()); }
    bool is_kept(int k) const { return frames_.count(k) != 0; }
    // The bytes the kept frames hold (each frame's own size and its vectors' capacity).
    std::size_t history_bytes() const {
        std::size_t bytes = 0;
        for (const auto& [k, f] : frames_) {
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
    // are not yet known, or recomputing it from the nearest kept frame before it. The
    // reference stays valid while frames are added, until that frame is dropped (an
    // update(), or with animation.history once that many other frames were computed).
    // If the physics diverges (an explicit integrator at too coarse a step), computing
    // stops there: error() says why and frame() returns the last good frame.
    const Flower& frame(int k) {
        k = frame_to_show(k, frame_count(), !error_.empty(), computed_);
        if (const auto it = frames_.find(k); it != frames_.end()) {
            return it->second;
        }
        for (int next = first_missing(frames_, k); next <= k; ++next) {
            // A frame computed before is computed again with the parameters and the push it
            // had; a new one with them as they are now.
            const auto past = past_.upper_bound(next);
            const Parameters& params = past == past_.end() ? params_ : past->second.params;
            const FlowerGrowth& growth = past == past_.end() ? growth_ : past->second.growth;
            const Push* push = nullptr;
            if (next < recorded_) {
                const auto p = pushes_.find(next);
                push = p != pushes_.end() ? &p->second : nullptr;
            } else {
                if (push_) {
                    push = &pushes_.insert_or_assign(next, *push_).first->second;
                }
                recorded_ = next + 1;
            }
            Flower f;
            if (!params.physics.enabled) {
                f = grow_kinematic(params, growth, time_of(next), next);
                if (params.collision.enabled) {
                    detect_collisions(params.collision, f);
                }
            } else if (next == 0) {
                f = physics_start(params, growth);
                if (params.collision.enabled) {
                    detect_collisions(params.collision, f);
                }
            } else {
                const Flower& previous = frames_.at(next - 1);
                const bool avoid = params.collision.enabled &&
                                   params.collision.response != CollisionResponse::Detect;
                f = avoid ? physics_frame_avoiding(params, growth, previous, time_of(next), next,
                                                   push)
                          : physics_frame(params, growth, previous, time_of(next), next, push);
                if (params.collision.enabled && !avoid) {
                    detect_collisions(params.collision, f);
                }
                if (!bounded(f)) {
                    char message[256];
                    std::snprintf(message, sizeof message,
                                  "the simulation diverged at frame %d (t = %g s): control "
                                  "points left every bound; use the implicit integrator, more "
                                  "substeps or softer springs",
                                  next, time_of(next));
                    error_ = message;
                    drop_from(next);
                    break;
                }
            }
            frames_.insert_or_assign(next, std::move(f));
            computed_ = std::max(computed_, next + 1);
            drop_beyond_history(next);
        }
        return frames_.at(std::min(k, computed_ - 1));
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
        frames_.at(k) = physics_relax(params_, growth_, current, params_.animation.interval,
                                      push_ ? &*push_ : nullptr);
        drop_from(k + 1);
        settled_.insert(k);  // no step from frame k - 1 gives it again: never dropped
    }

    // New parameters, effective from frame k. Growth rates and final values change from
    // frame k on; anything else (the bud, petal and seed counts, initial values, the
    // interval, the seed) changes the flower from its start, so everything is recomputed.
    // The frame count only trims or extends, the history only bounds. Returns the first
    // frame that changed.
    // The frames before k stay as they were computed: with a bounded history, one of them
    // dropped is recomputed with the parameters and growth functions it was first computed
    // with, kept for as long as such a frame may be asked for (one copy per change at a
    // new frame), so a bounded history gives the frames an unbounded one does.
    int update(const Parameters& next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        int first_changed = frame_count();
        if (structure_differs(params_, next)) {
            growth_ = FlowerGrowth(next);
            drop_from(0);
            first_changed = 0;
        } else {
            Setting was{params_, growth_};
            if (growth_.change(time_of(from_frame), params_, next) ||
                params_.physics != next.physics || !(params_.collision == next.collision)) {
                first_changed = std::min(from_frame, computed_);
                drop_from(first_changed, from_frame);  // the pushes before from_frame stay
                // The frames from the last change (or the bud) up to here were computed with
                // the setting as it was: kept for them (frame 0 alone is never recomputed).
                const int since = past_.empty() ? 0 : past_.rbegin()->first;
                if (first_changed > std::max(since, 1)) {
                    past_.emplace(first_changed, std::move(was));
                }
            }
        }
        params_ = next;
        if (first_changed < frame_count()) {
            error_.clear();
        }
        if (computed_frames() > frame_count()) {
            drop_from(frame_count());
        }
        drop_beyond_history(from_frame);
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
    // Forgets frames k and on (kept or not): they are computed anew with the parameters as
    // they are now, with the pushes they were computed with up to frame pushes_from, with
    // the push of the moment after it.
    void drop_from(int k, int pushes_from = -1) {
        pushes_from = std::max(k, pushes_from);
        frames_.erase(frames_.lower_bound(k), frames_.end());
        pushes_.erase(pushes_.lower_bound(pushes_from), pushes_.end());
        settled_.erase(settled_.lower_bound(k), settled_.end());
        computed_ = std::min(computed_, k);
        recorded_ = std::min(recorded_, pushes_from);
        // The setting that computed frame k − 1 now ends at k; those after it go.
        if (auto it = past_.upper_bound(k); it != past_.end()) {
            const int since = it == past_.begin() ? 0 : std::prev(it)->first;
            Setting kept = std::move(it->second);
            past_.erase(it, past_.end());
            if (k > std::max(since, 1)) {
                past_.emplace(k, std::move(kept));
            }
        }
    }

    // With animation.history, drops the kept frames farthest from frame `near` until no
    // more are kept than it allows: never the bud, `near` itself or a settled frame.
    void drop_beyond_history(int near) {
        drop_farthest(frames_, params_.animation.history, near,
                      [&](int frame) { return settled_.count(frame) != 0; });
    }

    // What frames are computed with: the parameters and the growth functions.
    struct Setting {
        Parameters params;
        FlowerGrowth growth;
    };

    Parameters params_;
    FlowerGrowth growth_;
    // The settings earlier frames were computed with, by the frame each ended before (an
    // update() from then on); frames after the last are computed with params_, growth_.
    std::map<int, Setting> past_;
    // By frame: adding or dropping frames never moves the others, so a reference that
    // frame() returned stays valid until that frame is dropped.
    std::map<int, Flower> frames_;
    int computed_ = 0;            // frames 0 .. computed_ - 1 have been computed
    int recorded_ = 0;            // frames 0 .. recorded_ - 1 are computed with the pushes recorded
    std::map<int, Push> pushes_;  // the push each frame was computed with, where there was one
    std::set<int> settled_;       // frames relax() settled
    std::optional<Push> push_;
    std::string error_;
};

}  // namespace anthesis
