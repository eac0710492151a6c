// The panel's parts, one file each (widgets, physics, timeline, collision, scene, dialogs),
// as plain functions over AppState; panel.cpp lays them out in the window.
#pragma once

#include "anthesis/parameter_ranges.hpp"
#include "app/app_state.hpp"
#include "app/panel.hpp"

#include <cstddef>
#include <string>

namespace anthesis::app {

// ---- widgets.cpp -------------------------------------------------------------------------
// A tooltip for the item just drawn, shown while it is hovered.
void tooltip(const char* text);
// One 4×4 table of a single coordinate (axis 0, 1, 2) of the control points.
bool control_point_table(const char* title, int axis, BezierPatch& patch);
// One row per growth channel with its "initial", "final" and "constant".
struct ChannelRow {
    const char* name;
    const char* unit;
    const char* help;
    ranges::ChannelRange range;  // the preset's range for initial and final
};
bool channel_table(const char* id, const ChannelRow* rows, ChannelParams* channels, int n);
// Why the simulation stopped, in red.
void simulation_error(const AppState& state);
// Begins a 4×4 control-point table (ImGui::EndTable after, when true): a column of row
// labels and one per column j = 0..3, with their headers.
bool begin_patch_table(const char* id);
// A button that puts settings back, with its tooltip; true when pressed.
bool reset_button(const char* label, const char* help);
// Starts row i (0: base … 3: tip) of a 4×4 control-point table, labelled in column 0.
void patch_row(int i);
// A small heading inside a section.
void subheading(const char* text);
// A double slider (logarithmic for quantities spanning decades), clamped to its range.
bool slider(const char* label, double& value, double lo, double hi, const char* format,
            bool logarithmic, const char* help);
bool slider(const char* label, double& value, ranges::Range range, const char* format,
            bool logarithmic, const char* help);
// A double dragged over a wide range, clamped to its range.
bool drag(const char* label, double& value, double lo, double hi, float speed, const char* format,
          const char* help);
bool drag(const char* label, double& value, ranges::Range range, float speed, const char* format,
          const char* help);
// A Vec3 dragged as three doubles, clamped to ±limit (cm).
bool drag_vec3(const char* label, Vec3& v, float speed, double limit, const char* help);

// ---- physics.cpp -------------------------------------------------------------------------
void physics_section(AppState& state);
void force_legend(AppState& state);

// ---- timeline.cpp ------------------------------------------------------------------------
void timeline(AppState& state);
void growth_curves(AppState& state);

// ---- collision.cpp -----------------------------------------------------------------------
void collision_section(AppState& state);

// ---- scene.cpp ---------------------------------------------------------------------------
// What a flower is called in the lists: its number and its preset's file name.
std::string flower_label(const SceneParams& scene, std::size_t i);
void scene_cost(AppState& state);
void scene_section(AppState& state);

// ---- dialogs.cpp -------------------------------------------------------------------------
// Starts an export (or generating every frame) as a job the window steps through.
void start_job(AppState& state, Job::Kind kind, const std::string& path);
void start_gltf_job(AppState& state, const std::string& path);

}  // namespace anthesis::app
