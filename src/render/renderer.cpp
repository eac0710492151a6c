#include "render/renderer.hpp"

#include "io/obstacle_mesh.hpp"
#include "render/gl.hpp"
#include "render/gl_helpers.hpp"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

extern "C" const char anthesis_shader_petal_vert[];
extern "C" const char anthesis_shader_petal_frag[];
extern "C" const char anthesis_shader_overlay_vert[];
extern "C" const char anthesis_shader_overlay_frag[];
extern "C" const char anthesis_shader_seed_vert[];
extern "C" const char anthesis_shader_seed_frag[];

namespace anthesis::render {

using namespace detail;

namespace {

GLuint compile(GLenum kind, const char* source, const std::string& name) {
    const GLuint shader = glCreateShader(kind);
    glShaderSource(shader, 1, &source, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok == 0) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader, std::max(length, 1), nullptr, log.data());
        glDeleteShader(shader);
        log.resize(std::strlen(log.c_str()));
        while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) {
            log.pop_back();  // the message ends where the log does
        }
        throw RenderError("shader " + name +
                          (kind == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") +
                          " does not compile: " + (log.empty() ? "(no log)" : log));
    }
    return shader;
}

}  // namespace

unsigned compile_program(const char* vertex_source, const char* fragment_source,
                         const std::string& name) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex_source, name);
    GLuint fs = 0;
    try {
        fs = compile(GL_FRAGMENT_SHADER, fragment_source, name);
    } catch (const RenderError&) {
        glDeleteShader(vs);
        throw;
    }
    const GLuint program = glCreateProgram();
    glAttachShader(program, vs);
    glAttachShader(program, fs);
    glLinkProgram(program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok == 0) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(static_cast<std::size_t>(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program, std::max(length, 1), nullptr, log.data());
        glDeleteProgram(program);
        log.resize(std::strlen(log.c_str()));
        while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) {
            log.pop_back();  // the message ends where the log does
        }
        throw RenderError("shader program " + name +
                          " does not link: " + (log.empty() ? "(no log)" : log));
    }
    return program;
}

namespace {

GLuint link(const char* vert, const char* frag, const char* name) {
    return compile_program(vert, frag, name);
}

// One arrow from `at` along `force` (dyn): the shaft, and a head of four short lines round
// its tip (a cone seen from any side). Each vertex is the mass's position and an offset in
// dyn, which the overlay shader scales to centimetres, so the arrow scale is a uniform.
void append_arrow(std::vector<float>& out, const Vec3& at, const Vec3& force) {
    const double length = force.norm();
    const Vec3 dir = force / length;
    Vec3 across = dir.cross(Vec3::UnitZ());
    if (across.norm() < 0.3) {
        across = dir.cross(Vec3::UnitX());
    }
    across.normalize();
    const Vec3 across2 = dir.cross(across);
    auto vertex = [&](const Vec3& offset) {
        append_point(out, at);
        append_point(out, offset);
    };
    vertex(Vec3::Zero());
    vertex(force);
    const Vec3 head = 0.78 * force;
    for (const Vec3& side : {across, Vec3(-across), across2, Vec3(-across2)}) {
        vertex(force);
        vertex(Vec3(head + 0.09 * length * side));
    }
}

// A unit UV sphere appended: positions (which are also the normals) and triangle indices.
void unit_sphere(int slices, int stacks, std::vector<float>& vertices,
                 std::vector<std::uint32_t>& indices) {
    const float pi = 3.14159265358979f;
    const auto first = static_cast<std::uint32_t>(vertices.size() / 3);
    for (int i = 0; i <= stacks; ++i) {
        const float phi = pi * static_cast<float>(i) / static_cast<float>(stacks);
        for (int j = 0; j <= slices; ++j) {
            const float theta = 2.0f * pi * static_cast<float>(j) / static_cast<float>(slices);
            vertices.push_back(std::sin(phi) * std::cos(theta));
            vertices.push_back(std::sin(phi) * std::sin(theta));
            vertices.push_back(std::cos(phi));
        }
    }
    anthesis::append_grid_indices(stacks, slices, first, indices);
}

// A tessellated surface into a vertex array of the petal layout (its element buffer bound
// to it); the index count.
int upload_mesh(GLuint vao, GLuint vbo, const FlowerMesh& mesh) {
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
                 mesh.vertices.data(), GL_DYNAMIC_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                 mesh.indices.data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(0);
    return static_cast<int>(mesh.indices.size());
}

// An obstacle's surface in the petal layout, from the same mesh the OBJ export writes:
// a sphere fine enough to look round, a box of six flat faces turned by its yaw.
void append_obstacle(const Obstacle& o, std::vector<float>& vertices,
                     std::vector<std::uint32_t>& indices) {
    append_solid(io::obstacle_mesh(o, 48, 24), vertices, indices);
}

Box3 joined(Box3 a, const Box3& b) {
    if (!b.isEmpty()) {
        a.extend(b);
    }
    return a;
}

}  // namespace

Lights lights_for(const Camera& camera) {
    const glm::vec3 forward = glm::normalize(camera.target - camera.eye());
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 0, 1)));
    return {glm::normalize(-0.6f * forward + 1.0f * right + glm::vec3(0, 0, 0.8f)),
            glm::normalize(-forward - 0.7f * right + glm::vec3(0, 0, -0.3f))};
}

Renderer::~Renderer() = default;

void Renderer::init() {
    if (petal_program_ != 0) {
        return;
    }
    const GLubyte* version = glGetString(GL_VERSION);
    if (version == nullptr) {
        throw RenderError("no current OpenGL context");
    }
    petal_program_ = link(anthesis_shader_petal_vert, anthesis_shader_petal_frag, "petal");
    overlay_program_ = link(anthesis_shader_overlay_vert, anthesis_shader_overlay_frag, "overlay");

    for (auto [vao, vbo, ebo] : {std::tuple{&mesh_vao_, &mesh_vbo_, &mesh_ebo_},
                                 std::tuple{&lowered_vao_, &lowered_vbo_, &lowered_ebo_}}) {
        glGenVertexArrays(1, vao);
        glGenBuffers(1, vbo);
        glGenBuffers(1, ebo);
        glBindVertexArray(*vao);
        glBindBuffer(GL_ARRAY_BUFFER, *vbo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, *ebo);
        petal_vertex_layout();
    }

    for (auto [vao, vbo] :
         {std::pair{&net_vao_, &net_vbo_}, std::pair{&points_vao_, &points_vbo_},
          std::pair{&colliding_vao_, &colliding_vbo_}, std::pair{&area_vao_, &area_vbo_}}) {
        glGenVertexArrays(1, vao);
        glGenBuffers(1, vbo);
        glBindVertexArray(*vao);
        glBindBuffer(GL_ARRAY_BUFFER, *vbo);
        glEnableVertexAttribArray(0);
        glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    }
    // Force arrows: each vertex a mass position (location 0) and an offset (location 1).
    glGenVertexArrays(1, &force_vao_);
    glGenBuffers(1, &force_vbo_);
    glBindVertexArray(force_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, force_vbo_);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    // The drag line: two points, written when drawn.
    glGenVertexArrays(1, &drag_vao_);
    glGenBuffers(1, &drag_vbo_);
    glBindVertexArray(drag_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, drag_vbo_);
    glBufferData(GL_ARRAY_BUFFER, 6 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);

    // Seeds: one sphere mesh, drawn once per seed with a per-instance centre and radius.
    seed_program_ = link(anthesis_shader_seed_vert, anthesis_shader_seed_frag, "seed");
    std::vector<float> sphere;
    std::vector<std::uint32_t> sphere_indices;
    for (std::size_t level = 0; level < kSeedDetails.size(); ++level) {
        const int first = static_cast<int>(sphere_indices.size());
        unit_sphere(kSeedDetails[level].slices, kSeedDetails[level].stacks, sphere, sphere_indices);
        sphere_ranges_[level] = {first, static_cast<int>(sphere_indices.size()) - first};
    }
    glGenVertexArrays(1, &seed_vao_);
    glGenBuffers(1, &sphere_vbo_);
    glGenBuffers(1, &sphere_ebo_);
    glGenBuffers(1, &seed_instances_);
    glBindVertexArray(seed_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, sphere_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(sphere.size() * sizeof(float)),
                 sphere.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, sphere_ebo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(sphere_indices.size() * sizeof(std::uint32_t)),
                 sphere_indices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, seed_instances_);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
    glVertexAttribDivisor(1, 1);

    // Obstacles and the ground: the petal shader's layout (position, normal, parameters).
    for (auto [vao, vbo] :
         {std::pair{&obstacle_vao_, &obstacle_vbo_}, std::pair{&ground_vao_, &ground_vbo_}}) {
        glGenVertexArrays(1, vao);
        glGenBuffers(1, vbo);
        glBindVertexArray(*vao);
        glBindBuffer(GL_ARRAY_BUFFER, *vbo);
        if (vao == &obstacle_vao_) {
            glGenBuffers(1, &obstacle_ebo_);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, obstacle_ebo_);
        }
        petal_vertex_layout();
    }
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(4 * kFloatsPerVertex * sizeof(float)),
                 nullptr, GL_DYNAMIC_DRAW);
    glBindVertexArray(0);

    // Wide lines are optional in core profiles; take what the implementation offers.
    GLfloat range[2] = {1.0f, 1.0f};
    glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
    line_width_ = std::clamp(1.5f, range[0], range[1]);
    init_natural();
    while (glGetError() != GL_NO_ERROR) {
    }
}

void Renderer::shutdown() {
    if (petal_program_ == 0) {
        return;
    }
    glDeleteProgram(petal_program_);
    glDeleteProgram(overlay_program_);
    glDeleteTextures(1, &whorl_texture_);
    whorl_texture_ = 0;
    glDeleteProgram(seed_program_);
    shutdown_natural();
    const GLuint arrays[] = {mesh_vao_,     net_vao_,    points_vao_,    seed_vao_,
                             force_vao_,    drag_vao_,   colliding_vao_, area_vao_,
                             obstacle_vao_, ground_vao_, lowered_vao_};
    const GLuint buffers[] = {mesh_vbo_,       mesh_ebo_,     lowered_vbo_,  lowered_ebo_,
                              net_vbo_,        points_vbo_,   sphere_vbo_,   sphere_ebo_,
                              seed_instances_, force_vbo_,    drag_vbo_,     colliding_vbo_,
                              area_vbo_,       obstacle_vbo_, obstacle_ebo_, ground_vbo_};
    glDeleteVertexArrays(static_cast<GLsizei>(std::size(arrays)), arrays);
    glDeleteBuffers(static_cast<GLsizei>(std::size(buffers)), buffers);
    petal_program_ = overlay_program_ = 0;
}

void Renderer::set_obstacles(const std::vector<Obstacle>& obstacles) {
    std::vector<float> vertices;
    std::vector<std::uint32_t> indices;
    obstacle_box_.setEmpty();
    obstacle_indices_.clear();
    for (const Obstacle& o : obstacles) {
        const int first = static_cast<int>(indices.size());
        append_obstacle(o, vertices, indices);
        obstacle_indices_.emplace_back(first, static_cast<int>(indices.size()) - first);
        obstacle_box_.extend(o.bounds());
    }
    glBindVertexArray(obstacle_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, obstacle_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                 vertices.data(), GL_DYNAMIC_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
                 GL_DYNAMIC_DRAW);
    glBindVertexArray(0);
    obstacle_index_count_ = static_cast<int>(indices.size());
    ground_extent_ = bounds();
    shadow_dirty_ = true;
}

void Renderer::set_ground(const Ground& ground) {
    ground_ = ground;
    ground_extent_ = bounds();
    shadow_dirty_ = true;
}

void Renderer::set_lowered_surface(const FlowerMesh& mesh) {
    lowered_index_count_ = upload_mesh(lowered_vao_, lowered_vbo_, mesh);
    lowered_vertices_per_petal_ = (mesh.steps + 1) * (mesh.steps + 1);
}

Box3 Renderer::bounds() const {
    return joined(flower_box_, obstacle_box_);
}

void Renderer::upload_whorls(const Flower& flower) {
    const std::size_t n = std::max<std::size_t>(1, flower.petals.size());
    const std::size_t rows = (n + kWhorlRow - 1) / kWhorlRow;
    // r: 1 on a sepal; g: how much of its bud green it still shows (petal_bud_fade).
    std::vector<unsigned char> whorl(2 * rows * kWhorlRow, 0);
    for (std::size_t q = 0; q < flower.petals.size(); ++q) {
        whorl[2 * q] = flower.petals[q].whorl == 1 ? 255 : 0;
        whorl[2 * q + 1] =
            static_cast<unsigned char>(std::lround(255.0 * petal_bud_fade(flower.petals[q])));
    }
    if (whorl_texture_ == 0) {
        glGenTextures(1, &whorl_texture_);
    }
    glBindTexture(GL_TEXTURE_2D, whorl_texture_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG8, kWhorlRow, static_cast<GLsizei>(rows), 0, GL_RG,
                 GL_UNSIGNED_BYTE, whorl.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
}

void Renderer::set_flower(const Flower& flower, const FlowerMesh& mesh,
                          const std::vector<PetalForces>& forces) {
    flower_box_ = flower.bounds();
    ground_extent_ = joined(ground_extent_, flower_box_);
    index_count_ = upload_mesh(mesh_vao_, mesh_vbo_, mesh);
    vertices_per_petal_ = (mesh.steps + 1) * (mesh.steps + 1);
    upload_whorls(flower);
    lowered_index_count_ = 0;  // of the flower before
    set_organs(Organs{});      // likewise
    shadow_dirty_ = true;

    std::vector<float> net, points, colliding;
    for (const PetalState& petal : flower.petals) {
        const BezierPatch& p = petal.patch;
        for (int a = 0; a < 4; ++a) {
            for (int b = 0; b < 3; ++b) {
                append_point(net, p(a, b));  // along a row
                append_point(net, p(a, b + 1));
                append_point(net, p(b, a));  // along a column
                append_point(net, p(b + 1, a));
            }
        }
        for (std::size_t k = 0; k < p.p.size(); ++k) {
            append_point(points, p.p[k]);
            if (k < petal.colliding.size() && petal.colliding[k]) {
                append_point(colliding, p.p[k]);
            }
        }
    }
    glBindVertexArray(net_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, net_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(net.size() * sizeof(float)), net.data(),
                 GL_DYNAMIC_DRAW);
    net_vertex_count_ = static_cast<int>(net.size() / 3);
    glBindVertexArray(points_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, points_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(points.size() * sizeof(float)),
                 points.data(), GL_DYNAMIC_DRAW);
    point_count_ = static_cast<int>(points.size() / 3);
    glBindVertexArray(colliding_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, colliding_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(colliding.size() * sizeof(float)),
                 colliding.data(), GL_DYNAMIC_DRAW);
    colliding_count_ = static_cast<int>(colliding.size() / 3);
    // The colliding areas: round each colliding point, its region of the surface (the
    // Greville cell [i − ½, i + ½]/3 × [j − ½, j + ½]/3), cut out by de Casteljau and
    // forward-differenced.
    std::vector<float> areas;
    for (const PetalState& petal : flower.petals) {
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                if (!petal.colliding[static_cast<std::size_t>(i * 4 + j)]) {
                    continue;
                }
                auto cut = [](double centre) {
                    return std::pair{std::max(0.0, (centre - 0.5) / 3.0),
                                     std::min(1.0, (centre + 0.5) / 3.0)};
                };
                const auto [s0, s1] = cut(i);
                const auto [t0, t1] = cut(j);
                BezierPatch region = petal.patch.split_s(s1).first;
                region = region.split_s(s0 / s1).second;
                region = region.split_t(t1).first;
                region = region.split_t(t0 / t1).second;
                const SurfaceSamples grid = tessellate_double(region, 4, 4);
                for (int a = 0; a < 4; ++a) {
                    for (int b = 0; b < 4; ++b) {
                        const auto at = [&](int u, int v) {
                            return grid.positions[static_cast<std::size_t>(u * 5 + v)];
                        };
                        for (const Vec3& q : {at(a, b), at(a + 1, b), at(a, b + 1), at(a + 1, b),
                                              at(a + 1, b + 1), at(a, b + 1)}) {
                            append_point(areas, q);
                        }
                    }
                }
            }
        }
    }
    glBindVertexArray(area_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, area_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(areas.size() * sizeof(float)),
                 areas.data(), GL_DYNAMIC_DRAW);
    area_vertex_count_ = static_cast<int>(areas.size() / 3);
    points_.clear();
    for (std::size_t k = 0; k + 2 < points.size(); k += 3) {
        points_.emplace_back(points[k], points[k + 1], points[k + 2]);
    }

    // The forces on every mass, kind by kind, and the arrow length they are fitted to.
    const bool have_forces = forces.size() == flower.petals.size();
    auto force_of = [&](std::size_t petal, std::size_t kind, std::size_t k) -> Vec3 {
        if (!have_forces) {
            return Vec3::Zero();
        }
        const PetalForces& f = forces[petal];
        if (kind < 4) {
            return f.growth[kind][k];
        }
        if (kind == static_cast<std::size_t>(ForceKind::Gravity)) {
            return f.mass[k] * flower.gravity;
        }
        return f.push[k];
    };
    double longest_petal = 0.0;
    force_max_.fill(0.0);
    for (std::size_t q = 0; q < flower.petals.size(); ++q) {
        const BezierPatch& p = flower.petals[q].patch;
        const Vec3 base = 0.5 * (p(0, 1) + p(0, 2)), tip = 0.5 * (p(3, 1) + p(3, 2));
        longest_petal = std::max(longest_petal, (tip - base).norm());
        for (std::size_t kind = 0; kind < kForceKinds; ++kind) {
            for (std::size_t k = 0; k < 16; ++k) {
                const double f = force_of(q, kind, k).norm();
                if (std::isfinite(f)) {
                    force_max_[kind] = std::max(force_max_[kind], f);
                }
            }
        }
    }
    arrow_reference_ = longest_petal > 0.0 ? 0.25 * longest_petal : 1.0;
    std::vector<float> arrows;
    for (std::size_t kind = 0; kind < kForceKinds; ++kind) {
        force_first_[kind] = static_cast<int>(arrows.size() / 6);
        for (std::size_t q = 0; q < flower.petals.size(); ++q) {
            for (std::size_t k = 0; k < 16; ++k) {
                const Vec3 f = force_of(q, kind, k);
                const double n = f.norm();
                // Arrows under a thousandth of the longest of their kind would be dots.
                if (std::isfinite(n) && n > 0.0 && n >= 1e-3 * force_max_[kind]) {
                    append_arrow(arrows, flower.petals[q].patch.p[k], f);
                }
            }
        }
        force_count_[kind] = static_cast<int>(arrows.size() / 6) - force_first_[kind];
    }
    glBindVertexArray(force_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, force_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(arrows.size() * sizeof(float)),
                 arrows.data(), GL_DYNAMIC_DRAW);

    seeds_.clear();
    seeds_.reserve(flower.seeds.size());
    for (const Seed& seed : flower.seeds) {
        seeds_.emplace_back(static_cast<float>(seed.position.x()),
                            static_cast<float>(seed.position.y()),
                            static_cast<float>(seed.position.z()), static_cast<float>(seed.radius));
    }
    glBindVertexArray(seed_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, seed_instances_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(seeds_.size() * sizeof(glm::vec4)),
                 seeds_.data(), GL_DYNAMIC_DRAW);
    seed_count_ = static_cast<int>(flower.seeds.size());
    glBindVertexArray(0);
}

float sphere_outline_error(const SphereDetail& detail) {
    const float pi = 3.14159265358979f;
    return std::max(1.0f - std::cos(pi / static_cast<float>(detail.slices)),
                    1.0f - std::cos(0.5f * pi / static_cast<float>(detail.stacks)));
}

int seed_detail_for(float radius_px) {
    int level = 0;  // the finest, also for a seed at or behind the eye (infinite)
    for (std::size_t k = 1; k < kSeedDetails.size(); ++k) {
        if (radius_px * sphere_outline_error(kSeedDetails[k]) <= kSeedOutlineError) {
            level = static_cast<int>(k);
        }
    }
    return level;
}

double Renderer::largest_force(ForceKind kind) const {
    return force_max_[static_cast<std::size_t>(kind)];
}

double Renderer::arrow_cm_per_dyn(ForceKind kind, const RenderOptions& options) const {
    double fitted = force_max_[static_cast<std::size_t>(kind)];
    if (fitted <= 0.0) {
        return 0.0;
    }
    if (options.forces_one_scale) {
        fitted = *std::max_element(force_max_.begin(), force_max_.end());
    }
    return options.force_scale * arrow_reference_ / fitted;
}

int Renderer::choose_seed_detail(const Camera& camera, int height) {
    // The level of detail of the seed that looks largest (the nearest of the largest).
    const glm::mat4 to_view = camera.view();
    const float pixels_per_unit_depth =
        0.5f * static_cast<float>(height) / std::tan(0.5f * glm::radians(camera.fov_deg));
    float largest_px = 0.0f;
    for (const glm::vec4& seed : seeds_) {
        const float depth = -(to_view * glm::vec4(glm::vec3(seed), 1.0f)).z;
        largest_px = depth > seed.w ? std::max(largest_px, seed.w / depth)
                                    : std::numeric_limits<float>::infinity();
    }
    seed_detail_ = seed_detail_for(largest_px * pixels_per_unit_depth);
    return seed_detail_;
}

void Renderer::draw_seeds(int level) {
    glBindVertexArray(seed_vao_);
    const auto [first, count] = sphere_ranges_[static_cast<std::size_t>(level)];
    glDrawElementsInstanced(
        GL_TRIANGLES, count, GL_UNSIGNED_INT,
        reinterpret_cast<const void*>(static_cast<std::uintptr_t>(first) * sizeof(std::uint32_t)),
        seed_count_);
}

void Renderer::draw_surface(bool lowered) {
    lowered = lowered && lowered_index_count_ > 0;
    glBindVertexArray(lowered ? lowered_vao_ : mesh_vao_);
    glDrawElements(GL_TRIANGLES, lowered ? lowered_index_count_ : index_count_, GL_UNSIGNED_INT,
                   nullptr);
}

void Renderer::draw_ground_square(double height, double scale) {
    Box3 box = ground_extent_;
    if (box.isEmpty()) {
        box = Box3(Vec3::Zero(), Vec3::Zero());
    }
    const Vec3 c = box.center();
    const double half =
        scale * std::max(10.0, 0.75 * std::max(box.sizes().x(), box.sizes().y()) + 5.0);
    std::vector<float> quad;
    for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        append_vertex(quad, Vec3(c.x() + a * half, c.y() + b * half, height), Vec3::UnitZ());
    }
    glBindVertexArray(ground_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, ground_vbo_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(quad.size() * sizeof(float)),
                    quad.data());
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 4.0f);
    glDrawArrays(GL_TRIANGLE_FAN, 0, 4);
    glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::draw(const Camera& camera, int width, int height, const RenderOptions& options) {
    if (options.look == Look::Plain) {
        draw_plain(camera, width, height, options);
    } else {
        draw_natural(camera, width, height, options);
    }
    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
    draw_overlays(camera.projection(aspect) * camera.view(), options);
}

void Renderer::draw_plain(const Camera& camera, int width, int height,
                          const RenderOptions& options) {
    glViewport(0, 0, width, height);
    glClearColor(options.background.r, options.background.g, options.background.b, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);  // petals are two-sided
    glDisable(GL_BLEND);

    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
    const glm::mat4 view_projection = camera.projection(aspect) * camera.view();
    const glm::vec3 eye = camera.eye();

    const Lights lights = lights_for(camera);
    const glm::vec3 key = lights.key, fill = lights.fill;

    // The lit programs share the view and the two lights.
    auto use_lit = [&](GLuint program) {
        glUseProgram(program);
        glUniformMatrix4fv(uniform(program, "u_view_projection"), 1, GL_FALSE,
                           glm::value_ptr(view_projection));
        set_vec3(program, "u_eye", eye);
        set_vec3(program, "u_key_dir", key);
        set_vec3(program, "u_fill_dir", fill);
    };

    if (options.surface && seed_count_ > 0) {
        use_lit(seed_program_);
        set_vec3(seed_program_, "u_seed_colour", options.seed_colour);
        glBindVertexArray(seed_vao_);
        // The spheres are closed: their far sides never show, and not rasterising them
        // spares a software rasteriser (llvmpipe) much of the frame (the app's 30 fps
        // target: MODEL.md §15).
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
        draw_seeds(choose_seed_detail(camera, height));
        glDisable(GL_CULL_FACE);
    }

    if (options.surface && index_count_ > 0) {
        use_lit(petal_program_);
        set_vec3(petal_program_, "u_base_colour", options.base_colour);
        set_vec3(petal_program_, "u_tip_colour", options.tip_colour);
        // The sepals a fixed green (the whorl of each petal by its number), unless petaloid.
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + kWhorlUnit));
        glBindTexture(GL_TEXTURE_2D, whorl_texture_);
        glActiveTexture(GL_TEXTURE0);
        glUniform1i(uniform(petal_program_, "u_whorls"), kWhorlUnit);
        glUniform1f(uniform(petal_program_, "u_petaloid"), options.petaloid_sepals ? 1.0f : 0.0f);
        glUniform1i(uniform(petal_program_, "u_vertices_per_petal"),
                    options.lowered_surface && lowered_index_count_ > 0
                        ? lowered_vertices_per_petal_
                        : vertices_per_petal_);
        draw_surface(options.lowered_surface);
        glUniform1i(uniform(petal_program_, "u_vertices_per_petal"), 0);
    }

    if (options.surface && (obstacle_index_count_ > 0 || ground_.enabled)) {
        // Obstacles and the ground: the petal shader with one grey for base and tip (a
        // closed solid shows only its outer side, so the shader's two-sidedness is unused).
        use_lit(petal_program_);
        if (obstacle_index_count_ > 0) {
            glBindVertexArray(obstacle_vao_);
            for (std::size_t k = 0; k < obstacle_indices_.size(); ++k) {
                const glm::vec3& c = static_cast<int>(k) == options.highlight_obstacle
                                         ? options.highlight_obstacle_colour
                                         : options.obstacle_colour;
                set_vec3(petal_program_, "u_base_colour", c);
                set_vec3(petal_program_, "u_tip_colour", c);
                const auto [first, count] = obstacle_indices_[k];
                glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(static_cast<std::uintptr_t>(first) *
                                                             sizeof(std::uint32_t)));
            }
        }
        if (ground_.enabled) {
            // A square under everything uploaded so far, half as wide again on each side
            // and at least 20 cm across, pushed back in depth so fallen petals lying on it
            // win.
            set_vec3(petal_program_, "u_base_colour", options.ground_colour);
            set_vec3(petal_program_, "u_tip_colour", options.ground_colour);
            draw_ground_square(ground_.height, 1.0);
        }
    }
}

void Renderer::draw_overlays(const glm::mat4& view_projection, const RenderOptions& options) {
    if (options.surface && options.collisions && area_vertex_count_ > 0) {
        // The colliding areas, flat red over the lit surface (pulled towards the eye so
        // they win the depth test where they lie on it).
        glUseProgram(overlay_program_);
        glUniformMatrix4fv(uniform(overlay_program_, "u_view_projection"), 1, GL_FALSE,
                           glm::value_ptr(view_projection));
        glUniform1f(uniform(overlay_program_, "u_offset_scale"), 0.0f);
        glUniform1i(uniform(overlay_program_, "u_round"), 0);
        set_vec3(overlay_program_, "u_colour", options.collision_colour);
        glEnable(GL_POLYGON_OFFSET_FILL);
        glPolygonOffset(-1.0f, -4.0f);
        glBindVertexArray(area_vao_);
        glDrawArrays(GL_TRIANGLES, 0, area_vertex_count_);
        glDisable(GL_POLYGON_OFFSET_FILL);
    }

    const bool drag_line = options.show_drag_target && options.highlight_point >= 0 &&
                           options.highlight_point < point_count_;
    if (options.control_net || options.control_points || options.forces || drag_line) {
        // The control structure is drawn over the surface: it is there to be understood.
        glDisable(GL_DEPTH_TEST);
        glUseProgram(overlay_program_);
        glUniformMatrix4fv(uniform(overlay_program_, "u_view_projection"), 1, GL_FALSE,
                           glm::value_ptr(view_projection));
        glUniform1f(uniform(overlay_program_, "u_offset_scale"), 0.0f);
        if (options.control_net && net_vertex_count_ > 0) {
            glLineWidth(line_width_);
            set_vec3(overlay_program_, "u_colour", options.net_colour);
            glUniform1i(uniform(overlay_program_, "u_round"), 0);
            glUniform1f(uniform(overlay_program_, "u_point_size"), 1.0f);
            glBindVertexArray(net_vao_);
            glDrawArrays(GL_LINES, 0, net_vertex_count_);
        }
        if (options.forces) {
            glLineWidth(line_width_);
            glUniform1i(uniform(overlay_program_, "u_round"), 0);
            glUniform1f(uniform(overlay_program_, "u_point_size"), 1.0f);
            glBindVertexArray(force_vao_);
            for (std::size_t kind = 0; kind < kForceKinds; ++kind) {
                if (force_count_[kind] == 0) {
                    continue;
                }
                set_vec3(overlay_program_, "u_colour", options.force_colours[kind]);
                glUniform1f(
                    uniform(overlay_program_, "u_offset_scale"),
                    static_cast<float>(arrow_cm_per_dyn(static_cast<ForceKind>(kind), options)));
                glDrawArrays(GL_LINES, force_first_[kind], force_count_[kind]);
            }
            glUniform1f(uniform(overlay_program_, "u_offset_scale"), 0.0f);
        }
        if (options.control_points && point_count_ > 0) {
            glEnable(GL_PROGRAM_POINT_SIZE);
            set_vec3(overlay_program_, "u_colour", options.point_colour);
            glUniform1i(uniform(overlay_program_, "u_round"), 1);
            glUniform1f(uniform(overlay_program_, "u_point_size"), options.point_size);
            glBindVertexArray(points_vao_);
            glDrawArrays(GL_POINTS, 0, point_count_);
            if (options.collisions && colliding_count_ > 0) {  // colliding: red, a size up
                set_vec3(overlay_program_, "u_colour", options.collision_colour);
                glUniform1f(uniform(overlay_program_, "u_point_size"), 1.3f * options.point_size);
                glBindVertexArray(colliding_vao_);
                glDrawArrays(GL_POINTS, 0, colliding_count_);
            }
        }
        if (drag_line) {
            const glm::vec3 from = points_[static_cast<std::size_t>(options.highlight_point)];
            const float line[6] = {from.x,
                                   from.y,
                                   from.z,
                                   options.drag_target.x,
                                   options.drag_target.y,
                                   options.drag_target.z};
            glBindVertexArray(drag_vao_);
            glBindBuffer(GL_ARRAY_BUFFER, drag_vbo_);
            glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof line, line);
            glLineWidth(line_width_);
            set_vec3(overlay_program_, "u_colour", options.highlight_colour);
            glUniform1i(uniform(overlay_program_, "u_round"), 0);
            glUniform1f(uniform(overlay_program_, "u_point_size"), 1.0f);
            glDrawArrays(GL_LINES, 0, 2);
            glEnable(GL_PROGRAM_POINT_SIZE);  // the target: a small square
            glUniform1f(uniform(overlay_program_, "u_point_size"), 0.6f * options.point_size);
            glDrawArrays(GL_POINTS, 1, 1);
        }
        if (options.control_points && options.highlight_point >= 0 &&
            options.highlight_point < point_count_) {
            glEnable(GL_PROGRAM_POINT_SIZE);
            set_vec3(overlay_program_, "u_colour", options.highlight_colour);
            glUniform1i(uniform(overlay_program_, "u_round"), 1);
            glUniform1f(uniform(overlay_program_, "u_point_size"), 1.7f * options.point_size);
            glBindVertexArray(points_vao_);
            glDrawArrays(GL_POINTS, options.highlight_point, 1);
        }
        glEnable(GL_DEPTH_TEST);
    }
    glBindVertexArray(0);
    glUseProgram(0);
}

}  // namespace anthesis::render
