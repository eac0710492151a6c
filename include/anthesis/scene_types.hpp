// What a scene is and what its frames hold: the flowers, each with its parameters, where
// it stands (a Placement: offset, turn about +z, uniform scale) and its delay; the
// obstacles and the ground; the contacts found between them; a frame's flowers, each in
// its own frame; and the user's push on one flower. scene_simulation.hpp computes the
// frames, garden.hpp places many flowers from a seed.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_physics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace anthesis {

inline bool channels_equal(const Parameters& a, const Parameters& b) {
    for (std::size_t c = 0; c < a.petal.growth.channels.size(); ++c) {
        const ChannelParams &x = a.petal.growth.channels[c], &y = b.petal.growth.channels[c];
        if (x.initial != y.initial || x.final_value != y.final_value || x.rate != y.rate) {
            return false;
        }
    }
    for (std::size_t c = 0; c < a.sepals.growth.channels.size(); ++c) {
        if (!(a.sepals.growth.channels[c] == b.sepals.growth.channels[c])) {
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
               delay == o.delay && !structure_differs(params, o.params) &&
               channels_equal(params, o.params) && params.physics == o.params.physics &&
               params.collision == o.params.collision;
    }
};

struct SceneParams {
    std::string description;  // what the scene shows (its file's "description")
    int frames = 240;
    double interval = 0.05;  // s between frames
    // The most frames kept (the file's animation.history): 0 keeps every frame computed,
    // else at least 2 (ranges::kHistory, kHistoryLeast).
    int history = 0;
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

// The user's push on one control point of one flower (MODEL.md, scenes): petal, point and
// target in that flower's own frame, as Simulation takes it for a flower alone.
struct ScenePush {
    std::size_t flower = 0;
    Push push;
};

}  // namespace anthesis
