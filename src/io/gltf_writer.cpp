#include "io/gltf_writer.hpp"

#include "io/atomic_file.hpp"
#include "io/morph_basis.hpp"

#include <tiny_gltf.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace anthesis::io {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Builds the one buffer and its views and accessors.
class Builder {
  public:
    explicit Builder(tinygltf::Model& model) : model_(model) {}

    // A view of `bytes` bytes appended to the buffer at a 4-byte boundary.
    int view(const void* data, std::size_t bytes, int target = 0) {
        std::vector<unsigned char>& buffer = model_.buffers.front().data;
        buffer.resize((buffer.size() + 3) & ~std::size_t{3}, 0);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = buffer.size();
        v.byteLength = bytes;
        v.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        buffer.insert(buffer.end(), p, p + bytes);
        model_.bufferViews.push_back(v);
        return static_cast<int>(model_.bufferViews.size() - 1);
    }

    // Floats, `width` a value (1 SCALAR, 3 VEC3), with their min and max when `bounds`.
    int floats(const std::vector<float>& values, int width, bool bounds, int target = 0) {
        tinygltf::Accessor a;
        a.bufferView = view(values.data(), values.size() * sizeof(float), target);
        a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.count = values.size() / static_cast<std::size_t>(width);
        a.type = width == 1   ? TINYGLTF_TYPE_SCALAR
                 : width == 2 ? TINYGLTF_TYPE_VEC2
                              : TINYGLTF_TYPE_VEC3;
        if (bounds) {
            a.minValues.assign(static_cast<std::size_t>(width), std::numeric_limits<double>::max());
            a.maxValues.assign(static_cast<std::size_t>(width),
                               std::numeric_limits<double>::lowest());
            for (std::size_t i = 0; i < values.size(); ++i) {
                const std::size_t c = i % static_cast<std::size_t>(width);
                a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
                a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
            }
        }
        return add(std::move(a));
    }

    // `count` VEC3 zeros with no data (an accessor without a buffer view reads as zeros): a
    // target's attribute that this target does not move.
    int zeros(std::size_t count, bool bounds) {
        tinygltf::Accessor a;
        a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.count = count;
        a.type = TINYGLTF_TYPE_VEC3;
        if (bounds) {
            a.minValues = {0, 0, 0};
            a.maxValues = {0, 0, 0};
        }
        return add(std::move(a));
    }

    // Triangle indices, 16-bit where every vertex fits.
    int indices(const std::vector<std::uint32_t>& values, std::size_t vertices) {
        tinygltf::Accessor a;
        a.count = values.size();
        a.type = TINYGLTF_TYPE_SCALAR;
        if (vertices <= 65535) {
            std::vector<std::uint16_t> small(values.begin(), values.end());
            a.bufferView =
                view(small.data(), small.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
        } else {
            a.bufferView =
                view(values.data(), values.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        }
        return add(std::move(a));
    }

  private:
    int add(tinygltf::Accessor a) {
        model_.accessors.push_back(std::move(a));
        return static_cast<int>(model_.accessors.size() - 1);
    }
    tinygltf::Model& model_;
};

std::vector<double> linear(const Vec3& c, double alpha) {
    return {c.x(), c.y(), c.z(), alpha};
}

// The flower's frame (cm, +z up) to glTF's (metres, +y up): x, z, −y.
Vec3 to_gltf(const Vec3& p) {
    return Vec3(p.x(), p.z(), -p.y()) * 0.01;
}

// A channel of `animation` moving `node`'s `path` by the keys input → output.
void add_channel(tinygltf::Animation& animation, int input, int output, const char* interpolation,
                 int node, const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = interpolation;
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = node;
    channel.target_path = path;
    animation.channels.push_back(channel);
}

tinygltf::Value object(std::initializer_list<std::pair<const std::string, tinygltf::Value>> items) {
    return tinygltf::Value(tinygltf::Value::Object(items));
}

tinygltf::Value triple(const Vec3& c) {
    return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(c.x()), tinygltf::Value(c.y()),
                                                  tinygltf::Value(c.z())});
}

void add_materials(const GltfModel& in, tinygltf::Model& out, Builder& build) {
    bool sheen = false, transmission = false;
    for (const GltfMaterial& m : in.materials) {
        tinygltf::Material mat;
        mat.name = m.name;
        mat.doubleSided = m.double_sided;
        mat.pbrMetallicRoughness.baseColorFactor = linear(m.colour, 1.0);
        mat.pbrMetallicRoughness.metallicFactor = 0.0;
        mat.pbrMetallicRoughness.roughnessFactor = m.roughness;
        if (m.texture.width > 0) {
            const std::string png = png_bytes(m.name + " texture", m.texture);
            tinygltf::Image image;
            image.name = m.name;
            image.mimeType = "image/png";
            image.bufferView = build.view(png.data(), png.size());
            out.images.push_back(image);
            tinygltf::Texture texture;
            texture.source = static_cast<int>(out.images.size() - 1);
            texture.sampler = 0;
            out.textures.push_back(texture);
            mat.pbrMetallicRoughness.baseColorTexture.index =
                static_cast<int>(out.textures.size() - 1);
        }
        if (m.sheen > 0.0) {
            mat.extensions["KHR_materials_sheen"] =
                object({{"sheenColorFactor", triple(m.tint * m.sheen)},
                        {"sheenRoughnessFactor", tinygltf::Value(0.6)}});
            sheen = true;
        }
        if (m.diffuse_transmission > 0.0) {
            mat.extensions["KHR_materials_diffuse_transmission"] =
                object({{"diffuseTransmissionFactor", tinygltf::Value(m.diffuse_transmission)},
                        {"diffuseTransmissionColorFactor", triple(m.tint)}});
            transmission = true;
        }
        out.materials.push_back(mat);
    }
    if (!out.textures.empty()) {
        tinygltf::Sampler s;
        s.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        s.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        s.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        s.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        out.samplers.push_back(s);
    }
    if (sheen) {
        out.extensionsUsed.push_back("KHR_materials_sheen");
    }
    if (transmission) {
        out.extensionsUsed.push_back("KHR_materials_diffuse_transmission");
    }
}

// The camera's node: at the eye, its −z towards the target and its +y up, in glTF's frame.
void add_camera(const GltfCamera& c, tinygltf::Model& out) {
    tinygltf::Camera camera;
    camera.type = "perspective";
    camera.name = "camera";
    camera.perspective.yfov = c.vertical_fov_deg * kPi / 180.0;
    camera.perspective.aspectRatio = c.aspect;
    const double distance = (c.target - c.eye).norm();
    camera.perspective.znear = std::max(1e-4, 0.01 * distance * 0.01);
    camera.perspective.zfar = 100.0 * distance * 0.01;
    out.cameras.push_back(camera);
    const Vec3 eye = to_gltf(c.eye);
    const Vec3 forward = (to_gltf(c.target) - eye).normalized();
    const Vec3 up_hint = to_gltf(c.up).normalized();
    const Vec3 right = forward.cross(up_hint).normalized();
    const Vec3 up = right.cross(forward);
    Eigen::Matrix3d turn;
    turn.col(0) = right;
    turn.col(1) = up;
    turn.col(2) = -forward;
    const Eigen::Quaterniond q(turn);
    tinygltf::Node node;
    node.name = "camera";
    node.camera = 0;
    node.translation = {eye.x(), eye.y(), eye.z()};
    node.rotation = {q.x(), q.y(), q.z(), q.w()};
    out.nodes.push_back(node);
}

std::vector<std::vector<float>> attribute(const GltfPart& part, std::size_t first, std::size_t end,
                                          std::vector<float> GltfFrame::*member) {
    std::vector<std::vector<float>> frames;
    frames.reserve(end - first);
    for (std::size_t k = first; k < end; ++k) {
        frames.push_back(part.frames[k].*member);
    }
    return frames;
}

// A run of keyframes [first, end) with the same vertices and triangles.
struct Run {
    std::size_t first = 0, end = 0;
    const std::vector<std::uint32_t>* indices = nullptr;
};

std::vector<Run> runs_of(const GltfPart& part, std::size_t keyframes) {
    if (part.frames.size() != keyframes) {
        throw IoError("glTF: " + part.name + " has " + std::to_string(part.frames.size()) +
                      " keyframes, the animation " + std::to_string(keyframes));
    }
    std::vector<Run> runs;
    Run run{0, 0, &part.frames.front().indices};
    for (std::size_t k = 0; k < part.frames.size(); ++k) {
        const GltfFrame& f = part.frames[k];
        const std::size_t n = f.vertex_count();
        const bool coloured = !part.frames.front().colours.empty();
        if (f.positions.size() != 3 * n || f.normals.size() != 3 * n ||
            f.colours.size() != (coloured ? 3 * n : 0)) {
            throw IoError("glTF: " + part.name +
                          " has attributes of different lengths at keyframe " + std::to_string(k));
        }
        if (k > 0) {
            const bool resized = n != part.frames[k - 1].vertex_count();
            if (resized && f.indices.empty()) {
                throw IoError("glTF: " + part.name + " changes its vertices at keyframe " +
                              std::to_string(k) + " without new triangles");
            }
            if (resized || (!f.indices.empty() && f.indices != *run.indices)) {
                run.end = k;
                runs.push_back(run);
                run = Run{k, 0, &f.indices};
            }
        }
        for (const std::uint32_t i : *run.indices) {
            if (i >= n) {
                throw IoError("glTF: " + part.name + " has a triangle past its vertices");
            }
        }
    }
    run.end = part.frames.size();
    runs.push_back(run);
    if (!part.texcoords.empty() &&
        part.texcoords.size() != 2 * part.frames.front().vertex_count()) {
        throw IoError("glTF: " + part.name + " has texture coordinates for " +
                      std::to_string(part.texcoords.size() / 2) + " of its " +
                      std::to_string(part.frames.front().vertex_count()) + " vertices");
    }
    return runs;
}

}  // namespace

std::string gltf_bytes(const GltfModel& in, GltfReport* report,
                       const std::function<bool(std::size_t, std::size_t)>& progress,
                       const GltfTolerance& tolerance) {
    if (in.times.empty()) {
        throw IoError("glTF: no frames to write");
    }
    tinygltf::Model out;
    out.asset.version = "2.0";
    out.asset.generator = "Anthesis";
    out.buffers.emplace_back();
    Builder build(out);
    add_materials(in, out, build);

    // The root: the flower's frame turned to glTF's (+y up) and its centimetres to metres.
    tinygltf::Node root;
    root.name = "anthesis";
    root.rotation = {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};
    root.scale = {0.01, 0.01, 0.01};
    out.nodes.push_back(root);

    const std::size_t keyframes = in.times.size();
    std::vector<float> times(in.times.begin(), in.times.end());
    const int time_accessor = keyframes > 1 ? build.floats(times, 1, true) : -1;
    tinygltf::Animation animation;
    animation.name = "growth";
    GltfReport result;
    for (std::size_t p = 0; p < in.parts.size(); ++p) {
        const GltfPart& part = in.parts[p];
        const std::vector<Run> runs = runs_of(part, keyframes);
        for (std::size_t r = 0; r < runs.size(); ++r) {
            const Run& run = runs[r];
            const std::size_t n = part.frames[run.first].vertex_count();
            const std::size_t count = run.end - run.first;
            const bool colours = !part.frames.front().colours.empty();
            // The positions' weights in 0..1, so that Blender's shape keys take them whole
            // (the normals and colours, which Blender works out for itself or leaves alone,
            // keep the first frame as their base: a NORMAL must be of unit length).
            const std::vector<std::vector<float>> positions =
                attribute(part, run.first, run.end, &GltfFrame::positions);
            MorphBasis pos = morph_basis(positions, tolerance.position * in.size, count);
            unit_weights(pos, positions);
            const MorphBasis nrm = morph_basis(
                attribute(part, run.first, run.end, &GltfFrame::normals), tolerance.normal, count);
            // The colours from the last keyframe back: Blender does not morph them and shows
            // their base, which is then the open flower's (its florets' pollen, not the bud's
            // green); three.js plays them.
            MorphBasis col;
            if (colours) {
                std::vector<std::vector<float>> backwards =
                    attribute(part, run.first, run.end, &GltfFrame::colours);
                std::reverse(backwards.begin(), backwards.end());
                col = morph_basis(backwards, tolerance.colour, count);
                std::reverse(col.weights.begin(), col.weights.end());
            }
            result.position_error = std::max(result.position_error, pos.max_error);
            result.normal_error = std::max(result.normal_error, nrm.max_error);

            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.material = part.material;
            prim.attributes["POSITION"] =
                build.floats(pos.base, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.attributes["NORMAL"] =
                build.floats(nrm.base, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
            if (!part.texcoords.empty() && part.texcoords.size() == 2 * n) {
                prim.attributes["TEXCOORD_0"] =
                    build.floats(part.texcoords, 2, false, TINYGLTF_TARGET_ARRAY_BUFFER);
            }
            if (colours) {
                prim.attributes["COLOR_0"] =
                    build.floats(col.base, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER);
            }
            prim.indices = build.indices(*run.indices, n);
            // Every target names each attribute it could move (one that it leaves reads as
            // zeros and costs nothing), so every importer sees the same attributes in each.
            const std::size_t targets =
                pos.targets.size() + nrm.targets.size() + col.targets.size();
            if (targets > 0) {
                const int zero_position = pos.targets.size() < targets ? build.zeros(n, true) : -1;
                const int zero_normal = nrm.targets.size() < targets ? build.zeros(n, false) : -1;
                const int zero_colour =
                    colours && col.targets.size() < targets ? build.zeros(n, false) : -1;
                auto target = [&](int position, int normal, int colour) {
                    std::map<std::string, int> t{{"POSITION", position}, {"NORMAL", normal}};
                    if (colours) {
                        t["COLOR_0"] = colour;
                    }
                    prim.targets.push_back(std::move(t));
                };
                for (const std::vector<float>& t : pos.targets) {
                    target(build.floats(t, 3, true, TINYGLTF_TARGET_ARRAY_BUFFER), zero_normal,
                           zero_colour);
                }
                for (const std::vector<float>& t : nrm.targets) {
                    target(zero_position, build.floats(t, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER),
                           zero_colour);
                }
                for (const std::vector<float>& t : col.targets) {
                    target(zero_position, zero_normal,
                           build.floats(t, 3, false, TINYGLTF_TARGET_ARRAY_BUFFER));
                }
            }
            const std::string name =
                runs.size() == 1 ? part.name : part.name + "_" + std::to_string(r + 1);
            tinygltf::Mesh mesh;
            mesh.name = name;
            mesh.primitives.push_back(prim);
            // Keyframe k's weights, the targets' order: positions, normals, colours.
            auto weights_at = [&](std::size_t k, std::vector<double>& into) {
                for (const MorphBasis* b : std::array<const MorphBasis*, 3>{&pos, &nrm, &col}) {
                    if (!b->targets.empty()) {
                        into.insert(into.end(), b->weights[k].begin(), b->weights[k].end());
                    }
                }
            };
            weights_at(0, mesh.weights);  // the run's first keyframe: the bud without animation
            out.meshes.push_back(mesh);
            tinygltf::Node node;
            node.name = name;
            node.mesh = static_cast<int>(out.meshes.size() - 1);
            if (run.first > 0) {
                node.scale = {0.0, 0.0, 0.0};  // not yet: shown from its run's first keyframe
            }
            out.nodes.push_back(node);
            const int node_index = static_cast<int>(out.nodes.size() - 1);
            out.nodes.front().children.push_back(node_index);

            // Its run's times: the animation's own where the run is all of it.
            const int input =
                count == keyframes
                    ? time_accessor
                    : (count > 1 ? build.floats(
                                       std::vector<float>(
                                           times.begin() + static_cast<std::ptrdiff_t>(run.first),
                                           times.begin() + static_cast<std::ptrdiff_t>(run.end)),
                                       1, true)
                                 : -1);
            if (targets > 0 && count > 1) {
                std::vector<double> keyed;
                keyed.reserve(count * targets);
                for (std::size_t k = 0; k < count; ++k) {
                    weights_at(k, keyed);
                }
                const std::vector<float> weights(keyed.begin(), keyed.end());
                add_channel(animation, input, build.floats(weights, 1, false), "LINEAR", node_index,
                            "weights");
            }
            if (runs.size() > 1) {  // shown during its run only: a step of its scale
                std::vector<float> at, scale;
                if (run.first > 0) {
                    at.push_back(times.front());
                    scale.insert(scale.end(), {0.0f, 0.0f, 0.0f});
                }
                at.push_back(times[run.first]);
                scale.insert(scale.end(), {1.0f, 1.0f, 1.0f});
                if (run.end < keyframes) {
                    at.push_back(times[run.end]);
                    scale.insert(scale.end(), {0.0f, 0.0f, 0.0f});
                }
                add_channel(animation, build.floats(at, 1, true), build.floats(scale, 3, false),
                            "STEP", node_index, "scale");
            }
            result.targets += targets;
        }
        if (progress && !progress(p + 1, in.parts.size())) {
            throw Cancelled("glTF export cancelled");
        }
    }
    if (!animation.channels.empty()) {
        out.animations.push_back(animation);
    }
    tinygltf::Scene scene;
    scene.name = "anthesis";
    scene.nodes.push_back(0);
    if (in.camera) {
        add_camera(*in.camera, out);
        scene.nodes.push_back(static_cast<int>(out.nodes.size() - 1));
    }
    out.scenes.push_back(scene);
    out.defaultScene = 0;
    out.buffers.front().data.resize((out.buffers.front().data.size() + 3) & ~std::size_t{3}, 0);

    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&out, stream, false, true)) {
        throw IoError("glTF: tinygltf could not write the model");
    }
    std::string bytes = stream.str();
    result.bytes = bytes.size();
    if (report != nullptr) {
        *report = result;
    }
    return bytes;
}

GltfReport write_gltf(const std::string& path, const GltfModel& model,
                      const std::function<bool(std::size_t, std::size_t)>& progress,
                      const GltfTolerance& tolerance) {
    GltfReport report;
    const std::string bytes = gltf_bytes(model, &report, progress, tolerance);
    write_file_atomically(path, bytes);
    return report;
}

}  // namespace anthesis::io
