// A garden simulated: several flowers (scene_types.hpp) growing among obstacles and over
// the ground, none passing through another (THESIS.md ch. 1: "neighbouring flowers must
// not intersect"; ch. 7: the GA avoids collisions "among the flower organs and the
// environments").
//
// Each flower grows in its own frame (its preset's coordinates) and stands in the scene
// by its Placement, with a delay. Each frame, the flowers are decided in a fixed order:
// flowers whose boxes (grown by a margin) overlap interact, and a greedy colouring of that
// graph in flower order gives rounds; a flower is decided against the flowers of earlier
// rounds at their new states and the others where they were. Flowers of one round do not
// interact, so they run in parallel, and the result is the same for any number of
// threads.
//
// SceneParams::history bounds how many frames are kept (0: all, the default), as
// animation.history does for one flower (simulation.hpp): beyond it, the kept frame
// farthest from the one just computed is dropped (never the bud, frame 0), and a dropped
// frame asked for again is recomputed from the nearest kept frame before it, with the
// parameters it was first computed with (an update() keeps those of the frames before
// it): the same state, bit for bit, as with every frame kept.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/collision.hpp"
#include "anthesis/collision_avoidance.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/frame_history.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_physics.hpp"
#include "anthesis/scene_types.hpp"
#include "anthesis/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace anthesis {

class SceneSimulation {
  public:
    explicit SceneSimulation(SceneParams params) {
        now_.scene = std::move(params);
        prepare();
    }

    const SceneParams& parameters() const { return now_.scene; }
    int frame_count() const { return now_.scene.frames; }
    double time_of(int frame) const { return frame * now_.scene.interval; }
    // Frames computed so far, in a row from the bud: one more than the latest frame
    // computed. Each of them is kept or, with a bounded history, recomputed when asked for.
    int computed_frames() const { return computed_; }
    // Frames whose state is held: computed_frames(), or fewer with a history.
    int kept_frames() const { return static_cast<int>(frames_.size()); }
    bool is_kept(int k) const { return frames_.count(k) != 0; }
    // The bytes the kept frames hold (each frame's own size and its vectors' capacity).
    std::size_t history_bytes() const {
        std::size_t bytes = 0;
        for (const auto& [k, f] : frames_) {
            bytes += sizeof(SceneFrame) + f.contacts.capacity() * sizeof(SceneContact) +
                     (f.flowers.capacity() - f.flowers.size()) * sizeof(Flower);
            for (const Flower& flower : f.flowers) {
                bytes += Simulation::frame_bytes(flower);
            }
        }
        return bytes;
    }
    // Each flower's parameters as the scene runs them (the scene's timeline and collision
    // switch applied).
    const Parameters& flower_parameters(std::size_t i) const { return now_.runs[i]; }
    const FlowerGrowth& growth(std::size_t i) const { return now_.growth[i]; }

    // Scene frame k (clamped), computing any frames up to it that are not yet known, or
    // recomputing it from the nearest kept frame before it, with the parameters it was
    // first computed with (see update()). The reference stays valid while frames are
    // added, until that frame is dropped (an update(), or with a history once that many
    // other frames were computed).
    const SceneFrame& frame(int k) {
        k = frame_to_show(k, frame_count(), !error_.empty(), computed_);
        if (const auto it = frames_.find(k); it != frames_.end()) {
            return it->second;
        }
        for (int next = first_missing(frames_, k); next <= k; ++next) {
            const Setting& at = setting_of(next);
            SceneFrame f = next == 0 ? start(at) : step(at, frames_.at(next - 1), next);
            // (The bud, frame 0, is always kept: there is then a last good frame to show. A
            // frame computed again is as it was the first time: it never diverges anew.)
            for (std::size_t i = 0; next > 0 && i < f.flowers.size(); ++i) {
                if (!Simulation::bounded(f.flowers[i])) {
                    // (appended piece by piece: GCC 12 warns falsely on "…" + to_string)
                    error_ = "flower ";
                    error_ += std::to_string(i);
                    error_ += " diverged at frame ";
                    error_ += std::to_string(next);
                    error_ += ": use the implicit integrator, more substeps or softer springs";
                }
            }
            if (!error_.empty()) {
                break;
            }
            frames_.insert_or_assign(next, std::move(f));
            computed_ = std::max(computed_, next + 1);
            drop_beyond_history(next);
        }
        return frames_.at(std::min(k, computed_ - 1));
    }
    const std::string& error() const { return error_; }

    // CPU seconds each flower took in the last frame computed (or computed again: the
    // app's read-out of how the cost divides across flowers); not part of the state.
    const std::vector<double>& flower_seconds() const { return seconds_; }

    // New scene parameters from frame k: a change of flowers' growth rates and final
    // values, or of the physics, collision settings, obstacles, placements or the margin
    // of the flowers' boxes (which flowers decide against which), re-computes
    // from frame k; a change of structure (flower count, a flower's bud or counts, the
    // timeline) from frame 0. The frame count only trims or extends, the history only
    // bounds. Returns the first frame that changed.
    // The frames before k stay as they were computed: with a bounded history, one of them
    // dropped is recomputed with the parameters (and growth functions) it was first
    // computed with, kept for as long as such a frame may be asked for, so a bounded
    // history gives the frames an unbounded one does after any updates.
    int update(SceneParams next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        const SceneParams& was = now_.scene;
        bool restart = next.flowers.size() != was.flowers.size() || next.interval != was.interval;
        for (std::size_t i = 0; !restart && i < next.flowers.size(); ++i) {
            restart =
                Simulation::structure_differs(was.flowers[i].params, next.flowers[i].params) ||
                next.flowers[i].delay != was.flowers[i].delay;
        }
        if (restart) {
            now_.scene = std::move(next);
            prepare();
            return 0;
        }
        // The runs and growth functions from frame k, worked out beside the ones before it.
        Setting after{std::move(next), now_.runs, now_.growth};
        bool changed = after.scene.collision != was.collision || after.scene.margin != was.margin ||
                       !(after.scene.ground == was.ground) ||
                       after.scene.obstacles != was.obstacles;
        for (std::size_t i = 0; i < after.scene.flowers.size(); ++i) {
            Parameters run = run_params(after.scene, after.scene.flowers[i]);
            const int lf = local_frame(after.scene, after.scene.flowers[i], from_frame);
            changed =
                after.growth[i].change(lf * after.scene.interval, now_.runs[i], run) || changed;
            changed = changed || !(after.scene.flowers[i] == was.flowers[i]);
            after.runs[i] = std::move(run);
        }
        const int first = changed ? from_frame : frame_count();
        if (changed) {
            drop_from(from_frame);
            // Frames from the last change (or the bud) up to here were computed with the
            // setting as it was: kept for them (frame 0 alone is never recomputed).
            const int since = past_.empty() ? 0 : past_.rbegin()->first;
            if (computed_ > std::max(since, 1)) {
                past_.emplace(computed_, std::move(now_));
            }
            error_.clear();
        }
        now_ = std::move(after);
        if (computed_ > frame_count()) {
            drop_from(frame_count());
        }
        drop_beyond_history(from_frame);
        return first;
    }

    // The environment of flower i: the other flowers' petals that may meet it (from `now`
    // for flowers already decided, else `before`), the obstacles and the ground, in its
    // own frame.
    // `boxes`, if given, are world_box() of each of `states`: flowers whose box misses this
    // one's are passed over whole, so a large garden does not place every petal of every
    // flower for every flower.
    Environment environment(std::size_t i, const std::vector<const Flower*>& states,
                            const std::vector<Box3>* boxes = nullptr) const {
        return environment_in(now_, i, states, boxes);
    }

  private:
    // What the frames are computed with: the scene, each flower's parameters as the scene
    // runs them, and each flower's growth functions.
    struct Setting {
        SceneParams scene;
        std::vector<Parameters> runs;
        std::vector<FlowerGrowth> growth;
    };

    static Parameters run_params(const SceneParams& scene, const SceneFlower& f) {
        Parameters p = f.params;
        p.animation.frames = scene.frames;
        p.animation.interval = scene.interval;
        p.collision.enabled = p.collision.enabled || scene.collision;
        return p;
    }

    // Everything computed from the scene's start, with the flowers' parameters as they are.
    void prepare() {
        frames_.clear();
        past_.clear();
        computed_ = 0;
        error_.clear();
        now_.runs.clear();
        now_.growth.clear();
        for (const SceneFlower& f : now_.scene.flowers) {
            now_.runs.push_back(run_params(now_.scene, f));
            now_.growth.emplace_back(now_.runs.back());
        }
        seconds_.assign(now_.scene.flowers.size(), 0.0);
    }

    // The setting frame k was (or is to be) computed with.
    const Setting& setting_of(int k) const {
        const auto it = past_.upper_bound(k);
        return it == past_.end() ? now_ : it->second;
    }

    // Forgets frames k and on (kept or not): they are computed anew, with the setting as
    // it is now.
    void drop_from(int k) {
        frames_.erase(frames_.lower_bound(k), frames_.end());
        computed_ = std::min(computed_, k);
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

    // With a history, drops the kept frames farthest from frame `near` until no more are
    // kept than it allows: never the bud or `near` itself.
    void drop_beyond_history(int near) {
        drop_farthest(frames_, now_.scene.history, near, [](int) { return false; });
    }

    // The environment of flower i in setting s (environment(), above).
    static Environment environment_in(const Setting& s, std::size_t i,
                                      const std::vector<const Flower*>& states,
                                      const std::vector<Box3>* boxes) {
        Environment env;
        const Placement& at = s.scene.flowers[i].placement;
        Box3 mine = boxes != nullptr ? (*boxes)[i] : world_box(s, i, *states[i]);
        for (std::size_t j = 0; j < states.size(); ++j) {
            if (j == i || (boxes != nullptr && !(*boxes)[j].intersects(mine))) {
                continue;
            }
            const Placement& other = s.scene.flowers[j].placement;
            for (const PetalState& p : states[j]->petals) {
                const BezierPatch world = other.apply(p.patch);
                if (world.bounds().intersects(mine)) {
                    env.add_patch(at.invert(world), static_cast<int>(j), p.index);
                }
            }
        }
        for (const Obstacle& o : s.scene.obstacles) {
            env.obstacles.push_back(at.invert(o));
        }
        env.ground.enabled = s.scene.ground.enabled;
        env.ground.height = (s.scene.ground.height - at.offset.z()) / at.scale;
        return env;
    }

    static Box3 world_box(const Setting& s, std::size_t i, const Flower& f) {
        const Placement& at = s.scene.flowers[i].placement;
        Box3 box;
        for (const PetalState& p : f.petals) {
            box.extend(at.apply(p.patch).bounds());
        }
        if (!box.isEmpty()) {
            box.min().array() -= s.scene.margin;
            box.max().array() += s.scene.margin;
        }
        return box;
    }

    static Flower flower_start(const Setting& s, std::size_t i) {
        const Parameters& p = s.runs[i];
        return p.physics.enabled ? physics_start(p, s.growth[i])
                                 : grow_kinematic(p, s.growth[i], 0.0, 0);
    }

    static SceneFrame start(const Setting& s) {
        SceneFrame f;
        for (std::size_t i = 0; i < s.scene.flowers.size(); ++i) {
            f.flowers.push_back(flower_start(s, i));
        }
        detect_all(s, f);
        return f;
    }

    // Flower i at scene frame k from its state at k − 1, against `states`.
    static Flower flower_step(const Setting& s, std::size_t i, const Flower& previous, int k,
                              const std::vector<const Flower*>& states,
                              const std::vector<Box3>& boxes) {
        const Parameters& p = s.runs[i];
        const FlowerGrowth& g = s.growth[i];
        const int lf = local_frame(s.scene, s.scene.flowers[i], k);
        const Environment env = environment_in(s, i, states, &boxes);
        const Environment* e = env.empty() ? nullptr : &env;
        Flower f;
        if (lf == 0) {
            f = flower_start(s, i);
            f.frame = 0;
        } else if (!p.physics.enabled) {
            f = grow_kinematic(p, g, lf * p.animation.interval, lf);
        } else if (p.collision.enabled && p.collision.response != CollisionResponse::Detect) {
            return physics_frame_avoiding(p, g, previous, lf * p.animation.interval, lf, nullptr,
                                          e);
        } else {
            f = physics_frame(p, g, previous, lf * p.animation.interval, lf);
        }
        if (p.collision.enabled) {
            detect_collisions(p.collision, f, e);
        }
        return f;
    }

    SceneFrame step(const Setting& s, const SceneFrame& prev, int k) {
        const std::size_t n = s.scene.flowers.size();
        SceneFrame next;
        next.frame = k;
        next.time = time_of(k);
        next.flowers.resize(n);
        // Rounds: a greedy colouring, in flower order, of which flowers may interact.
        std::vector<Box3> boxes;
        for (std::size_t i = 0; i < n; ++i) {
            boxes.push_back(world_box(s, i, prev.flowers[i]));
        }
        std::vector<int> round(n, 0);
        int rounds = n > 0 ? 1 : 0;
        for (std::size_t i = 0; i < n; ++i) {
            std::vector<bool> taken(n + 1, false);
            for (std::size_t j = 0; j < i; ++j) {
                if (boxes[i].intersects(boxes[j])) {
                    taken[static_cast<std::size_t>(round[j])] = true;
                }
            }
            while (taken[static_cast<std::size_t>(round[i])]) {
                ++round[i];
            }
            rounds = std::max(rounds, round[i] + 1);
        }
        std::vector<const Flower*> states(n);
        for (std::size_t i = 0; i < n; ++i) {
            states[i] = &prev.flowers[i];
        }
        seconds_.assign(n, 0.0);
        std::vector<Box3> state_boxes = boxes;  // world_box() of each of `states`
        for (int r = 0; r < rounds; ++r) {
            std::vector<std::size_t> members;
            for (std::size_t i = 0; i < n; ++i) {
                if (round[i] == r) {
                    members.push_back(i);
                }
            }
            run_parallel(members.size(), [&](std::size_t m) {
                const std::size_t i = members[m];
                const auto t0 = std::chrono::steady_clock::now();
                // Each flower keeps its own frame and time (behind the scene's by its delay).
                next.flowers[i] = flower_step(s, i, prev.flowers[i], k, states, state_boxes);
                seconds_[i] =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            });
            for (std::size_t i : members) {
                states[i] = &next.flowers[i];
                state_boxes[i] = world_box(s, i, next.flowers[i]);
            }
        }
        detect_all(s, next);
        return next;
    }

    // Runs job(0..count−1) on up to `threads` workers; each job writes only its own slot.
    template <typename Job>
    void run_parallel(std::size_t count, const Job& job) const {
        const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
        const std::size_t workers = std::min<std::size_t>(
            count, now_.scene.threads > 0 ? static_cast<std::size_t>(now_.scene.threads) : hw);
        if (workers <= 1) {
            for (std::size_t m = 0; m < count; ++m) {
                job(m);
            }
            return;
        }
        std::atomic<std::size_t> next{0};
        std::vector<std::thread> pool;
        for (std::size_t w = 0; w < workers; ++w) {
            pool.emplace_back([&] {
                for (std::size_t m = next++; m < count; m = next++) {
                    job(m);
                }
            });
        }
        for (std::thread& t : pool) {
            t.join();
        }
    }

    // The contacts between flowers and with obstacles and the ground (the hierarchy, in
    // scene coordinates), when collision detection is on.
    static void detect_all(const Setting& s, SceneFrame& f) {
        f.contacts.clear();
        if (!s.scene.collision) {
            bool any = false;
            for (const Parameters& p : s.runs) {
                any = any || p.collision.enabled;
            }
            if (!any) {
                return;
            }
        }
        const std::size_t n = f.flowers.size();
        std::vector<std::vector<BezierPatch>> world(n);
        std::vector<std::vector<Box3>> bounds(n);
        std::vector<Box3> flower_box(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (const PetalState& p : f.flowers[i].petals) {
                world[i].push_back(s.scene.flowers[i].placement.apply(p.patch));
                bounds[i].push_back(world[i].back().bounds());
                flower_box[i].extend(bounds[i].back());
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            HierarchyParams hp{s.runs[i].collision.depth, s.runs[i].collision.leaf_steps, 0.0};
            hp.penetration = false;  // which petals meet, not how deep
            for (std::size_t a = 0; a < world[i].size(); ++a) {
                const Box3& box = bounds[i][a];
                for (std::size_t j = i + 1; j < n; ++j) {
                    if (!flower_box[j].intersects(box)) {
                        continue;
                    }
                    for (std::size_t b = 0; b < world[j].size(); ++b) {
                        if (box.intersects(bounds[j][b]) &&
                            patch_collision(world[i][a], world[j][b], hp).collide) {
                            f.contacts.push_back({static_cast<int>(i), static_cast<int>(a),
                                                  static_cast<int>(j), static_cast<int>(b)});
                        }
                    }
                }
                for (std::size_t o = 0; o < s.scene.obstacles.size(); ++o) {
                    if (patch_obstacle_collision(world[i][a], s.scene.obstacles[o], hp).collide) {
                        f.contacts.push_back(
                            {static_cast<int>(i), static_cast<int>(a), -1, static_cast<int>(o)});
                    }
                }
                if (patch_ground_collision(world[i][a], s.scene.ground, hp).collide) {
                    f.contacts.push_back({static_cast<int>(i), static_cast<int>(a), -1, -1});
                }
            }
        }
    }

    Setting now_;  // the setting as it is: frames from past_'s last key on are computed with it
    // By the frame where each stopped: the setting frames before it (from the key before)
    // were computed with. Only frames computed so far: no key beyond computed_.
    std::map<int, Setting> past_;
    // By frame: adding or dropping frames never moves the others, so a reference that
    // frame() returned stays valid until that frame is dropped.
    std::map<int, SceneFrame> frames_;
    int computed_ = 0;  // frames 0 .. computed_ - 1 have been computed
    std::string error_;
    std::vector<double> seconds_;
};

// The exact checker on a scene frame, at `steps` per side: every pair of petals of
// different flowers that intersect, and every petal entering an obstacle or the ground.
inline std::vector<SceneContact> exact_scene_contacts(const SceneParams& scene, const SceneFrame& f,
                                                      int steps = 32) {
    std::vector<SceneContact> out;
    const std::size_t n = f.flowers.size();
    std::vector<std::vector<BezierPatch>> world(n);
    std::vector<std::vector<TriangleTree>> trees(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (const PetalState& p : f.flowers[i].petals) {
            world[i].push_back(scene.flowers[i].placement.apply(p.patch));
            trees[i].emplace_back(patch_mesh(world[i].back(), steps));
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t a = 0; a < world[i].size(); ++a) {
            const Box3 box = world[i][a].bounds();
            for (std::size_t j = i + 1; j < n; ++j) {
                for (std::size_t b = 0; b < world[j].size(); ++b) {
                    if (box.intersects(world[j][b].bounds()) &&
                        trees[i][a].intersects(trees[j][b])) {
                        out.push_back({static_cast<int>(i), static_cast<int>(a),
                                       static_cast<int>(j), static_cast<int>(b)});
                    }
                }
            }
            for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
                if (box.intersects(scene.obstacles[o].bounds()) &&
                    mesh_meets_obstacle(trees[i][a].mesh(), scene.obstacles[o])) {
                    out.push_back(
                        {static_cast<int>(i), static_cast<int>(a), -1, static_cast<int>(o)});
                }
            }
            const auto& v = trees[i][a].mesh().vertices;
            if (scene.ground.enabled && !v.empty() &&
                min_z(v.data(), static_cast<int>(v.size())) <= scene.ground.height) {
                out.push_back({static_cast<int>(i), static_cast<int>(a), -1, -1});
            }
        }
    }
    return out;
}

}  // namespace anthesis
