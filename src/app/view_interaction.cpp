#include "app/view_interaction.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace anthesis::app {

namespace {

// Where the cursor pulls the held point, in the flower's own frame.
ScenePush push_of(const AppState& state, const Drag& drag) {
    const Placement& at =
        state.doc.scene.flowers[static_cast<std::size_t>(state.selected)].placement;
    const Vec3 world(drag.target.x, drag.target.y, drag.target.z);
    return ScenePush{static_cast<std::size_t>(state.selected),
                     Push{drag.petal, drag.point, at.invert(world)}};
}

// With the control points shown, a left press on a marker of the selected flower (not a
// point the receptacle holds) grabs that point and pulls it towards the cursor in the plane
// through it facing the camera; a paused flower settles under the pull every app frame, a
// playing one grows under it. The whole drag, from the press to the flower settled after
// the release, is one step of the undo history. Returns whether a point is held.
bool drag_points(AppState& state, const View& view, const Pointer& p) {
    state.hover_point = -1;
    SimWorker& worker = state.editor.worker();
    if (state.drag) {
        Drag& drag = *state.drag;
        if (!p.left) {  // released: the point springs back (a paused flower settles)
            worker.set_push(std::nullopt);
            state.drag.reset();
            state.settle_frames = state.playing ? 0 : 45;
            if (state.settle_frames == 0) {
                state.editor.end_drag();
            }
            return false;
        }
        drag.target = view.on_plane(p.x, p.y, drag.origin) + drag.grab_offset;
        worker.set_push(push_of(state, drag));
        if (!state.playing) {
            worker.relax(state.frame);
        }
        return true;
    }
    const auto i = static_cast<std::size_t>(state.selected);
    if (p.over_panel || !state.params.render.control_points || (p.left && !p.pressed) ||
        state.selected < 0 || !state.shown_is_asked()) {
        return false;
    }
    const Placement& at = state.doc.scene.flowers[i].placement;
    const Flower flower = to_world(state.edited(), at);
    const auto pick = pick_point(flower, state.params.petal.shape, view, p.x, p.y);
    if (!pick) {
        return false;
    }
    if (!flower.physics) {
        ImGui::BeginTooltip();
        ImGui::TextUnformatted("Dragging a point needs the physics model (Physics > Model)");
        ImGui::EndTooltip();
        return false;
    }
    state.hover_point = pick->petal * kPatchPoints + pick->point;
    ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
    if (!p.pressed) {
        return false;
    }
    Drag drag;
    drag.petal = pick->petal;
    drag.point = pick->point;
    drag.origin = to_glm(flower.petals[static_cast<std::size_t>(pick->petal)]
                             .patch.p[static_cast<std::size_t>(pick->point)]);
    // The cursor was up to a marker's radius off the point: keep that offset, so the
    // point does not jump when grabbed.
    drag.grab_offset = drag.origin - view.on_plane(p.x, p.y, drag.origin);
    drag.target = drag.origin;
    state.drag = drag;
    state.settle_frames = 0;
    state.editor.begin_drag(state.frame);
    worker.set_push(push_of(state, drag));
    // Frames already computed ahead did not feel the pull: relaxing drops them (and lets
    // this one settle under it), so the frames grown while the point is held do.
    worker.relax(state.frame);
    return true;
}

// A released point springs back: a paused flower settles for a few app frames, and the
// drag's undo step closes once it has.
void settle(AppState& state) {
    if (state.drag || state.settle_frames <= 0) {
        return;
    }
    if (!state.playing) {
        state.editor.worker().relax(state.frame);
    }
    if (--state.settle_frames == 0 || state.playing) {
        state.settle_frames = 0;
        state.editor.end_drag();
    }
}

// A scene, Shift + left drag on the view: the press picks the flower or obstacle whose
// centre on screen is nearest the cursor (within 60 px; else what the panel selected), and
// the drag slides it on the horizontal plane through where it stood, re-simulating from
// the frame shown at every step (one undo step for the whole drag). Returns whether
// something is being moved.
bool move_items(AppState& state, const View& view, const Pointer& p) {
    if (!state.is_scene()) {
        return false;
    }
    SceneParams& params = state.doc.scene;
    if (state.move) {
        MoveDrag& move = *state.move;
        const bool gone = move.obstacle ? move.index >= static_cast<int>(params.obstacles.size())
                                        : move.index >= static_cast<int>(params.flowers.size());
        if (!p.left || gone) {
            state.move.reset();
            return false;
        }
        const auto hit = view.on_horizontal(p.x, p.y, move.plane_z);
        if (!hit) {
            return true;
        }
        const glm::vec2 xy = glm::vec2(*hit) + move.grab_offset;
        const auto i = static_cast<std::size_t>(move.index);
        Vec3& at = move.obstacle ? params.obstacles[i].centre : params.flowers[i].placement.offset;
        // To a hundredth of a millimetre, so a saved scene reads well.
        const double x_cm = std::round(xy.x * 1000.0) / 1000.0;
        const double y_cm = std::round(xy.y * 1000.0) / 1000.0;
        if (x_cm != at.x() || y_cm != at.y()) {
            at.x() = x_cm;
            at.y() = y_cm;
            state.commit_scene(move.moved);
            move.moved = true;
        }
        ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeAll);
        return true;
    }
    if (p.over_panel || !p.pressed || !p.shift || !state.snapshot) {
        return false;
    }
    // The item nearest the cursor on screen: a flower by its box's centre or its base.
    const SceneFrame& frame = *state.snapshot.frame;
    int best = -1;
    bool best_obstacle = false;
    float best_d = 60.0f;
    auto consider = [&](const Vec3& at, int index, bool obstacle) {
        const auto on_screen = view.project(to_glm(at));
        const float d = on_screen ? glm::length(*on_screen - glm::vec2(p.x, p.y)) : 1e9f;
        if (d < best_d) {
            best_d = d;
            best = index;
            best_obstacle = obstacle;
        }
    };
    for (std::size_t i = 0; i < params.flowers.size() && i < frame.flowers.size(); ++i) {
        const Box3 box = to_world(frame.flowers[i], params.flowers[i].placement).bounds();
        if (!box.isEmpty()) {
            consider(box.center(), static_cast<int>(i), false);
        }
        consider(params.flowers[i].placement.offset, static_cast<int>(i), false);
    }
    for (std::size_t o = 0; o < params.obstacles.size(); ++o) {
        consider(params.obstacles[o].centre, static_cast<int>(o), true);
    }
    if (best < 0) {  // nothing near: what the panel selected
        best_obstacle = state.move_obstacle && state.obstacle >= 0;
        best = best_obstacle ? state.obstacle : state.selected;
    }
    if (best < 0) {
        return false;  // an empty scene: the drag pans as usual
    }
    if (best_obstacle) {
        state.obstacle = best;
        state.move_obstacle = true;
    } else if (best != state.selected) {
        state.select_flower(best);
    } else {
        state.move_obstacle = false;
    }
    const auto i = static_cast<std::size_t>(best);
    const Vec3 at = best_obstacle ? params.obstacles[i].centre : params.flowers[i].placement.offset;
    MoveDrag move;
    move.obstacle = best_obstacle;
    move.index = best;
    move.plane_z = static_cast<float>(at.z());
    if (const auto hit = view.on_horizontal(p.x, p.y, move.plane_z)) {
        move.grab_offset =
            glm::vec2(static_cast<float>(at.x()), static_cast<float>(at.y())) - glm::vec2(*hit);
    }
    state.move = move;
    return true;
}

}  // namespace

void interact(AppState& state, const View& view, const Pointer& pointer, float framebuffer_height) {
    const bool dragging = drag_points(state, view, pointer) || move_items(state, view, pointer);
    settle(state);
    if (!pointer.over_panel && !dragging) {
        if (pointer.right || (pointer.left && pointer.shift)) {
            state.camera.pan(pointer.dx, pointer.dy, framebuffer_height);
        } else if (pointer.left) {
            state.camera.orbit(pointer.dx, pointer.dy);
        }
        if (pointer.scroll != 0.0) {
            state.camera.zoom(static_cast<float>(pointer.scroll));
        }
    }
}

}  // namespace anthesis::app
