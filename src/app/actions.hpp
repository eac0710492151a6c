// What the app's menus, keys and drops do with files. Every failure is reported through
// state.say(…, true) and leaves the state as it was.
#pragma once

#include "app/app_state.hpp"
#include "io/atomic_file.hpp"
#include "io/preset.hpp"
#include "io/scene.hpp"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace anthesis::app {

// What is done once unsaved edits are saved or let go: at once when there are none, else
// after the "Save your edits?" dialog (dialogs.cpp) says so.
inline void unless_unsaved(AppState& state, const std::string& what, std::function<void()> then) {
    if (!state.editor.dirty()) {
        then();
        return;
    }
    state.discard = PendingDiscard{what, std::move(then)};
}

// Ctrl+Q and the window's close button.
inline void ask_to_quit(AppState& state) {
    unless_unsaved(state, "quit", [&state] { state.quit = true; });
}

// Nothing is unsaved any more: the recovery file goes.
inline void after_save(AppState& state, const std::string& path) {
    state.editor.saved(path);
    state.doc.path = path;
    if (state.recovery && !state.editor.dirty()) {
        state.recovery->discard();
    }
    state.recovery_version = state.editor.version();
}

inline void open_preset(AppState& state, const std::string& path) {
    try {
        const Parameters p = io::load_preset(path);
        state.load(preset_document(p, path), "open " + path);
        const std::string unlisted = state.recent.add(path);
        state.say("Opened " + path + (unlisted.empty() ? "" : "; but " + unlisted),
                  !unlisted.empty());
    } catch (const io::PresetError& e) {
        state.say(e.what(), true);  // the current flower stays
    }
}

// Saves the flower edited (a preset: the document; a scene: its selected flower) as a
// preset file.
inline void save_preset_to(AppState& state, const std::string& path) {
    if (path.empty()) {
        state.say("Give a file name to save to", true);
        return;
    }
    try {
        io::save_preset(path, state.params);
        if (!state.is_scene()) {
            after_save(state, path);
        }
        const std::string unlisted = state.recent.add(path);
        state.say("Saved " + path + (unlisted.empty() ? "" : "; but " + unlisted),
                  !unlisted.empty());
    } catch (const io::IoError& e) {
        state.say(e.what(), true);  // the old file, if any, is untouched
    }
}

// Opens a scene file (--scene, "Open scene..."): a scene that cannot be read is refused
// with the loader's message, and what the app had stays.
inline void open_scene(AppState& state, const std::string& path,
                       const std::vector<std::string>& overrides = {}) {
    try {
        Document d;
        d.kind = Document::Kind::Scene;
        d.scene = io::load_scene(path, overrides);
        d.path = path;
        state.load(std::move(d), "open scene " + path);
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

// Saves the scene (a preset document: the flower as a one-flower scene, which becomes
// the document: it is a scene file from now on).
inline void save_scene_to(AppState& state, const std::string& path) {
    if (path.empty()) {
        state.say("Give a file name to save the scene to", true);
        return;
    }
    try {
        io::save_scene(path, state.scene());
        if (state.is_scene()) {
            after_save(state, path);
        }
        state.say("Saved scene " + path);
    } catch (const io::IoError& e) {
        state.say(e.what(), true);
    }
}

// Ctrl+S: the document to its file (asking for a name the first time).
inline void save_document(AppState& state) {
    if (state.doc.path.empty()) {
        (state.is_scene() ? state.save_scene_dialog : state.save_dialog) = true;
    } else if (state.is_scene()) {
        save_scene_to(state, state.doc.path);
    } else {
        save_preset_to(state, state.doc.path);
    }
}

// The unsaved edits a run that did not end cleanly left (AppState::recovered), as the
// document: still unsaved, with the file they were edited from.
inline void restore_recovered(AppState& state) {
    if (!state.recovered) {
        return;
    }
    Document d = state.recovered->doc;
    std::error_code ec;
    std::filesystem::remove(state.recovered->file, ec);
    state.recovered.reset();
    state.load(std::move(d), "restore unsaved edits", false);
    state.say("Restored the unsaved edits of the last run");
}

// A flower for the scene from a preset file ("" or "default": the built-in default), set
// beside the others: 7 cm right of the rightmost.
inline void add_flower_from(AppState& state, const std::string& path) {
    if (!state.is_scene()) {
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
    SceneParams& scene = state.doc.scene;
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
