// Everything the app's window shows and edits, as one struct the panel functions take.
#pragma once

#include "anthesis/anthesis.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

#include <string>

namespace anthesis::app {

struct AppState {
    Parameters params;    // what the preset holds; the panel edits it live
    Parameters defaults;  // the preset the app started from, for "Reset"
    render::RenderOptions options;
    render::Camera camera;
    bool geometry_dirty = true;  // re-tessellate and upload before the next draw
    bool frame_requested = false;
    float panel_width = 0.0f;  // pixels the panel covers at the window's left

    // Read-outs.
    double frame_ms = 0.0;       // whole frame, averaged
    double tessellate_ms = 0.0;  // the last re-tessellation on the CPU
    std::size_t vertex_count = 0;
    std::size_t triangle_count = 0;
};

}  // namespace anthesis::app
