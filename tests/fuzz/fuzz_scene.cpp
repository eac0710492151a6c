// libFuzzer target: the bytes as a scene file's text, read as load_scene reads it
// (io::parse_scene). A NUL byte, if any, ends the scene: the lines after it are "--set"
// overrides of the scene. A scene that loads must also round-trip through scene_to_json.
//
// Preset references are looked up in assets/presets (ANTHESIS_PRESET_DIR); an input that
// names one by a path (a '/' or '\' in a "preset" or an override) is skipped, so the fuzzer
// reads no file elsewhere (/dev/zero would never end).
#include "fuzz_target.hpp"
#include "io/scene.hpp"

namespace {

using nlohmann::json;

bool names_a_path(const std::string& text) {
    return text.find_first_of("/\\") != std::string::npos;
}

// Whether any "preset" in the document, however deep, is a string with a path in it.
bool refers_to_a_path(const json& v) {
    if (v.is_object()) {
        for (auto it = v.begin(); it != v.end(); ++it) {
            if ((it.key() == "preset" && it->is_string() && names_a_path(it->get<std::string>())) ||
                refers_to_a_path(*it)) {
                return true;
            }
        }
    } else if (v.is_array()) {
        for (const json& x : v) {
            if (refers_to_a_path(x)) {
                return true;
            }
        }
    }
    return false;
}

// Saving a scene writes every flower out whole; more than this many make a run slow.
constexpr std::size_t kMostFlowersChecked = 100;

}  // namespace

extern "C" int ANTHESIS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
    namespace io = anthesis::io;
    const std::string bytes = anthesis::fuzz::text_of(data, size);
    const std::size_t nul = bytes.find('\0');
    const std::string text = bytes.substr(0, nul);
    const std::vector<std::string> overrides =
        nul == std::string::npos ? std::vector<std::string>{}
                                 : anthesis::fuzz::lines_of(bytes.substr(nul + 1));
    const std::string source = "fuzz-scene.json";
    anthesis::SceneParams scene;
    try {
        if (refers_to_a_path(io::parse_json(text, source))) {
            return 0;
        }
        for (const std::string& o : overrides) {
            if (names_a_path(o)) {
                return 0;
            }
        }
        scene = io::parse_scene(text, source, ANTHESIS_PRESET_DIR, overrides);
    } catch (const io::PresetError&) {
        return 0;  // refused, as bad input should be
    }
    if (scene.flowers.size() > kMostFlowersChecked) {
        return 0;
    }
    // Saved (as save_scene writes it) and loaded back, the scene is the same.
    const json saved = io::scene_to_json(scene);
    anthesis::SceneParams again;
    try {
        again = io::parse_scene(saved.dump(2) + "\n", "saved.json", "");
    } catch (const io::PresetError& e) {
        throw anthesis::fuzz::Finding(std::string("a scene that loaded does not load back once "
                                                  "saved: ") +
                                      e.what());
    }
    if (io::scene_to_json(again) != saved) {
        throw anthesis::fuzz::Finding("a scene saved and loaded back differs: " +
                                      json::diff(saved, io::scene_to_json(again)).dump());
    }
    return 0;
}
