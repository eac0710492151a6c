// Shared by the libFuzzer targets in tests/fuzz/ (fuzz_preset, fuzz_scene, fuzz_set).
//
// Each target's entry point is LLVMFuzzerTestOneInput for libFuzzer (`make fuzz`, built
// with clang into build-fuzz); the regression runner (regress.cpp, anthesis-fuzz-regress)
// links all three into one GCC-built program, each compiled with ANTHESIS_FUZZ_ENTRY set
// to a name of its own (CMakeLists.txt).
//
// A target catches the errors bad input is meant to give (io::PresetError) and nothing
// else: a crash, a sanitizer report, any other exception, or a Finding (a check of the
// target's own, such as a round trip that changed the parameters) is a bug.
#pragma once

#include "io/preset.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef ANTHESIS_FUZZ_ENTRY
#define ANTHESIS_FUZZ_ENTRY LLVMFuzzerTestOneInput
#endif

extern "C" int ANTHESIS_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size);

namespace anthesis::fuzz {

// A failed check of a target: not a PresetError, so it escapes the target (libFuzzer
// reports the uncaught exception as a crash, the regression runner as a failure).
struct Finding : std::logic_error {
    using std::logic_error::logic_error;
};

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
    return size == 0 ? std::string() : std::string(reinterpret_cast<const char*>(data), size);
}

// The lines of `text` (a last newline ends the last line; it starts no empty one).
inline std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) {
            end = text.size();
        }
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return lines;
}

// Parameters that loaded must save (as save_preset writes them) and load back the same.
inline void check_round_trip(const Parameters& params) {
    const nlohmann::json saved = io::parameters_to_json(params);
    Parameters again;
    try {
        again = io::parameters_from_json(io::parse_json(saved.dump(2) + "\n", "saved"), "saved");
    } catch (const io::PresetError& e) {
        throw Finding(std::string("a preset that loaded does not load back once saved: ") +
                      e.what());
    }
    if (io::parameters_to_json(again) != saved) {
        throw Finding("a preset saved and loaded back differs: " +
                      nlohmann::json::diff(saved, io::parameters_to_json(again)).dump());
    }
}

}  // namespace anthesis::fuzz
