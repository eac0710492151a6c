// The growth as one binary glTF 2.0 file (.glb), written with tinygltf (docs/MODEL.md
// §21): every organ a node with its own mesh, whose vertices and triangles stay the same
// while morph targets move them; the frames are keyframes of the targets' weights at the
// animation's interval. Materials follow the metallic-roughness model; the headless
// render's camera comes along.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "io/exporters.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis::io {

// One organ's geometry at one frame: 3 floats per vertex each, in the flower's own
// coordinates (cm, +z up); `colours` (linear RGB) only where the part's material reads
// vertex colours.
// `indices`: its triangles where they are not the previous keyframe's (empty: the same).
struct GltfFrame {
    std::vector<float> positions;
    std::vector<float> normals;
    std::vector<float> colours;
    std::vector<std::uint32_t> indices;

    std::size_t vertex_count() const { return positions.size() / 3; }
};

// An organ over the keyframes, and its (s, t) texture coordinates where its material has a
// texture (the same at every keyframe). Where its vertices or triangles change (the
// receptacle's, when the floor under the florets takes a ring more), each run of
// keyframes with the same ones becomes a node of its own, shown only during its run.
struct GltfPart {
    std::string name;
    int material = 0;
    std::vector<float> texcoords;   // 2 per vertex, or empty
    std::vector<GltfFrame> frames;  // one per keyframe; the first has its indices
};

struct GltfMaterial {
    std::string name;
    Vec3 colour{1, 1, 1};  // linear base colour factor
    double roughness = 0.8;
    Vec3 tint{1, 1, 1};  // linear: the colour of its sheen and of the light through it
    double sheen = 0.0;  // KHR_materials_sheen: a velvet's grazing light, 0..1
    double diffuse_transmission = 0.0;  // KHR_materials_diffuse_transmission, 0..1
    bool double_sided = true;
    bool vertex_colours = false;  // COLOR_0 multiplies the colour
    Image texture;                // the base colour map (sRGB), or none (width 0)
};

struct GltfCamera {
    Vec3 eye, target, up{0, 0, 1};  // the flower's coordinates, cm
    double vertical_fov_deg = 35.0;
    double aspect = 4.0 / 3.0;
};

// What the file holds. The keyframes' times are seconds from the first.
struct GltfModel {
    std::vector<double> times;
    std::vector<GltfMaterial> materials;
    std::vector<GltfPart> parts;
    std::optional<GltfCamera> camera;
    double size = 1.0;  // the flower's size, cm (the positions' tolerance is a share of it)
};

// How closely the morph targets must give back each keyframe (checked against every value;
// docs/MODEL.md §21.2).
struct GltfTolerance {
    double position = 1e-5;  // of GltfModel::size
    double normal = 0.02;    // of a unit normal
    double colour = 0.004;   // about one step of 8 bits
};

// What writing it found: its size, each attribute's targets and the largest error.
struct GltfReport {
    std::size_t bytes = 0;
    std::size_t targets = 0;                          // over every part
    double position_error = 0.0, normal_error = 0.0;  // cm, unit
};

// The .glb's bytes. `progress`, when given, is told after each part (done, of) and may
// return false to stop: gltf_bytes then throws Cancelled. Throws IoError on a model whose
// parts' frames disagree in size (naming the part).
struct Cancelled : std::runtime_error {
    using std::runtime_error::runtime_error;
};
std::string gltf_bytes(const GltfModel& model, GltfReport* report = nullptr,
                       const std::function<bool(std::size_t, std::size_t)>& progress = {},
                       const GltfTolerance& tolerance = {});
// Written atomically: the whole file or none, any previous file kept until then.
GltfReport write_gltf(const std::string& path, const GltfModel& model,
                      const std::function<bool(std::size_t, std::size_t)>& progress = {},
                      const GltfTolerance& tolerance = {});

}  // namespace anthesis::io
