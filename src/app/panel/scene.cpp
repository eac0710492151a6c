// The Scene section: the scene's flowers and obstacles, the garden generator, and where a
// frame's cost goes across flowers.
#include "app/panel/sections.hpp"

#include "app/actions.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace anthesis::app {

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

// How the last frame computed divided its cost across the flowers
// (SceneSimulation::flower_seconds): the total and the slowest few.
void scene_cost(AppState& state) {
    const std::vector<double>& seconds = state.status.flower_seconds;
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
    if (!state.is_scene()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled(
            "One flower. Make a scene of it to add flowers (a garden), obstacles and the "
            "ground, or open a scene file.");
        ImGui::PopTextWrapPos();
        if (ImGui::Button("Make a scene of this flower")) {
            state.make_scene();
            state.say("Scene mode: one flower; add flowers, obstacles and the ground below");
        }
        tooltip("The flower as it is becomes flower #0 of a scene, at the origin");
        ImGui::SameLine();
        if (ImGui::Button("Open scene...##scene")) {
            state.open_scene_dialog = true;
        }
        return;
    }
    SceneParams& scene = state.doc.scene;
    bool changed = false;
    if (ImGui::Button("Back to one flower")) {
        const Parameters p = state.params;
        const int frame = state.frame;
        if (state.selected >= 0) {
            state.load(preset_document(p, ""), "back to one flower");
            state.say("One flower again: the scene's selected flower");
        } else {
            state.load(preset_document(io::load_preset(""), ""), "back to one flower");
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
            const bool selected = static_cast<int>(i) == state.selected;
            ImGui::PushID(static_cast<int>(i));
            if (ImGui::Selectable(flower_label(scene, i).c_str(),
                                  selected && !state.move_obstacle)) {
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
    const bool has_flower = state.selected >= 0;
    // A scene keeps at least one flower (as its file must).
    const bool can_remove = has_flower && scene.flowers.size() > 1;
    if (!can_remove) {
        ImGui::BeginDisabled();
    }
    if (ImGui::Button("Remove##flower")) {
        const int i = state.selected;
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
    if (state.selected >= 0) {
        SceneFlower& f = scene.flowers[static_cast<std::size_t>(state.selected)];
        ImGui::PushID("placement");
        changed |=
            drag_vec3("Position (cm)", f.placement.offset, 0.05f, ranges::kSceneCoordinateSlider.hi,
                      "Where the flower's base stands, x, y, z in cm (z up). Shift + "
                      "left drag in the view moves it on the ground.");
        changed |= slider("Yaw (deg)", f.placement.yaw_deg, ranges::kYawSlider, "%.1f", false,
                          "The flower turned about the vertical, degrees");
        changed |= slider("Scale", f.placement.scale, ranges::kFlowerScaleSlider, "%.2f", true,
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
                if (ImGui::Selectable(
                        label, static_cast<int>(o) == state.obstacle && state.move_obstacle)) {
                    state.obstacle = static_cast<int>(o);
                    state.move_obstacle = true;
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
        Vec3 at = has_flower
                      ? scene.flowers[static_cast<std::size_t>(state.selected)].placement.offset
                      : Vec3::Zero();
        at += Vec3(3.5, -3.5, 0.0);
        at.z() = (scene.ground.enabled ? scene.ground.height : at.z()) + 1.5;
        ob.centre = at;
        scene.obstacles.push_back(ob);
        state.obstacle = static_cast<int>(scene.obstacles.size()) - 1;
        state.move_obstacle = true;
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
        state.obstacle >= 0 && state.obstacle < static_cast<int>(scene.obstacles.size());
    ImGui::SameLine();
    if (!has_obstacle) {
        ImGui::BeginDisabled();
    }
    if (ImGui::Button("Remove##obstacle")) {
        scene.obstacles.erase(scene.obstacles.begin() + state.obstacle);
        state.obstacle = std::min(state.obstacle, static_cast<int>(scene.obstacles.size()) - 1);
        changed = true;
    }
    tooltip("Take the selected obstacle out of the scene");
    if (!has_obstacle) {
        ImGui::EndDisabled();
    } else if (state.obstacle < static_cast<int>(scene.obstacles.size())) {
        Obstacle& ob = scene.obstacles[static_cast<std::size_t>(state.obstacle)];
        ImGui::PushID("obstacle");
        changed |= drag_vec3("Centre (cm)", ob.centre, 0.05f, ranges::kSceneCoordinateSlider.hi,
                             "The obstacle's centre, x, y, z in cm. Shift + left drag in the "
                             "view moves it on the ground.");
        if (ob.shape == ObstacleShape::Sphere) {
            changed |= slider("Radius (cm)", ob.radius, ranges::kSphereRadiusSlider, "%.2f", true,
                              "The sphere's radius in cm");
        } else {
            Vec3 size = 2.0 * ob.half;
            if (drag_vec3("Size (cm)", size, 0.05f, ranges::kBoxSizeSlider.hi,
                          "The box's width, depth and height in cm, along its own axes")) {
                ob.half = (0.5 * size).cwiseMax(Vec3::Constant(0.025));
                changed = true;
            }
            changed |= slider("Yaw (deg)##box", ob.yaw_deg, ranges::kYawSlider, "%.1f", false,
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
        changed |= drag("Height (cm)##ground", scene.ground.height, ranges::kGroundHeightSlider,
                        0.02f, "%.2f", "The ground's height, z in cm");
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
        changed = true;  // the frames stay: the result does not depend on it
    }
    tooltip(
        "Worker threads for flowers that cannot meet (0: every core); the result is the "
        "same for any number");
    if (state.detecting() && state.snapshot) {
        const SceneFrame& shown = *state.snapshot.frame;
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
    GardenParams& g = state.garden;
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
    ImGui::SliderInt("Count", &g.count, ranges::kGardenCountSlider.lo,
                     ranges::kGardenCountSlider.hi);
    g.count = std::clamp(g.count, ranges::kGardenCountSlider.lo, ranges::kGardenCountSlider.hi);
    ImGui::SetNextItemWidth(130.0f);
    drag("Spacing (cm)", g.spacing, ranges::kGardenSpacingSlider, 0.05f, "%.1f",
         "Between neighbours (grid, phyllotaxis), or the least distance (random), cm");
    if (g.layout == GardenLayout::Random) {
        double area[2] = {g.width, g.depth};
        const double lo = ranges::kGardenAreaSlider.lo, hi = ranges::kGardenAreaSlider.hi;
        if (ImGui::DragScalarN("Area (cm)", ImGuiDataType_Double, area, 2, 0.2f, &lo, &hi, "%.0f",
                               ImGuiSliderFlags_AlwaysClamp)) {
            g.width = std::clamp(area[0], lo, hi);
            g.depth = std::clamp(area[1], lo, hi);
        }
        tooltip("Random layout: width and depth of the area the flowers are thrown into, cm");
    }
    double scales[2] = {g.scale_min, g.scale_max};
    const double s_lo = ranges::kFlowerScaleSlider.lo, s_hi = ranges::kFlowerScaleSlider.hi;
    if (ImGui::DragScalarN("Scale range", ImGuiDataType_Double, scales, 2, 0.01f, &s_lo, &s_hi,
                           "%.2f", ImGuiSliderFlags_AlwaysClamp)) {
        g.scale_min = std::clamp(std::min(scales[0], scales[1]), s_lo, s_hi);
        g.scale_max = std::clamp(std::max(scales[0], scales[1]), s_lo, s_hi);
    }
    tooltip("Each flower's scale, drawn uniformly between these two");
    drag("Delay up to (s)", g.delay_max, ranges::kGardenDelaySlider, 0.01f, "%.2f",
         "Each flower starts growing after a delay drawn from 0 to this");
    int seed = static_cast<int>(
        std::min<std::uint64_t>(g.seed, static_cast<std::uint64_t>(ranges::kGardenSeedSlider.hi)));
    ImGui::SetNextItemWidth(110.0f);
    if (ImGui::InputInt("Seed", &seed)) {
        g.seed = static_cast<std::uint64_t>(
            std::clamp(seed, ranges::kGardenSeedSlider.lo, ranges::kGardenSeedSlider.hi));
    }
    tooltip("The random seed of the layout, turns, scales and delays");
    ImGui::SameLine();
    ImGui::Checkbox("Turn", &g.turn);
    tooltip("Each flower turned about the vertical at random");
    if (ImGui::Button("Generate")) {
        SceneFlower base;
        if (has_flower) {
            base = scene.flowers[static_cast<std::size_t>(state.selected)];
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

}  // namespace anthesis::app
