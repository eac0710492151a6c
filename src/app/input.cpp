#include "app/input.hpp"

#include "app/actions.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <string>

namespace anthesis::app {

namespace {

double g_scroll = 0.0;
std::string g_dropped;  // a file dropped on the window, opened on the next frame

struct KeyEvents {
    bool frame = false, toggle_net = false, toggle_points = false, toggle_forces = false;
    bool toggle_collision = false, toggle_look = false;
    bool quit = false;
    bool play = false, home = false, end = false;
    bool save = false, open = false, screenshot = false, export_gltf = false;
    bool undo = false, redo = false;
    int step = 0;  // frames to step: ←/→
} g_keys;

void on_scroll(GLFWwindow*, double, double dy) {
    g_scroll += dy;
}

void on_drop(GLFWwindow*, int count, const char** paths) {
    if (count > 0) {
        g_dropped = paths[0];
    }
}

void on_key(GLFWwindow*, int key, int, int action, int mods) {
    if (action == GLFW_RELEASE || ImGui::GetIO().WantCaptureKeyboard) {
        return;
    }
    if (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT) {  // steps repeat while held
        g_keys.step += key == GLFW_KEY_LEFT ? -1 : 1;
        return;
    }
    const bool control = (mods & GLFW_MOD_CONTROL) != 0;
    if (control && key == GLFW_KEY_Z) {  // undo repeats while held, as in every editor
        ((mods & GLFW_MOD_SHIFT) != 0 ? g_keys.redo : g_keys.undo) = true;
        return;
    }
    if (control && key == GLFW_KEY_Y) {
        g_keys.redo = true;
        return;
    }
    if (action != GLFW_PRESS) {
        return;
    }
    if (control) {
        g_keys.quit = g_keys.quit || key == GLFW_KEY_Q;
        g_keys.save = g_keys.save || key == GLFW_KEY_S;
        g_keys.open = g_keys.open || key == GLFW_KEY_O;
        g_keys.export_gltf = g_keys.export_gltf || key == GLFW_KEY_E;
        return;
    }
    switch (key) {
        case GLFW_KEY_F:
            g_keys.frame = true;
            break;
        case GLFW_KEY_B:
            g_keys.toggle_net = true;
            break;
        case GLFW_KEY_C:
            g_keys.toggle_points = true;
            break;
        case GLFW_KEY_G:
            g_keys.toggle_forces = true;
            break;
        case GLFW_KEY_K:
            g_keys.toggle_collision = true;
            break;
        case GLFW_KEY_L:
            g_keys.toggle_look = true;
            break;
        case GLFW_KEY_P:
            g_keys.screenshot = true;
            break;
        case GLFW_KEY_SPACE:
            g_keys.play = true;
            break;
        case GLFW_KEY_HOME:
            g_keys.home = true;
            break;
        case GLFW_KEY_END:
            g_keys.end = true;
            break;
        default:
            break;
    }
}

// The window's close button, as Ctrl+Q: unsaved edits are asked about first.
void on_close(GLFWwindow* window) {
    glfwSetWindowShouldClose(window, GLFW_FALSE);
    g_keys.quit = true;
}

}  // namespace

void install_input(GLFWwindow* window) {
    glfwSetScrollCallback(window, on_scroll);
    glfwSetKeyCallback(window, on_key);
    glfwSetDropCallback(window, on_drop);
    glfwSetWindowCloseCallback(window, on_close);
}

double take_scroll() {
    const double s = g_scroll;
    g_scroll = 0.0;
    return s;
}

void apply_input(AppState& state, GLFWwindow* window) {
    const KeyEvents keys = g_keys;
    g_keys = KeyEvents{};
    if (keys.toggle_net) {
        state.params.render.control_net = !state.params.render.control_net;
        state.options.control_net = state.params.render.control_net;
    }
    if (keys.toggle_points) {
        state.params.render.control_points = !state.params.render.control_points;
        state.options.control_points = state.params.render.control_points;
    }
    if (keys.toggle_forces) {
        state.options.forces = !state.options.forces;
    }
    if (keys.toggle_look) {  // L: natural and plain in turn
        state.params.render.look = state.params.render.look == RenderLook::Natural
                                       ? RenderLook::Plain
                                       : RenderLook::Natural;
        state.options.look = state.params.render.look == RenderLook::Plain ? render::Look::Plain
                                                                           : render::Look::Natural;
    }
    if (keys.toggle_collision) {  // K: as the checkbox does, re-simulating from here
        if (state.is_scene()) {   // the scene's switch, for every flower
            state.doc.scene.collision = !state.doc.scene.collision;
            state.commit_scene();
        } else {
            state.params.collision.enabled = !state.params.collision.enabled;
            state.commit();
        }
        state.edit_open = false;  // a key press is a step of its own
    }
    if (keys.undo) {
        state.undo();
    }
    if (keys.redo) {
        state.redo();
    }
    state.frame_requested = state.frame_requested || keys.frame;
    if (keys.play) {
        state.playing = !state.playing;
    }
    state.set_frame(state.frame + keys.step);
    if (keys.home) {
        state.set_frame(0);
    }
    if (keys.end) {
        state.set_frame(state.frame_count() - 1);
    }
    state.save_requested = state.save_requested || keys.save;
    state.open_dialog = state.open_dialog || keys.open;
    state.gltf_dialog = state.gltf_dialog || (keys.export_gltf && !state.job);
    state.screenshot_requested = state.screenshot_requested || keys.screenshot;
    if (keys.quit) {
        ask_to_quit(state);
    }
    if (state.quit) {
        glfwSetWindowShouldClose(window, GLFW_TRUE);
    }
    if (!g_dropped.empty()) {
        const std::string path = g_dropped;
        g_dropped.clear();
        unless_unsaved(state, "open " + path, [&state, path] { open_dropped(state, path); });
    }
}

}  // namespace anthesis::app
