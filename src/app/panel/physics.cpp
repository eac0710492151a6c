// The Physics section (the mass-spring model's settings) and the force arrows' legend.
#include "app/panel/sections.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace anthesis::app {

// The physics model (MODEL.md §7–§8): every edit re-simulates from the current frame
// (§14.2), as the growth rates do.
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
    if (reset_button("Reset physics to preset",
                     "Put back the physics settings of the preset the app started with.")) {
        ph = state.defaults.physics;
        changed = true;
    }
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

}  // namespace anthesis::app
