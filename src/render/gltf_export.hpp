// What the renderer draws, frame by frame, as the parts of one animated glTF file
// (io/gltf_writer.hpp; docs/MODEL.md §21): every petal and sepal, the stem, the receptacle
// and its floor, the stamens and pistil, the florets (or seeds), the obstacles; their
// materials from the natural look, the petals' colour map and veins baked into a texture.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/obstacle.hpp"
#include "io/gltf_writer.hpp"
#include "render/renderer.hpp"
#include "render/view_setup.hpp"

#include <map>
#include <string>
#include <vector>

namespace anthesis::render {

// The floret mesh's level of detail in the file (florets.hpp): 1, 40 triangles a floret.
inline constexpr int kGltfFloretDetail = 1;
// The florets go in rings of about kGltfFloretsPerRing, kGltfFloretRings at most.
inline constexpr std::size_t kGltfFloretsPerRing = 8;
inline constexpr std::size_t kGltfFloretRings = 24;

// The petal's base colour map as the natural look paints its inner face (natural.frag's
// petal_albedo without the per-petal tint or the bud's green): sRGB, `marks`' size, s down
// the rows and t across. The sepals' when `sepal`.
io::Image petal_colour_map(const NaturalLook& look, const PetalMarks& marks, bool sepal);

class GltfRecorder {
  public:
    // `marks`: the petals' veins and spots (petal_marks of the flower's parameters).
    GltfRecorder(const RenderOptions& options, const PetalMarks& marks,
                 std::vector<Obstacle> obstacles = {});

    // One keyframe at `time` s: the flower as drawn (`names`: each petal's node name, as
    // the OBJ's; empty: petal_<index> and sepal_<index>). Every keyframe must hold the same
    // organs (a flower's do; their vertices may change): IoError names what changed.
    void add(const Flower& flower, const FlowerMesh& mesh, const Organs& organs, double time,
             const std::vector<std::string>& names = {});
    // A scene's keyframe: its flowers' organs each on their own (scene_organs_each), named
    // flower_<i>_stem, flower_<i>_florets_<ring>, …
    void add(const Flower& flower, const FlowerMesh& mesh, const std::vector<Organs>& each,
             double time, const std::vector<std::string>& names);

    std::size_t keyframes() const { return model_.times.size(); }

    // The model, with `camera` and the flower's size (the largest side of the box of every
    // keyframe). The recorder is left empty.
    io::GltfModel finish(const std::optional<io::GltfCamera>& camera);

  private:
    int material(const std::string& name);
    void add_part(std::size_t& next, const std::string& name, const std::string& material,
                  io::GltfFrame frame, std::vector<std::uint32_t> indices,
                  std::vector<float> texcoords = {});
    void add_solid(std::size_t& next, const std::string& name, const std::string& material,
                   const SolidMesh& mesh, const std::vector<float>* colours = nullptr);
    void add_organs(std::size_t& next, const Flower& flower, const Organs& organs,
                    const std::string& prefix, std::size_t floret_first);
    void add_petals(std::size_t& next, const Flower& flower, const FlowerMesh& mesh,
                    const std::vector<std::string>& names);
    void add_obstacles(std::size_t& next);

    RenderOptions options_;
    PetalMarks marks_;
    std::vector<Obstacle> obstacles_;
    io::GltfModel model_;
    std::map<std::string, int> materials_;
    std::vector<std::vector<std::uint32_t>> indices_;  // each part's triangles at the last keyframe
    Box3 box_;
};

// The headless render's camera, for the file.
io::GltfCamera gltf_camera(const Camera& camera, int width, int height);

}  // namespace anthesis::render
