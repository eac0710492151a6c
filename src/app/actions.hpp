// What the app's menus, keys and drops do with files. Every failure is reported through
// state.say(…, true) and leaves the state as it was.
#pragma once

#include "app/app_state.hpp"
#include "io/atomic_file.hpp"
#include "io/preset.hpp"

#include <string>

namespace anthesis::app {

inline void open_preset(AppState& state, const std::string& path) {
    try {
        const Parameters p = io::load_preset(path);
        state.load(p, path);
        state.recent.add(path);
        state.say("Opened " + path);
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
        state.recent.add(path);
        state.say("Saved " + path);
    } catch (const io::IoError& e) {
        state.say(e.what(), true);  // the old file, if any, is untouched
    }
}

}  // namespace anthesis::app
