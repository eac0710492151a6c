// The animation: frame count and interval (the thesis's "Animation frames"), and the state
// of every frame computed so far, so the timeline scrubs both ways without recomputing.
// Changing a growth rate or final value at frame k re-computes from frame k, with each
// changed growth function continuing from where it was (THESIS.md ch. 5).
#pragma once

#include "anthesis/kinematic_growth.hpp"

#include <algorithm>
#include <deque>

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
    const Flower& frame(int k) {
        k = std::clamp(k, 0, frame_count() - 1);
        while (computed_frames() <= k) {
            const int next = computed_frames();
            frames_.push_back(grow_kinematic(params_, growth_, time_of(next), next));
        }
        return frames_[static_cast<std::size_t>(k)];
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
        } else if (growth_.change(time_of(from_frame), params_, next)) {
            frames_.resize(std::min(frames_.size(), static_cast<std::size_t>(from_frame)));
            first_changed = from_frame;
        }
        params_ = next;
        if (computed_frames() > frame_count()) {
            frames_.resize(static_cast<std::size_t>(frame_count()));
        }
        return first_changed;
    }

  private:
    static bool structure_differs(const Parameters& a, const Parameters& b) {
        if (a.seed != b.seed || a.animation.interval != b.animation.interval ||
            a.petal.count != b.petal.count || a.petal.shape != b.petal.shape ||
            a.centre.seeds != b.centre.seeds) {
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

    Parameters params_;
    FlowerGrowth growth_;
    // A deque: appending frames never moves those already computed, so a reference that
    // frame() returned stays valid until an update() drops that frame.
    std::deque<Flower> frames_;
};

}  // namespace anthesis
