// The mouse on the view: dragging a control point of the selected flower, moving a scene's
// flowers and obstacles (Shift + drag), and orbiting, panning and zooming the camera.
#pragma once

#include "app/app_state.hpp"
#include "app/drag.hpp"

namespace anthesis::app {

struct Pointer {
    float x = 0.0f, y = 0.0f;    // the cursor, window pixels
    float dx = 0.0f, dy = 0.0f;  // its travel since the last app frame
    bool left = false;           // the left button is down
    bool pressed = false;        // ... and went down this app frame
    bool right = false;
    bool shift = false;
    bool over_panel = false;  // ImGui has the mouse
    double scroll = 0.0;
};

// Everything the mouse does to the view this app frame; `framebuffer_height` scales a pan.
void interact(AppState& state, const View& view, const Pointer& pointer, float framebuffer_height);

}  // namespace anthesis::app
