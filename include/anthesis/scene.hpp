// A garden: several flowers and obstacles, none passing through another (THESIS.md ch. 1:
// "neighbouring flowers must not intersect"; ch. 7: the GA avoids collisions "among the
// flower organs and the environments").
//
// Each flower grows in its own frame (its preset's coordinates) and stands in the scene
// by a Placement (offset, turn about +z, uniform scale) with a delay. Each frame, the
// flowers are decided in a fixed order: flowers whose boxes (grown by a margin) overlap
// interact, and a greedy colouring of that graph in flower order gives rounds; a flower
// is decided against the flowers of earlier rounds at their new states and the others
// where they were. Flowers of one round do not interact, so they run in parallel, and the
// result is the same for any number of threads.
#pragma once

#include "anthesis/collision_avoidance.hpp"
#include "anthesis/simulation.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace anthesis {

inline bool channels_equal(const Parameters& a, const Parameters& b) {
    for (std::size_t c = 0; c < a.petal.growth.channels.size(); ++c) {
        const ChannelParams &x = a.petal.growth.channels[c], &y = b.petal.growth.channels[c];
        if (x.initial != y.initial || x.final_value != y.final_value || x.rate != y.rate) {
            return false;
        }
    }
    return true;
}

struct SceneFlower {
    Parameters params;               // its preset, with its variation applied (its seed among them)
    std::string preset = "default";  // where the parameters came from (a name or a path)
    Placement placement;             // where it stands
    double delay = 0.0;  // s: it starts growing this much after the scene (rounded to frames)

    bool operator==(const SceneFlower& o) const {
        return params.seed == o.params.seed && preset == o.preset && placement == o.placement &&
               delay == o.delay && !Simulation::structure_differs(params, o.params) &&
               channels_equal(params, o.params) && params.physics == o.params.physics &&
               params.collision == o.params.collision;
    }
};

struct SceneParams {
    std::string description;  // what the scene shows (its file's "description")
    int frames = 240;
    double interval = 0.05;  // s between frames
    bool collision = false;  // collision detection (and, with physics, avoidance) for all
    Ground ground;           // the ground plane, world z
    std::vector<SceneFlower> flowers;
    std::vector<Obstacle> obstacles;
    int threads = 0;  // worker threads; 0: every core
    // How far (cm) a flower's box is grown before testing which flowers interact: more
    // than any petal moves in one frame.
    double margin = 0.5;
};

// One petal of one flower meeting another flower's petal, or an obstacle
// (other_flower −1, other = obstacle index), or the ground (other_flower −1, other −1).
struct SceneContact {
    int flower = 0, petal = 0;
    int other_flower = -1, other = -1;
    bool operator==(const SceneContact&) const = default;
};

struct SceneFrame {
    int frame = 0;
    double time = 0.0;
    std::vector<Flower> flowers;         // each in its own frame
    std::vector<SceneContact> contacts;  // what the hierarchy found between flowers and obstacles
};

// Which frame of a flower's own timeline scene frame k is (0 until its delay has passed).
inline int local_frame(const SceneParams& scene, const SceneFlower& f, int k) {
    const int delay = static_cast<int>(std::lround(f.delay / scene.interval));
    return std::max(0, k - delay);
}

// A flower's state in the scene's coordinates: patches, seeds (and their radii), gravity.
inline Flower to_world(const Flower& local, const Placement& at) {
    Flower w = local;
    for (PetalState& p : w.petals) {
        p.patch = at.apply(p.patch);
        for (Vec3& v : p.velocity) {
            v = at.scale * (at.rotation() * v);
        }
    }
    for (Seed& s : w.seeds) {
        s.position = at.apply(s.position);
        s.radius *= at.scale;
    }
    return w;
}

// Every flower of a frame in scene coordinates as one flower: petals and seeds of flower 0
// first, then flower 1's, … (what renderers and exporters draw and write).
inline Flower merged(const SceneParams& scene, const SceneFrame& frame) {
    Flower all;
    all.frame = frame.frame;
    all.time = frame.time;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        const Flower w = to_world(frame.flowers[i], scene.flowers[i].placement);
        const int base = static_cast<int>(all.petals.size());
        for (const PetalState& p : w.petals) {
            all.petals.push_back(p);
            all.petals.back().index = base + p.index;
        }
        all.seeds.insert(all.seeds.end(), w.seeds.begin(), w.seeds.end());
        all.physics = all.physics || w.physics;
        for (const auto& [a, b] : w.collisions) {
            all.collisions.emplace_back(base + a, base + b);
        }
    }
    return all;
}

// ---- gardens: placements generated from a seed ----------------------------------------------

enum class GardenLayout { Grid, Random, Phyllotaxis };

struct GardenParams {
    GardenLayout layout = GardenLayout::Grid;
    int count = 9;                      // flowers
    double spacing = 7.0;               // cm between neighbours (grid, phyllotaxis), or the least
                                        // distance between two flowers (random)
    double width = 30.0, depth = 30.0;  // random: the area, centred on the origin, cm
    double scale_min = 1.0, scale_max = 1.0;  // each flower's scale, drawn uniformly
    double delay_max = 0.0;                   // each flower's delay, drawn from [0, delay_max] s
    double dome = 0.0;  // phyllotaxis: the head's height at its centre over its rim, cm
    bool turn = true;   // each flower turned about +z at random
    std::uint64_t seed = 1;
};

// The flowers of a garden, each a copy of `flower` with its own placement, scale, delay
// and seed. Random placement throws darts (at most 1000 per flower) and returns fewer
// flowers when the area is full; the caller reports it.
inline std::vector<SceneFlower> garden(const GardenParams& g, const SceneFlower& flower) {
    std::mt19937_64 rng(g.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<SceneFlower> out;
    auto add = [&](const Vec3& at, double yaw) {
        SceneFlower f = flower;
        f.placement.offset = at;
        f.placement.yaw_deg = g.turn ? yaw : 0.0;
        f.placement.scale = g.scale_min + (g.scale_max - g.scale_min) * unit(rng);
        f.delay = g.delay_max * unit(rng);
        f.params.seed = flower.params.seed + 7919 * (out.size() + 1);
        out.push_back(std::move(f));
    };
    if (g.layout == GardenLayout::Grid) {
        const int columns = std::max(1, static_cast<int>(std::ceil(std::sqrt(g.count))));
        const int rows = (g.count + columns - 1) / columns;
        for (int k = 0; k < g.count; ++k) {
            const int r = k / columns, c = k % columns;
            add(Vec3((c - 0.5 * (columns - 1)) * g.spacing, (r - 0.5 * (rows - 1)) * g.spacing, 0),
                360.0 * unit(rng));
        }
    } else if (g.layout == GardenLayout::Random) {
        for (int k = 0; k < g.count; ++k) {
            for (int tries = 0; tries < 1000; ++tries) {
                const Vec3 at((unit(rng) - 0.5) * g.width, (unit(rng) - 0.5) * g.depth, 0);
                bool clear = true;
                for (const SceneFlower& f : out) {
                    clear = clear && (f.placement.offset - at).norm() >= g.spacing;
                }
                if (clear) {
                    add(at, 360.0 * unit(rng));
                    break;
                }
            }
        }
    } else {
        // Vogel's spiral (THESIS.md ch. 3) with the flowers as its florets: r = c·√k,
        // θ = k·137.5°; on a dome, the centre stands higher.
        const double rim = g.spacing * std::sqrt(std::max(1, g.count));
        for (int k = 0; k < g.count; ++k) {
            const double r = g.spacing * std::sqrt(k + 0.5);
            const double theta = deg_to_rad(golden_angle_deg()) * k;
            const double z = g.dome * (1.0 - (r * r) / (rim * rim));
            add(Vec3(r * std::cos(theta), r * std::sin(theta), z), golden_angle_deg() * k);
        }
    }
    return out;
}

// ---- the simulation -------------------------------------------------------------------------

class SceneSimulation {
  public:
    explicit SceneSimulation(SceneParams params) : params_(std::move(params)) { prepare(); }

    const SceneParams& parameters() const { return params_; }
    int frame_count() const { return params_.frames; }
    double time_of(int frame) const { return frame * params_.interval; }
    int computed_frames() const { return static_cast<int>(frames_.size()); }
    // Each flower's parameters as the scene runs them (the scene's timeline and collision
    // switch applied).
    const Parameters& flower_parameters(std::size_t i) const { return runs_[i]; }
    const FlowerGrowth& growth(std::size_t i) const { return growth_[i]; }

    // Scene frame k (clamped), computing any frames up to it; see Simulation::frame.
    const SceneFrame& frame(int k) {
        k = std::clamp(k, 0, frame_count() - 1);
        while (computed_frames() <= k && error_.empty()) {
            const int next = computed_frames();
            SceneFrame f = next == 0 ? start() : step(frames_.back(), next);
            // (The bud, frame 0, is always kept: there is then a last good frame to show.)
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
            frames_.push_back(std::move(f));
        }
        return frames_[static_cast<std::size_t>(std::min(k, computed_frames() - 1))];
    }
    const std::string& error() const { return error_; }

    // CPU seconds each flower took in the last frame computed (the app's read-out of how
    // the cost divides across flowers); not part of the state.
    const std::vector<double>& flower_seconds() const { return seconds_; }

    // New scene parameters from frame k: a change of flowers' growth rates and final
    // values, or of the physics, collision settings, obstacles or placements, re-computes
    // from frame k; a change of structure (flower count, a flower's bud or counts, the
    // timeline) from frame 0. Returns the first frame that changed.
    int update(SceneParams next, int from_frame) {
        from_frame = std::clamp(from_frame, 0, std::max(0, frame_count() - 1));
        bool restart =
            next.flowers.size() != params_.flowers.size() || next.interval != params_.interval;
        for (std::size_t i = 0; !restart && i < next.flowers.size(); ++i) {
            restart =
                Simulation::structure_differs(params_.flowers[i].params, next.flowers[i].params) ||
                next.flowers[i].delay != params_.flowers[i].delay;
        }
        int first = frame_count();
        if (restart) {
            first = 0;
        } else {
            bool changed = next.collision != params_.collision ||
                           !(next.ground == params_.ground) || next.obstacles != params_.obstacles;
            for (std::size_t i = 0; i < next.flowers.size(); ++i) {
                Parameters run = run_params(next, next.flowers[i]);
                const int lf = local_frame(next, next.flowers[i], from_frame);
                changed = growth_[i].change(lf * next.interval, runs_[i], run) || changed;
                changed = changed || !(next.flowers[i] == params_.flowers[i]);
                runs_[i] = run;
            }
            if (changed) {
                first = from_frame;
            }
        }
        params_ = std::move(next);
        if (restart) {
            prepare();
        } else if (first < frame_count()) {
            frames_.resize(std::min(frames_.size(), static_cast<std::size_t>(first)));
            error_.clear();
        }
        if (computed_frames() > frame_count()) {
            frames_.resize(static_cast<std::size_t>(frame_count()));
        }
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
        Environment env;
        const Placement& at = params_.flowers[i].placement;
        Box3 mine = boxes != nullptr ? (*boxes)[i] : world_box(i, *states[i]);
        for (std::size_t j = 0; j < states.size(); ++j) {
            if (j == i || (boxes != nullptr && !(*boxes)[j].intersects(mine))) {
                continue;
            }
            const Placement& other = params_.flowers[j].placement;
            for (const PetalState& p : states[j]->petals) {
                const BezierPatch world = other.apply(p.patch);
                if (world.bounds().intersects(mine)) {
                    env.add_patch(at.invert(world), static_cast<int>(j), p.index);
                }
            }
        }
        for (const Obstacle& o : params_.obstacles) {
            env.obstacles.push_back(at.invert(o));
        }
        env.ground.enabled = params_.ground.enabled;
        env.ground.height = (params_.ground.height - at.offset.z()) / at.scale;
        return env;
    }

  private:
    static Parameters run_params(const SceneParams& scene, const SceneFlower& f) {
        Parameters p = f.params;
        p.animation.frames = scene.frames;
        p.animation.interval = scene.interval;
        p.collision.enabled = p.collision.enabled || scene.collision;
        return p;
    }

    void prepare() {
        frames_.clear();
        error_.clear();
        runs_.clear();
        growth_.clear();
        for (const SceneFlower& f : params_.flowers) {
            runs_.push_back(run_params(params_, f));
            growth_.emplace_back(runs_.back());
        }
        seconds_.assign(params_.flowers.size(), 0.0);
    }

    Box3 world_box(std::size_t i, const Flower& f) const {
        const Placement& at = params_.flowers[i].placement;
        Box3 box;
        for (const PetalState& p : f.petals) {
            box.extend(at.apply(p.patch).bounds());
        }
        if (!box.isEmpty()) {
            box.min().array() -= params_.margin;
            box.max().array() += params_.margin;
        }
        return box;
    }

    Flower flower_start(std::size_t i) const {
        const Parameters& p = runs_[i];
        return p.physics.enabled ? physics_start(p, growth_[i])
                                 : grow_kinematic(p, growth_[i], 0.0, 0);
    }

    SceneFrame start() {
        SceneFrame f;
        for (std::size_t i = 0; i < params_.flowers.size(); ++i) {
            f.flowers.push_back(flower_start(i));
        }
        detect_all(f);
        return f;
    }

    // Flower i at scene frame k from its state at k − 1, against `states`.
    Flower flower_step(std::size_t i, const Flower& previous, int k,
                       const std::vector<const Flower*>& states,
                       const std::vector<Box3>& boxes) const {
        const Parameters& p = runs_[i];
        const FlowerGrowth& g = growth_[i];
        const int lf = local_frame(params_, params_.flowers[i], k);
        const Environment env = environment(i, states, &boxes);
        const Environment* e = env.empty() ? nullptr : &env;
        Flower f;
        if (lf == 0) {
            f = flower_start(i);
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

    SceneFrame step(const SceneFrame& prev, int k) {
        const std::size_t n = params_.flowers.size();
        SceneFrame next;
        next.frame = k;
        next.time = time_of(k);
        next.flowers.resize(n);
        // Rounds: a greedy colouring, in flower order, of which flowers may interact.
        std::vector<Box3> boxes;
        for (std::size_t i = 0; i < n; ++i) {
            boxes.push_back(world_box(i, prev.flowers[i]));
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
                next.flowers[i] = flower_step(i, prev.flowers[i], k, states, state_boxes);
                seconds_[i] =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            });
            for (std::size_t i : members) {
                states[i] = &next.flowers[i];
                state_boxes[i] = world_box(i, next.flowers[i]);
            }
        }
        detect_all(next);
        return next;
    }

    // Runs job(0..count−1) on up to `threads` workers; each job writes only its own slot.
    template <typename Job>
    void run_parallel(std::size_t count, const Job& job) const {
        const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
        const std::size_t workers = std::min<std::size_t>(
            count, params_.threads > 0 ? static_cast<std::size_t>(params_.threads) : hw);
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
    void detect_all(SceneFrame& f) const {
        f.contacts.clear();
        if (!params_.collision) {
            bool any = false;
            for (const Parameters& p : runs_) {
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
                world[i].push_back(params_.flowers[i].placement.apply(p.patch));
                bounds[i].push_back(world[i].back().bounds());
                flower_box[i].extend(bounds[i].back());
            }
        }
        for (std::size_t i = 0; i < n; ++i) {
            HierarchyParams hp{runs_[i].collision.depth, runs_[i].collision.leaf_steps, 0.0};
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
                for (std::size_t o = 0; o < params_.obstacles.size(); ++o) {
                    if (patch_obstacle_collision(world[i][a], params_.obstacles[o], hp).collide) {
                        f.contacts.push_back(
                            {static_cast<int>(i), static_cast<int>(a), -1, static_cast<int>(o)});
                    }
                }
                if (patch_ground_collision(world[i][a], params_.ground, hp).collide) {
                    f.contacts.push_back({static_cast<int>(i), static_cast<int>(a), -1, -1});
                }
            }
        }
    }

    SceneParams params_;
    std::vector<Parameters> runs_;
    std::vector<FlowerGrowth> growth_;
    std::deque<SceneFrame> frames_;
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
