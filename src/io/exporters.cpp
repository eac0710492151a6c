#include "io/exporters.hpp"

#include "anthesis/parameters.hpp"
#include "io/atomic_file.hpp"
#include "io/obstacle_mesh.hpp"

#include <stb/stb_image_write.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace anthesis::io {

namespace {

void append_line(std::string& out, const char* format, double a, double b, double c) {
    char line[128];
    const int n = std::snprintf(line, sizeof line, format, a, b, c);
    out.append(line, static_cast<std::size_t>(n));
}

}  // namespace

std::string obj_text(const Flower& flower, const FlowerMesh& mesh, bool seeds,
                     const std::vector<std::string>& petal_names,
                     const std::vector<Obstacle>& obstacles) {
    std::string out;
    out.reserve(mesh.vertex_count() * 64 + mesh.indices.size() * 12);
    out += "# Anthesis: " + std::to_string(flower.petals.size()) + " petal(s), frame " +
           std::to_string(flower.frame) + ", " + std::to_string(mesh.steps) +
           " forward-differencing steps per side; units: cm, z up\n";
    for (std::size_t k = 0; k < flower.petals.size(); ++k) {
        const std::size_t v0 = mesh.petal_first_vertex[k];
        const std::size_t v1 =
            k + 1 < flower.petals.size() ? mesh.petal_first_vertex[k + 1] : mesh.vertex_count();
        const std::size_t i0 = mesh.petal_first_index[k];
        const std::size_t i1 =
            k + 1 < flower.petals.size() ? mesh.petal_first_index[k + 1] : mesh.indices.size();
        const std::string name = k < petal_names.size() && !petal_names[k].empty()
                                     ? petal_names[k]
                                     : "petal_" + std::to_string(flower.petals[k].index);
        out += "o " + name + "\ng " + name + "\n";  // an object (Blender) and a group
        for (std::size_t v = v0; v < v1; ++v) {
            const float* p = mesh.vertices.data() + v * kFloatsPerVertex;
            append_line(out, "v %.7g %.7g %.7g\n", p[0], p[1], p[2]);
        }
        for (std::size_t v = v0; v < v1; ++v) {
            const float* p = mesh.vertices.data() + v * kFloatsPerVertex;
            append_line(out, "vn %.6g %.6g %.6g\n", p[3], p[4], p[5]);
        }
        for (std::size_t v = v0; v < v1; ++v) {
            const float* p = mesh.vertices.data() + v * kFloatsPerVertex;
            char line[64];
            const int n = std::snprintf(line, sizeof line, "vt %.6g %.6g\n", p[7], p[6]);
            out.append(line, static_cast<std::size_t>(n));
        }
        for (std::size_t i = i0; i < i1; i += 3) {
            char line[128];
            const unsigned a = mesh.indices[i] + 1, b = mesh.indices[i + 1] + 1,
                           c = mesh.indices[i + 2] + 1;
            const int n = std::snprintf(line, sizeof line, "f %u/%u/%u %u/%u/%u %u/%u/%u\n", a, a,
                                        a, b, b, b, c, c, c);
            out.append(line, static_cast<std::size_t>(n));
        }
    }
    std::size_t written = mesh.vertex_count();  // vertices so far (OBJ indices count from 1)
    if (seeds && !flower.seeds.empty()) {
        // A small UV sphere per seed (4 stacks, 8 slices: 26 vertices, 48 faces), enough for a seed
        // a few pixels across; vertex normals point out from the seed's centre.
        std::vector<Vec3> unit;
        std::vector<std::array<int, 3>> faces;
        const int stacks = 4, slices = 8;
        unit.push_back(Vec3(0, 0, 1));
        for (int i = 1; i < stacks; ++i) {
            const double phi = 3.14159265358979323846 * i / stacks;
            for (int j = 0; j < slices; ++j) {
                const double theta = 2 * 3.14159265358979323846 * j / slices;
                unit.push_back(Vec3(std::sin(phi) * std::cos(theta),
                                    std::sin(phi) * std::sin(theta), std::cos(phi)));
            }
        }
        unit.push_back(Vec3(0, 0, -1));
        const int south = static_cast<int>(unit.size()) - 1;
        for (int j = 0; j < slices; ++j) {
            const int a = 1 + j, b = 1 + (j + 1) % slices;
            faces.push_back({0, a, b});
            for (int i = 0; i + 1 < stacks - 1; ++i) {
                const int a0 = 1 + i * slices + j, b0 = 1 + i * slices + (j + 1) % slices;
                faces.push_back({a0, a0 + slices, b0 + slices});
                faces.push_back({a0, b0 + slices, b0});
            }
            const int c = 1 + (stacks - 2) * slices + j,
                      d = 1 + (stacks - 2) * slices + (j + 1) % slices;
            faces.push_back({c, south, d});
        }
        out += "o seeds\ng seeds\n";
        const std::size_t first = mesh.vertex_count() + 1;
        for (const Seed& seed : flower.seeds) {
            for (const Vec3& u : unit) {
                const Vec3 p = seed.position + seed.radius * u;
                append_line(out, "v %.7g %.7g %.7g\n", p.x(), p.y(), p.z());
            }
        }
        for (std::size_t k = 0; k < flower.seeds.size(); ++k) {
            for (const Vec3& u : unit) {
                append_line(out, "vn %.6g %.6g %.6g\n", u.x(), u.y(), u.z());
            }
        }
        for (std::size_t k = 0; k < flower.seeds.size(); ++k) {
            const std::size_t base = first + k * unit.size();
            for (const auto& f : faces) {
                char line[128];
                const auto a = base + static_cast<std::size_t>(f[0]),
                           b = base + static_cast<std::size_t>(f[1]),
                           c = base + static_cast<std::size_t>(f[2]);
                const int n = std::snprintf(line, sizeof line, "f %zu//%zu %zu//%zu %zu//%zu\n", a,
                                            a, b, b, c, c);
                out.append(line, static_cast<std::size_t>(n));
            }
        }
        written += flower.seeds.size() * unit.size();
    }
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const SolidMesh solid = obstacle_mesh(obstacles[k]);
        const std::string name = "obstacle_" + std::to_string(k);
        out += "o " + name + "\ng " + name + "\n";
        for (const Vec3& p : solid.vertices) {
            append_line(out, "v %.7g %.7g %.7g\n", p.x(), p.y(), p.z());
        }
        for (const Vec3& n : solid.normals) {
            append_line(out, "vn %.6g %.6g %.6g\n", n.x(), n.y(), n.z());
        }
        for (const auto& t : solid.triangles) {
            char line[128];
            const std::size_t a = written + t[0] + 1, b = written + t[1] + 1,
                              c = written + t[2] + 1;
            const int n = std::snprintf(line, sizeof line, "f %zu//%zu %zu//%zu %zu//%zu\n", a, a,
                                        b, b, c, c);
            out.append(line, static_cast<std::size_t>(n));
        }
        written += solid.vertices.size();
    }
    return out;
}

nlohmann::json state_json(const Flower& flower, const std::vector<PetalForces>& forces) {
    if (flower.physics && forces.size() != flower.petals.size()) {
        throw std::invalid_argument("state_json: one PetalForces per petal needed");
    }
    nlohmann::json seeds = nlohmann::json::array();
    for (const Seed& seed : flower.seeds) {
        seeds.push_back({{"position", {seed.position.x(), seed.position.y(), seed.position.z()}},
                         {"radius", seed.radius}});
    }
    auto points = [](const std::array<Vec3, 16>& ps) {
        nlohmann::json out = nlohmann::json::array();
        for (const Vec3& q : ps) {
            out.push_back({q.x(), q.y(), q.z()});
        }
        return out;
    };
    nlohmann::json petals = nlohmann::json::array();
    for (std::size_t q = 0; q < flower.petals.size(); ++q) {
        const PetalState& petal = flower.petals[q];
        const nlohmann::json cps = points(petal.patch.p);
        nlohmann::json progress = nlohmann::json::object();
        nlohmann::json value = nlohmann::json::object();
        for (std::size_t c = 0; c < kPetalChannelNames.size(); ++c) {
            progress[std::string(kPetalChannelNames[c])] = petal.progress[c];
            value[std::string(kPetalChannelNames[c])] = petal.value[c];
        }
        nlohmann::json colliding = nlohmann::json::array();
        for (std::size_t k = 0; k < 16; ++k) {
            if (petal.colliding[k]) {
                colliding.push_back(k);
            }
        }
        nlohmann::json entry{{"index", petal.index},  {"base_angle_deg", petal.base_angle_deg},
                             {"control_points", cps}, {"progress", progress},
                             {"value", value},        {"colliding_points", colliding}};
        if (petal.whorl == 1) {
            entry["whorl"] = "sepal";  // after the petals (MODEL.md §6.6); a petal has none
        }
        if (petal.genome.size() == 64) {
            std::string bits;
            for (std::uint8_t b : petal.genome) {
                bits += b != 0 ? '1' : '0';
            }
            entry["genome"] = bits;  // 4 bits per point (length, width, curvature, opening)
        }
        if (!petal.ga_best.empty()) {
            entry["ga"] = {{"best", petal.ga_best}, {"mean", petal.ga_mean}};
        }
        if (flower.physics) {
            const PetalForces& on = forces[q];
            nlohmann::json force = nlohmann::json::object();
            for (std::size_t c = 0; c < kGrowthForceNames.size(); ++c) {
                force[std::string(kGrowthForceNames[c])] = points(on.growth[c]);
            }
            std::array<Vec3, 16> weight = zero_points();
            for (std::size_t k = 0; k < 16; ++k) {
                weight[k] = on.mass[k] * flower.gravity;
            }
            force["gravity"] = points(weight);
            force["push"] = points(on.push);
            entry["velocities"] = points(petal.velocity);
            entry["masses"] = on.mass;
            entry["forces"] = force;
            entry["strain"] = petal.strain;
            entry["detached"] = petal.detached;
        }
        petals.push_back(entry);
    }
    nlohmann::json doc{{"frame", flower.frame},
                       {"time", flower.time},
                       {"model", flower.physics ? "physics" : "kinematic"},
                       {"seeds", seeds},
                       {"petals", petals},
                       {"collisions", flower.collisions}};
    if (flower.physics) {
        doc["max_strain"] = flower.max_strain();
    }
    return doc;
}

nlohmann::json state_json(const Flower& flower, const Parameters& params,
                          const FlowerGrowth& growth, const Push* push) {
    return state_json(flower, flower_forces(params, growth, flower, push));
}

std::string state_text(const Flower& flower, const Parameters& params, const FlowerGrowth& growth,
                       const Push* push) {
    return state_json(flower, params, growth, push).dump(1) + "\n";
}

void write_obj(const std::string& path, const Flower& flower, const FlowerMesh& mesh, bool seeds,
               const std::vector<std::string>& petal_names,
               const std::vector<Obstacle>& obstacles) {
    write_file_atomically(path, obj_text(flower, mesh, seeds, petal_names, obstacles));
}

void write_state(const std::string& path, const Flower& flower, const Parameters& params,
                 const FlowerGrowth& growth, const Push* push) {
    write_file_atomically(path, state_text(flower, params, growth, push));
}

std::string png_bytes(const std::string& path, const Image& image) {
    std::string bytes;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
    };
    if (stbi_write_png_to_func(append, &bytes, image.width, image.height, 4, image.rgba.data(),
                               image.width * 4) == 0) {
        throw IoError(path + ": cannot encode PNG");
    }
    return bytes;
}

void write_png(const std::string& path, const Image& image) {
    write_file_atomically(path, png_bytes(path, image));
}

}  // namespace anthesis::io
