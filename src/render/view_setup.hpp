// The view both front ends start from, so the app's first frame and anthesis-render's
// image of the same preset match.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/parameters.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

namespace anthesis::render {

inline Camera default_camera(const Flower& flower) {
    Camera camera;
    camera.frame(flower.bounds());
    return camera;
}

inline RenderOptions options_from(const RenderParams& params) {
    RenderOptions options;
    options.control_net = params.control_net;
    options.control_points = params.control_points;
    return options;
}

}  // namespace anthesis::render
