// The Dear ImGui control panel: plain functions over AppState.
#pragma once

#include "app/app_state.hpp"

#include <string>

namespace anthesis::app {

// Draws the panel; edits mark state.geometry_dirty.
void draw_panel(AppState& state);

// "Largest spring strain: 3.2 % (limit 10 %)" for a frame of the physics model.
std::string strain_text(const Flower& flower, const PhysicsParams& physics);

// The open and save dialogs and the export progress window, when they are up.
void draw_dialogs(AppState& state);

}  // namespace anthesis::app
