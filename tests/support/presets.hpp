// A shipped preset by name (assets/presets/NAME.json), with --set overrides.
#pragma once

#include "io/preset.hpp"

#include <string>
#include <vector>

namespace anthesis::testing {

inline Parameters preset(const std::string& name, const std::vector<std::string>& set = {}) {
    return io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/" + name + ".json", set);
}

}  // namespace anthesis::testing
