// The window's long work, a frame at a time so the window stays live: exports (a GIF, PNG
// frames), generating every frame, and POV-Ray on the frame shown.
#pragma once

#include "app/app_state.hpp"
#include "render/image_target.hpp"
#include "render/renderer.hpp"

#include <vector>

namespace anthesis::app {

// The forces on the masses of a frame as drawn: every flower's, in the merged order, with
// the user's push, from the setting the frame was computed with.
std::vector<PetalForces> snapshot_forces(const FrameSnapshot& snapshot);

// One step of the job in progress: the next frame rendered and written once the worker has
// computed it. Returns whether it drew into the renderer (the view must be drawn again).
bool step_job(AppState& state, render::Renderer& renderer, render::ImageTarget& target,
              const render::Camera& camera);

// Writes the frame shown as a POV-Ray scene, seen as the window sees it, and starts POV-Ray.
void start_render(AppState& state);
// Loads POV-Ray's image into a texture and opens the window that shows it.
void show_render(AppState& state);

}  // namespace anthesis::app
