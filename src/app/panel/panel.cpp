// The Dear ImGui control panel: the window, its file and view sections, and the sections that
// edit one flower; each other section has its own file in app/panel/.
#include "app/panel/sections.hpp"

#include "app/actions.hpp"
#include "app/panel.hpp"
#include "app/view_quality.hpp"
#include "io/frame_pattern.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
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

// A combo of the named petal shapes; true when another was picked.
bool shape_combo(const char* label, PetalShape& shape) {
    std::array<const char*, kPetalShapeNames.size()> names{};
    for (std::size_t k = 0; k < kPetalShapeNames.size(); ++k) {
        names[k] = kPetalShapeNames[k].second.data();
    }
    int picked = static_cast<int>(shape);
    if (!ImGui::Combo(label, &picked, names.data(), static_cast<int>(names.size()))) {
        return false;
    }
    shape = static_cast<PetalShape>(picked);
    return true;
}

// Stamens and the pistil (MODEL.md §19.5): drawn from each frame, so a change redraws and
// recomputes nothing.
void stamen_controls(AppState& state) {
    StamenParams& st = state.params.stamens;
    bool changed = ImGui::Checkbox("Stamens", &st.enabled);
    tooltip(
        "A ring of stamens round a pistil, for a flower that is not a composite head: they "
        "lean out and lengthen as the petals open");
    if (st.enabled) {
        int count = st.count;
        if (ImGui::SliderInt("Stamen count", &count, ranges::kStamens.lo, 400)) {
            st.count = std::clamp(count, ranges::kStamens.lo, ranges::kStamens.hi);
            changed = true;
        }
        tooltip("How many stamens, placed by the golden angle in their ring");
        changed |= slider("Stamen length (cm)", st.length, 0.05, 3.0, "%.2f", false,
                          "A grown filament's length; it grows from 40% as the flower opens");
        changed |= slider("Stamen spread (deg)", st.spread_deg, ranges::kStamenSpread, "%.0f",
                          false, "How far the outer stamens lean out once the flower is open");
        changed |= slider("Pistil (cm)", st.pistil, 0.0, 2.0, "%.2f", false,
                          "The pistil's height in the middle (0: none)");
        changed |= ImGui::Checkbox("Versatile anthers", &st.versatile);
        tooltip(
            "Each anther hinged at its middle across the filament's tip, as a lily's, "
            "instead of standing on it");
    }
    if (changed) {
        state.commit();
    }
}

// What is drawn on the petals beyond their colour map (MODEL.md §20.4–20.5): spots, the
// bud's green, the band along the midrib, and the sepals drawn as petals (tepals). Drawing
// only.
void petal_mark_controls(AppState& state) {
    PetalLook& p = state.params.look.petal;
    bool changed = false;
    int spots = p.spots.count;
    if (ImGui::SliderInt("Spots", &spots, ranges::kSpots.lo, 400)) {
        p.spots.count = std::clamp(spots, ranges::kSpots.lo, ranges::kSpots.hi);
        changed = true;
    }
    tooltip(
        "Seeded dark spots on the petals' inner face, as a lily's tepals carry them, thinning "
        "out towards the tip and the margins (0: none)");
    if (p.spots.count > 0) {
        changed |= slider("Spot size", p.spots.size, ranges::kSpotSize, "%.3f", false,
                          "The largest spot's radius, of the petal's length");
    }
    changed |= slider("Bud green", p.bud.amount, ranges::kBudAmount, "%.2f", false,
                      "How green the petals are while the flower is closed, fading as they "
                      "open (0: they have their colours from the start)");
    changed |= slider("Midrib band", p.midrib.width, ranges::kMidribWidth, "%.2f", false,
                      "A band of the midrib colour from the base along the midline, this share "
                      "of the half-width at the base (0: none; a lily's green nectary furrow)");
    if (state.params.sepals.enabled) {
        changed |= ImGui::Checkbox("Sepals as petals", &state.params.look.petaloid_sepals);
        tooltip(
            "Draw the sepal whorl with the petals' colours, midrib and spots (tepals, as a "
            "lily's outer three) instead of the bracts' green");
    }
    if (changed) {
        state.commit();
    }
}

// The petal's outline and its seeded variation (MODEL.md §20), under the shape.
void outline_controls(AppState& state) {
    PetalOutline& o = state.params.petal.outline;
    int kind = static_cast<int>(o.kind);
    std::array<const char*, kOutlineNames.size()> kinds{};
    for (std::size_t k = 0; k < kOutlineNames.size(); ++k) {
        kinds[k] = kOutlineNames[k].second.data();
    }
    bool changed = false;
    if (ImGui::Combo("Outline", &kind, kinds.data(), static_cast<int>(kinds.size()))) {
        o.kind = static_cast<OutlineKind>(kind);
        changed = true;
    }
    tooltip(
        "How the petal's tip is cut: entire, one notch (cosmos), rounded teeth (a daisy's "
        "ray) or a fringe of pointed teeth (a carnation); the mesh follows the cut");
    if (o.kind != OutlineKind::Entire) {
        if (o.kind != OutlineKind::Notched) {
            int teeth = o.teeth;
            if (ImGui::SliderInt("Teeth", &teeth, ranges::kOutlineTeeth.lo,
                                 ranges::kOutlineTeeth.hi)) {
                o.teeth = std::clamp(teeth, ranges::kOutlineTeeth.lo, ranges::kOutlineTeeth.hi);
                changed = true;
            }
            tooltip("Teeth across the tip");
        }
        changed |= slider("Cut depth", o.depth, ranges::kOutlineDepth, "%.2f", false,
                          "How deep the cut goes, as a share of the petal's length");
    }
    PetalVariation& v = state.params.petal.variation;
    changed |= slider("Vary length", v.length, ranges::kVariationLength, "%.2f", false,
                      "Each petal's growth in length differs by up to this share (seeded)");
    changed |= slider("Vary twist (deg)", v.twist_deg, ranges::kVariationTwist, "%.0f", false,
                      "Each open petal's tip turns about its midline by up to this (seeded)");
    changed |= slider("Vary droop (deg)", v.droop_deg, ranges::kVariationDroop, "%.0f", false,
                      "Each open petal bends out towards its tip by up to this (seeded)");
    if (changed) {
        state.commit();
    }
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

constexpr ChannelRow kSepalRows[5] = {
    {"length", "factor of the bud's length", "How long the sepal grows", ranges::kPetalChannels[0]},
    {"width", "factor of the bud's width", "How wide the sepal grows", ranges::kPetalChannels[1]},
    {"curvature", "factor of the bud's depth",
     "How far the sepal's tip stays curled over the bud; below 1 it straightens",
     ranges::kPetalChannels[2]},
    {"open", "degrees at the base hinge",
     "The sepals' opening: faster than the petals' so they open first; past 90 they bend back",
     ranges::kPetalChannels[3]},
    {"mass", "grams", "The sepal's mass, which grows to its maximum", ranges::kPetalChannels[4]},
};

constexpr ChannelRow kCentreRows[3] = {
    {"spacing D", "cm", "Seed spacing: seed k sits at r = D*sqrt(k)", ranges::kCentreChannels[0]},
    {"cone h", "cm per seed", "Cone height: the centre rises h per seed above the rim",
     ranges::kCentreChannels[1]},
    {"seed radius", "cm", "Radius of each seed sphere", ranges::kCentreChannels[2]},
};

// Where the window's frame time goes (MODEL.md §15): the frame rate, then each stage as the mean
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
        if (shape_combo("Shape", state.params.petal.shape)) {
            if (state.params.petal.shape != PetalShape::User) {
                state.params.petal.control_points = petal_shape(state.params.petal.shape);
            }
            state.commit();
        }
        tooltip(
            "The bud petal's shape (thesis fig. 4.2): picking one replaces the control "
            "points; 'user' keeps what the matrix editor holds.");
        outline_controls(state);
    }

    if (ImGui::CollapsingHeader(state.params.sepals.enabled ? "Sepals: on###Sepals"
                                                            : "Sepals: off###Sepals")) {
        SepalParams& s = state.params.sepals;
        if (ImGui::Checkbox("Sepals (or bracts)", &s.enabled)) {
            state.commit();
        }
        tooltip(
            "A whorl of green sepals (a composite head's involucral bracts) outside the "
            "petals: closed over the bud at frame 0, opening first; collision avoidance "
            "treats them as petals");
        int count = s.count;
        if (ImGui::SliderInt("Sepal count", &count, ranges::kSepals.lo, ranges::kSepals.hi)) {
            s.count = std::clamp(count, ranges::kSepals.lo, ranges::kSepals.hi);
            state.commit();
        }
        if (shape_combo("Sepal shape", s.shape)) {
            if (s.shape != PetalShape::User) {
                s.control_points = sepal_shape(s.shape);
            }
            state.commit();
        }
        tooltip("The bud sepal: ovate (a sepal), lanceolate (a narrow bract) or a petal shape");
        auto slider = [&](const char* label, double& value, const ranges::Range& r,
                          const char* tip) {
            float v = static_cast<float>(value);
            if (ImGui::SliderFloat(label, &v, static_cast<float>(r.lo), static_cast<float>(r.hi))) {
                value = std::clamp(static_cast<double>(v), r.lo, r.hi);
                state.commit();
            }
            tooltip(tip);
        };
        slider("Turn", s.turn, ranges::kSepalTurn,
               "The whorl's turn about the axis, of the petals' divergence (0.5: between petals)");
        slider("Outset (cm)", s.outset, ranges::kSepalOutset,
               "How far outside the petal ring the sepals stand");
        slider("Drop (cm)", s.drop, ranges::kSepalDrop, "How far below the petal ring");
        if (channel_table("sepal_growth", kSepalRows, s.growth.channels.data(), 5)) {
            state.commit();
        }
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
            state.params.collision.enabled || (state.is_scene() && state.doc.scene.collision)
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

// The Edit menu: Undo and Redo naming what they do, and the steps before them.
void edit_menu(AppState& state) {
    if (!ImGui::BeginMenuBar()) {
        return;
    }
    if (ImGui::BeginMenu("Export")) {
        if (ImGui::MenuItem("Export glTF...", "Ctrl+E", false, state.job == nullptr)) {
            state.gltf_dialog = true;
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip(
                "The whole growth as one animated binary glTF file (.glb): every "
                "organ, its materials and the camera, for Blender, game engines "
                "and the browser");
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::vector<std::string> undo = state.editor.undo_labels();
        const std::vector<std::string> redo = state.editor.redo_labels();
        const std::string undo_item = undo.empty() ? "Undo" : "Undo " + undo.front();
        const std::string redo_item = redo.empty() ? "Redo" : "Redo " + redo.front();
        if (ImGui::MenuItem(undo_item.c_str(), "Ctrl+Z", false, !undo.empty() && !state.drag)) {
            state.undo();
        }
        if (ImGui::MenuItem(redo_item.c_str(), "Ctrl+Shift+Z", false,
                            !redo.empty() && !state.drag)) {
            state.redo();
        }
        if (ImGui::BeginMenu("History", undo.size() + redo.size() > 0)) {
            // Newest at the top; a click undoes (or redoes) up to that step.
            for (std::size_t k = redo.size(); k-- > 0;) {
                ImGui::PushID(static_cast<int>(1000000 + k));
                if (ImGui::MenuItem(redo[k].c_str(), nullptr, false)) {
                    for (std::size_t n = 0; n <= k; ++n) {
                        state.redo();
                    }
                }
                ImGui::PopID();
            }
            for (std::size_t k = 0; k < undo.size(); ++k) {
                ImGui::PushID(static_cast<int>(k));
                if (ImGui::MenuItem(undo[k].c_str(), nullptr, k == 0)) {
                    for (std::size_t n = 0; n < k; ++n) {
                        state.undo();
                    }
                }
                ImGui::PopID();
            }
            ImGui::EndMenu();
        }
        ImGui::EndMenu();
    }
    if (state.editor.dirty()) {
        ImGui::TextDisabled("(unsaved)");
    }
    ImGui::EndMenuBar();
}

void draw_panel(AppState& state) {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(430, ImGui::GetIO().DisplaySize.y - 20.0f),
                             ImGuiCond_FirstUseEver);
    if (!ImGui::Begin("Anthesis", nullptr, ImGuiWindowFlags_MenuBar)) {  // collapsed
        state.panel_width = 0.0f;
        ImGui::End();
        return;
    }
    edit_menu(state);

    frame_time_readout(state);
    ImGui::Text("Tessellation %.3f ms, %zu vertices, %zu triangles", state.tessellate_ms,
                state.vertex_count, state.triangle_count);
    tooltip("CPU time of the last forward-differencing pass over the petal.");
    if (state.is_scene()) {
        scene_cost(state);
    }
    ImGui::Separator();

    if (ImGui::CollapsingHeader("File", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (state.is_scene()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::Text("Scene: %s, %s, %s",
                        state.doc.path.empty() ? "not saved" : state.doc.path.c_str(),
                        counted(state.doc.scene.flowers.size(), "flower").c_str(),
                        counted(state.doc.scene.obstacles.size(), "obstacle").c_str());
            ImGui::PopTextWrapPos();
        } else {
            ImGui::Text("Preset: %s",
                        state.doc.path.empty() ? "built-in default" : state.doc.path.c_str());
        }
        if (ImGui::Button("Open... (Ctrl+O)")) {
            state.open_dialog = true;
        }
        tooltip(state.is_scene()
                    ? "Load a preset (JSON): the scene is left for that one flower"
                    : "Load a preset (JSON); you can also drop a preset file on the window");
        ImGui::SameLine();
        if (ImGui::Button(state.is_scene() ? "Save scene (Ctrl+S)" : "Save (Ctrl+S)")) {
            state.save_requested = true;
        }
        tooltip(state.is_scene()
                    ? "Save the scene to its file (asks for a name the first time)"
                    : "Save every parameter to the current preset file (asks for a name "
                      "the first time)");
        ImGui::SameLine();
        if (ImGui::Button(state.is_scene() ? "Save flower as..." : "Save as...")) {
            state.save_dialog = true;
        }
        tooltip(state.is_scene() ? "Save the selected flower's parameters as a preset"
                                 : "Save every parameter to a new preset file");
        if (ImGui::Button("Open scene...")) {
            state.open_scene_dialog = true;
        }
        tooltip("Load a scene file (JSON): several flowers, obstacles and the ground");
        ImGui::SameLine();
        if (ImGui::Button("Save scene as...")) {
            state.save_scene_dialog = true;
        }
        tooltip(state.is_scene() ? "Save the scene, every flower written whole, to a new file"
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
        if (state.is_scene()) {
            if (ImGui::Checkbox("Enable collision detection", &state.doc.scene.collision)) {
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
        if (state.is_scene()) {
            std::snprintf(header, sizeof header, "Scene: %s, %s###Scene",
                          counted(state.doc.scene.flowers.size(), "flower").c_str(),
                          counted(state.doc.scene.obstacles.size(), "obstacle").c_str());
        } else {
            std::snprintf(header, sizeof header, "Scene: one flower###Scene");
        }
        if (ImGui::CollapsingHeader(header,
                                    state.is_scene() ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
            scene_section(state);
        }
    }
    if (state.is_scene()) {  // the sections below edit one flower: the selected one
        ImGui::Spacing();
        if (state.selected < 0) {
            ImGui::TextDisabled("No flower selected: add one in the Scene section");
        } else {
            ImGui::TextColored(
                ImVec4(0.95f, 0.8f, 0.45f, 1.0f), "Editing flower %s",
                flower_label(state.doc.scene, static_cast<std::size_t>(state.selected)).c_str());
        }
    }
    const bool flower_sections = !state.is_scene() || state.selected >= 0;
    if (flower_sections) {
        per_flower_sections(state);
    }

    if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
        int look = state.params.render.look == RenderLook::Plain ? 1 : 0;
        if (ImGui::Combo("Look (L)", &look, "Natural\0Plain (thesis figures)\0")) {
            state.params.render.look = look == 1 ? RenderLook::Plain : RenderLook::Natural;
            state.options.look = look == 1 ? render::Look::Plain : render::Look::Natural;
        }
        tooltip(
            "Natural: a sky and a ground, the sun with its soft shadow, petals with their "
            "colour map and veins that let light through. Plain: the thesis's figures, a "
            "colour gradient on a slate background. Key: L");
        if (state.options.look == render::Look::Natural) {
            render::NaturalLook& n = state.options.natural;
            bool shadows = n.shadow_size > 0;
            if (ImGui::Checkbox("Shadows", &shadows)) {
                n.shadow_size = shadows ? render::NaturalLook{}.shadow_size : 0;
            }
            tooltip(
                "The sun's soft shadow: the petals on the disc and on each other, and "
                "the flower's on the ground.");
            ImGui::SliderFloat("Sun azimuth", &n.sun_azimuth_deg, 0.0f, 360.0f, "%.0f deg");
            tooltip("Where the sun stands round the flower, from +x towards +y.");
            ImGui::SliderFloat("Sun elevation", &n.sun_elevation_deg, 5.0f, 90.0f, "%.0f deg");
            tooltip(
                "How high the sun stands above the horizon: low light glows through "
                "the petals seen against it.");
            stamen_controls(state);
            petal_mark_controls(state);
        }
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
        ImGui::Checkbox("Fast view while moving", &state.fast_view);
        tooltip(
            "While the view changes from frame to frame (turning the camera, playing, a "
            "slider held) and the full picture would slow the window down, draw it without "
            "antialiasing, and smaller if need be; the full picture follows as soon as the "
            "view is still. Off: always the full picture.");
        if (state.fast_view && state.view_level > 0) {
            ImGui::SameLine();
            const ViewLevel& how = kViewLevels[static_cast<std::size_t>(state.view_level)];
            ImGui::TextDisabled("(now %d%%, no antialiasing)",
                                static_cast<int>(std::lround(100.0f * how.scale)));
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
        if (reset_button("Reset to preset",
                         "Put back the control points of the preset the app started with.")) {
            state.params.petal.control_points = state.defaults.petal.control_points;
            state.params.petal.shape = state.defaults.petal.shape;
            state.commit();
        }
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
