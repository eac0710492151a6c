// The panel's own widgets: sliders clamped to the preset's ranges, tooltips, the control-point
// and growth-channel tables.
#include "app/panel/sections.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace anthesis::app {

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
    if (begin_patch_table("matrix")) {
        for (int i = 3; i >= 0; --i) {  // tip at the top, as the petal stands
            patch_row(i);
            for (int j = 0; j < 4; ++j) {
                ImGui::TableSetColumnIndex(j + 1);
                ImGui::PushID(i * 4 + j);
                ImGui::SetNextItemWidth(-1.0f);
                double& value = patch(i, j)[axis];
                double edited = value;
                const double lo = -ranges::kControlPoint, hi = ranges::kControlPoint;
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

bool channel_table(const char* id, const ChannelRow* rows, ChannelParams* channels, int n) {
    bool changed = false;
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame;
    if (ImGui::BeginTable(id, 4, flags)) {
        ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 78.0f);
        ImGui::TableSetupColumn("initial");
        ImGui::TableSetupColumn("final");
        ImGui::TableSetupColumn("constant");
        ImGui::TableHeadersRow();
        for (int r = 0; r < n; ++r) {
            const ChannelRow& row = rows[r];
            ChannelParams& ch = channels[r];
            ImGui::PushID(r);
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(row.name);
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip("%s (%s)", row.help, row.unit);
            }
            double* fields[3] = {&ch.initial, &ch.final_value, &ch.rate};
            const char* what[3] = {"initial value (the bud)", "final value (the open flower)",
                                   "growth constant l of dz/dt = l*dz*(1 - dz/dz_max), per s"};
            for (int c = 0; c < 3; ++c) {
                ImGui::TableSetColumnIndex(c + 1);
                ImGui::PushID(c);
                ImGui::SetNextItemWidth(-1.0f);
                double edited = *fields[c];
                const ranges::Range range = c == 0   ? row.range.initial()
                                            : c == 1 ? row.range.final_value()
                                                     : ranges::kChannelRate;
                const double lo = range.lo, hi = range.hi;
                // Rates drag at 0.04 per pixel, values at 1/500 of their range.
                const double speed = c == 2 ? 0.04 : (hi - lo) * 0.002;
                if (ImGui::DragScalar("##v", ImGuiDataType_Double, &edited,
                                      static_cast<float>(speed), &lo, &hi, "%.3g",
                                      ImGuiSliderFlags_AlwaysClamp) &&
                    std::isfinite(edited) && range.contains(edited)) {
                    *fields[c] = edited;
                    changed = true;
                }
                if (ImGui::IsItemHovered()) {
                    ImGui::SetTooltip("%s: %s%s", row.name, what[c],
                                      c == 2 ? "" : (std::string(", ") + row.unit).c_str());
                }
                ImGui::PopID();
            }
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    return changed;
}

// Why the physics stopped (an explicit integrator at too coarse a step), in red.
void simulation_error(const AppState& state) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f),
                       "Stopped: %s; frames from there on show "
                       "the last good one",
                       state.sim_error().c_str());
    ImGui::PopTextWrapPos();
}

// Starts row i of a 4×4 control-point table: its label in the first column.
bool begin_patch_table(const char* id) {
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame;
    if (!ImGui::BeginTable(id, 5, flags)) {
        return false;
    }
    ImGui::TableSetupColumn("row", ImGuiTableColumnFlags_WidthFixed, 34.0f);
    for (int j = 0; j < 4; ++j) {
        char name[8];
        std::snprintf(name, sizeof name, "j=%d", j);
        ImGui::TableSetupColumn(name);
    }
    ImGui::TableHeadersRow();
    return true;
}

bool reset_button(const char* label, const char* help) {
    const bool pressed = ImGui::Button(label);
    tooltip(help);
    return pressed;
}

void patch_row(int i) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    if (i == 0 || i == 3) {
        ImGui::TextUnformatted(i == 0 ? "base" : "tip");
    } else {
        ImGui::Text("i=%d", i);
    }
}

// A small heading inside a section.
void subheading(const char* text) {
    ImGui::Spacing();
    ImGui::TextDisabled("%s", text);
    ImGui::Separator();
}

// A double slider, logarithmic for quantities that span decades (stiffnesses, rates);
// typed values (Ctrl+click) are clamped to the preset's range.
bool slider(const char* label, double& value, double lo, double hi, const char* format,
            bool logarithmic, const char* help) {
    double edited = value;
    ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
    if (logarithmic) {
        flags |= ImGuiSliderFlags_Logarithmic;
    }
    const bool changed =
        ImGui::SliderScalar(label, ImGuiDataType_Double, &edited, &lo, &hi, format, flags) &&
        std::isfinite(edited);
    tooltip(help);
    if (changed) {
        value = std::clamp(edited, lo, hi);
    }
    return changed;
}

bool slider(const char* label, double& value, ranges::Range range, const char* format,
            bool logarithmic, const char* help) {
    return slider(label, value, range.lo, range.hi, format, logarithmic, help);
}

// A double dragged over a wide range (ages, heights), clamped to the preset's range.
bool drag(const char* label, double& value, double lo, double hi, float speed, const char* format,
          const char* help) {
    double edited = value;
    const bool changed = ImGui::DragScalar(label, ImGuiDataType_Double, &edited, speed, &lo, &hi,
                                           format, ImGuiSliderFlags_AlwaysClamp) &&
                         std::isfinite(edited);
    tooltip(help);
    if (changed) {
        value = std::clamp(edited, lo, hi);
    }
    return changed;
}

bool drag(const char* label, double& value, ranges::Range range, float speed, const char* format,
          const char* help) {
    return drag(label, value, range.lo, range.hi, speed, format, help);
}

// A Vec3 dragged as three doubles, clamped to ±limit (cm).
bool drag_vec3(const char* label, Vec3& v, float speed, double limit, const char* help) {
    double xyz[3] = {v.x(), v.y(), v.z()};
    const double lo = -limit, hi = limit;
    const bool changed = ImGui::DragScalarN(label, ImGuiDataType_Double, xyz, 3, speed, &lo, &hi,
                                            "%.2f", ImGuiSliderFlags_AlwaysClamp) &&
                         std::isfinite(xyz[0] + xyz[1] + xyz[2]);
    tooltip(help);
    if (changed) {
        v = Vec3(std::clamp(xyz[0], lo, hi), std::clamp(xyz[1], lo, hi),
                 std::clamp(xyz[2], lo, hi));
    }
    return changed;
}

}  // namespace anthesis::app
