// Presets: JSON files holding every parameter (MODEL.md §14.5; the keys: README.md, "Presets").
//
// Any section or key left out keeps its default (Parameters{}, the default preset's values);
// only "version" is required (and control_points with shape "user"). Loading is strict: a
// wrong type, a value out of range, a non-finite number or an unknown key is an error whose
// message names the file, the key and what was expected (a number too large for a double,
// also its line and column). Nothing is applied unless the whole preset is valid.
#pragma once

#include "anthesis/parameters.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis::io {

inline constexpr int kPresetVersion = 1;

struct PresetError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The built-in default preset (assets/presets/default.json, compiled in).
const std::string& default_preset_text();

// Parses preset (or scene) text; `source` names it in error messages (a path, or "built-in
// default").
nlohmann::json parse_json(const std::string& text, const std::string& source);

// Applies one "--set key.path=value" override to a preset document. The value is read
// as JSON when it parses (numbers, true/false, arrays) and as a string otherwise. The key
// must already exist in the document, so typing errors are reported, not silently added.
void apply_override(nlohmann::json& doc, const std::string& assignment, const std::string& source);

// Validates the whole document and converts it; throws PresetError.
Parameters parameters_from_json(const nlohmann::json& doc, const std::string& source);

nlohmann::json parameters_to_json(const Parameters& params);

// Writes every parameter as a preset (atomically: a failed save leaves the old file as it
// was); throws IoError naming the file and the reason.
void save_preset(const std::string& path, const Parameters& params);

// Reads, overrides and validates in one go: `path` empty means the built-in default.
Parameters load_preset(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace anthesis::io
