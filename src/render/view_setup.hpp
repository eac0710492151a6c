// The view both front ends start from, so the app's first frame and anthesis-render's
// image of the same preset match.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/simulation.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

namespace anthesis::render {

inline Camera default_camera(const Flower& flower) {
    Camera camera;
    camera.frame(flower.bounds());
    return camera;
}

// Frames the whole animation — the bud and the open flower together — so the camera holds
// still over a sequence and a single frame looks as it does within the sequence.
inline Camera default_camera(Simulation& sim) {
    Box3 box = sim.frame(0).bounds();
    box.extend(sim.frame(sim.frame_count() - 1).bounds());
    Camera camera;
    camera.frame(box);
    return camera;
}

inline RenderOptions options_from(const RenderParams& params) {
    RenderOptions options;
    options.control_net = params.control_net;
    options.control_points = params.control_points;
    return options;
}

}  // namespace anthesis::render
