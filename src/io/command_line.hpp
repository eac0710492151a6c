// The model options both front ends take (--preset, --set), parsed the same way, so the
// app and anthesis-render build the same flower from the same command line.
#pragma once

#include "io/preset.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace anthesis::io {

struct ModelOptions {
    std::string preset_path;             // empty: the built-in default
    std::vector<std::string> overrides;  // "key.path=value"
    std::optional<std::uint64_t> seed;   // --seed: overrides the preset's seed
    std::string look;                    // --look: "natural" or "plain", else the preset's

    void add_to(CLI::App& app) {
        app.add_option("--preset", preset_path, "preset JSON file (default: the built-in default)");
        app.add_option("--set", overrides, "override one preset field, KEY=VALUE (repeatable)")
            ->take_all();
        app.add_option("--seed", seed,
                       "random seed, a non-negative integer (overrides the preset's)");
        app.add_option("--look", look,
                       "natural (sky, sun and shadow, veined petals) or plain (the thesis's "
                       "figures on slate); default: the preset's render.look")
            ->check(CLI::IsMember({"natural", "plain"}));
    }

    // The parameters, or nullopt after printing one line naming what is wrong.
    std::optional<Parameters> load(const char* program) const {
        try {
            std::vector<std::string> all = overrides;
            if (seed) {
                all.push_back("seed=" + std::to_string(*seed));
            }
            return load_preset(preset_path, all);
        } catch (const PresetError& e) {
            std::fprintf(stderr, "%s: %s\n", program, e.what());
            return std::nullopt;
        }
    }
};

// A frame given as a number or "last" for an animation of `frames` frames; returns the
// frame, or a message in `error`.
inline int parse_frame(const std::string& text, int frames, std::string& error) {
    if (text == "last") {
        return frames - 1;
    }
    const bool digits = !text.empty() && text.size() <= 6 &&
                        text.find_first_not_of("0123456789") == std::string::npos;
    if (!digits) {
        error = "--frame '" + text + "': expected a frame number or 'last'";
        return 0;
    }
    const int frame = std::stoi(text);
    if (frame >= frames) {
        error = "frame " + text + " is past the animation's last frame " +
                std::to_string(frames - 1) + " (set animation.frames to have more)";
    }
    return frame;
}

// Parses argv; returns an exit status to leave with (0 for --help, 2 for bad usage), or
// nullopt to carry on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv,
                                             const char* program) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "%s: %s (see --help)\n", program, e.what());
        return 2;
    }
    return std::nullopt;
}

}  // namespace anthesis::io
