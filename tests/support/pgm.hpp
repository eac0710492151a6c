// write_pgm: a grey-scale image as binary PGM (P5), to look at a map a test computed
// (convert it with ImageMagick: `convert x.pgm x.png`).
#pragma once

#include <algorithm>
#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis::testing {

// values: row-major, width × height, 0..1 (clamped); the first row is written first.
// ink: 0 is drawn white and 1 black (a vein map on paper) instead of 0 black.
inline void write_pgm(const std::string& path, int width, int height,
                      const std::vector<float>& values, bool ink = true) {
    if (width <= 0 || height <= 0 ||
        values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
        throw std::invalid_argument("write_pgm: " + path + ": size does not match");
    }
    std::ofstream out(path, std::ios::binary);
    out << "P5\n" << width << ' ' << height << "\n255\n";
    for (const float v : values) {
        const float c = std::clamp(ink ? 1.0f - v : v, 0.0f, 1.0f);
        out.put(static_cast<char>(static_cast<unsigned char>(c * 255.0f + 0.5f)));
    }
    if (!out) {
        throw std::runtime_error("write_pgm: cannot write " + path);
    }
}

}  // namespace anthesis::testing
