// What a frame of the flower becomes on disk: Wavefront OBJ, the JSON state file, PNG.
// Every writer goes through write_file_atomically, so a failure leaves no partial file.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/petal_physics.hpp"

#include <nlohmann/json.hpp>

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

// OBJ text: positions, normals, (s, t) texture coordinates, one object and group per
// petal ("o/g petal_<index>", or petal_names[k] for petal k when given, e.g.
// flower_<i>_petal_<j> in a scene); with `seeds`, the seeds as small spheres in a group
// "seeds"; then each obstacle as a mesh, "o/g obstacle_<k>".
std::string obj_text(const Flower& flower, const FlowerMesh& mesh, bool seeds = false,
                     const std::vector<std::string>& petal_names = {},
                     const std::vector<Obstacle>& obstacles = {});

// The --state file of one frame (MODEL.md §14.5), as JSON and as the text written. A
// physics frame's masses and forces are not kept in it: `forces` gives them, one per petal
// (what flower_forces() works out); or the flower's parameters and growth functions, and
// the user's push it was computed with, do.
nlohmann::json state_json(const Flower& flower, const std::vector<PetalForces>& forces);
nlohmann::json state_json(const Flower& flower, const Parameters& params,
                          const FlowerGrowth& growth, const Push* push = nullptr);
std::string state_text(const Flower& flower, const Parameters& params, const FlowerGrowth& growth,
                       const Push* push = nullptr);

void write_obj(const std::string& path, const Flower& flower, const FlowerMesh& mesh,
               bool seeds = false, const std::vector<std::string>& petal_names = {},
               const std::vector<Obstacle>& obstacles = {});
void write_state(const std::string& path, const Flower& flower, const Parameters& params,
                 const FlowerGrowth& growth, const Push* push = nullptr);
void write_png(const std::string& path, const Image& image);
// The PNG file's bytes (`path` names it in the error when it cannot be encoded).
std::string png_bytes(const std::string& path, const Image& image);

}  // namespace anthesis::io
