// The keyboard, the scroll wheel and files dropped on the window: GLFW's callbacks collect
// them, and apply_input hands them to the state once per app frame.
#pragma once

#include "app/app_state.hpp"

struct GLFWwindow;

namespace anthesis::app {

// Installs the callbacks (before ImGui's backend, which chains to them).
void install_input(GLFWwindow* window);
// What the keys pressed since the last call ask for, and a file dropped on the window.
void apply_input(AppState& state, GLFWwindow* window);
// The scroll wheel's travel since the last call (the view zooms with it).
double take_scroll();

}  // namespace anthesis::app
