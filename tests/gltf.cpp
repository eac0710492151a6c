// The animated glTF export (MODEL.md §21): the morph basis, and the file read back with
// tinygltf's own loader against the geometry it was made from.
#include "anthesis/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/gltf_writer.hpp"
#include "io/morph_basis.hpp"
#include "render/gltf_export.hpp"
#include "render/view_setup.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <tiny_gltf.h>

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

namespace fs = std::filesystem;
using anthesis::io::GltfModel;

namespace {

// The images are kept as the bytes they are (the test reads only the geometry).
bool keep_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
    return true;
}

tinygltf::Model load(const std::string& bytes) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keep_image, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(
        &model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
        static_cast<unsigned>(bytes.size()));
    INFO(err << warn);
    REQUIRE(ok);
    return model;
}

std::vector<float> floats(const tinygltf::Model& m, int accessor) {
    const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(accessor));
    const std::size_t width = a.type == TINYGLTF_TYPE_SCALAR ? 1
                              : a.type == TINYGLTF_TYPE_VEC2 ? 2
                                                             : 3;
    std::vector<float> out(a.count * width, 0.0f);
    if (a.bufferView < 0) {
        return out;  // zeros
    }
    const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(a.bufferView));
    REQUIRE(a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
    std::memcpy(out.data(), m.buffers[0].data.data() + v.byteOffset + a.byteOffset, out.size() * 4);
    return out;
}

const tinygltf::Node& node_named(const tinygltf::Model& m, const std::string& name) {
    for (const tinygltf::Node& n : m.nodes) {
        if (n.name == name) {
            return n;
        }
    }
    FAIL("no node " << name);
    return m.nodes.front();
}

// The POSITION values of `node`'s mesh at keyframe k: its base plus each target times its
// weight in the animation (LINEAR keys at the keyframes' times).
std::vector<float> positions_at(const tinygltf::Model& m, const tinygltf::Node& node,
                                std::size_t k) {
    const tinygltf::Primitive& prim =
        m.meshes.at(static_cast<std::size_t>(node.mesh)).primitives[0];
    std::vector<float> out = floats(m, prim.attributes.at("POSITION"));
    const std::size_t targets = prim.targets.size();
    std::vector<float> weights(m.meshes[static_cast<std::size_t>(node.mesh)].weights.begin(),
                               m.meshes[static_cast<std::size_t>(node.mesh)].weights.end());
    const int index = static_cast<int>(&node - m.nodes.data());
    for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels) {
        if (c.target_node == index && c.target_path == "weights") {
            const std::vector<float> all =
                floats(m, m.animations[0].samplers.at(static_cast<std::size_t>(c.sampler)).output);
            weights.assign(all.begin() + static_cast<std::ptrdiff_t>(k * targets),
                           all.begin() + static_cast<std::ptrdiff_t>((k + 1) * targets));
        }
    }
    for (std::size_t t = 0; t < targets; ++t) {
        const std::vector<float> d = floats(m, prim.targets[t].at("POSITION"));
        for (std::size_t i = 0; i < out.size(); ++i) {
            out[i] += weights[t] * d[i];
        }
    }
    return out;
}

// A part of n vertices whose frames move along `modes` fixed random fields.
std::vector<std::vector<float>> family(std::size_t n, std::size_t frames, std::size_t modes,
                                       unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<std::vector<float>> fields(modes + 1, std::vector<float>(n));
    for (auto& f : fields) {
        for (float& x : f) {
            x = u(rng);
        }
    }
    std::vector<std::vector<float>> out;
    for (std::size_t f = 0; f < frames; ++f) {
        std::vector<float> frame = fields[0];
        for (std::size_t k = 0; k < modes; ++k) {
            const float c = std::sin(0.3f * static_cast<float>(f * (k + 1))) * 2.0f;
            for (std::size_t i = 0; i < n; ++i) {
                frame[i] += c * fields[k + 1][i];
            }
        }
        out.push_back(std::move(frame));
    }
    return out;
}

}  // namespace

TEST_CASE(
    "morph basis: frames moving along k fields need k targets, and give them back within the "
    "tolerance",
    "[gltf]") {
    const auto frames = family(300, 40, 5, 7);
    const anthesis::io::MorphBasis b = anthesis::io::morph_basis(frames, 1e-4, 40);
    CHECK(b.targets.size() == 5);
    CHECK(b.max_error <= 1e-4);
    CHECK(anthesis::io::reconstruction_error(frames, b) == Approx(b.max_error));
    for (float w : b.weights.front()) {
        CHECK(w == 0.0f);  // the first frame is the base
    }
    // A coarse tolerance keeps fewer; a cap keeps at most that many and says how far off.
    const anthesis::io::MorphBasis coarse = anthesis::io::morph_basis(frames, 10.0, 40);
    CHECK(coarse.targets.size() < 5);
    CHECK(coarse.max_error <= 10.0);
    const anthesis::io::MorphBasis capped = anthesis::io::morph_basis(frames, 1e-4, 2);
    CHECK(capped.targets.size() == 2);
    CHECK(capped.max_error > 1e-4);
    // Frames that do not move need none.
    const anthesis::io::MorphBasis still =
        anthesis::io::morph_basis(std::vector<std::vector<float>>(10, frames.front()), 1e-6, 10);
    CHECK(still.targets.empty());
    CHECK(still.max_error == 0.0);
}

TEST_CASE("morph basis: unit weights lie in 0..1 and reconstruct the same frames", "[gltf]") {
    const auto frames = family(200, 30, 4, 3);
    anthesis::io::MorphBasis b = anthesis::io::morph_basis(frames, 1e-4, 30);
    anthesis::io::unit_weights(b, frames);
    CHECK(b.max_error <= 2e-4);
    for (const auto& w : b.weights) {
        for (float x : w) {
            CHECK(x >= 0.0f);
            CHECK(x <= 1.0f);
        }
    }
}

TEST_CASE(
    "glTF of the default flower: every organ a node, each petal's keyframes within 1e-5 of its "
    "size",
    "[gltf]") {
    anthesis::Parameters params = anthesis::testing::preset("default");
    anthesis::Simulation sim(params);
    const anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    anthesis::render::GltfRecorder recorder(options, anthesis::render::petal_marks(params));
    // Every 24th frame of the whole growth; under the sanitizers (where the simulation is
    // 20-60 times slower) every 12th of its first 61 frames.
    const int step = anthesis::testing::sample_size(24, 12);
    const int frames = anthesis::testing::sample_size(sim.frame_count(), 61);
    std::vector<int> kept;
    std::vector<anthesis::FlowerMesh> meshes;
    for (int f = 0; f < frames; f += step) {
        const anthesis::Flower& flower = sim.frame(f);
        meshes.push_back(anthesis::tessellate(flower, params.render.tessellation));
        recorder.add(flower, meshes.back(), anthesis::render::organs_of(flower, params),
                     f * params.animation.interval);
        kept.push_back(f);
    }
    const anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    const GltfModel model = recorder.finish(anthesis::render::gltf_camera(camera, 960, 720));
    anthesis::io::GltfReport report;
    const tinygltf::Model m = load(anthesis::io::gltf_bytes(model, &report));
    CHECK(report.position_error <= 1e-5 * model.size);

    // The root turns +z up to glTF's +y and cm to m; the parts hang from it, named.
    REQUIRE(m.scenes.size() == 1);
    const tinygltf::Node& root = m.nodes.at(0);
    CHECK(root.scale == std::vector<double>{0.01, 0.01, 0.01});
    CHECK(root.rotation[0] == Approx(-std::sqrt(0.5)));
    std::vector<std::string> names;
    for (int c : root.children) {
        names.push_back(m.nodes[static_cast<std::size_t>(c)].name);
    }
    for (const char* organ : {"petal_0", "petal_4", "stem", "florets_1"}) {
        CHECK(std::find(names.begin(), names.end(), organ) != names.end());
    }
    CHECK(std::any_of(names.begin(), names.end(),
                      [](const std::string& n) { return n.rfind("receptacle", 0) == 0; }));
    // The camera of the headless render.
    REQUIRE(m.cameras.size() == 1);
    CHECK(m.cameras[0].perspective.yfov == Approx(camera.fov_deg * 3.14159265358979 / 180.0));
    CHECK(m.cameras[0].perspective.aspectRatio == Approx(960.0 / 720.0));
    // The keyframes at the animation's interval.
    REQUIRE(m.animations.size() == 1);
    const std::vector<float> times = floats(m, m.animations[0].samplers[0].input);
    REQUIRE(times.size() == kept.size());
    CHECK(times.back() == Approx(kept.back() * params.animation.interval));

    // Each petal at each keyframe, from the file, against the tessellation it was made of.
    for (std::size_t p = 0; p < 5; ++p) {
        const tinygltf::Node& node = node_named(m, "petal_" + std::to_string(p));
        const tinygltf::Primitive& prim =
            m.meshes[static_cast<std::size_t>(node.mesh)].primitives[0];
        CHECK(prim.targets.size() <= 48 + 48);  // a patch's positions span 48 at most
        for (std::size_t k = 0; k < kept.size(); ++k) {
            const std::vector<float> got = positions_at(m, node, k);
            const anthesis::FlowerMesh& mesh = meshes[k];
            double worst = 0.0;
            for (std::size_t v = 0; v < got.size() / 3; ++v) {
                const float* want = mesh.vertices.data() +
                                    (mesh.petal_first_vertex[p] + v) * anthesis::kFloatsPerVertex;
                for (int c = 0; c < 3; ++c) {
                    worst =
                        std::max(worst, static_cast<double>(std::abs(got[v * 3 + c] - want[c])));
                }
            }
            INFO("petal " << p << " keyframe " << k);
            CHECK(worst <= 1e-5 * model.size * 1.01);
        }
    }
    // The petals' material: a baked colour map, double-sided, matte, not metal, velvet and
    // translucent; the florets' takes their vertex colours.
    const tinygltf::Primitive& petal =
        m.meshes[static_cast<std::size_t>(node_named(m, "petal_0").mesh)].primitives[0];
    const tinygltf::Material& mat = m.materials.at(static_cast<std::size_t>(petal.material));
    CHECK(mat.doubleSided);
    CHECK(mat.pbrMetallicRoughness.metallicFactor == 0.0);
    CHECK(mat.pbrMetallicRoughness.baseColorTexture.index >= 0);
    CHECK(mat.extensions.count("KHR_materials_sheen") == 1);
    CHECK(mat.extensions.count("KHR_materials_diffuse_transmission") == 1);
    CHECK(petal.attributes.count("TEXCOORD_0") == 1);
    const tinygltf::Primitive& florets =
        m.meshes[static_cast<std::size_t>(node_named(m, "florets_1").mesh)].primitives[0];
    CHECK(florets.attributes.count("COLOR_0") == 1);
}

TEST_CASE("glTF: a part whose vertices change is a node per run, each shown during its run only",
          "[gltf]") {
    GltfModel model;
    model.times = {0.0, 0.1, 0.2, 0.3};
    model.materials.emplace_back();
    anthesis::io::GltfPart part;
    part.name = "cup";
    for (std::size_t k = 0; k < 4; ++k) {
        anthesis::io::GltfFrame f;
        const std::size_t n = k < 2 ? 3 : 4;  // a vertex more from keyframe 2
        for (std::size_t v = 0; v < n; ++v) {
            f.positions.insert(f.positions.end(),
                               {static_cast<float>(v), static_cast<float>(k), 0.0f});
            f.normals.insert(f.normals.end(), {0.0f, 0.0f, 1.0f});
        }
        if (k == 0) {
            f.indices = {0, 1, 2};
        } else if (k == 2) {
            f.indices = {0, 1, 2, 0, 2, 3};
        }
        part.frames.push_back(std::move(f));
    }
    model.parts.push_back(part);
    const tinygltf::Model m = load(anthesis::io::gltf_bytes(model));
    const tinygltf::Node& first = node_named(m, "cup_1");
    const tinygltf::Node& second = node_named(m, "cup_2");
    CHECK(first.scale.empty());
    CHECK(second.scale == std::vector<double>{0.0, 0.0, 0.0});
    int steps = 0;
    for (const tinygltf::AnimationChannel& c : m.animations.at(0).channels) {
        if (c.target_path == "scale") {
            const tinygltf::AnimationSampler& s =
                m.animations[0].samplers[static_cast<std::size_t>(c.sampler)];
            CHECK(s.interpolation == "STEP");
            const std::vector<float> at = floats(m, s.input);
            CHECK(std::find(at.begin(), at.end(), 0.2f) != at.end());  // the switch
            ++steps;
        }
    }
    CHECK(steps == 2);
    CHECK(positions_at(m, second, 1)[4] == Approx(3.0f).margin(1e-5));  // keyframe 3's y
}

TEST_CASE("glTF: a model that cannot be written is refused naming the part, and a cancel stops it",
          "[gltf]") {
    GltfModel model;
    model.times = {0.0, 0.1};
    model.materials.emplace_back();
    anthesis::io::GltfPart part;
    part.name = "petal_3";
    anthesis::io::GltfFrame f;
    f.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    f.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    f.indices = {0, 1, 2};
    part.frames.push_back(f);
    model.parts.push_back(part);
    CHECK_THROWS_WITH(anthesis::io::gltf_bytes(model),
                      Catch::Contains("petal_3") && Catch::Contains("1 keyframes"));
    model.parts[0].frames.push_back(f);
    model.parts[0].frames[1].normals.pop_back();
    CHECK_THROWS_WITH(anthesis::io::gltf_bytes(model), Catch::Contains("petal_3"));
    model.parts[0].frames[1] = f;
    model.parts[0].frames[1].indices = {0, 1, 7};
    CHECK_THROWS_WITH(anthesis::io::gltf_bytes(model), Catch::Contains("past its vertices"));
    model.parts[0].frames[1].indices.clear();
    CHECK_NOTHROW(anthesis::io::gltf_bytes(model));
    CHECK_THROWS_AS(
        anthesis::io::gltf_bytes(model, nullptr, [](std::size_t, std::size_t) { return false; }),
        anthesis::io::Cancelled);
    // A full disk leaves the previous file as it was, and no temporary one.
    const fs::path dir =
        fs::temp_directory_path() / ("anthesis-gltf-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const std::string path = (dir / "kept.glb").string();
    anthesis::io::write_file_atomically(path, "previous");
    anthesis::io::set_injected_write_failure(anthesis::io::InjectedWriteFailure{ENOSPC, 100});
    CHECK_THROWS_AS(anthesis::io::write_gltf(path, model), anthesis::io::IoError);
    anthesis::io::set_injected_write_failure(std::nullopt);
    CHECK(anthesis::io::read_file(path) == "previous");
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);
    fs::remove_all(dir);
}

TEST_CASE("glTF: the petal's baked colour map runs from base to tip, with its eye and darker veins",
          "[gltf]") {
    anthesis::Parameters params = anthesis::testing::preset("rudbeckia");
    const anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    const anthesis::render::PetalMarks marks = anthesis::render::petal_marks(params);
    const anthesis::io::Image map =
        anthesis::render::petal_colour_map(options.natural, marks, false);
    REQUIRE(map.width == marks.veins.map.width);
    REQUIRE(map.height == marks.veins.map.height);
    auto luma = [&](int x, int y) {
        const std::uint8_t* p = map.pixel(x, y);
        return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    };
    const anthesis::render::NaturalLook& l = options.natural;
    if (l.eye_size > 0.0f) {  // the eye at the base is darker than the middle
        CHECK(luma(map.width / 2, 0) < luma(map.width / 2, map.height / 2));
    }
    // Over the veins (the map's strongest texels in a row) darker than between them.
    const int row = map.height * 3 / 5;
    int vein = 0, between = 0;
    for (int x = 1; x < map.width - 1; ++x) {
        const float v = marks.veins.map.texel(row, x);
        if (v > marks.veins.map.texel(row, vein)) {
            vein = x;
        }
        if (v < marks.veins.map.texel(row, between)) {
            between = x;
        }
    }
    CHECK(luma(vein, row) < luma(between, row));
}
