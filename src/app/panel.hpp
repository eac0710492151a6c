// The Dear ImGui control panel: plain functions over AppState.
#pragma once

#include "app/app_state.hpp"

namespace anthesis::app {

// Draws the panel; edits mark state.geometry_dirty.
void draw_panel(AppState& state);

}  // namespace anthesis::app
