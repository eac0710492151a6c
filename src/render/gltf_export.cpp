#include "render/gltf_export.hpp"

#include "anthesis/florets.hpp"
#include "anthesis/stem.hpp"
#include "io/atomic_file.hpp"
#include "io/obstacle_mesh.hpp"

#include <algorithm>
#include <cmath>

namespace anthesis::render {

namespace {

Vec3 vec(const glm::vec3& c) {
    return Vec3(c.r, c.g, c.b);
}

Vec3 linear(const glm::vec3& srgb) {
    return vec(srgb_to_linear(glm::clamp(srgb, glm::vec3(0.0f), glm::vec3(1.0f))));
}

float smoothstep(float a, float b, float x) {
    const float t = std::clamp((x - a) / (b - a), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

std::uint8_t srgb_byte(float linear_value) {
    const float v = std::clamp(linear_value, 0.0f, 1.0f);
    const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return static_cast<std::uint8_t>(std::lround(255.0f * s));
}

// A floret's body colour at `openness` and how much of the pollen's it shows (the floret
// shader's): bud green to open to spent, linear.
glm::vec3 floret_body(const NaturalLook& l, float o) {
    return o < 1.0f ? glm::mix(srgb_to_linear(l.floret_bud), srgb_to_linear(l.floret_open),
                               smoothstep(0.3f, 0.9f, o))
                    : glm::mix(srgb_to_linear(l.floret_open), srgb_to_linear(l.floret_spent),
                               smoothstep(1.1f, 1.8f, o));
}
float floret_pollen(float o) {
    return smoothstep(0.6f, 0.9f, o) * (1.0f - smoothstep(1.3f, 1.7f, o));
}

void push(std::vector<float>& out, const Vec3& v) {
    out.push_back(static_cast<float>(v.x()));
    out.push_back(static_cast<float>(v.y()));
    out.push_back(static_cast<float>(v.z()));
}

std::vector<std::uint32_t> solid_indices(const SolidMesh& mesh) {
    std::vector<std::uint32_t> out;
    out.reserve(mesh.triangles.size() * 3);
    for (const auto& t : mesh.triangles) {
        out.insert(out.end(), t.begin(), t.end());
    }
    return out;
}

}  // namespace

io::Image petal_colour_map(const NaturalLook& look, const PetalMarks& marks, bool sepal) {
    const VeinMap& veins = marks.veins.map;
    io::Image image;
    image.width = std::max(veins.width, 1);
    image.height = std::max(veins.height, 1);
    image.rgba.resize(static_cast<std::size_t>(image.width) * image.height * 4);
    const glm::vec3 base = srgb_to_linear(look.petal_base),
                    middle = srgb_to_linear(look.petal_middle),
                    tip = srgb_to_linear(look.petal_tip),
                    margin = srgb_to_linear(look.petal_margin),
                    eye = srgb_to_linear(look.petal_eye), midrib = srgb_to_linear(look.midrib),
                    spot = srgb_to_linear(look.spot), bract = srgb_to_linear(look.bract);
    for (int i = 0; i < image.height; ++i) {
        for (int j = 0; j < image.width; ++j) {
            const float s = (static_cast<float>(i) + 0.5f) / static_cast<float>(image.height);
            const float t = (static_cast<float>(j) + 0.5f) / static_cast<float>(image.width);
            const std::size_t at = static_cast<std::size_t>(i) * image.width + j;
            const float vein_mark = at < veins.value.size() ? veins.value[at] : 0.0f;
            const float spot_mark = at < marks.spots.value.size() ? marks.spots.value[at] : 0.0f;
            const float vein = std::sqrt(std::max(vein_mark, 0.0f));
            glm::vec3 c;
            if (sepal) {
                c = bract * glm::mix(0.7f, 1.1f, smoothstep(0.0f, 0.8f, s));
                c = glm::mix(c, c * 0.7f, vein * 0.5f * look.veins);
            } else {
                const float across = std::abs(2.0f * t - 1.0f);
                c = glm::mix(base, middle, smoothstep(0.0f, 0.5f, s));
                c = glm::mix(c, tip, smoothstep(0.5f, 1.0f, s));
                const float edge =
                    std::max(smoothstep(1.0f - 2.0f * look.margin_width, 1.0f, across),
                             smoothstep(1.0f - look.margin_width, 1.0f, s));
                c = glm::mix(c, margin, edge);
                if (look.eye_size > 0.0f) {
                    c = glm::mix(eye, c, smoothstep(0.6f * look.eye_size, look.eye_size, s));
                }
                const float band =
                    look.midrib_width * std::max(1.0f - s / look.midrib_length, 0.0f);
                if (band > 0.0f) {
                    c = glm::mix(c, midrib, 1.0f - smoothstep(0.6f * band, band, across));
                }
                c = glm::mix(c, c * c * 0.55f, vein * look.veins);
                c = glm::mix(c, spot, std::clamp(spot_mark, 0.0f, 1.0f));
            }
            std::uint8_t* px = image.rgba.data() + at * 4;
            px[0] = srgb_byte(c.r);
            px[1] = srgb_byte(c.g);
            px[2] = srgb_byte(c.b);
            px[3] = 255;
        }
    }
    return image;
}

io::GltfCamera gltf_camera(const Camera& camera, int width, int height) {
    io::GltfCamera c;
    const glm::vec3 eye = camera.eye();
    c.eye = Vec3(eye.x, eye.y, eye.z);
    c.target = Vec3(camera.target.x, camera.target.y, camera.target.z);
    c.up = Vec3(0, 0, 1);
    c.vertical_fov_deg = camera.fov_deg;
    c.aspect = static_cast<double>(width) / std::max(height, 1);
    return c;
}

GltfRecorder::GltfRecorder(const RenderOptions& options, const PetalMarks& marks,
                           std::vector<Obstacle> obstacles)
    : options_(options), marks_(marks), obstacles_(std::move(obstacles)) {}

int GltfRecorder::material(const std::string& name) {
    const auto found = materials_.find(name);
    if (found != materials_.end()) {
        return found->second;
    }
    const NaturalLook& l = options_.natural;
    io::GltfMaterial m;
    m.name = name;
    m.roughness = 0.75;
    if (name == "petal" || name == "sepal") {
        const bool sepal = name == "sepal";
        m.texture = petal_colour_map(l, marks_, sepal);
        m.roughness = 0.9;  // matte
        const Vec3 tint = linear(sepal ? l.bract : l.petal_middle);
        m.tint = tint;
        m.sheen = sepal ? 0.0 : 0.5;  // velvet
        m.diffuse_transmission = (sepal ? 0.3 : 1.0) * l.translucency;
    } else if (name == "florets") {
        m.vertex_colours = true;
        m.roughness = 0.85;
    } else {  // one colour from the look, and how rough
        const std::map<std::string, std::pair<glm::vec3, double>> plain{
            {"stem", {l.stem, 0.75}},
            {"receptacle", {l.receptacle, 0.75}},
            {"receptacle_floor", {receptacle_floor(l, true), 0.75}},
            {"filament", {l.filament, 0.75}},
            {"anther", {l.anther, 0.9}},
            {"pistil", {l.pistil, 0.75}},
            {"seed", {l.seed, 0.75}},
            {"obstacle", {options_.obstacle_colour, 0.6}}};
        const auto& [colour, roughness] = plain.at(name);
        m.colour = linear(colour);
        m.roughness = roughness;
    }
    model_.materials.push_back(std::move(m));
    const int index = static_cast<int>(model_.materials.size() - 1);
    materials_[name] = index;
    return index;
}

// Appends this keyframe's geometry to part `next` (creating it at the first keyframe), with
// its triangles where they changed.
void GltfRecorder::add_part(std::size_t& next, const std::string& name,
                            const std::string& material_name, io::GltfFrame frame,
                            std::vector<std::uint32_t> indices, std::vector<float> texcoords) {
    if (model_.times.size() == 1) {
        io::GltfPart part;
        part.name = name;
        part.material = material(material_name);
        part.texcoords = std::move(texcoords);
        model_.parts.push_back(std::move(part));
        indices_.emplace_back();
    }
    if (next >= model_.parts.size() || model_.parts[next].name != name) {
        throw io::IoError("glTF: " + name +
                          " is not in the first frame exported (every keyframe "
                          "must hold the same organs)");
    }
    if (model_.parts[next].frames.empty() || indices != indices_[next]) {
        frame.indices = indices;
        indices_[next] = std::move(indices);
    }
    for (std::size_t i = 0; i + 2 < frame.positions.size(); i += 3) {
        box_.extend(Vec3(frame.positions[i], frame.positions[i + 1], frame.positions[i + 2]));
    }
    model_.parts[next].frames.push_back(std::move(frame));
    ++next;
}

void GltfRecorder::add_solid(std::size_t& next, const std::string& name,
                             const std::string& material_name, const SolidMesh& mesh,
                             const std::vector<float>* colours) {
    if (mesh.triangles.empty()) {
        return;
    }
    io::GltfFrame frame;
    frame.positions.reserve(mesh.vertices.size() * 3);
    frame.normals.reserve(mesh.vertices.size() * 3);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        push(frame.positions, mesh.vertices[i]);
        push(frame.normals, mesh.normals[i]);
    }
    if (colours != nullptr) {
        frame.colours = *colours;
    }
    add_part(next, name, material_name, std::move(frame), solid_indices(mesh));
}

void GltfRecorder::add_petals(std::size_t& next, const Flower& flower, const FlowerMesh& mesh,
                              const std::vector<std::string>& names) {
    // The petals and sepals, each its own node, with the colour map's (s, t).
    for (std::size_t k = 0; k < flower.petals.size(); ++k) {
        const PetalState& petal = flower.petals[k];
        const bool sepal = petal.whorl == 1;
        const std::size_t first = mesh.petal_first_vertex[k];
        const std::size_t end =
            k + 1 < flower.petals.size() ? mesh.petal_first_vertex[k + 1] : mesh.vertex_count();
        io::GltfFrame frame;
        std::vector<float> texcoords;
        for (std::size_t v = first; v < end; ++v) {
            const float* p = mesh.vertices.data() + v * kFloatsPerVertex;
            frame.positions.insert(frame.positions.end(), p, p + 3);
            frame.normals.insert(frame.normals.end(), p + 3, p + 6);
            texcoords.push_back(p[7]);  // u = t, across
            texcoords.push_back(p[6]);  // v = s, along: the map's rows
        }
        std::vector<std::uint32_t> indices;
        const std::size_t i0 = mesh.petal_first_index[k];
        const std::size_t i1 =
            k + 1 < flower.petals.size() ? mesh.petal_first_index[k + 1] : mesh.indices.size();
        for (std::size_t i = i0; i < i1; ++i) {
            indices.push_back(mesh.indices[i] - static_cast<std::uint32_t>(first));
        }
        const std::string name = k < names.size()
                                     ? names[k]
                                     : (sepal ? "sepal_" : "petal_") + std::to_string(petal.index);
        const bool petal_texture = !sepal || options_.petaloid_sepals;
        add_part(next, name, petal_texture ? "petal" : "sepal", std::move(frame), indices,
                 std::move(texcoords));
    }
}

// One flower's organs (all of a scene's flowers' seeds when `flower` is their merge and
// `organs` has no florets).
void GltfRecorder::add_organs(std::size_t& next, const Flower& flower, const Organs& organs,
                              const std::string& prefix, std::size_t floret_first) {
    add_solid(next, prefix + "stem", "stem", organs.stem);
    add_solid(next, prefix + "receptacle", "receptacle",
              triangles_of_part(organs.receptacle, kReceptacleFloor, false));
    add_solid(next, prefix + "receptacle_floor", "receptacle_floor",
              triangles_of_part(organs.receptacle, kReceptacleFloor));
    add_solid(next, prefix + "filaments", "filament", organs.filaments);
    add_solid(next, prefix + "anthers", "anther", organs.anthers);
    add_solid(next, prefix + "pistil", "pistil", organs.pistil);
    // The florets in rings from the centre out, a mesh each: the opening wave runs from the
    // rim inwards, so the florets of a ring open together and their ring's morph targets
    // follow them with few (docs/MODEL.md §21.2). Each floret has the same floret_mesh
    // topology (the bud's tip closes its triangles to points), placed on its seed and
    // coloured by its stage.
    if (!organs.florets.empty()) {
        static const SolidMesh open = floret_mesh(1.0, kGltfFloretDetail);
        const NaturalLook& l = options_.natural;
        const std::size_t count = organs.florets.size();
        const std::size_t rings =
            std::clamp<std::size_t>(count / kGltfFloretsPerRing, 1, kGltfFloretRings);
        for (std::size_t ring = 0; ring < rings; ++ring) {
            SolidMesh all;
            std::vector<float> colours;
            for (std::size_t i = ring * count / rings; i < (ring + 1) * count / rings; ++i) {
                const Floret& f = organs.florets[i];
                const SolidMesh one = floret_mesh(f.openness, kGltfFloretDetail);
                const Eigen::Matrix3d basis = floret_basis(f.axis);
                const auto first = static_cast<std::uint32_t>(all.vertices.size());
                const auto o = static_cast<float>(f.openness);
                const float bright = floret_brightness(floret_first + i);
                const Vec3 body = vec(floret_body(l, o) * bright);
                const Vec3 with_pollen = vec(
                    glm::mix(floret_body(l, o), srgb_to_linear(l.floret_pollen), floret_pollen(o)) *
                    bright);
                for (std::size_t v = 0; v < one.vertices.size(); ++v) {
                    all.vertices.push_back(f.position + basis * one.vertices[v] * f.radius);
                    all.normals.push_back(basis * one.normals[v]);
                    const bool is_pollen = v < one.part.size() && one.part[v] == kFloretPollen;
                    // (glTF's COLOR_0 lies in 0..1: a bright floret's pollen is clamped.)
                    push(colours, (is_pollen ? with_pollen : body).cwiseMin(1.0));
                }
                for (const auto& t : open.triangles) {
                    all.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
                }
            }
            add_solid(next, rings == 1 ? "florets" : "florets_" + std::to_string(ring + 1),
                      "florets", all, &colours);
        }
    } else if (!flower.seeds.empty()) {
        SolidMesh seeds;
        Obstacle sphere;
        sphere.radius = 1.0;
        const SolidMesh unit = io::obstacle_mesh(sphere, 8, 5);
        for (const Seed& s : flower.seeds) {
            const auto first = static_cast<std::uint32_t>(seeds.vertices.size());
            for (std::size_t v = 0; v < unit.vertices.size(); ++v) {
                seeds.vertices.push_back(s.position + unit.vertices[v] * s.radius);
                seeds.normals.push_back(unit.normals[v]);
            }
            for (const auto& t : unit.triangles) {
                seeds.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
            }
        }
        add_solid(next, prefix + "seeds", "seed", seeds);
    }
}

void GltfRecorder::add_obstacles(std::size_t& next) {
    for (std::size_t k = 0; k < obstacles_.size(); ++k) {
        add_solid(next, "obstacle_" + std::to_string(k), "obstacle",
                  io::obstacle_mesh(obstacles_[k]));
    }
}

void GltfRecorder::add(const Flower& flower, const FlowerMesh& mesh, const Organs& organs,
                       double time, const std::vector<std::string>& names) {
    model_.times.push_back(time);
    std::size_t next = 0;
    add_petals(next, flower, mesh, names);
    add_organs(next, flower, organs, "", 0);
    add_obstacles(next);
    if (next != model_.parts.size()) {
        throw io::IoError("glTF: the keyframe at " + std::to_string(time) +
                          " s has fewer organs than the first");
    }
}

void GltfRecorder::add(const Flower& flower, const FlowerMesh& mesh,
                       const std::vector<Organs>& each, double time,
                       const std::vector<std::string>& names) {
    model_.times.push_back(time);
    std::size_t next = 0;
    add_petals(next, flower, mesh, names);
    std::size_t florets = 0;
    bool any_florets = false;
    for (const Organs& o : each) {
        any_florets = any_florets || !o.florets.empty();
    }
    for (std::size_t i = 0; i < each.size(); ++i) {
        // The seeds (where there are no florets) go once, for every flower.
        add_organs(next, any_florets ? Flower{} : (i == 0 ? flower : Flower{}), each[i],
                   each.size() == 1 ? "" : "flower_" + std::to_string(i) + "_", florets);
        florets += each[i].florets.size();
    }
    add_obstacles(next);
    if (next != model_.parts.size()) {
        throw io::IoError("glTF: the keyframe at " + std::to_string(time) +
                          " s has fewer organs than the first");
    }
}

io::GltfModel GltfRecorder::finish(const std::optional<io::GltfCamera>& camera) {
    io::GltfModel out = std::move(model_);
    out.camera = camera;
    out.size = box_.isEmpty() ? 1.0 : std::max(box_.sizes().maxCoeff(), 1e-6);
    model_ = {};
    materials_.clear();
    indices_.clear();
    box_ = Box3();
    return out;
}

}  // namespace anthesis::render
