// What the app's menus, keys and drops do with files. Every failure is reported through
// state.say(…, true) and leaves the state as it was.
#pragma once

#include "app/app_state.hpp"
#include "io/atomic_file.hpp"
#include "io/preset.hpp"
#include "io/scene.hpp"

#include <algorithm>
#include <exception>
#include <string>
#include <vector>

namespace anthesis::app {

inline void open_preset(AppState& state, const std::string& path) {
    try {
        const Parameters p = io::load_preset(path);
        state.load(p, path);
        const std::string unlisted = state.recent.add(path);
        state.say("Opened " + path + (unlisted.empty() ? "" : "; but " + unlisted),
                  !unlisted.empty());
    } catch (const io::PresetError& e) {
        state.say(e.what(), true);  // the current flower stays
    }
}

inline void save_preset_to(AppState& state, const std::string& path) {
    if (path.empty()) {
        state.say("Give a file name to save to", true);
        return;
    }
    try {
        io::save_preset(path, state.params);
        state.preset_path = path;
        const std::string unlisted = state.recent.add(path);
        state.say("Saved " + path + (unlisted.empty() ? "" : "; but " + unlisted),
                  !unlisted.empty());
    } catch (const io::IoError& e) {
        state.say(e.what(), true);  // the old file, if any, is untouched
    }
}

// Opens a scene file (--scene, "Open scene..."): a scene that cannot be read is refused
// with the loader's message, and what the app had (a flower or a scene) stays.
inline void open_scene(AppState& state, const std::string& path,
                       const std::vector<std::string>& overrides = {}) {
    try {
        SceneParams scene = io::load_scene(path, overrides);
        state.enter_scene(std::move(scene), path);
        state.say("Opened scene " + path);
    } catch (const std::exception& e) {  // PresetError, IoError
        state.say(e.what(), true);
    }
}

// A file dropped on the window: a scene (a JSON object with "flowers" or "garden") opens
// as a scene, anything else as a preset (whose loader says what is wrong with it).
inline void open_dropped(AppState& state, const std::string& path) {
    bool scene = false;
    try {
        const nlohmann::json doc = io::parse_json(io::read_file(path), path);
        scene = doc.is_object() && (doc.contains("flowers") || doc.contains("garden"));
    } catch (const std::exception&) {
        // not readable or not JSON: the preset loader reports it
    }
    if (scene) {
        open_scene(state, path);
    } else {
        open_preset(state, path);
    }
}

// Saves the scene (in single-flower mode, the flower as a one-flower scene).
inline void save_scene_to(AppState& state, const std::string& path) {
    if (path.empty()) {
        state.say("Give a file name to save the scene to", true);
        return;
    }
    try {
        io::save_scene(path, state.scene ? state.scene->params : state.scene_of_flower());
        if (state.scene) {
            state.scene->path = path;
        }
        state.say("Saved scene " + path);
    } catch (const io::IoError& e) {
        state.say(e.what(), true);
    }
}

// A flower for the scene from a preset file ("" or "default": the built-in default), set
// beside the others: 7 cm right of the rightmost.
inline void add_flower_from(AppState& state, const std::string& path) {
    if (!state.scene) {
        return;
    }
    SceneFlower f;
    try {
        f.params = io::load_preset(path == "default" ? "" : path);
    } catch (const std::exception& e) {  // PresetError, IoError
        state.say(e.what(), true);
        return;
    }
    f.preset = path.empty() ? "default" : path;
    SceneParams& scene = state.scene->params;
    if (!scene.flowers.empty()) {
        double right = scene.flowers.front().placement.offset.x();
        for (const SceneFlower& other : scene.flowers) {
            right = std::max(right, other.placement.offset.x());
        }
        f.placement.offset = Vec3(right + 7.0, 0.0, 0.0);
    }
    scene.flowers.push_back(std::move(f));
    state.commit_scene();
    state.select_flower(static_cast<int>(scene.flowers.size()) - 1);
    state.camera_reset_requested = true;
    state.say("Added flower " + std::to_string(scene.flowers.size() - 1) + " (" +
              (path.empty() ? std::string("default") : path) + ")");
}

}  // namespace anthesis::app
