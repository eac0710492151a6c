#include "io/pov_writer.hpp"

#include "io/atomic_file.hpp"

#include <cmath>
#include <cstdio>

namespace anthesis::io {

namespace {

std::string vec(const Vec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "<%.9g, %.9g, %.9g>", v.x(), v.y(), v.z());
    return text;
}

}  // namespace

std::string pov_text(const Flower& flower, const PovCamera& camera, const PovColours& colours,
                     const std::vector<Obstacle>& obstacles) {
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
    out += "background { srgb " + vec(colours.background) + " }\n";
    // right -x·aspect: POV-Ray is left-handed, so the right vector is flipped to keep our
    // right-handed, z-up world the right way round.
    char cam[512];
    std::snprintf(cam, sizeof cam,
                  "camera {\n  perspective\n  location %s\n  sky <0, 0, 1>\n  up <0, 0, 1>\n"
                  "  right <%.9g, 0, 0>\n  angle %.9g\n  look_at %s\n}\n",
                  vec(camera.eye).c_str(), -aspect, h_fov, vec(camera.target).c_str());
    out += cam;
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
        "] } }\n  finish { ambient 0.18 diffuse 0.7, 0.25 specular 0.12 roughness 0.02 }\n}\n";
    out += "#declare SeedTexture = texture { pigment { srgb " + vec(colours.seed) +
           " } finish { ambient 0.2 diffuse 0.8 specular 0.15 } }\n";
    for (const PetalState& petal : flower.petals) {
        out += "// petal " + std::to_string(petal.index) + ", base at " +
               std::to_string(petal.base_angle_deg) + " deg\n";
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
        out += "  texture { PetalTexture }\n}\n";  // default uv: u along a row, v across rows
    }
    if (!flower.seeds.empty()) {
        out += "union {\n";
        for (const Seed& seed : flower.seeds) {
            char line[160];
            std::snprintf(line, sizeof line, "  sphere { %s, %.9g }\n", vec(seed.position).c_str(),
                          seed.radius);
            out += line;
        }
        out += "  texture { SeedTexture }\n}\n";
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

void write_pov(const std::string& path, const Flower& flower, const PovCamera& camera,
               const PovColours& colours, const std::vector<Obstacle>& obstacles) {
    write_file_atomically(path, pov_text(flower, camera, colours, obstacles));
}

}  // namespace anthesis::io
