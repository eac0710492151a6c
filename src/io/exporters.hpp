// What a frame of the flower becomes on disk: Wavefront OBJ, the JSON state file, PNG.
// Every writer goes through write_file_atomically, so a failure leaves no partial file.
#pragma once

#include "anthesis/flower.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace anthesis::io {

// An RGBA8 image, top row first.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;

    const std::uint8_t* pixel(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
};

// OBJ text: positions, normals, (s, t) texture coordinates, one group per petal
// ("g petal_<index>"); with `seeds`, the seeds as small spheres in a group "seeds".
std::string obj_text(const Flower& flower, const FlowerMesh& mesh, bool seeds = false);

// DESIGN.md's state file of one frame.
std::string state_text(const Flower& flower);

void write_obj(const std::string& path, const Flower& flower, const FlowerMesh& mesh,
               bool seeds = false);
void write_state(const std::string& path, const Flower& flower);
void write_png(const std::string& path, const Image& image);

}  // namespace anthesis::io
