// Output names for frame sequences: a printf pattern with one integer conversion for the
// frame number ("out/f_%04d.png"); "%%" is a literal percent sign.
#pragma once

#include <cstdio>
#include <string>

namespace anthesis::io {

// "" when `pattern` is usable, else a message naming it. Several frames need a frame number
// in the name, or each frame would overwrite the last.
inline std::string check_frame_pattern(const std::string& option, const std::string& pattern,
                                       bool several_frames) {
    int conversions = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') {
            continue;
        }
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        while (j < pattern.size() && pattern[j] >= '0' && pattern[j] <= '9') {
            ++j;
        }
        if (j >= pattern.size() || pattern[j] != 'd' || j - i > 4) {
            return option + " '" + pattern +
                   "': the only conversion allowed is a frame number like %d or %04d";
        }
        ++conversions;
        i = j;
    }
    if (conversions > 1) {
        return option + " '" + pattern + "': give one frame number (%d), not " +
               std::to_string(conversions);
    }
    if (conversions == 0 && several_frames) {
        return option + " '" + pattern +
               "': several frames need a frame number in the name, e.g. out/f_%04d.png";
    }
    return "";
}

// The name of one frame; the pattern must have passed check_frame_pattern.
inline std::string frame_path(const std::string& pattern, int frame) {
    if (pattern.find('%') == std::string::npos) {
        return pattern;
    }
    const int n = std::snprintf(nullptr, 0, pattern.c_str(), frame);
    std::string out(static_cast<std::size_t>(n) + 1, '\0');
    std::snprintf(out.data(), out.size(), pattern.c_str(), frame);
    out.resize(static_cast<std::size_t>(n));
    return out;
}

}  // namespace anthesis::io
