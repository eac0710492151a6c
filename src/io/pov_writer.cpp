#include "io/pov_writer.hpp"

#include "anthesis/forward_difference.hpp"
#include "io/atomic_file.hpp"
#include "io/exporters.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace anthesis::io {

namespace {

std::string vec(const Vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "<%.9g, %.9g, %.9g>", v.x(), v.y(), v.z());
    return text;
}

Vec3 mix(const Vec3& a, const Vec3& b, double t) {
    return a + (b - a) * t;
}

// A solid mesh as POV-Ray's mesh2.
std::string mesh2(const SolidMesh& mesh, const std::string& texture) {
    std::string out = "mesh2 {\n  vertex_vectors { " + std::to_string(mesh.vertices.size());
    for (const Vec3& v : mesh.vertices) {
        out += ", " + vec(v);
    }
    out += " }\n  normal_vectors { " + std::to_string(mesh.normals.size());
    for (const Vec3& n : mesh.normals) {
        out += ", " + vec(n);
    }
    out += " }\n  face_indices { " + std::to_string(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        out += ", <" + std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
               std::to_string(t[2]) + ">";
    }
    out += " }\n  " + texture + "\n}\n";
    return out;
}

// A petal whose outline trims its tip (MODEL.md §20): POV-Ray's bicubic_patch cannot be
// trimmed, so the petal is the mesh the renderer draws, drawn in to its outline, with the
// patch's own (t, s) as each vertex's uv (what a bicubic_patch's uv_mapping gives), so
// the same PetalTexture lies on it.
std::string trimmed_petal(const PetalState& petal, const std::string& texture) {
    constexpr int kSteps = 24;
    std::vector<float> v(vertex_count(kSteps, kSteps) * kFloatsPerVertex);
    tessellate(petal.patch, petal.outline, kSteps, kSteps, v.data());
    const std::size_t n = v.size() / kFloatsPerVertex;
    auto at = [&](std::size_t k, int c) {
        return static_cast<double>(v[k * kFloatsPerVertex + c]);
    };
    std::string out = "mesh2 {\n  vertex_vectors { " + std::to_string(n);
    for (std::size_t k = 0; k < n; ++k) {
        out += ", " + vec(Vec3(at(k, 0), at(k, 1), at(k, 2)));
    }
    out += " }\n  normal_vectors { " + std::to_string(n);
    for (std::size_t k = 0; k < n; ++k) {
        out += ", " + vec(Vec3(at(k, 3), at(k, 4), at(k, 5)));
    }
    out += " }\n  uv_vectors { " + std::to_string(n);
    for (std::size_t k = 0; k < n; ++k) {
        char uv[64];
        std::snprintf(uv, sizeof uv, ", <%.6g, %.6g>", at(k, 7), at(k, 6));
        out += uv;
    }
    std::vector<std::uint32_t> indices;
    append_grid_indices(kSteps, kSteps, 0, indices);
    std::string faces;
    for (std::size_t k = 0; k + 2 < indices.size(); k += 3) {
        faces += ", <" + std::to_string(indices[k]) + ", " + std::to_string(indices[k + 1]) + ", " +
                 std::to_string(indices[k + 2]) + ">";
    }
    const std::string count = std::to_string(indices.size() / 3);
    out += " }\n  face_indices { " + count + faces + " }\n  uv_indices { " + count + faces +
           " }\n  texture { " + texture + " }\n}\n";
    return out;
}

// The natural look's sky, ground, sun and petal texture (MODEL.md §18).
std::string natural_setting(const PovCamera& camera, const PovNatural& n,
                            const std::string& veins_file, const std::string& spots_file) {
    const double distance = (camera.target - camera.eye).norm();
    std::string out;
    out += "sky_sphere { pigment { gradient z color_map { [0 srgb " + vec(n.sky_horizon) +
           "] [1 srgb " + vec(n.sky_zenith) + "] } } }\n";
    out += "plane { z, " + std::to_string(n.ground_height) + " texture { pigment { srgb " +
           vec(n.ground) + " } finish { ambient 0 diffuse 0.8 } } }\n";
    // The haze over the ground far off: ground fog, thick only near the ground's height.
    out += "fog { fog_type 2 distance " + std::to_string(n.haze_far) + " color srgb " +
           vec(n.sky_horizon) + " fog_offset " + std::to_string(n.ground_height + 1.0) +
           " fog_alt 0.5 up z }\n";
    // The sun: an area light far off along its direction, for a soft shadow.
    const Vec3 sun = n.sun_dir.normalized();
    const double far = 40.0 * std::max(distance, 1.0);
    const Vec3 across = sun.cross(Vec3::UnitZ()).norm() > 1e-6
                            ? Vec3(sun.cross(Vec3::UnitZ()).normalized())
                            : Vec3::UnitX();
    const Vec3 up = across.cross(sun);
    const double spread = 0.02 * far;
    out += "light_source { " + vec(camera.target + sun * far) + " color rgb " +
           std::to_string(n.sun_intensity * 0.85) + "\n  area_light " + vec(across * spread) +
           ", " + vec(up * spread) + ", 5, 5 adaptive 1 jitter circular\n}\n";
    // The sky's hemisphere, roughly: a soft fill from above.
    out += "light_source { " + vec(camera.target + Vec3(0, 0, far)) + " color srgb " +
           vec(0.35 * n.sky_zenith) + " shadowless parallel point_at " + vec(camera.target) +
           " }\n";
    if (n.radiosity) {
        out +=
            "global_settings { radiosity { pretrace_start 0.08 pretrace_end 0.02 count 80 "
            "recursion_limit 1 brightness 1 } }\n";
    }
    // The petal: the colour map along s (v) with the basal eye, the margin across t (u)
    // and near the tip, the veins from the map beside the scene; matte, light through.
    out += "#declare PetalTexture = texture {\n  pigment { uv_mapping gradient y color_map {\n";
    if (n.eye_size > 0.0) {
        const double e = std::min(n.eye_size, 0.49);
        out += "    [0 srgb " + vec(n.eye) + "] [" + std::to_string(0.6 * e) + " srgb " +
               vec(n.eye) + "]\n    [" + std::to_string(e) + " srgb " +
               vec(mix(n.base, n.middle, e / 0.5)) + "]\n";
    } else {
        out += "    [0 srgb " + vec(n.base) + "]\n";
    }
    out += "    [0.5 srgb " + vec(n.middle) + "] [1 srgb " + vec(n.tip) + "] } }\n";
    out += "  finish { ambient 0.05 diffuse 0.65, " + std::to_string(0.6 * n.translucency) +
           " specular 0 }\n}\n";
    // Each layer over the colour map: its pigment, then this finish.
    const std::string petal_finish = "  finish { ambient 0.05 diffuse 0.65, " +
                                     std::to_string(0.6 * n.translucency) + " specular 0 } }\n";
    auto rgb_of = [](const Vec3& c) { return vec(c).substr(1, vec(c).size() - 2); };
    const double w = std::clamp(2.0 * n.margin_width, 0.001, 0.49);
    out += "texture { pigment { uv_mapping gradient x color_map {\n    [0 srgbt <" +
           rgb_of(n.margin) + ", 0>] [" + std::to_string(w) + " rgbt 1]\n    [" +
           std::to_string(1.0 - w) + " rgbt 1] [1 srgbt <" + rgb_of(n.margin) + ", 0>] } }\n" +
           petal_finish;
    if (n.midrib_width > 0.0) {
        // The midrib's band: b = width·(1 − s/length) about t = ½, its edge a ramp over the
        // outer 40 % (u = t, v = s under uv_mapping).
        const std::string band = std::to_string(n.midrib_width) + " * max(0, 1 - y / " +
                                 std::to_string(std::max(n.midrib_length, 0.01)) + ")";
        out += "texture { pigment { uv_mapping function { min(1, max(0, (" + band +
               " - abs(2 * x - 1)) / max(1e-4, 0.4 * " + band +
               "))) }\n    color_map { [0 rgbt 1] [1 srgbt <" + rgb_of(n.midrib) + ", 0>] } }\n" +
               petal_finish;
    }
    if (!veins_file.empty() && n.veins > 0.0) {
        out += "texture { pigment { uv_mapping pigment_pattern { image_map { png \"" + veins_file +
               "\" interpolate 2 } }\n    color_map { [0 rgbt 1] [1 rgbt <" +
               rgb_of(0.45 * n.middle) + ", " + std::to_string(1.0 - n.veins) + ">] } }\n" +
               petal_finish;
    }
    if (!spots_file.empty()) {
        out += "texture { pigment { uv_mapping pigment_pattern { image_map { png \"" + spots_file +
               "\" interpolate 2 } }\n    color_map { [0 rgbt 1] [1 srgbt <" + rgb_of(n.spot) +
               ", 0>] } }\n" + petal_finish;
    }
    return out;
}

}  // namespace

std::string pov_text(const Flower& flower, const PovCamera& camera, const PovColours& colours,
                     const std::vector<Obstacle>& obstacles, const PovNatural& natural,
                     const std::string& veins_file, const std::string& spots_file) {
    const double aspect = static_cast<double>(camera.width) / camera.height;
    const double pi = 3.14159265358979323846;
    // POV-Ray's camera angle is horizontal; ours is vertical.
    const double h_fov =
        2.0 * std::atan(std::tan(camera.vertical_fov_deg * pi / 360.0) * aspect) * 180.0 / pi;
    const double distance = (camera.target - camera.eye).norm();
    std::string out;
    out += "// Anthesis frame " + std::to_string(flower.frame) +
           ", t = " + std::to_string(flower.time) + " s. Units: cm, z up (right-handed).\n";
    out += "// Render: povray +W" + std::to_string(camera.width) + " +H" +
           std::to_string(camera.height) + " +A this.pov\n";
    out += "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n";
    if (!natural.enabled) {
        out += "background { srgb " + vec(colours.background) + " }\n";
    }
    // right -x·aspect: POV-Ray is left-handed, so the right vector is flipped to keep our
    // right-handed, z-up world the right way round.
    char cam[512];
    std::snprintf(cam, sizeof cam,
                  "camera {\n  perspective\n  location %s\n  sky <0, 0, 1>\n  up <0, 0, 1>\n"
                  "  right <%.9g, 0, 0>\n  angle %.9g\n  look_at %s\n}\n",
                  vec(camera.eye).c_str(), -aspect, h_fov, vec(camera.target).c_str());
    out += cam;
    if (natural.enabled) {
        out += natural_setting(camera, natural, veins_file, spots_file);
    } else {
        // The renderer's key and fill lights, far away in their directions.
        const Vec3 key = camera.key_dir.normalized();
        const Vec3 fill = camera.fill_dir.normalized();
        out += "light_source { " + vec(camera.target + key * distance * 10) +
               " rgb 0.9 parallel point_at " + vec(camera.target) + " }\n";
        out += "light_source { " + vec(camera.target + fill * distance * 10) +
               " rgb 0.3 parallel point_at " + vec(camera.target) + " shadowless }\n";
        out +=
            "#declare PetalTexture = texture {\n  uv_mapping pigment { gradient y color_map {\n"
            "    [0 srgb " +
            vec(colours.base) + "]\n    [1 srgb " + vec(colours.tip) +
            "] } }\n  finish { ambient 0.18 diffuse 0.7, 0.25 specular 0.12 roughness 0.02 "
            "}\n}\n";
    }
    out += "#declare SeedTexture = texture { pigment { srgb " + vec(colours.seed) +
           " } finish { ambient 0.2 diffuse 0.8 specular 0.15 } }\n";
    // The sepals (or bracts): green, darker at the base, less light through than a petal.
    const Vec3 bract = natural.enabled ? natural.bract : colours.bract;
    out +=
        "#declare SepalTexture = texture {\n  uv_mapping pigment { gradient y color_map {\n"
        "    [0 srgb " +
        vec(0.7 * bract) + "] [0.8 srgb " + vec(1.1 * bract) + "] [1 srgb " + vec(1.1 * bract) +
        "] } }\n  finish { ambient 0.05 diffuse 0.65, 0.12 specular 0 }\n}\n";
    // A petal's texture: the colour map, and over it the bud's green while it is closed.
    auto petal_texture = [&](const PetalState& petal, bool sepal) {
        const double bud =
            natural.enabled && !sepal ? natural.bud_amount * petal_bud_fade(petal) : 0.0;
        if (sepal) {
            return std::string("SepalTexture");
        }
        if (bud < 0.004) {
            return std::string("PetalTexture");
        }
        char layer[256];
        std::snprintf(layer, sizeof layer,
                      "PetalTexture }\n  texture { pigment { srgbt <%.6g, %.6g, %.6g, %.6g> } "
                      "finish { ambient 0.05 diffuse 0.65 specular 0 }",
                      natural.bud.x(), natural.bud.y(), natural.bud.z(), 1.0 - bud);
        return std::string(layer);
    };
    for (const PetalState& petal : flower.petals) {
        const bool sepal = petal.whorl == 1 && !natural.petaloid_sepals;
        out += std::string(petal.whorl == 1 ? "// sepal " : "// petal ") +
               std::to_string(petal.index) + ", base at " + std::to_string(petal.base_angle_deg) +
               " deg\n";
        if (petal.outline.trims()) {
            out += trimmed_petal(petal, petal_texture(petal, sepal));
            continue;
        }
        out += "bicubic_patch {\n  type 1 flatness 0.001 u_steps 4 v_steps 4\n";
        for (int i = 0; i < 4; ++i) {
            out += "  ";
            for (int j = 0; j < 4; ++j) {
                out += vec(petal.patch(i, j));
                out += (i == 3 && j == 3) ? "\n" : ", ";
            }
            if (i < 3) {
                out += "\n";
            }
        }
        // default uv: u along a row, v across rows
        out += "  texture { " + petal_texture(petal, sepal) + " }\n}\n";
    }
    if (natural.enabled && !natural.florets.empty()) {
        // The disc florets: one mesh per stage (openness 0, 0.25, …, 2), each floret an
        // instance placed by its basis, radius and foot.
        std::array<bool, 9> used{};
        for (const Floret& f : natural.florets) {
            used[static_cast<std::size_t>(
                std::clamp(static_cast<int>(std::lround(f.openness * 4.0)), 0, 8))] = true;
        }
        for (int k = 0; k < 9; ++k) {
            if (!used[static_cast<std::size_t>(k)]) {
                continue;
            }
            const double o = 0.25 * k;
            const Vec3 body = o < 1.0 ? mix(natural.floret_bud, natural.floret_open,
                                            std::clamp((o - 0.3) / 0.6, 0.0, 1.0))
                                      : mix(natural.floret_open, natural.floret_spent,
                                            std::clamp((o - 1.1) / 0.7, 0.0, 1.0));
            out += "#declare Floret" + std::to_string(k) + " = " +
                   mesh2(floret_mesh(o, 1), "texture { pigment { srgb " + vec(body) +
                                                " } finish { ambient 0.05 diffuse 0.75, 0.2 } }");
        }
        for (const Floret& f : natural.florets) {
            const int k = std::clamp(static_cast<int>(std::lround(f.openness * 4.0)), 0, 8);
            const Eigen::Matrix3d b = floret_basis(f.axis) * f.radius;
            char line[400];
            std::snprintf(line, sizeof line,
                          "object { Floret%d matrix <%.6g, %.6g, %.6g, %.6g, %.6g, %.6g, %.6g, "
                          "%.6g, %.6g, %.9g, %.9g, %.9g> }\n",
                          k, b(0, 0), b(1, 0), b(2, 0), b(0, 1), b(1, 1), b(2, 1), b(0, 2), b(1, 2),
                          b(2, 2), f.position.x(), f.position.y(), f.position.z());
            out += line;
        }
    } else if (!flower.seeds.empty()) {
        out += "union {\n";
        for (const Seed& seed : flower.seeds) {
            char line[160];
            std::snprintf(line, sizeof line, "  sphere { %s, %.9g }\n", vec(seed.position).c_str(),
                          seed.radius);
            out += line;
        }
        out += "  texture { SeedTexture }\n}\n";
    }
    if (natural.enabled) {
        for (const auto& [mesh, colour] :
             {std::pair{&natural.stem, natural.stem_colour},
              std::pair{&natural.receptacle, natural.receptacle_colour},
              std::pair{&natural.receptacle_floor, natural.receptacle_floor_colour},
              std::pair{&natural.filaments, natural.filament_colour},
              std::pair{&natural.anthers, natural.anther_colour},
              std::pair{&natural.pistil, natural.pistil_colour}}) {
            if (!mesh->triangles.empty()) {
                out += mesh2(*mesh, "texture { pigment { srgb " + vec(colour) +
                                        " } finish { ambient 0.05 diffuse 0.75 specular 0.05 } }");
            }
        }
    }
    if (!obstacles.empty()) {
        out += "#declare ObstacleTexture = texture { pigment { srgb " + vec(colours.obstacle) +
               " } finish { ambient 0.18 diffuse 0.75 specular 0.1 } }\n";
    }
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const Obstacle& o = obstacles[k];
        char line[512];
        if (o.shape == ObstacleShape::Sphere) {
            std::snprintf(
                line, sizeof line,
                "// obstacle %zu: sphere\nsphere { %s, %.9g texture { ObstacleTexture } }\n", k,
                vec(o.centre).c_str(), o.radius);
        } else {
            // POV-Ray applies `matrix` to row vectors: its rows are the turn's columns, then
            // the translation.
            const Eigen::Matrix3d r = o.rotation();
            std::snprintf(line, sizeof line,
                          "// obstacle %zu: box, turned %.9g deg\nbox { %s, %s\n  matrix <%.9g, "
                          "%.9g, %.9g, %.9g, %.9g, %.9g, %.9g, %.9g, %.9g, %.9g, %.9g, %.9g>\n"
                          "  texture { ObstacleTexture }\n}\n",
                          k, o.yaw_deg, vec(Vec3(-o.half)).c_str(), vec(o.half).c_str(), r(0, 0),
                          r(1, 0), r(2, 0), r(0, 1), r(1, 1), r(2, 1), r(0, 2), r(1, 2), r(2, 2),
                          o.centre.x(), o.centre.y(), o.centre.z());
        }
        out += line;
    }
    return out;
}

namespace {

// A map over the petals' (s, t) as a grey PNG beside the scene: its file name for the scene
// and its path and bytes, or nothing when the map is empty or not width × height.
// POV-Ray lays an image's top row at v = 1: the rows go in from the tip (s = 1).
struct MapFile {
    std::string name, path, bytes;
};
MapFile map_file(const std::string& scene_path, const char* extension, int width, int height,
                 const std::vector<float>& values) {
    MapFile f;
    if (width <= 0 || height <= 0 ||
        values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
        return f;
    }
    Image map;
    map.width = width;
    map.height = height;
    map.rgba.resize(static_cast<std::size_t>(width) * height * 4);
    for (int i = 0; i < height; ++i) {
        for (int j = 0; j < width; ++j) {
            const float v = values[static_cast<std::size_t>(i) * width + j];
            const auto byte =
                static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(v, 0.0f, 1.0f)));
            std::uint8_t* px =
                map.rgba.data() + (static_cast<std::size_t>(height - 1 - i) * width + j) * 4;
            px[0] = px[1] = px[2] = byte;
            px[3] = 255;
        }
    }
    std::filesystem::path png = scene_path;
    png.replace_extension(extension);
    f.name = png.filename().string();
    f.path = png.string();
    f.bytes = png_bytes(f.path, map);
    return f;
}

}  // namespace

void write_pov(const std::string& path, const Flower& flower, const PovCamera& camera,
               const PovColours& colours, const std::vector<Obstacle>& obstacles,
               const PovNatural& natural) {
    MapFile veins, spots;
    if (natural.enabled) {
        veins = map_file(path, ".veins.png", natural.vein_width, natural.vein_height,
                         natural.vein_values);
        spots = map_file(path, ".spots.png", natural.vein_width, natural.vein_height,
                         natural.spot_values);
    }
    // All the files or none: the scene first (so a failure names it), each into its
    // temporary file, then all put in place.
    AtomicFile scene(path);
    scene.write(pov_text(flower, camera, colours, obstacles, natural, veins.name, spots.name));
    std::vector<std::unique_ptr<AtomicFile>> maps;
    for (const MapFile* m : {&veins, &spots}) {
        if (!m->path.empty()) {
            maps.push_back(std::make_unique<AtomicFile>(m->path));
            maps.back()->write(m->bytes);
        }
    }
    for (auto& m : maps) {
        m->commit();
    }
    scene.commit();
}

}  // namespace anthesis::io
