// The Dear ImGui control panel: plain functions over AppState.
#pragma once

#include "app/app_state.hpp"

namespace anthesis::app {

// Draws the panel; edits mark state.geometry_dirty.
void draw_panel(AppState& state);

// The open and save dialogs and the export progress window, when they are up.
void draw_dialogs(AppState& state);

}  // namespace anthesis::app
