// A garden simulated: several flowers (scene_types.hpp) growing among obstacles and over
// the ground, none passing through another (MODEL.md §13; the thesis, ch. 1: "neighbouring
// flowers must not intersect"; ch. 7: the GA avoids collisions "among the flower organs and
// the environments").
//
// Each flower grows in its own frame (its preset's coordinates) and stands in the scene
// by its Placement, with a delay. Each frame, the flowers are decided in a fixed order:
// flowers whose boxes (grown by a margin) overlap interact, and a greedy colouring of that
// graph in flower order gives rounds; a flower is decided against the flowers of earlier
// rounds at their new states and the others where they were. Flowers of one round do not
// interact, so they run in parallel, and the result is the same for any number of
// threads. Each flower's frame is computed by the rule Simulation uses (flower_frame):
// a scene of one flower at the identity placement with no delay gives Simulation's states,
// bit for bit, with the same pushes, relax() calls and updates.
//
// The user may push one control point of one flower and let a frame settle under it with
// time held (set_push(), relax()), as for a flower alone. SceneParams::history bounds how
// many frames are kept, as animation.history does for one flower: frame_history.hpp
// holds the frames and the rules for both.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/bud_nesting.hpp"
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
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace anthesis {

class SceneSimulation {
  public:
    explicit SceneSimulation(SceneParams params)
        : history_(prepared(std::move(params))), seconds_(parameters().flowers.size(), 0.0) {}

    const SceneParams& parameters() const { return history_.now().scene; }
    int frame_count() const { return parameters().frames; }
    double time_of(int frame) const { return frame * parameters().interval; }
    // Frames computed so far, in a row from the bud: one more than the latest frame
    // computed. Each of them is kept or, with a bounded history, recomputed when asked for.
    int computed_frames() const { return history_.computed(); }
    // Frames whose state is held: computed_frames(), or fewer with a history.
    int kept_frames() const { return history_.kept(); }
    bool is_kept(int k) const { return history_.is_kept(k); }
    // The bytes the kept frames hold (each frame's own size and its vectors' capacity).
    std::size_t history_bytes() const {
        std::size_t bytes = 0;
        for (const auto& [k, f] : history_.frames()) {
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
    const Parameters& flower_parameters(std::size_t i) const { return history_.now().runs[i]; }
    const FlowerGrowth& growth(std::size_t i) const { return history_.now().growth[i]; }

    // Scene frame k (clamped), computing any frames up to it that are not yet known, or
    // recomputing it from the nearest kept frame before it, with the parameters and the
    // push it was first computed with (see update()). The reference stays valid while
    // frames are added, until that frame is dropped (an update(), a relax() of an earlier
    // frame, or with a history once that many other frames were computed). If a flower's
    // physics diverges, computing stops there: error() says why and frame() returns the
    // last good frame.
    const SceneFrame& frame(int k) {
        return history_.frame(k, frame_count(), parameters().history,
                              [&](int next, const Setting& at, const ScenePush* push,
                                  const SceneFrame* previous, std::string& error) {
                                  return next == 0 ? start(at)
                                                   : step(at, *previous, next, push, error);
                              });
    }
    const std::string& error() const { return history_.error(); }

    // The user's push on one control point of one flower (the human intervention; the
    // target in that flower's own frame), as Simulation::set_push for a flower alone:
    // frames computed from now on feel it, until it is cleared. A push on a flower the
    // scene does not have, or on a kinematic one, pulls nothing.
    void set_push(const std::optional<ScenePush>& push) { history_.set_push(push); }
    const std::optional<ScenePush>& push() const { return history_.push(); }

    // Lets every physics flower of frame k settle for one frame's worth of steps with time
    // held (the pushed one under the push; the scene paused while a point is dragged);
    // frames after k are dropped, to be grown again from the new states, and frame k is
    // never dropped to keep the history's bound. The contacts between flowers are found
    // again; each flower's own collisions stay as its step found them (as for a flower
    // alone). Does nothing where every flower is kinematic.
    void relax(int k) {
        const Setting& now = history_.now();
        const SceneFrame& current = frame(k);
        SceneFrame settled = current;
        bool any = false;
        for (std::size_t i = 0; i < settled.flowers.size(); ++i) {
            const Parameters& p = now.runs[i];
            if (p.physics.enabled) {
                settled.flowers[i] = flower_relax(p, now.growth[i], current.flowers[i],
                                                  p.animation.interval, push_on(push(), i));
                any = true;
            }
        }
        if (any) {
            detect_all(now, settled);
            history_.settle(current.frame, std::move(settled));
        }
    }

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
    // dropped is recomputed with the parameters (and growth functions) and the push it
    // was first computed with (frame_history.hpp), so a bounded history gives the frames
    // an unbounded one does after any updates.
    int update(SceneParams next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        const Setting& now = history_.now();
        const SceneParams& was = now.scene;
        bool restart = next.flowers.size() != was.flowers.size() || next.interval != was.interval;
        for (std::size_t i = 0; !restart && i < next.flowers.size(); ++i) {
            restart = structure_differs(was.flowers[i].params, next.flowers[i].params) ||
                      next.flowers[i].delay != was.flowers[i].delay;
        }
        if (restart) {
            history_.restart(prepared(std::move(next)));
            history_.clear_error();
            seconds_.assign(parameters().flowers.size(), 0.0);
            return 0;
        }
        // The runs and growth functions from frame k, worked out beside the ones before it.
        Setting after{std::move(next), now.runs, now.growth};
        bool changed = after.scene.collision != was.collision || after.scene.margin != was.margin ||
                       !(after.scene.ground == was.ground) ||
                       after.scene.obstacles != was.obstacles;
        for (std::size_t i = 0; i < after.scene.flowers.size(); ++i) {
            Parameters run = run_params(after.scene, after.scene.flowers[i]);
            const int lf = local_frame(after.scene, after.scene.flowers[i], from_frame);
            changed =
                after.growth[i].change(lf * after.scene.interval, now.runs[i], run) || changed;
            changed = changed || !(after.scene.flowers[i] == was.flowers[i]);
            after.runs[i] = std::move(run);
        }
        const int first = changed ? from_frame : frame_count();
        if (changed) {
            history_.change_from(from_frame, std::move(after));
            history_.clear_error();
        } else {
            history_.now() = std::move(after);  // nothing any frame is computed from
        }
        if (computed_frames() > frame_count()) {
            history_.drop_from(frame_count());
        }
        history_.drop_beyond(parameters().history, from_frame);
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
        return environment_in(history_.now(), i, states, boxes);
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

    // The setting of `scene` from its start, with the flowers' parameters as they are.
    static Setting prepared(SceneParams scene) {
        Setting s{std::move(scene), {}, {}};
        for (const SceneFlower& f : s.scene.flowers) {
            s.runs.push_back(run_params(s.scene, f));
            s.growth.push_back(make_growth(s.runs.back()));
        }
        return s;
    }

    // The push on flower i, if `push` is on it.
    static const Push* push_on(const ScenePush* push, std::size_t i) {
        return push != nullptr && push->flower == i ? &push->push : nullptr;
    }
    static const Push* push_on(const std::optional<ScenePush>& push, std::size_t i) {
        return push_on(push ? &*push : nullptr, i);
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
                    env.add_patch(at.invert(world), static_cast<int>(j), p.index, p.outline);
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

    // Every flower's bud (its own frame 0), with collision detection where it is on against
    // the other buds, the obstacles and the ground, as a flower alone has it.
    static SceneFrame start(const Setting& s) {
        const std::size_t n = s.scene.flowers.size();
        SceneFrame f;
        for (std::size_t i = 0; i < n; ++i) {
            const Parameters& p = s.runs[i];
            f.flowers.push_back(p.physics.enabled ? physics_start(p, s.growth[i])
                                                  : grow_kinematic(p, s.growth[i], 0.0, 0));
        }
        // (Detection sets only a flower's flags, never the patches the others meet.)
        std::vector<const Flower*> states(n);
        std::vector<Box3> boxes(n);
        for (std::size_t i = 0; i < n; ++i) {
            states[i] = &f.flowers[i];
            boxes[i] = world_box(s, i, f.flowers[i]);
        }
        for (std::size_t i = 0; i < n; ++i) {
            const Parameters& p = s.runs[i];
            if (p.collision.enabled) {
                const Environment env = environment_in(s, i, states, &boxes);
                detect_collisions(p.collision, f.flowers[i], env.empty() ? nullptr : &env);
            }
        }
        detect_all(s, f);
        return f;
    }

    // Flower i at scene frame k from its state at k − 1, against `states`, under `push`
    // (nullptr: none): its own frame, behind the scene's by its delay; before its delay has
    // passed, its bud.
    static Flower flower_step(const Setting& s, std::size_t i, const Flower& previous, int k,
                              const Push* push, const std::vector<const Flower*>& states,
                              const std::vector<Box3>& boxes, std::string& error) {
        const Parameters& p = s.runs[i];
        const int lf = local_frame(s.scene, s.scene.flowers[i], k);
        const Environment env = environment_in(s, i, states, &boxes);
        return flower_frame(p, s.growth[i], lf, lf * p.animation.interval,
                            lf == 0 ? nullptr : &previous, push, error,
                            env.empty() ? nullptr : &env);
    }

    // Scene frame k from frame k − 1; where a flower diverges, sets `error` (naming the
    // first such flower in a scene of several).
    SceneFrame step(const Setting& s, const SceneFrame& prev, int k, const ScenePush* push,
                    std::string& error) {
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
        std::vector<std::string> diverged(n);   // each flower's, written by its own job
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
                next.flowers[i] = flower_step(s, i, prev.flowers[i], k, push_on(push, i), states,
                                              state_boxes, diverged[i]);
                seconds_[i] =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            });
            for (std::size_t i : members) {
                states[i] = &next.flowers[i];
                state_boxes[i] = world_box(s, i, next.flowers[i]);
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (!diverged[i].empty()) {
                // (a flower alone says it as Simulation does)
                error = divergence_message(k, time_of(k), n > 1 ? static_cast<int>(i) : -1);
                return next;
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
            count, parameters().threads > 0 ? static_cast<std::size_t>(parameters().threads) : hw);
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
                            patch_collision(world[i][a], world[j][b], hp,
                                            f.flowers[i].petals[a].outline,
                                            f.flowers[j].petals[b].outline)
                                .collide) {
                            f.contacts.push_back({static_cast<int>(i), static_cast<int>(a),
                                                  static_cast<int>(j), static_cast<int>(b)});
                        }
                    }
                }
                for (std::size_t o = 0; o < s.scene.obstacles.size(); ++o) {
                    if (patch_obstacle_collision(world[i][a], s.scene.obstacles[o], hp,
                                                 f.flowers[i].petals[a].outline)
                            .collide) {
                        f.contacts.push_back(
                            {static_cast<int>(i), static_cast<int>(a), -1, static_cast<int>(o)});
                    }
                }
                if (patch_ground_collision(world[i][a], s.scene.ground, hp,
                                           f.flowers[i].petals[a].outline)
                        .collide) {
                    f.contacts.push_back({static_cast<int>(i), static_cast<int>(a), -1, -1});
                }
            }
        }
    }

    FrameHistory<SceneFrame, Setting, ScenePush> history_;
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
            trees[i].emplace_back(patch_mesh(world[i].back(), steps, p.outline));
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
