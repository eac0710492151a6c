#include "app/panel.hpp"

#include "anthesis/parameter_ranges.hpp"
#include "app/actions.hpp"
#include "io/frame_pattern.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace anthesis::app {

// "Largest spring strain: 3.2 % (limit 10 %)" for the frame shown.
std::string strain_text(const Flower& flower, const PhysicsParams& physics) {
    if (!flower.physics) {
        return "kinematic model: no springs";
    }
    char text[96];
    if (physics.stretch_limit > 0.0) {
        std::snprintf(text, sizeof text, "Largest spring strain: %.1f %% (limit %.3g %%)",
                      100.0 * flower.max_strain(), 100.0 * physics.stretch_limit);
    } else {
        std::snprintf(text, sizeof text, "Largest spring strain: %.1f %% (no limit)",
                      100.0 * flower.max_strain());
    }
    return text;
}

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

// One row per growth channel with the thesis's "initial", "final" and "constant".
struct ChannelRow {
    const char* name;
    const char* unit;
    const char* help;
    ranges::ChannelRange range;  // the preset's range for initial and final
};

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

constexpr ChannelRow kPetalRows[5] = {
    {"length", "factor of the bud's length", "How long the petal grows", ranges::kPetalChannels[0]},
    {"width", "factor of the bud's width", "How wide the petal grows", ranges::kPetalChannels[1]},
    {"curvature", "factor of the bud's depth", "How cupped the petal is; below 1 it flattens",
     ranges::kPetalChannels[2]},
    {"open", "degrees at the base hinge",
     "The flower's opening: negative leans petals over the centre, 90 lies flat",
     ranges::kPetalChannels[3]},
    {"mass", "grams", "The petal's mass, which grows to its maximum", ranges::kPetalChannels[4]},
};

constexpr ChannelRow kCentreRows[3] = {
    {"spacing D", "cm", "Seed spacing: seed k sits at r = D*sqrt(k)", ranges::kCentreChannels[0]},
    {"cone h", "cm per seed", "Cone height: the centre rises h per seed above the rim",
     ranges::kCentreChannels[1]},
    {"seed radius", "cm", "Radius of each seed sphere", ranges::kCentreChannels[2]},
};

// Why the physics stopped (an explicit integrator at too coarse a step), in red.
void simulation_error(const AppState& state) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.35f, 1.0f),
                       "Stopped: %s; frames from there on show "
                       "the last good one",
                       state.sim_error().c_str());
    ImGui::PopTextWrapPos();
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

// The physics model (THESIS.md ch. 6): every edit re-simulates from the current frame, as
// the growth rates do.
void physics_section(AppState& state) {
    PhysicsParams& ph = state.params.physics;
    bool changed = false;
    const Flower& flower = state.edited();
    const float strain_limit = static_cast<float>(ph.stretch_limit);
    const float strain = static_cast<float>(flower.max_strain());
    const ImVec4 colour = !flower.physics ? ImVec4(0.7f, 0.7f, 0.7f, 1)
                          : strain_limit > 0.0f && strain > strain_limit ? ImVec4(1, 0.4f, 0.35f, 1)
                          : strain_limit > 0.0f && strain > 0.5f * strain_limit
                              ? ImVec4(1, 0.78f, 0.3f, 1)
                              : ImVec4(0.6f, 0.9f, 0.6f, 1);
    if (!state.sim_error().empty()) {
        simulation_error(state);
    }
    ImGui::TextColored(colour, "%s", strain_text(flower, ph).c_str());
    tooltip(
        "The most any spring of any petal is stretched in the frame shown, |L|/L0 - 1. "
        "Provot's limit pulls back springs longer than (1 + tau) L0, so the petal never "
        "visibly stretches (thesis fig. 6.5).");

    int model = ph.enabled ? 0 : 1;
    ImGui::TextUnformatted("Model");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("physics", &model, 0);
    tooltip("The mass-spring net of ch. 6: growth forces, gravity, springs, implicit Euler");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("kinematic", &model, 1);
    tooltip("Ch. 4.5: each control point placed by its growth functions; no forces");
    ph.enabled = model == 0;
    const bool disabled = !ph.enabled;
    if (disabled) {
        ImGui::BeginDisabled();
    }

    int integrator = ph.integrator == Integrator::Implicit ? 0 : 1;
    const char* integrators[2] = {"implicit Euler", "symplectic Euler"};
    ImGui::SetNextItemWidth(160.0f);
    if (ImGui::Combo("Integrator", &integrator, integrators, 2)) {
        ph.integrator = integrator == 0 ? Integrator::Implicit : Integrator::Symplectic;
        changed = true;
    }
    tooltip(
        "Implicit Euler as Baraff and Witkin linearise it (eqs. 6.5-6.7): stable at any step. "
        "Symplectic Euler is explicit: cheap, but stiff springs need small steps (the default "
        "springs: about 0.5 ms).");
    const double interval = state.params.animation.interval;
    double step_ms = 1000.0 * interval / std::max(1, ph.substeps);
    ImGui::SetNextItemWidth(110.0f);
    if (ImGui::InputDouble("Time step (ms)", &step_ms, 0.0, 0.0, "%.3f") &&
        std::isfinite(step_ms) && step_ms > 0.0) {
        const double n = std::round(interval / (step_ms / 1000.0));
        ph.substeps = static_cast<int>(std::clamp(n, 1.0, double(ranges::kSubsteps.hi)));
        changed = true;
    }
    tooltip(
        "The integration step h in milliseconds: smaller is more accurate and slower (thesis "
        "app. A). Sets the steps per frame to interval / h, 1 to 1000.");
    ImGui::SameLine();
    int substeps = ph.substeps;
    ImGui::SetNextItemWidth(90.0f);
    if (ImGui::InputInt("steps/frame", &substeps, 1, 10)) {
        ph.substeps = std::clamp(substeps, ranges::kSubsteps.lo, ranges::kSubsteps.hi);
        changed = true;
    }
    tooltip("Integration steps per animation frame, 1 to 1000: h = time interval / steps");

    subheading("Springs");
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp;
    if (ImGui::BeginTable("springs", 4, flags)) {
        ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 74.0f);
        ImGui::TableSetupColumn("on", ImGuiTableColumnFlags_WidthFixed, 24.0f);
        ImGui::TableSetupColumn("stiffness (dyn/cm)", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("damping (dyn s/cm)", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableHeadersRow();
        struct Row {
            const char* name;
            const char* help;
            SpringTypeParams* spring;
        };
        const Row rows[3] = {
            {"structural", "[i,j]-[i+1,j] and [i,j]-[i,j+1]: the thesis's only springs",
             &ph.structural},
            {"shear", "[i,j]-[i+1,j+1] and [i+1,j]-[i,j+1]: resist shearing", &ph.shear},
            {"flexion", "[i,j]-[i+2,j] and [i,j]-[i,j+2]: resist bending", &ph.flexion},
        };
        for (int r = 0; r < 3; ++r) {
            ImGui::PushID(r);
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            ImGui::TextUnformatted(rows[r].name);
            tooltip(rows[r].help);
            ImGui::TableSetColumnIndex(1);
            changed |= ImGui::Checkbox("##on", &rows[r].spring->enabled);
            tooltip("Whether the net has springs of this type");
            ImGui::TableSetColumnIndex(2);
            ImGui::SetNextItemWidth(-1.0f);
            changed |= slider("##k", rows[r].spring->stiffness, ranges::kSpringStiffness, "%.0f",
                              true, "Spring constant K: dyn of pull per cm of stretch (Hooke)");
            ImGui::TableSetColumnIndex(3);
            ImGui::SetNextItemWidth(-1.0f);
            changed |= slider("##d", rows[r].spring->damping, ranges::kSpringDamping, "%.1f", true,
                              "Damping along the spring: dyn per cm/s of stretching speed");
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    changed |= slider("Hinge (dyn/cm)", ph.hinge, ranges::kHinge, "%.0f", true,
                      "Stiffness holding the points next to the base at their targets: the "
                      "petal's attachment, which carries the opening angle (dyn/cm)");

    subheading("Forces");
    double g[3] = {ph.gravity.x(), ph.gravity.y(), ph.gravity.z()};
    const double g_lo = -ranges::kGravityLength, g_hi = ranges::kGravityLength;
    if (ImGui::DragScalarN("Gravity (cm/s2)", ImGuiDataType_Double, g, 3, 5.0f, &g_lo, &g_hi,
                           "%.1f", ImGuiSliderFlags_AlwaysClamp) &&
        std::isfinite(g[0] + g[1] + g[2])) {
        Vec3 next(g[0], g[1], g[2]);
        ph.gravity = ranges::clamp_gravity(next);
        changed = true;
    }
    tooltip(
        "Gravity's acceleration in cm/s^2, x, y, z (z up; Earth: 0, 0, -981). It pulls "
        "the petal open and, at full mass, down (thesis fig. 6.5).");
    changed |= slider("Damping (1/s)", ph.damping, ranges::kDamping, "%.2f", true,
                      "Viscous damping: a force -damping * m * v on every mass, per second");
    changed |= slider("Stretch limit tau", ph.stretch_limit, ranges::kStretchLimit, "%.3f", true,
                      "Provot's constraint: no spring ends longer than (1 + tau) L0; 0.1 = 10 %; "
                      "0 turns it off");
    changed |= slider("Mass bias", ph.mass_bias, ranges::kMassBias, "%.2f", false,
                      "The four inner points weigh (1 + bias) times the twelve on the border: "
                      "the petal's mass biased towards its centre");
    ImGui::TextUnformatted("Growth forces u*a_grow:");
    for (std::size_t c = 0; c < kGrowthForceNames.size(); ++c) {
        if (c % 2 == 1) {
            ImGui::SameLine(200.0f);
        }
        ImGui::PushID(static_cast<int>(c));
        changed |= ImGui::Checkbox(kGrowthForceNames[c].data(), &ph.growth_forces[c]);
        ImGui::PopID();
        tooltip(
            "Whether this channel's growth force acts (dyn): the mass times the second "
            "derivative of its target as the channel grows. Fig. 6.4 keeps length only.");
    }

    subheading("End of life");
    ImGui::PushID("wilt");
    changed |= ImGui::Checkbox("Wilting", &ph.wilt.enabled);
    tooltip(
        "From its age the petal's springs soften and its cup flattens, and gravity "
        "makes it droop");
    if (ph.wilt.enabled) {
        changed |= drag("Age (s)##wilt", ph.wilt.age, ranges::kWiltAge, 0.05f, "%.2f",
                        "When wilting starts, seconds into the animation");
        changed |= slider("Rate (1/s)##wilt", ph.wilt.rate, ranges::kWiltRate, "%.2f", true,
                          "How fast the springs and the cup decline, per second");
        changed |= slider("Stiffness left", ph.wilt.stiffness, ranges::kWiltLeft, "%.2f", false,
                          "What is left of the springs' stiffness in the end, 0 to 1");
        changed |= slider("Curvature left", ph.wilt.curvature, ranges::kWiltLeft, "%.2f", false,
                          "What is left of the cup's depth in the end, 0 to 1");
    }
    ImGui::PopID();
    ImGui::PushID("fall");
    changed |= ImGui::Checkbox("Falling", &ph.fall.enabled);
    tooltip("At its age each petal detaches and falls under gravity to the ground plane");
    if (ph.fall.enabled) {
        changed |= drag("Age (s)##fall", ph.fall.age, ranges::kFallAge, 0.05f, "%.2f",
                        "When the first petal falls, seconds into the animation");
        changed |= drag("Stagger (s)", ph.fall.stagger, ranges::kFallStagger, 0.01f, "%.2f",
                        "Seconds between successive petals' falls, in phyllotactic order");
        changed |= slider("Drag (1/s)", ph.fall.drag, ranges::kFallDrag, "%.2f", true,
                          "Air resistance on a falling petal, per second");
        changed |= drag("Ground (cm)", ph.fall.ground, ranges::kFallGround, 0.05f, "%.2f",
                        "Height of the ground plane the petals come to rest on, cm");
        changed |= slider("Friction", ph.fall.friction, ranges::kFallFriction, "%.2f", false,
                          "Share of a petal's sliding speed lost per step on the ground, 0 to 1");
    }
    ImGui::PopID();
    if (disabled) {
        ImGui::EndDisabled();
    }
    if (ImGui::Button("Reset physics to preset")) {
        ph = state.defaults.physics;
        changed = true;
    }
    tooltip("Put back the physics settings of the preset the app started with.");
    if (changed) {
        state.commit();
    }
}

// The colours and scales of the force arrows, with the largest force of each kind.
void force_legend(AppState& state) {
    if (!state.shown().physics) {
        ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                           "Forces need the physics model (Physics > Model)");
        return;
    }
    ImGui::Checkbox("One scale for all", &state.options.forces_one_scale);
    tooltip(
        "Off: each kind of force is fitted so its longest arrow is a quarter petal (growth "
        "forces are some 10^4 times weaker than gravity). On: one scale, so lengths compare.");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(140.0f);
    ImGui::SliderFloat("Arrow scale", &state.options.force_scale, 0.05f, 20.0f, "%.2f",
                       ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    tooltip("Multiplies the fitted arrow lengths; 1: the longest arrow is a quarter petal");
    if (ImGui::BeginTable("legend", 3, ImGuiTableFlags_SizingFixedFit)) {
        for (std::size_t k = 0; k < render::kForceKinds; ++k) {
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            const glm::vec3 c = state.options.force_colours[k];
            ImGui::ColorButton(render::kForceKindNames[k], ImVec4(c.r, c.g, c.b, 1.0f),
                               ImGuiColorEditFlags_NoTooltip, ImVec2(14.0f, 14.0f));
            ImGui::SameLine();
            ImGui::TextUnformatted(render::kForceKindNames[k]);
            ImGui::TableSetColumnIndex(1);
            const double largest = state.force_max[k];
            if (largest > 0.0) {
                ImGui::Text("max %.3g dyn", largest);
                ImGui::TableSetColumnIndex(2);
                ImGui::TextDisabled("1 cm = %.3g dyn", 1.0 / state.force_cm_per_dyn[k]);
            } else {
                ImGui::TextDisabled("none");
            }
        }
        ImGui::EndTable();
    }
    if (std::all_of(state.force_max.begin(), state.force_max.begin() + 4,
                    [](double f) { return f <= 0.0; })) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled(
            "No growth forces in this frame: growth has ended, its forces are switched off, or "
            "time is held while a paused flower settles under a drag.");
        ImGui::PopTextWrapPos();
    }
}

void timeline(AppState& state) {
    const int last = state.frame_count() - 1;
    if (ImGui::Button("|<")) {
        state.set_frame(0);
    }
    tooltip("First frame: the bud (Home)");
    ImGui::SameLine();
    if (ImGui::Button("<")) {
        state.set_frame(state.frame - 1);
    }
    tooltip("One frame back (Left arrow)");
    ImGui::SameLine();
    if (ImGui::Button(state.playing ? "Pause" : "Play", ImVec2(60, 0))) {
        state.playing = !state.playing;
        if (state.playing && state.frame == last && !state.loop) {
            state.set_frame(0);
        }
    }
    tooltip("Play the animation at its own pace, one frame per time interval (Space)");
    ImGui::SameLine();
    if (ImGui::Button(">")) {
        state.set_frame(state.frame + 1);
    }
    tooltip("One frame on (Right arrow)");
    ImGui::SameLine();
    if (ImGui::Button(">|")) {
        state.set_frame(last);
    }
    tooltip("Last frame: the open flower (End)");
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &state.loop);
    tooltip("Start again from the bud after the last frame");
    int frame = state.frame;
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::SliderInt("##frame", &frame, 0, last, "frame %d")) {
        state.set_frame(frame);
    }
    tooltip("Scrub through the animation; computed frames are kept, so going back is free");
    ImGui::Text("t = %.2f s of %.2f s, %d of %d frames computed", state.time_of(state.frame),
                state.time_of(last), state.computed_frames(), state.frame_count());
    if (!state.sim_error().empty()) {
        simulation_error(state);
    }
    int frames = state.params.animation.frames;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Frames", &frames, 10, 100)) {
        state.params.animation.frames = std::clamp(frames, ranges::kFrames.lo, ranges::kFrames.hi);
        state.commit();
    }
    tooltip("Number of animation frames (thesis: \"Animation frames\"), 1 to 100000");
    double interval = state.params.animation.interval;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputDouble("Time interval (s)", &interval, 0.01, 0.1, "%.3f") &&
        std::isfinite(interval) && ranges::kInterval.contains(interval)) {
        state.params.animation.interval = interval;
        state.commit();
    }
    tooltip("Seconds of growth between two frames; also the playback pace");
    int history = state.params.animation.history;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Frames kept", &history, 1, 64)) {
        history = std::clamp(history, ranges::kHistory.lo, ranges::kHistory.hi);
        if (history == 1) {  // 1 is not a bound: stepping down goes to 0, up to 2
            history = state.params.animation.history == 0 ? ranges::kHistoryLeast : 0;
        }
        state.params.animation.history = history;
        state.commit();
    }
    tooltip(
        "The most frames kept in memory (0: every frame, the default; else at least 2). "
        "Beyond it the frame farthest from the one computed is dropped (never the bud) and "
        "recomputed, to the same state, when it is shown again.");
}

// The thesis's "graphical representation of the growth function" (ch. 5): value, rate and
// change rate of one channel over the animation, next to Prusinkiewicz's cubic with the
// same end values, the current frame marked.
void growth_curves(AppState& state) {
    const char* names[5] = {"length", "width", "curvature", "open", "mass"};
    ImGui::SetNextItemWidth(140.0f);
    ImGui::Combo("Channel", &state.curve_channel, names, 5);
    tooltip("Which petal growth channel to draw");
    const std::size_t c = static_cast<std::size_t>(state.curve_channel);
    const GrowthFunction& thesis = state.edited_growth().petal[c];
    const ChannelParams& ch = state.params.petal.growth.channels[c];
    const int n = std::max(2, std::min(state.frame_count(), 400));
    const double duration = state.time_of(state.frame_count() - 1);
    // The cubic ends when the thesis curve is 99% of the way: both finish together.
    double T = duration;
    for (int k = 0; k < n; ++k) {
        const double t = duration * k / (n - 1);
        if (thesis.progress(t) >= 0.99) {
            T = std::max(t, 1e-3);
            break;
        }
    }
    const CubicGrowth cubic(ch.initial, ch.final_value, std::max(T, 1e-3));
    std::vector<float> curves[6];
    for (auto& v : curves) {
        v.resize(static_cast<std::size_t>(n));
    }
    for (int k = 0; k < n; ++k) {
        const double t = duration * k / (n - 1);
        const GrowthSample a = thesis.at(t), b = cubic.at(t);
        const std::size_t i = static_cast<std::size_t>(k);
        curves[0][i] = static_cast<float>(a.value);
        curves[1][i] = static_cast<float>(a.rate);
        curves[2][i] = static_cast<float>(a.change_rate);
        curves[3][i] = static_cast<float>(b.value);
        curves[4][i] = static_cast<float>(b.rate);
        curves[5][i] = static_cast<float>(b.change_rate);
    }
    const float marker =
        duration > 0 ? static_cast<float>(state.time_of(state.frame) / duration) : 0.0f;
    const char* rows[3] = {"value", "rate", "change rate"};
    const float width = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    ImGui::TextUnformatted("thesis (eq. 5.10)");
    ImGui::SameLine(width + ImGui::GetStyle().ItemSpacing.x + ImGui::GetStyle().WindowPadding.x);
    ImGui::TextUnformatted("Prusinkiewicz (eq. 5.7)");
    for (int r = 0; r < 3; ++r) {
        for (int side = 0; side < 2; ++side) {
            const std::vector<float>& v = curves[side * 3 + r];
            // Both sides of a row share one scale, so the curves compare.
            const auto [lo_a, hi_a] = std::minmax_element(curves[r].begin(), curves[r].end());
            const auto [lo_b, hi_b] =
                std::minmax_element(curves[3 + r].begin(), curves[3 + r].end());
            float lo = std::min(*lo_a, *lo_b), hi = std::max(*hi_a, *hi_b);
            if (hi - lo < 1e-9f) {
                hi = lo + 1.0f;
            }
            ImGui::PushID(r * 2 + side);
            if (side == 1) {
                ImGui::SameLine();
            }
            ImGui::PlotLines("##curve", v.data(), n, 0, side == 0 ? rows[r] : nullptr, lo, hi,
                             ImVec2(width, 48.0f));
            const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
            const float x = a.x + marker * (b.x - a.x);
            ImGui::GetWindowDrawList()->AddLine(ImVec2(x, a.y), ImVec2(x, b.y),
                                                IM_COL32(255, 200, 60, 220), 1.5f);
            ImGui::PopID();
        }
    }
    tooltip(
        "The change rate (second derivative) is what becomes the growth force. The cubic's "
        "is largest at both ends and jumps at its end; the thesis curve's is smooth.");
}

// The exact checker's intersecting petal pairs for the frame shown, computed once per frame
// (and again after an edit); kept while a point is dragged, to keep the drag smooth.
void update_exact_pairs(AppState& state, const Flower& flower) {
    if (state.exact_frame == state.frame && state.exact_revision == state.revision) {
        return;
    }
    if (state.drag && state.exact_frame >= 0) {
        return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    // At 32 steps per side: the surfaces sampled as the hierarchy samples them (depth 3,
    // 4-step leaves), the resolution at which "no collision" is claimed.
    state.exact_pairs = exact_collisions(flower, 32);
    state.exact_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.exact_frame = state.frame;
    state.exact_revision = state.revision;
}

// "0-1, 2-4, ..." for a list of petal pairs, at most `limit` of them.
std::string pair_list(const std::vector<std::pair<int, int>>& pairs, std::size_t limit = 24) {
    std::string text;
    for (std::size_t k = 0; k < pairs.size() && k < limit; ++k) {
        if (k > 0) {
            text += ", ";
        }
        text += std::to_string(pairs[k].first) + "-" + std::to_string(pairs[k].second);
    }
    if (pairs.size() > limit) {
        text += std::string(", ... (") + std::to_string(pairs.size() - limit) + " more)";
    }
    return text;
}

// Best and mean fitness per generation of one petal's GA run this frame, overlaid on one
// scale: best in orange, mean in blue.
void fitness_plot(const PetalState& petal) {
    std::vector<float> best, mean;
    best.reserve(petal.ga_best.size() + 1);
    mean.reserve(petal.ga_mean.size() + 1);
    for (double f : petal.ga_best) {
        best.push_back(static_cast<float>(f));
    }
    for (double f : petal.ga_mean) {
        mean.push_back(static_cast<float>(f));
    }
    if (best.size() == 1) {  // the initial population only: a flat line
        best.push_back(best.front());
    }
    if (mean.size() == 1) {
        mean.push_back(mean.front());
    }
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const std::vector<float>* v : {&best, &mean}) {
        for (float f : *v) {
            if (std::isfinite(f)) {
                lo = std::min(lo, f);
                hi = std::max(hi, f);
            }
        }
    }
    if (!(lo <= hi)) {
        lo = 0.0f;
        hi = 1.0f;
    }
    const bool flat = hi - lo <= 1e-6f * std::max(1.0f, std::abs(hi));
    const float shown_lo = lo, shown_hi = hi;
    // A flat run sits in the middle; otherwise a small margin above and below.
    const float pad = flat ? 0.01f * std::max(1.0f, std::abs(hi)) : 0.06f * (hi - lo);
    lo -= pad;
    hi += pad;
    const ImVec4 best_colour(1.0f, 0.62f, 0.18f, 1.0f), mean_colour(0.45f, 0.7f, 1.0f, 1.0f);
    const ImVec2 size(ImGui::GetContentRegionAvail().x, 120.0f);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const int n = static_cast<int>(std::max(best.size(), mean.size()));
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "F per generation, %d generations", n - 1);
    ImGui::PushStyleColor(ImGuiCol_PlotLines, mean_colour);
    ImGui::PlotLines("##ga_mean", mean.data(), static_cast<int>(mean.size()), 0, overlay, lo, hi,
                     size);
    ImGui::PopStyleColor();
    ImGui::SetCursorScreenPos(at);
    ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_PlotLines, best_colour);
    ImGui::PlotLines("##ga_best", best.data(), static_cast<int>(best.size()), 0, nullptr, lo, hi,
                     size);
    ImGui::PopStyleColor(2);
    tooltip(
        "The fitness F = k1*S1 + k2*S2 + k3*S3 (to minimise) of the population's best "
        "genome (orange) and its mean (blue) per generation; generation 0 is the initial "
        "population, which holds the all-ones genome 'grow everywhere'. Survival is elitist, "
        "so the best never rises.");
    ImGui::TextColored(best_colour, "best %.7g -> %.7g",
                       petal.ga_best.empty() ? 0.0 : petal.ga_best.front(),
                       petal.ga_best.empty() ? 0.0 : petal.ga_best.back());
    ImGui::SameLine();
    ImGui::TextColored(mean_colour, "  mean %.7g -> %.7g",
                       petal.ga_mean.empty() ? 0.0 : petal.ga_mean.front(),
                       petal.ga_mean.empty() ? 0.0 : petal.ga_mean.back());
    if (flat) {
        ImGui::TextDisabled("flat: every generation's best and mean are %.6g", shown_lo);
    } else {
        ImGui::TextDisabled("scale: F from %.6g (bottom) to %.6g (top)", shown_lo, shown_hi);
    }
}

// The genome the GA chose for one petal, per control point: four characters, length,
// width, curvature, opening, 1 = grows this frame, 0 = held. Cells with a held channel are
// shaded amber; colliding points are written in red.
void genome_grid(const PetalState& petal) {
    const ImGuiTableFlags flags = ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchSame;
    if (!ImGui::BeginTable("genome", 5, flags)) {
        return;
    }
    ImGui::TableSetupColumn("row", ImGuiTableColumnFlags_WidthFixed, 34.0f);
    for (int j = 0; j < 4; ++j) {
        char name[8];
        std::snprintf(name, sizeof name, "j=%d", j);
        ImGui::TableSetupColumn(name);
    }
    ImGui::TableHeadersRow();
    const char* channels[4] = {"length", "width", "curvature", "opening"};
    for (int i = 3; i >= 0; --i) {  // tip at the top, as the petal stands
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        if (i == 0 || i == 3) {
            ImGui::TextUnformatted(i == 0 ? "base" : "tip");
        } else {
            ImGui::Text("i=%d", i);
        }
        for (int j = 0; j < 4; ++j) {
            const std::size_t k = static_cast<std::size_t>(i * 4 + j);
            ImGui::TableSetColumnIndex(j + 1);
            char code[5] = "1111";
            bool held = false;
            for (std::size_t c = 0; c < 4; ++c) {
                const std::size_t bit = k * 4 + c;
                if (bit < petal.genome.size() && petal.genome[bit] == 0) {
                    code[c] = '0';
                    held = true;
                }
            }
            if (held) {
                ImGui::TableSetBgColor(ImGuiTableBgTarget_CellBg, IM_COL32(150, 105, 20, 150));
            }
            if (petal.colliding[k]) {
                ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s !", code);
            } else {
                ImGui::TextUnformatted(code);
            }
            if (ImGui::IsItemHovered()) {
                ImGui::BeginTooltip();
                ImGui::Text("P%d%d%s", i, j, petal.colliding[k] ? ": its region collides" : "");
                const std::array<double, 4> lag =
                    k < petal.lag.size() ? petal.lag[k] : std::array<double, 4>{};
                for (std::size_t c = 0; c < 4; ++c) {
                    ImGui::Text("%-9s %s, held %.3f s in all", channels[c],
                                code[c] == '1' ? "grows" : "held ", lag[c]);
                }
                ImGui::EndTooltip();
            }
        }
    }
    ImGui::EndTable();
}

// Collision detection and avoidance (THESIS.md ch. 7, app. A "Enable collision
// detection"): the switches, the GA's parameters, and what it did in the frame shown.
void collision_section(AppState& state) {
    CollisionParams& col = state.params.collision;
    GaParams& ga = col.ga;
    bool changed = false;
    // In a scene, the scene's switch turns detection on for every flower.
    const bool scene_detects = state.scene && state.scene->params.collision;
    changed |= ImGui::Checkbox(state.scene ? "Collision detection for this flower##ga"
                                           : "Enable collision detection (K)##ga",
                               &col.enabled);
    tooltip(
        "Each frame, petals in priority order try to grow; where one would meet a petal "
        "already placed, the genetic algorithm chooses which growth directions (4 bits per "
        "control point) it may use this frame (thesis ch. 7). Key: K");
    if ((col.enabled || scene_detects) && !state.params.physics.enabled) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                           "Avoidance needs the physics model (Physics > Model): with the "
                           "kinematic model, detection still runs and marks colliding points, "
                           "but nothing holds growth.");
        ImGui::PopTextWrapPos();
    }

    const Flower& flower = state.edited();
    update_exact_pairs(state, flower);
    const ImVec4 bad(1.0f, 0.4f, 0.35f, 1.0f), good(0.6f, 0.9f, 0.6f, 1.0f);
    ImGui::TextColored(state.exact_pairs.empty() ? good : bad,
                       "Intersecting petal pairs (exact): %zu", state.exact_pairs.size());
    tooltip(("The ground truth for the frame shown: every pair of petals whose surfaces (" +
             std::to_string(kExactCheckSteps) +
             " forward-differencing steps a side) intersect, by an exact triangle test. Computed "
             "once per frame shown.")
                .c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("(%.1f ms)", state.exact_ms);
    if (!state.exact_pairs.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(bad, "  %s", pair_list(state.exact_pairs).c_str());
        ImGui::PopTextWrapPos();
    }
    if (col.enabled || scene_detects) {
        ImGui::Text("Touching pairs (hierarchy): %zu", flower.collisions.size());
        tooltip(
            "Petal pairs the detection hierarchy found touching in this frame: convex hulls of "
            "control points (GJK), de Casteljau subdivision to the depth below, triangle "
            "leaves. It is conservative: hulls can touch where the surfaces do not.");
        if (!flower.collisions.empty()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextDisabled("  %s", pair_list(flower.collisions).c_str());
            ImGui::PopTextWrapPos();
        }
    } else {
        ImGui::TextDisabled("Touching pairs (hierarchy): detection is off");
    }

    subheading("Response");
    int response = col.response == CollisionResponse::GeneticAlgorithm ? 0 : 1;
    changed |= ImGui::RadioButton("genetic algorithm", &response, 0);
    tooltip(
        "Thesis ch. 7: a GA over genomes of 64 bits (length, width, curvature, opening per "
        "control point; 1 = grows this frame) minimising F = k1*S1 + k2*S2 + k3*S3");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("penalty springs", &response, 1);
    tooltip(
        "For comparison: no GA; penalty springs push the offending points apart, with the "
        "stiffness below");
    col.response = response == 0 ? CollisionResponse::GeneticAlgorithm : CollisionResponse::Penalty;
    const bool is_ga = col.response == CollisionResponse::GeneticAlgorithm;

    subheading("Genetic algorithm");
    if (!is_ga) {
        ImGui::BeginDisabled();
    }
    ImGui::PushItemWidth(200.0f);
    auto int_slider = [&](const char* label, int& value, ranges::IntRange range, bool logarithmic,
                          const char* help) {
        const int lo = range.lo, hi = range.hi;
        int edited = value;
        ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
        if (logarithmic) {
            flags |= ImGuiSliderFlags_Logarithmic;
        }
        const bool moved = ImGui::SliderInt(label, &edited, lo, hi, "%d", flags);
        tooltip(help);
        if (moved) {
            value = std::clamp(edited, lo, hi);
            changed = true;
        }
    };
    int_slider("Population", ga.population, ranges::kPopulation, true,
               "Genomes in the population, 2 to 4096. The GA runs per petal per frame, so "
               "it is kept small (default 16).");
    int_slider("Generations", ga.generations, ranges::kGenerations, true,
               "At most this many generations per run, 1 to 100000 (default 12)");
    changed |= slider("Crossover", ga.crossover, ranges::kProbability, "%.3f", false,
                      "Probability that a pair of parents is crossed (single-point crossover: "
                      "the children swap tails after a random cut)");
    changed |= slider("Mutation (per bit)", ga.mutation, ranges::kProbability, "%.4f", true,
                      "Probability per bit of a flip (bit-flip mutation); 1/64 = one bit per "
                      "genome on average");
    changed |= slider("Opposite direction", ga.opposite, ranges::kProbability, "%.3f", false,
                      "Probability per child of the thesis's perturbation 'to the opposite "
                      "growth direction': one control point's four bits all turned over");
    int selection = ga.selection == Selection::Tournament ? 0 : 1;
    const char* selections[2] = {"tournament", "roulette"};
    if (ImGui::Combo("Selection", &selection, selections, 2)) {
        ga.selection = selection == 0 ? Selection::Tournament : Selection::Roulette;
        changed = true;
    }
    tooltip(
        "How parents are chosen: the best of a few random contestants (tournament), or "
        "with probability growing with fitness (roulette wheel)");
    if (ga.selection != Selection::Tournament) {
        ImGui::BeginDisabled();
    }
    int_slider("Tournament size", ga.tournament, ranges::kTournament, false,
               "Contestants per tournament, 1 to 64: more is greedier (1: random parents)");
    if (ga.selection != Selection::Tournament) {
        ImGui::EndDisabled();
    }
    int_slider("Stall", ga.stall, ranges::kStall, true,
               "Stop after this many generations without a better best (0: never; run all "
               "the generations)");
    changed |= slider("Stall tolerance", ga.tolerance, ranges::kStallTolerance, "%.3g", true,
                      "A best better by no more than this (in F) counts as no better for the "
                      "stall rule (default 0.1; 0: any gain resets it)");
    ImGui::PopItemWidth();

    subheading("Fitness F = k1*S1 + k2*S2 + k3*S3 (minimised)");
    ImGui::PushItemWidth(200.0f);
    changed |= slider("k1 (collisions)", col.k1, ranges::kFitnessWeight, "%.4g", true,
                      "Weight of S1, the number of colliding control points: large, so "
                      "collisions are avoided at all costs (default 100)");
    changed |= slider("k2 (velocity match)", col.k2, ranges::kFitnessWeight, "%.4g", true,
                      "Weight of S2 = sum |D_i - D_j|, per cm: each point moves as far as the "
                      "matching point of the adjacent petal (velocity matching, default 1)");
    changed |= slider("k3 (centring)", col.k3, ranges::kFitnessWeight, "%.4g", true,
                      "Weight of S3 = sum |V_i . V_c|, per cm: points move perpendicular to "
                      "the horizontal line through the flower centre, so bases stay close and "
                      "tops open along it (flower centring, very small, default 0.01)");
    changed |= slider("Catch-up", col.catch_up, ranges::kCatchUp, "%.2f", false,
                      "Growth the GA held back is made up: a held point's clock runs this much "
                      "faster than the flower's while it is free, until it has caught up (1 = "
                      "up to twice as fast, default; 0 = a petal held early stays behind)");
    changed |= ImGui::Checkbox("Keep a clear genome", &col.keep_genome);
    tooltip(
        "A petal whose last frame's genome still keeps it clear keeps it, with no search "
        "(resting contact); off, the GA runs every frame the petal meets something, as in "
        "the thesis (about twice the time on head-21 and sunflower)");
    ImGui::PopItemWidth();
    if (!is_ga) {
        ImGui::EndDisabled();
    }

    subheading("Detection");
    ImGui::PushItemWidth(200.0f);
    changed |= slider("Clearance (cm)", col.clearance, ranges::kClearance, "%.3f", false,
                      "Avoidance keeps petals at least this far apart, 0 to 1 cm");
    int_slider("Hierarchy depth", col.depth, ranges::kDepth, false,
               "De Casteljau subdivisions of each patch in the detection hierarchy, 0 to 6: "
               "deeper is tighter and slower (each level splits a patch in four)");
    int_slider("Leaf steps", col.leaf_steps, ranges::kLeafSteps, false,
               "Forward-differencing steps per side of a leaf, whose triangles are tested "
               "exactly, 1 to 32");
    if (is_ga) {
        ImGui::BeginDisabled();
    }
    changed |= slider("Penalty (dyn/cm)", col.penalty, ranges::kPenalty, "%.4g", true,
                      "The penalty response's stiffness: dyn per cm of penetration (with the "
                      "penalty response only)");
    if (is_ga) {
        ImGui::EndDisabled();
    }
    ImGui::PopItemWidth();
    if (ImGui::Button("Reset collision settings to preset")) {
        col = state.defaults.collision;
        changed = true;
    }
    tooltip("Put back the collision settings of the preset the app started with.");
    if (changed) {
        state.commit();
    }

    subheading("This frame");
    if (!col.enabled && !scene_detects) {
        ImGui::TextDisabled("Collision detection is off: the GA does not run");
        return;
    }
    const Flower& shown = state.edited();
    std::vector<int> ran;
    for (std::size_t p = 0; p < shown.petals.size(); ++p) {
        if (!shown.petals[p].ga_best.empty()) {
            ran.push_back(static_cast<int>(p));
        }
    }
    int colliding = 0;
    for (const PetalState& petal : shown.petals) {
        colliding +=
            static_cast<int>(std::count(petal.colliding.begin(), petal.colliding.end(), true));
    }
    ImGui::Text("Colliding control points: %d", colliding);
    tooltip(
        "Control points whose regions of the hierarchy collide; with Show control points "
        "(C) their markers are red");
    std::string kept;
    for (std::size_t p = 0; p < shown.petals.size(); ++p) {
        if (shown.petals[p].ga_best.empty() && shown.petals[p].genome.size() == 64) {
            kept += (kept.empty() ? "" : ", ") + std::to_string(p);
        }
    }
    if (!kept.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled("Kept the last frame's genome, still clear (no search): petal %s",
                            kept.c_str());
        ImGui::PopTextWrapPos();
        if (ran.empty()) {
            return;
        }
    }
    if (ran.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled(!(col.enabled || scene_detects)
                                ? "Collision detection is off: the GA does not run"
                            : !is_ga ? "The penalty response is chosen: the GA does not run"
                                     : "The GA did not run this frame: nothing would collide");
        ImGui::PopTextWrapPos();
        return;
    }
    if (std::find(ran.begin(), ran.end(), state.ga_petal) == ran.end()) {
        state.ga_petal = ran.front();
    }
    auto petal_name = [&shown](int p) {
        const PetalState& q = shown.petals[static_cast<std::size_t>(p)];
        return std::string("petal ") + std::to_string(p) + " (" +
               std::to_string(std::max<std::size_t>(q.ga_best.size(), 1) - 1) + " gen.)";
    };
    const std::string preview = petal_name(state.ga_petal);
    ImGui::SetNextItemWidth(170.0f);
    if (ImGui::BeginCombo("Petal", preview.c_str())) {
        for (int p : ran) {
            const std::string name = petal_name(p);
            if (ImGui::Selectable(name.c_str(), p == state.ga_petal)) {
                state.ga_petal = p;
            }
        }
        ImGui::EndCombo();
    }
    tooltip("The petals the GA ran for in this frame (those that would have collided), by index");
    ImGui::SameLine();
    ImGui::TextDisabled("GA ran for %zu of %zu petals", ran.size(), shown.petals.size());
    const PetalState& petal = shown.petals[static_cast<std::size_t>(state.ga_petal)];
    fitness_plot(petal);
    ImGui::TextUnformatted("Chosen genome: length, width, curvature, opening");
    tooltip(
        "Per control point (rows i from base to tip, columns j across), the genome's four "
        "bits: 1 = that channel grows this frame, 0 = held (shaded). A red '!' marks a "
        "colliding point. Hover a cell for how long each channel has been held.");
    genome_grid(petal);
}

// ---- scenes -------------------------------------------------------------------------------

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

// What a flower is called in the lists: its number and its preset's file name.
std::string flower_label(const SceneParams& scene, std::size_t i) {
    const SceneFlower& f = scene.flowers[i];
    std::string name = f.preset;
    if (const auto slash = name.find_last_of('/'); slash != std::string::npos) {
        name = name.substr(slash + 1);
    }
    char text[160];
    std::snprintf(text, sizeof text, "#%zu %s  (%.1f, %.1f)%s", i, name.c_str(),
                  f.placement.offset.x(), f.placement.offset.y(), f.delay > 0.0 ? "  delayed" : "");
    return text;
}

// Where the window's frame time goes (issue 8): the frame rate, then each stage as the mean
// over the last app frames with the worst of them (frame_stats.hpp).
void frame_time_readout(const AppState& state) {
    const StageTotals& t = state.stage_means;
    ImGui::Text("Frame %.2f ms (%.0f fps), worst %.2f ms", t.mean(Stage::Frame), t.fps(),
                t.max(Stage::Frame));
    tooltip(
        "Time for one whole frame of the window: the mean over the last 60 frames, the "
        "frame rate from it, and the slowest of those frames.");
    if (!ImGui::TreeNodeEx("Frame time by stage, mean / worst ms",
                           ImGuiTreeNodeFlags_DefaultOpen)) {
        return;
    }
    static constexpr std::array<const char*, kStages> kStageTips{
        "Growth and physics of the frames computed this app frame (Flower::cost; a scene sums "
        "its flowers, which may run on several threads at once, so the sum can exceed the "
        "frame); frames played back from those kept cost nothing",
        "Collision avoidance on top of the physics in those frames: hierarchy tests, the "
        "genetic algorithm's trial steps, holding points (0 with collision detection off)",
        "Forward differencing of the petals into triangles (a scene's flowers merged first); "
        "only when the frame shown or the view's options change",
        "Handing the triangles, control nets, points, arrows and seeds (and a scene's "
        "obstacles) to OpenGL: glBufferData, CPU clock",
        "The GL draw calls of the view and the panel, until glFinish returns (CPU clock): "
        "llvmpipe, the software OpenGL, renders when the commands are flushed, so this is the "
        "rendering itself. The view (4x multisampled) is rendered again only when it changes; "
        "else its last picture is copied",
        "glfwSwapBuffers: the picture handed to the window (under Xvfb a copy to the X server)",
        "The rest of the frame: events, building the panel, the window title",
        "The whole frame"};
    const ImGuiTableFlags flags = ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg;
    if (ImGui::BeginTable("stages", 4, flags)) {
        // Two stages a row: the first four down the left, the rest down the right.
        constexpr std::size_t kRows = 4;
        for (std::size_t row = 0; row < kRows; ++row) {
            ImGui::TableNextRow();
            for (std::size_t half = 0; half < 2; ++half) {
                const std::size_t k = half * kRows + row;
                if (k + 1 >= kStages) {  // the whole frame is the line above
                    continue;
                }
                const auto stage = static_cast<Stage>(k);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(kStageNames[k]);
                tooltip(kStageTips[k]);
                ImGui::TableNextColumn();
                ImGui::Text("%7.2f /%7.2f", t.mean(stage), t.max(stage));
                tooltip(kStageTips[k]);
            }
        }
        ImGui::EndTable();
    }
    ImGui::TreePop();
}

// How the last frame computed divided its cost across the flowers
// (SceneSimulation::flower_seconds): the total and the slowest few.
void scene_cost(AppState& state) {
    const std::vector<double>& seconds = state.scene->sim->flower_seconds();
    double total = 0.0;
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < seconds.size(); ++i) {
        total += seconds[i];
        order.push_back(i);
    }
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return seconds[a] > seconds[b]; });
    std::string slowest;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, order.size()); ++k) {
        char part[48];
        std::snprintf(part, sizeof part, "%s#%zu %.1f", k == 0 ? "" : ", ", order[k],
                      1000.0 * seconds[order[k]]);
        slowest += part;
    }
    ImGui::PushTextWrapPos(0.0f);
    ImGui::Text("Flowers: %.1f ms CPU; slowest %s ms", 1000.0 * total,
                slowest.empty() ? "-" : slowest.c_str());
    ImGui::PopTextWrapPos();
    if (ImGui::IsItemHovered()) {
        ImGui::BeginTooltip();
        ImGui::TextUnformatted(
            "CPU time of each flower in the last scene frame computed (growth, physics, the GA "
            "against its neighbours and the obstacles). Flowers that cannot meet run in "
            "parallel, so the frame's wall time can be less than the total.");
        const double worst = order.empty() ? 0.0 : seconds[order.front()];
        for (std::size_t i = 0; i < seconds.size() && i < 24; ++i) {
            const float share = worst > 0.0 ? static_cast<float>(seconds[i] / worst) : 0.0f;
            char text[48];
            std::snprintf(text, sizeof text, "#%zu  %.2f ms", i, 1000.0 * seconds[i]);
            ImGui::ProgressBar(share, ImVec2(260.0f, 0.0f), text);
        }
        ImGui::EndTooltip();
    }
}

// The Scene section: in single-flower mode a way in; in scene mode the flowers, the
// obstacles, the ground, the scene's switches and the garden generator. Every change
// re-simulates from the frame shown (SceneSimulation::update).
void scene_section(AppState& state) {
    if (!state.scene) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled(
            "One flower. Make a scene of it to add flowers (a garden), obstacles and the "
            "ground, or open a scene file.");
        ImGui::PopTextWrapPos();
        if (ImGui::Button("Make a scene of this flower")) {
            state.enter_scene(state.scene_of_flower(), "");
            state.say("Scene mode: one flower; add flowers, obstacles and the ground below");
        }
        tooltip("The flower as it is becomes flower #0 of a scene, at the origin");
        ImGui::SameLine();
        if (ImGui::Button("Open scene...##scene")) {
            state.open_scene_dialog = true;
        }
        return;
    }
    SceneMode& sc = *state.scene;
    SceneParams& scene = sc.params;
    bool changed = false;
    if (ImGui::Button("Back to one flower")) {
        const Parameters p = state.params;
        const int frame = state.frame;
        if (sc.selected >= 0) {
            state.load(p, "");
            state.say("One flower again: the scene's selected flower");
        } else {
            state.load(io::load_preset(""), "");
            state.say("One flower again: the default");
        }
        state.set_frame(frame);
        return;
    }
    tooltip("Leave the scene; the flower selected (or the default) stays, on its own");

    subheading("Flowers");
    const float rows = static_cast<float>(std::clamp<std::size_t>(scene.flowers.size(), 2, 7));
    if (ImGui::BeginListBox("##flowers",
                            ImVec2(-1.0f, rows * ImGui::GetTextLineHeightWithSpacing() + 6.0f))) {
        for (std::size_t i = 0; i < scene.flowers.size(); ++i) {
            const bool selected = static_cast<int>(i) == sc.selected;
            ImGui::PushID(static_cast<int>(i));
            if (ImGui::Selectable(flower_label(scene, i).c_str(), selected && !sc.move_obstacle)) {
                state.select_flower(static_cast<int>(i));
            }
            ImGui::PopID();
        }
        ImGui::EndListBox();
    }
    tooltip(
        "Pick the flower that the position sliders, the Shift+drag and the sections below "
        "(growth, physics, collision) edit");
    if (ImGui::Button("Add default flower")) {
        add_flower_from(state, "");
    }
    tooltip("A flower of the built-in default preset, 7 cm right of the rightmost");
    ImGui::SameLine();
    if (ImGui::Button("Add from preset...")) {
        state.add_flower_dialog = true;
    }
    tooltip("A flower of a preset file, 7 cm right of the rightmost");
    ImGui::SameLine();
    const bool has_flower = sc.selected >= 0;
    // A scene keeps at least one flower (as its file must).
    const bool can_remove = has_flower && scene.flowers.size() > 1;
    if (!can_remove) {
        ImGui::BeginDisabled();
    }
    if (ImGui::Button("Remove##flower")) {
        const int i = sc.selected;
        scene.flowers.erase(scene.flowers.begin() + i);
        state.commit_scene();
        state.select_flower(std::min(i, static_cast<int>(scene.flowers.size()) - 1));
        state.say("Removed flower #" + std::to_string(i));
    }
    tooltip(
        "Take the selected flower out of the scene (the scene starts again from frame 0); "
        "the last flower stays");
    if (!can_remove) {
        ImGui::EndDisabled();
    }
    if (sc.selected >= 0) {
        SceneFlower& f = scene.flowers[static_cast<std::size_t>(sc.selected)];
        ImGui::PushID("placement");
        changed |= drag_vec3("Position (cm)", f.placement.offset, 0.05f, 1000.0,
                             "Where the flower's base stands, x, y, z in cm (z up). Shift + "
                             "left drag in the view moves it on the ground.");
        changed |= slider("Yaw (deg)", f.placement.yaw_deg, -180.0, 180.0, "%.1f", false,
                          "The flower turned about the vertical, degrees");
        changed |= slider("Scale", f.placement.scale, 0.1, 10.0, "%.2f", true,
                          "The flower's size: a uniform scale of its preset's centimetres");
        const double duration = scene.interval * std::max(0, scene.frames - 1);
        if (slider("Delay (s)", f.delay, 0.0, std::max(duration, scene.interval), "%.2f", false,
                   "It starts growing this many seconds after the scene (rounded to frames); "
                   "a change starts the scene again from frame 0")) {
            changed = true;
        }
        ImGui::PopID();
    }

    subheading("Obstacles");
    if (!scene.obstacles.empty()) {
        const float orows =
            static_cast<float>(std::clamp<std::size_t>(scene.obstacles.size(), 1, 5));
        if (ImGui::BeginListBox(
                "##obstacles",
                ImVec2(-1.0f, orows * ImGui::GetTextLineHeightWithSpacing() + 6.0f))) {
            for (std::size_t o = 0; o < scene.obstacles.size(); ++o) {
                const Obstacle& ob = scene.obstacles[o];
                char label[96];
                std::snprintf(label, sizeof label, "#%zu %s at (%.1f, %.1f, %.1f)", o,
                              ob.shape == ObstacleShape::Sphere ? "sphere" : "box", ob.centre.x(),
                              ob.centre.y(), ob.centre.z());
                ImGui::PushID(static_cast<int>(o));
                if (ImGui::Selectable(label,
                                      static_cast<int>(o) == sc.obstacle && sc.move_obstacle)) {
                    sc.obstacle = static_cast<int>(o);
                    sc.move_obstacle = true;
                }
                ImGui::PopID();
            }
            ImGui::EndListBox();
        }
        tooltip("Pick the obstacle the sliders below and the Shift+drag edit");
    }
    auto add_obstacle = [&](ObstacleShape shape) {
        Obstacle ob;
        ob.shape = shape;
        ob.radius = 1.5;
        ob.half = Vec3(1.5, 1.5, 1.5);
        // Beside the selected flower (or the origin), resting on the ground.
        Vec3 at = has_flower ? scene.flowers[static_cast<std::size_t>(sc.selected)].placement.offset
                             : Vec3::Zero();
        at += Vec3(3.5, -3.5, 0.0);
        at.z() = (scene.ground.enabled ? scene.ground.height : at.z()) + 1.5;
        ob.centre = at;
        scene.obstacles.push_back(ob);
        sc.obstacle = static_cast<int>(scene.obstacles.size()) - 1;
        sc.move_obstacle = true;
        changed = true;
    };
    if (ImGui::Button("Add sphere")) {
        add_obstacle(ObstacleShape::Sphere);
    }
    tooltip(
        "A sphere of radius 1.5 cm beside the selected flower; petals grow round it with "
        "collision detection on");
    ImGui::SameLine();
    if (ImGui::Button("Add box")) {
        add_obstacle(ObstacleShape::Box);
    }
    tooltip("A 3 cm cube beside the selected flower; turn it with Yaw");
    const bool has_obstacle =
        sc.obstacle >= 0 && sc.obstacle < static_cast<int>(scene.obstacles.size());
    ImGui::SameLine();
    if (!has_obstacle) {
        ImGui::BeginDisabled();
    }
    if (ImGui::Button("Remove##obstacle")) {
        scene.obstacles.erase(scene.obstacles.begin() + sc.obstacle);
        sc.obstacle = std::min(sc.obstacle, static_cast<int>(scene.obstacles.size()) - 1);
        changed = true;
    }
    tooltip("Take the selected obstacle out of the scene");
    if (!has_obstacle) {
        ImGui::EndDisabled();
    } else if (sc.obstacle < static_cast<int>(scene.obstacles.size())) {
        Obstacle& ob = scene.obstacles[static_cast<std::size_t>(sc.obstacle)];
        ImGui::PushID("obstacle");
        changed |= drag_vec3("Centre (cm)", ob.centre, 0.05f, 1000.0,
                             "The obstacle's centre, x, y, z in cm. Shift + left drag in the "
                             "view moves it on the ground.");
        if (ob.shape == ObstacleShape::Sphere) {
            changed |= slider("Radius (cm)", ob.radius, 0.05, 100.0, "%.2f", true,
                              "The sphere's radius in cm");
        } else {
            Vec3 size = 2.0 * ob.half;
            if (drag_vec3("Size (cm)", size, 0.05f, 200.0,
                          "The box's width, depth and height in cm, along its own axes")) {
                ob.half = (0.5 * size).cwiseMax(Vec3::Constant(0.025));
                changed = true;
            }
            changed |= slider("Yaw (deg)##box", ob.yaw_deg, -180.0, 180.0, "%.1f", false,
                              "The box turned about the vertical, degrees");
        }
        ImGui::PopID();
    }

    subheading("Ground and collisions");
    changed |= ImGui::Checkbox("Ground", &scene.ground.enabled);
    tooltip(
        "A ground plane (drawn grey): petals that reach it are flagged, and with "
        "avoidance they keep above it");
    if (scene.ground.enabled) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(140.0f);
        changed |= drag("Height (cm)##ground", scene.ground.height, -1000.0, 1000.0, 0.02f, "%.2f",
                        "The ground's height, z in cm");
    }
    changed |= ImGui::Checkbox("Collision detection (K)##scene", &scene.collision);
    tooltip(
        "Collision detection for the whole scene: between flowers, with the obstacles and "
        "the ground; with physics, the GA keeps them apart (each flower's own settings in "
        "\"Collision avoidance (GA)\"). Key: K");
    ImGui::SameLine();
    int threads = scene.threads;
    ImGui::SetNextItemWidth(110.0f);
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (ImGui::SliderInt("Threads", &threads, 0, std::max(cores, 1), threads == 0 ? "all" : "%d")) {
        scene.threads = std::clamp(threads, 0, 256);
        sc.sim->update(scene, state.frame);  // the result does not depend on it
        state.frames_dropped();
    }
    tooltip(
        "Worker threads for flowers that cannot meet (0: every core); the result is the "
        "same for any number");
    if (state.detecting()) {
        const SceneFrame& shown = sc.sim->frame(state.frame);
        int flowers = 0, obstacles = 0, ground = 0;
        for (const SceneContact& c : shown.contacts) {
            (c.other_flower >= 0 ? flowers : c.other >= 0 ? obstacles : ground) += 1;
        }
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(shown.contacts.empty() ? ImVec4(0.6f, 0.9f, 0.6f, 1.0f)
                                                  : ImVec4(1.0f, 0.4f, 0.35f, 1.0f),
                           "This frame: %d petal contacts between flowers, %d with obstacles, "
                           "%d with the ground",
                           flowers, obstacles, ground);
        ImGui::PopTextWrapPos();
        tooltip("What the hierarchy finds in the frame shown, in scene coordinates");
    }

    subheading("Garden");
    GardenParams& g = sc.garden;
    int layout = static_cast<int>(g.layout);
    const char* layouts[3] = {"grid", "random", "phyllotaxis"};
    ImGui::SetNextItemWidth(130.0f);
    ImGui::Combo("Layout", &layout, layouts, 3);
    g.layout = static_cast<GardenLayout>(layout);
    tooltip(
        "Grid: rows and columns; random: darts thrown in the area, no two closer than the "
        "spacing; phyllotaxis: Vogel's spiral with the flowers as florets");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110.0f);
    ImGui::SliderInt("Count", &g.count, 1, 100);
    g.count = std::clamp(g.count, 1, 100);
    ImGui::SetNextItemWidth(130.0f);
    drag("Spacing (cm)", g.spacing, 0.5, 200.0, 0.05f, "%.1f",
         "Between neighbours (grid, phyllotaxis), or the least distance (random), cm");
    if (g.layout == GardenLayout::Random) {
        double area[2] = {g.width, g.depth};
        const double lo = 1.0, hi = 1000.0;
        if (ImGui::DragScalarN("Area (cm)", ImGuiDataType_Double, area, 2, 0.2f, &lo, &hi, "%.0f",
                               ImGuiSliderFlags_AlwaysClamp)) {
            g.width = std::clamp(area[0], lo, hi);
            g.depth = std::clamp(area[1], lo, hi);
        }
        tooltip("Random layout: width and depth of the area the flowers are thrown into, cm");
    }
    double scales[2] = {g.scale_min, g.scale_max};
    const double s_lo = 0.1, s_hi = 10.0;
    if (ImGui::DragScalarN("Scale range", ImGuiDataType_Double, scales, 2, 0.01f, &s_lo, &s_hi,
                           "%.2f", ImGuiSliderFlags_AlwaysClamp)) {
        g.scale_min = std::clamp(std::min(scales[0], scales[1]), s_lo, s_hi);
        g.scale_max = std::clamp(std::max(scales[0], scales[1]), s_lo, s_hi);
    }
    tooltip("Each flower's scale, drawn uniformly between these two");
    drag("Delay up to (s)", g.delay_max, 0.0, 3600.0, 0.01f, "%.2f",
         "Each flower starts growing after a delay drawn from 0 to this");
    int seed = static_cast<int>(std::min<std::uint64_t>(g.seed, 1000000));
    ImGui::SetNextItemWidth(110.0f);
    if (ImGui::InputInt("Seed", &seed)) {
        g.seed = static_cast<std::uint64_t>(std::clamp(seed, 0, 1000000));
    }
    tooltip("The random seed of the layout, turns, scales and delays");
    ImGui::SameLine();
    ImGui::Checkbox("Turn", &g.turn);
    tooltip("Each flower turned about the vertical at random");
    if (ImGui::Button("Generate")) {
        SceneFlower base;
        if (has_flower) {
            base = scene.flowers[static_cast<std::size_t>(sc.selected)];
        } else {
            base.params = io::load_preset("");
        }
        std::vector<SceneFlower> flowers = garden(g, base);
        const std::size_t made = flowers.size();
        scene.flowers = std::move(flowers);
        state.commit_scene();
        state.select_flower(made > 0 ? 0 : -1);
        state.camera_reset_requested = true;
        if (made < static_cast<std::size_t>(g.count)) {  // the area is full: said in red
            state.say("Garden: only " + std::to_string(made) + " of " + std::to_string(g.count) +
                          " flowers fit the area at that spacing",
                      true);
        } else {
            state.say("Garden: " + counted(made, "flower"));
        }
        return;
    }
    tooltip(
        "Replace the scene's flowers with a garden of copies of the selected flower (or "
        "the default), each with its own place, turn, scale, delay and seed");
    if (changed) {
        state.commit_scene();
    }
}

}  // namespace

// A modal asking for a file path (Enter accepts, Escape cancels), optionally listing the
// recent presets to pick from.
void path_dialog(AppState& state, const char* title, const char* prompt, const char* accept,
                 bool show_recent, void (*action)(AppState&, const std::string&)) {
    ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing,
                            ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        return;
    }
    ImGui::TextUnformatted(prompt);
    ImGui::SetNextItemWidth(420.0f);
    if (ImGui::IsWindowAppearing()) {
        ImGui::SetKeyboardFocusHere();
    }
    const bool enter =
        ImGui::InputText("##path", &state.path_input, ImGuiInputTextFlags_EnterReturnsTrue);
    if (show_recent && !state.recent.paths().empty()) {
        ImGui::TextDisabled("Recent:");
        for (const std::string& p : state.recent.paths()) {
            if (ImGui::Selectable(p.c_str(), p == state.path_input)) {
                state.path_input = p;
            }
        }
    }
    if (ImGui::Button(accept) || enter) {
        action(state, state.path_input);
        ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
}

// Queues a long export or generation over the whole animation.
void start_job(AppState& state, Job::Kind kind, const std::string& path) {
    auto job = std::make_unique<Job>();
    job->kind = kind;
    job->path = path;
    job->last = state.frame_count() - 1;
    job->width = state.export_width;
    job->height = state.export_height;
    state.job = std::move(job);
}

void draw_dialogs(AppState& state) {
    if (state.open_dialog) {
        ImGui::OpenPopup("Open preset");
        state.path_input = state.preset_path;
        state.open_dialog = false;
    }
    if (state.save_dialog) {
        ImGui::OpenPopup("Save preset as");
        state.path_input = state.preset_path.empty() ? "my-flower.json" : state.preset_path;
        state.save_dialog = false;
    }
    if (state.open_scene_dialog) {
        ImGui::OpenPopup("Open scene");
        state.path_input = state.scene ? state.scene->path : "";
        state.open_scene_dialog = false;
    }
    if (state.save_scene_dialog) {
        ImGui::OpenPopup("Save scene as");
        state.path_input =
            state.scene && !state.scene->path.empty() ? state.scene->path : "my-scene.json";
        state.save_scene_dialog = false;
    }
    if (state.add_flower_dialog) {
        ImGui::OpenPopup("Add flower from preset");
        state.path_input.clear();
        state.add_flower_dialog = false;
    }
    const ImVec2 centre = ImGui::GetMainViewport()->GetCenter();
    path_dialog(state, "Open preset", "Preset file (JSON):", "Open", true, open_preset);
    path_dialog(state, "Save preset as", "Save every parameter to (JSON):", "Save", false,
                save_preset_to);
    path_dialog(state, "Open scene", "Scene file (JSON):", "Open", false,
                [](AppState& s, const std::string& path) { open_scene(s, path); });
    path_dialog(state, "Save scene as",
                state.scene ? "Save the scene, every flower whole, to (JSON):"
                            : "Save this flower as a one-flower scene to (JSON):",
                "Save", false, save_scene_to);
    path_dialog(state, "Add flower from preset", "Preset file (JSON; empty: the default):", "Add",
                true, add_flower_from);
    if (state.povray.running()) {
        ImGui::SetNextWindowPos(centre, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("POV-Ray", nullptr,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
        ImGui::Text("Rendering %s ...", state.povray.image().c_str());
        ImGui::ProgressBar(-1.0f * static_cast<float>(ImGui::GetTime()), ImVec2(320.0f, 0.0f),
                           "POV-Ray is rendering");
        if (ImGui::Button("Cancel")) {
            state.povray.cancel();
            state.say("Render cancelled; no image was left");
        }
        ImGui::End();
    }
    if (state.show_render && state.render_texture != 0) {
        ImGui::SetNextWindowSize(ImVec2(static_cast<float>(state.render_width) + 20.0f,
                                        static_cast<float>(state.render_height) + 60.0f),
                                 ImGuiCond_Appearing);
        ImGui::Begin("POV-Ray render", &state.show_render);
        ImGui::TextUnformatted(state.render_path.c_str());
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const float scale = std::min(avail.x / static_cast<float>(state.render_width),
                                     avail.y / static_cast<float>(state.render_height));
        ImGui::Image(
            reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(state.render_texture)),
            ImVec2(state.render_width * scale, state.render_height * scale));
        ImGui::End();
    }
    if (state.job) {
        const Job& job = *state.job;
        ImGui::SetNextWindowPos(centre, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
        ImGui::Begin("Working", nullptr,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse);
        const char* what = job.kind == Job::Kind::Gif           ? "Writing the GIF"
                           : job.kind == Job::Kind::PngSequence ? "Writing PNG frames"
                                                                : "Generating all frames";
        ImGui::Text("%s: frame %d of %d", what, job.next, job.last + 1);
        ImGui::ProgressBar(static_cast<float>(job.next) / static_cast<float>(job.last + 1),
                           ImVec2(320.0f, 0.0f));
        if (ImGui::Button("Cancel")) {
            state.job.reset();  // a GIF in progress removes its temporary file
            state.say("Cancelled; nothing half-written was left");
        }
        ImGui::End();
    }
}

namespace {

// The sections that edit one flower (in a scene, the selected one): growth rates, petal
// options, centre growth, physics, collision avoidance and the growth curves.
void per_flower_sections(AppState& state) {
    if (ImGui::CollapsingHeader("Petal growth rates", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (channel_table("petal_growth", kPetalRows, state.params.petal.growth.channels.data(),
                          5)) {
            state.commit();
        }
    }

    if (ImGui::CollapsingHeader("Petal options", ImGuiTreeNodeFlags_DefaultOpen)) {
        int petals = state.params.petal.count;
        if (ImGui::SliderInt("Petals", &petals, ranges::kPetals.lo, ranges::kPetals.hi)) {
            state.params.petal.count = std::clamp(petals, ranges::kPetals.lo, ranges::kPetals.hi);
            state.commit();
        }
        tooltip("Number of petals, placed by phyllotaxis after the last seed (1 to 89)");
        if (!is_fibonacci(state.params.petal.count)) {
            ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                               "%d is not a Fibonacci number: petals are spaced by the golden "
                               "angle and the flower will be asymmetrical.",
                               state.params.petal.count);
        } else {
            ImGui::TextDisabled("divergence %.2f deg between successive petals",
                                petal_divergence_deg(state.params.petal.count));
        }
        int seeds = state.params.centre.seeds;
        if (ImGui::SliderInt("Seeds", &seeds, ranges::kSeeds.lo, ranges::kSeeds.hi, "%d",
                             ImGuiSliderFlags_Logarithmic)) {
            state.params.centre.seeds = std::clamp(seeds, ranges::kSeeds.lo, ranges::kSeeds.hi);
            state.commit();
        }
        tooltip("Number of seeds in the head: seed k at angle k*137.508 deg, radius D*sqrt(k)");
        int shape = static_cast<int>(state.params.petal.shape);
        const char* shapes[6];
        for (std::size_t k = 0; k < kPetalShapeNames.size(); ++k) {
            shapes[k] = kPetalShapeNames[k].second.data();
        }
        if (ImGui::Combo("Shape", &shape, shapes, 6)) {
            state.params.petal.shape = static_cast<PetalShape>(shape);
            if (state.params.petal.shape != PetalShape::User) {
                state.params.petal.control_points = petal_shape(state.params.petal.shape);
            }
            state.commit();
        }
        tooltip(
            "The bud petal's shape (thesis fig. 4.2): picking one replaces the control "
            "points; 'user' keeps what the matrix editor holds.");
    }

    if (ImGui::CollapsingHeader("Flower centre growth")) {
        if (channel_table("centre_growth", kCentreRows, state.params.centre.channels.data(), 3)) {
            state.commit();
        }
    }

    {
        // The stretch read-out rides in the header, so it shows with the section closed.
        const Flower& shown = state.edited();
        char header[80];
        if (!state.sim_error().empty()) {
            std::snprintf(header, sizeof header, "Physics: diverged###Physics");
        } else if (shown.physics) {
            std::snprintf(header, sizeof header, "Physics: strain %.1f %%###Physics",
                          100.0 * shown.max_strain());
        } else {
            std::snprintf(header, sizeof header, "Physics: off (kinematic)###Physics");
        }
        if (ImGui::CollapsingHeader(header)) {
            physics_section(state);
        }
    }

    {
        const char* header =
            state.params.collision.enabled || (state.scene && state.scene->params.collision)
                ? "Collision avoidance (GA): on###Collision"
                : "Collision avoidance (GA): off###Collision";
        if (ImGui::CollapsingHeader(header)) {
            collision_section(state);
        }
    }

    if (ImGui::CollapsingHeader("Growth curves")) {
        growth_curves(state);
    }
}

}  // namespace

void draw_panel(AppState& state) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(430, ImGui::GetIO().DisplaySize.y - 20.0f),
                             ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Anthesis")) {  // collapsed: nothing to draw, nothing covered
        state.panel_width = 0.0f;
        ImGui::End();
        return;
    }

    frame_time_readout(state);
    ImGui::Text("Tessellation %.3f ms, %zu vertices, %zu triangles", state.tessellate_ms,
                state.vertex_count, state.triangle_count);
    tooltip("CPU time of the last forward-differencing pass over the petal.");
    if (state.scene) {
        scene_cost(state);
    }
    ImGui::Separator();

    if (ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (state.scene) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::Text("Scene: %s, %s, %s",
                        state.scene->path.empty() ? "not saved" : state.scene->path.c_str(),
                        counted(state.scene->params.flowers.size(), "flower").c_str(),
                        counted(state.scene->params.obstacles.size(), "obstacle").c_str());
            ImGui::PopTextWrapPos();
        } else {
            ImGui::Text("Preset: %s",
                        state.preset_path.empty() ? "built-in default" : state.preset_path.c_str());
        }
        if (ImGui::Button("Open... (Ctrl+O)")) {
            state.open_dialog = true;
        }
        tooltip(state.scene
                    ? "Load a preset (JSON): the scene is left for that one flower"
                    : "Load a preset (JSON); you can also drop a preset file on the window");
        ImGui::SameLine();
        if (ImGui::Button(state.scene ? "Save scene (Ctrl+S)" : "Save (Ctrl+S)")) {
            state.save_requested = true;
        }
        tooltip(state.scene ? "Save the scene to its file (asks for a name the first time)"
                            : "Save every parameter to the current preset file (asks for a name "
                              "the first time)");
        ImGui::SameLine();
        if (ImGui::Button(state.scene ? "Save flower as..." : "Save as...")) {
            state.save_dialog = true;
        }
        tooltip(state.scene ? "Save the selected flower's parameters as a preset"
                            : "Save every parameter to a new preset file");
        if (ImGui::Button("Open scene...")) {
            state.open_scene_dialog = true;
        }
        tooltip("Load a scene file (JSON): several flowers, obstacles and the ground");
        ImGui::SameLine();
        if (ImGui::Button("Save scene as...")) {
            state.save_scene_dialog = true;
        }
        tooltip(state.scene ? "Save the scene, every flower written whole, to a new file"
                            : "Save this flower as a one-flower scene file");
        if (!state.message.empty()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextColored(state.message_is_error ? ImVec4(1.0f, 0.4f, 0.35f, 1.0f)
                                                      : ImVec4(0.6f, 0.9f, 0.6f, 1.0f),
                               "%s", state.message.c_str());
            ImGui::PopTextWrapPos();
        }
    }

    if (ImGui::CollapsingHeader("Render, Display, GIF")) {
        ImGui::SetNextItemWidth(90.0f);
        ImGui::InputInt("##w", &state.export_width, 0);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90.0f);
        ImGui::InputInt("Image size", &state.export_height, 0);
        state.export_width = std::clamp(state.export_width, 16, 8192);
        state.export_height = std::clamp(state.export_height, 16, 8192);
        tooltip("Width and height in pixels of exported images");
        const bool busy = state.job != nullptr;
        if (busy) {
            ImGui::BeginDisabled();
        }
        if (ImGui::Button("Render")) {
            state.render_requested = true;
        }
        tooltip(
            "Render the current frame with POV-Ray (its own bicubic patches) at the image "
            "size; the scene is kept beside the image as a .pov file");
        ImGui::SameLine();
        if (ImGui::Button("Display")) {
            start_job(state, Job::Kind::GenerateFrames, "");
        }
        tooltip("Generate all frames, then show them one by one (the thesis's display step)");
        ImGui::SetNextItemWidth(220.0f);
        ImGui::InputText("##gif", &state.gif_path);
        ImGui::SameLine();
        if (ImGui::Button("GIF")) {
            start_job(state, Job::Kind::Gif, state.gif_path);
        }
        tooltip("Join all frames into an animated GIF, one frame per time interval");
        ImGui::SetNextItemWidth(220.0f);
        ImGui::InputText("##png", &state.png_pattern);
        ImGui::SameLine();
        if (ImGui::Button("PNG frames")) {
            const std::string error =
                io::check_frame_pattern("PNG frames", state.png_pattern, true);
            if (!error.empty()) {
                state.say(error, true);
            } else {
                start_job(state, Job::Kind::PngSequence, state.png_pattern);
            }
        }
        tooltip("Write every frame as a PNG; the name needs a frame number such as %04d");
        if (busy) {
            ImGui::EndDisabled();
        }
        if (state.scene) {
            if (ImGui::Checkbox("Enable collision detection", &state.scene->params.collision)) {
                state.commit_scene();
            }
        } else if (ImGui::Checkbox("Enable collision detection", &state.params.collision.enabled)) {
            state.commit();
        }
        tooltip(
            "Genetic-algorithm collision avoidance (thesis ch. 7): petals hold the growth "
            "that would make them meet; settings in \"Collision avoidance (GA)\". Key: K");
        if (state.params.collision.enabled && !state.params.physics.enabled) {
            ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                               "Avoidance needs the physics model; detection still runs");
        }
        ImGui::TextDisabled("P saves a screenshot of the view");
    }

    if (ImGui::CollapsingHeader("Animation frames", ImGuiTreeNodeFlags_DefaultOpen)) {
        timeline(state);
    }

    {
        char header[96];
        if (state.scene) {
            std::snprintf(header, sizeof header, "Scene: %s, %s###Scene",
                          counted(state.scene->params.flowers.size(), "flower").c_str(),
                          counted(state.scene->params.obstacles.size(), "obstacle").c_str());
        } else {
            std::snprintf(header, sizeof header, "Scene: one flower###Scene");
        }
        if (ImGui::CollapsingHeader(header, state.scene ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
            scene_section(state);
        }
    }
    if (state.scene) {  // the sections below edit one flower: the selected one
        ImGui::Spacing();
        if (state.scene->selected < 0) {
            ImGui::TextDisabled("No flower selected: add one in the Scene section");
        } else {
            ImGui::TextColored(
                ImVec4(0.95f, 0.8f, 0.45f, 1.0f), "Editing flower %s",
                flower_label(state.scene->params, static_cast<std::size_t>(state.scene->selected))
                    .c_str());
        }
    }
    const bool flower_sections = !state.scene || state.scene->selected >= 0;
    if (flower_sections) {
        per_flower_sections(state);
    }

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
        if (state.params.render.control_points) {
            ImGui::SameLine();
            ImGui::Checkbox("Colliding red", &state.show_colliding);
            tooltip(
                "Draw the markers of control points whose regions collide (collision "
                "detection, key K) red");
        }
        if (ImGui::Checkbox("Show forces (G)", &state.options.forces)) {
            state.geometry_dirty = true;
        }
        tooltip(
            "Arrows at every mass: the growth forces of length, width, curvature and opening, "
            "gravity m*g, and your pull on a dragged point (thesis fig. 6.3). Key: G");
        if (state.options.forces) {
            force_legend(state);
        }
        if (state.params.render.control_points) {
            ImGui::TextDisabled(state.params.physics.enabled
                                    ? "Drag a control point to pull it (left button)"
                                    : "Dragging a point needs the physics model");
        }
        int steps = state.params.render.tessellation;
        if (ImGui::SliderInt("Tessellation", &steps, kMinSteps, kMaxSteps, "%d steps",
                             ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp)) {
            state.params.render.tessellation = steps;
            state.geometry_dirty = true;  // drawing only: the simulation is unchanged
        }
        tooltip(
            "Forward-differencing steps per side of each patch, 1 to 512 (thesis app. "
            "A.2). More steps: a smoother surface and more vertices.");
        if (ImGui::Button("Frame flower (F)")) {
            state.frame_requested = true;
        }
        tooltip("Point the camera at the whole flower and fit it in the view.");
    }

    if (flower_sections && ImGui::CollapsingHeader("Control points (cm)")) {
        ImGui::TextWrapped(
            "The bud petal's 16 control points, one matrix per axis: x across "
            "the width, y the depth (curvature), z along the length.");
        BezierPatch& patch = state.params.petal.control_points;
        bool changed = control_point_table("x (width)", 0, patch);
        changed |= control_point_table("y (depth)", 1, patch);
        changed |= control_point_table("z (length)", 2, patch);
        if (changed) {
            state.params.petal.shape = PetalShape::User;  // edited by hand now
            state.commit();
        }
        if (ImGui::Button("Reset to preset")) {
            state.params.petal.control_points = state.defaults.petal.control_points;
            state.params.petal.shape = state.defaults.petal.shape;
            state.commit();
        }
        tooltip("Put back the control points of the preset the app started with.");
    }

    if (ImGui::CollapsingHeader("Controls")) {
        ImGui::BulletText("Left drag: orbit   Right or Shift+left drag: pan");
        ImGui::BulletText("Wheel: zoom   F: frame the flower");
        ImGui::BulletText("Space: play/pause   Left/Right: step   Home/End: bud/open");
        ImGui::BulletText("B: control net   C: control points   G: forces   Ctrl+Q: quit");
        ImGui::BulletText("K: collision detection and avoidance (the GA) on/off");
        ImGui::BulletText("Left drag on a control point (C): pull it (physics, one flower)");
        ImGui::BulletText("Scene: Shift+left drag moves the flower or obstacle nearest the");
        ImGui::TextUnformatted("      cursor (else the one selected) on the ground; right");
        ImGui::TextUnformatted("      drag pans; K: the scene's collision detection");
    }
    state.panel_width = ImGui::GetWindowPos().x + ImGui::GetWindowWidth();
    ImGui::End();
}

}  // namespace anthesis::app
