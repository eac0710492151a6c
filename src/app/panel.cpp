#include "app/panel.hpp"

#include <imgui.h>

#include <cmath>
#include <cstdio>

namespace anthesis::app {

namespace {

void tooltip(const char* text) {
    if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28.0f);
        ImGui::TextUnformatted(text);
        ImGui::PopTextWrapPos();
        ImGui::EndTooltip();
    }
}

// One 4×4 table of a single coordinate of the control points, as the thesis lets the user
// type "the control points matrix for x, y, z individually". Rows run from the base (0)
// to the tip (3); columns across the width.
bool control_point_table(const char* title, int axis, BezierPatch& patch) {
    bool changed = false;
    ImGui::PushID(axis);
    ImGui::TextUnformatted(title);
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame;
    if (ImGui::BeginTable("matrix", 5, flags)) {
        ImGui::TableSetupColumn("row", ImGuiTableColumnFlags_WidthFixed, 34.0f);
        for (int j = 0; j < 4; ++j) {
            char name[8];
            std::snprintf(name, sizeof name, "j=%d", j);
            ImGui::TableSetupColumn(name);
        }
        ImGui::TableHeadersRow();
        for (int i = 3; i >= 0; --i) {  // tip at the top, as the petal stands
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            if (i == 0 || i == 3) {
                ImGui::TextUnformatted(i == 0 ? "base" : "tip");
            } else {
                ImGui::Text("i=%d", i);
            }
            for (int j = 0; j < 4; ++j) {
                ImGui::TableSetColumnIndex(j + 1);
                ImGui::PushID(i * 4 + j);
                ImGui::SetNextItemWidth(-1.0f);
                double& value = patch(i, j)[axis];
                double edited = value;
                const double lo = -100.0, hi = 100.0;
                if (ImGui::DragScalar("##v", ImGuiDataType_Double, &edited, 0.01f, &lo, &hi, "%.3f",
                                      ImGuiSliderFlags_AlwaysClamp) &&
                    std::isfinite(edited)) {  // a typed "nan" or "inf" is ignored
                    value = edited;
                    changed = true;
                }
                if (ImGui::IsItemHovered()) {
                    ImGui::SetTooltip("P%d%d.%c in cm: drag, or Ctrl+click to type", i, j,
                                      "xyz"[axis]);
                }
                ImGui::PopID();
            }
        }
        ImGui::EndTable();
    }
    ImGui::PopID();
    return changed;
}

}  // namespace

void draw_panel(AppState& state) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(380, 0), ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Anthesis")) {  // collapsed: nothing to draw, nothing covered
        state.panel_width = 0.0f;
        ImGui::End();
        return;
    }

    ImGui::Text("Frame %.2f ms (%.0f fps)", state.frame_ms,
                state.frame_ms > 0 ? 1000.0 / state.frame_ms : 0.0);
    tooltip("Time for one whole frame of the window, averaged over half a second.");
    ImGui::Text("Tessellation %.3f ms, %zu vertices, %zu triangles", state.tessellate_ms,
                state.vertex_count, state.triangle_count);
    tooltip("CPU time of the last forward-differencing pass over the petal.");
    ImGui::Separator();

    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Checkbox("Bicubic patch", &state.params.render.control_net)) {
            state.options.control_net = state.params.render.control_net;
        }
        tooltip(
            "Show the patch's control net: lines joining the 16 control points by rows "
            "and columns (thesis app. A, \"Bicubic patch\"). Key: B");
        ImGui::SameLine();
        if (ImGui::Checkbox("Show control points", &state.params.render.control_points)) {
            state.options.control_points = state.params.render.control_points;
        }
        tooltip(
            "Mark the 16 control points, the masses of the petal (thesis app. A, \"show "
            "control points\"). Key: C");
        int steps = state.params.render.tessellation;
        if (ImGui::SliderInt("Tessellation", &steps, kMinSteps, kMaxSteps, "%d steps",
                             ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
            state.params.render.tessellation = steps;
            state.geometry_dirty = true;
        }
        tooltip(
            "Forward-differencing steps per side of each patch, 1 to 512 (thesis app. "
            "A.2). More steps: a smoother surface and more vertices.");
        if (ImGui::Button("Frame petal (F)")) {
            state.frame_requested = true;
        }
        tooltip("Point the camera at the petal and fit it in the view.");
    }

    if (ImGui::CollapsingHeader("Control points (cm)", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::TextWrapped(
            "The bud petal's 16 control points, one matrix per axis: x across "
            "the width, y the depth (curvature), z along the length.");
        BezierPatch& patch = state.params.petal.control_points;
        bool changed = control_point_table("x (width)", 0, patch);
        changed |= control_point_table("y (depth)", 1, patch);
        changed |= control_point_table("z (length)", 2, patch);
        if (changed) {
            state.geometry_dirty = true;
        }
        if (ImGui::Button("Reset to preset")) {
            state.params.petal = state.defaults.petal;
            state.geometry_dirty = true;
        }
        tooltip("Put back the control points of the preset the app started with.");
    }

    if (ImGui::CollapsingHeader("Controls")) {
        ImGui::BulletText("Left drag: orbit   Right or Shift+left drag: pan");
        ImGui::BulletText("Wheel: zoom   F: frame the petal");
        ImGui::BulletText("B: control net   C: control points   Ctrl+Q: quit");
    }
    state.panel_width = ImGui::GetWindowPos().x + ImGui::GetWindowWidth();
    ImGui::End();
}

}  // namespace anthesis::app
