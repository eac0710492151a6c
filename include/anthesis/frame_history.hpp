// The frame history of a simulation (one flower, simulation.hpp, or a scene,
// scene_simulation.hpp): the state of every frame computed so far, so the timeline scrubs
// both ways without recomputing, and the rules for keeping it bounded and for changing
// what the frames are computed with part way through.
//
// Frames are computed in a row from the bud (frame 0): frame k from frame k − 1. A
// setting (what the frames are computed with: the parameters and the growth functions)
// changed from frame k drops frames k and on; the frames before k stay as they were, and
// the setting they were computed with is kept for them, so that one of them, dropped and
// asked for again, is computed again the same. The user's push on a control point is
// recorded per frame for the same reason.
//
// With a bound (animation.history, SceneParams::history; 0: none), the kept frame
// farthest from the one just computed is dropped (never the bud, frame 0, nor a frame
// settled with time held: no step from the frame before it gives it again), and a dropped
// frame asked for again is recomputed from the nearest kept frame before it, with the
// setting and the push it was first computed with: the same state, bit for bit, as with
// every frame kept (the computation is deterministic; the GA's random numbers come from
// the seed and the frame).
#pragma once

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace anthesis {

// Drops the kept frames farthest from frame `near` until no more than `bound` are kept (0:
// no bound), never the bud (frame 0), `near` itself or a frame `pinned` holds.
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

// Frame k clamped to the frames there are, and after an error to those computed.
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

// Frame: a frame's state (a Flower, a SceneFrame). Setting: what frames are computed with.
// Push: the user's push, as a frame is computed with it.
template <typename Frame, typename Setting, typename Push>
class FrameHistory {
  public:
    explicit FrameHistory(Setting now) : now_(std::move(now)) {}

    // The setting as it is: new frames are computed with it.
    const Setting& now() const { return now_; }
    // To change the setting in place where no frame computed so far changes with it (a
    // value the computation does not read); else change_from() or restart().
    Setting& now() { return now_; }
    // The setting frame k was (or is to be) computed with.
    const Setting& setting_of(int k) const {
        const auto it = past_.upper_bound(k);
        return it == past_.end() ? now_ : it->second;
    }

    // Frames computed so far, in a row from the bud: one more than the latest computed.
    int computed() const { return computed_; }
    // Frames whose state is held: computed(), or fewer with a bound.
    int kept() const { return static_cast<int>(frames_.size()); }
    bool is_kept(int k) const { return frames_.count(k) != 0; }
    // The kept frames, by frame.
    const std::map<int, Frame>& frames() const { return frames_; }

    // Why frames stopped being computed; empty while all is well.
    const std::string& error() const { return error_; }
    void clear_error() { error_.clear(); }

    // The push frames computed from now on feel, until it is cleared.
    void set_push(const std::optional<Push>& push) { push_ = push; }
    const std::optional<Push>& push() const { return push_; }

    // Frame k (clamped to the `count` frames there are), computing any frames up to it that
    // are not yet known, or recomputing it from the nearest kept frame before it; then no
    // more than `bound` frames are kept. `step(k, setting, push, previous, error)` computes
    // frame k with the setting and the push (nullptr: none) it is computed with, from
    // `previous` (nullptr for the bud); where it sets `error`, computing stops there and
    // frame() returns the last good frame (the bud is never stepped, so there is one).
    // The reference stays valid while frames are added, until that frame is dropped.
    template <typename Step>
    const Frame& frame(int k, int count, int bound, Step&& step) {
        k = frame_to_show(k, count, !error_.empty(), computed_);
        if (const auto it = frames_.find(k); it != frames_.end()) {
            return it->second;
        }
        for (int next = first_missing(frames_, k); next <= k; ++next) {
            const Push* push = push_of(next);
            const Frame* previous = next == 0 ? nullptr : &frames_.at(next - 1);
            Frame f = step(next, setting_of(next), push, previous, error_);
            if (!error_.empty()) {
                // (A frame computed again is as it was the first time: only a new one fails.)
                drop_from(next);
                break;
            }
            frames_.insert_or_assign(next, std::move(f));
            computed_ = std::max(computed_, next + 1);
            drop_beyond(bound, next);
        }
        return frames_.at(std::min(k, computed_ - 1));
    }

    // Frame k (kept) replaced by `settled`, a state no step from frame k − 1 gives (time
    // held under a push): the frames after it are dropped, to be computed again from it,
    // and it is never dropped to keep a bound (until frame k itself is changed).
    void settle(int k, Frame settled) {
        frames_.at(k) = std::move(settled);
        drop_from(k + 1);
        settled_.insert(k);
    }

    // A new setting from frame k: frames k and on are dropped, to be computed with it; the
    // frames computed before them keep the setting as it was (and their pushes), for as
    // long as such a frame may be asked for again (one copy per change at a new frame;
    // frame 0 alone is never recomputed). Returns the first frame dropped, min(k,
    // computed()).
    int change_from(int k, Setting next) {
        const int first = std::min(k, computed_);
        drop_from(first, k);
        const int since = past_.empty() ? 0 : past_.rbegin()->first;
        if (first > std::max(since, 1)) {
            past_.emplace(first, std::move(now_));
        }
        now_ = std::move(next);
        return first;
    }

    // A new setting from the bud: every frame, setting and recorded push forgotten (the
    // push as it is stays). The error stays for the caller to clear.
    void restart(Setting next) {
        frames_.clear();
        past_.clear();
        pushes_.clear();
        settled_.clear();
        computed_ = 0;
        recorded_ = 0;
        now_ = std::move(next);
    }

    // Forgets frames k and on (kept or not): they are computed anew with the setting as it
    // is now, with the pushes they were computed with before frame pushes_from (no earlier
    // than k), and from there the push of the moment.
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

    // Drops the kept frames farthest from frame `near` until no more than `bound` are kept
    // (0: no bound): never the bud, `near` itself or a settled frame.
    void drop_beyond(int bound, int near) {
        drop_farthest(frames_, bound, near, [&](int frame) { return settled_.count(frame) != 0; });
    }

  private:
    // The push frame k is computed with: the one it was first computed with, or for a new
    // frame the push of the moment, recorded for it.
    const Push* push_of(int k) {
        if (k < recorded_) {
            const auto p = pushes_.find(k);
            return p != pushes_.end() ? &p->second : nullptr;
        }
        recorded_ = k + 1;
        return push_ ? &pushes_.insert_or_assign(k, *push_).first->second : nullptr;
    }

    Setting now_;
    // The settings earlier frames were computed with, by the frame each ended before (a
    // change from then on); frames from the last key on are computed with now_. Only
    // frames computed so far: no key beyond computed_.
    std::map<int, Setting> past_;
    // By frame: adding or dropping frames never moves the others, so a reference that
    // frame() returned stays valid until that frame is dropped.
    std::map<int, Frame> frames_;
    int computed_ = 0;            // frames 0 .. computed_ - 1 have been computed
    int recorded_ = 0;            // frames 0 .. recorded_ - 1 are computed with the pushes recorded
    std::map<int, Push> pushes_;  // the push each frame was computed with, where there was one
    std::set<int> settled_;       // frames settle() replaced
    std::optional<Push> push_;    // the push of the moment
    std::string error_;
};

}  // namespace anthesis
