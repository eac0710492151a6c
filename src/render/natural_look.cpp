// The natural look (MODEL.md §18): the sky, the ground, the sun's soft shadow and the
// petals' colour map, veins and translucency, in linear light with a filmic tone curve.
#include "anthesis/stem.hpp"
#include "render/gl.hpp"
#include "render/gl_helpers.hpp"
#include "render/renderer.hpp"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

extern "C" const char anthesis_shader_common_glsl[];
extern "C" const char anthesis_shader_natural_vert[];
extern "C" const char anthesis_shader_natural_seed_vert[];
extern "C" const char anthesis_shader_natural_floret_vert[];
extern "C" const char anthesis_shader_natural_frag[];
extern "C" const char anthesis_shader_sky_vert[];
extern "C" const char anthesis_shader_sky_frag[];
extern "C" const char anthesis_shader_shadow_vert[];
extern "C" const char anthesis_shader_shadow_frag[];
extern "C" const char anthesis_shader_ground_shadow_frag[];

namespace anthesis::render {

using namespace detail;

namespace {

// The texture units the natural programs read: the shadow map and the vein map.
constexpr int kShadowUnit = 1;
constexpr int kVeinUnit = 2;
constexpr int kGroundPatternUnit = 3;
constexpr int kGroundShadowUnit = 4;
constexpr int kGroundShadowSize = 512;
constexpr int kGroundShadowLevels = 3;  // the finest read (level 2.5 in natural.frag) and one more
constexpr int kGroundPatternSize = 256;
// Where the ground starts to fade into the haze and where it is all haze: so many flower
// sizes away, and at least so many cm (so a bud, small, sees the same garden round it as
// the open flower does).
constexpr float kHazeNear = 1.5f, kHazeFar = 12.0f;
constexpr float kHazeNearCm = 25.0f, kHazeFarCm = 140.0f;

// The materials of natural.frag, each compiled into a program of its own.
enum Material { kPetal = 0, kSolid = 1, kGround = 2, kFloret = 3 };

// A fragment shader of the natural look: the version, the material it shades (natural.frag),
// common.glsl, then its own text.
// `one_tap`: the sun's shadow in one tap of the 2×2 filter (a lowered picture's petals and
// solids, as a floret always has it).
std::string natural_fragment(const char* body, Material material = kPetal, bool one_tap = false) {
    return std::string("#version 330 core\n#define MATERIAL ") + std::to_string(material) + "\n" +
           (one_tap ? "#define ONE_SHADOW_TAP\n" : "") + anthesis_shader_common_glsl + "\n" + body;
}

// Value noise on a lattice of `period` cells that wraps round the unit square, so the
// pattern tiles; smooth (cubic) between the lattice's hashed values.
float tiling_noise(float u, float v, int period, std::uint32_t salt) {
    auto lattice = [&](int i, int j) {
        std::uint32_t h = static_cast<std::uint32_t>((i % period + period) % period) * 73856093u ^
                          static_cast<std::uint32_t>((j % period + period) % period) * 19349663u ^
                          salt * 83492791u;
        h ^= h >> 13;
        h *= 0x5bd1e995u;
        h ^= h >> 15;
        return static_cast<float>(h & 0xffffu) / 65535.0f;
    };
    const float x = u * static_cast<float>(period), y = v * static_cast<float>(period);
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    const float fx = x - static_cast<float>(i), fy = y - static_cast<float>(j);
    const float sx = fx * fx * (3.0f - 2.0f * fx), sy = fy * fy * (3.0f - 2.0f * fy);
    const float a = lattice(i, j), b = lattice(i + 1, j), c = lattice(i, j + 1),
                d = lattice(i + 1, j + 1);
    return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

// The ground's pattern: r lighter or darker foliage (three octaves), g where soil shows
// through (broad patches).
std::vector<std::uint8_t> ground_pattern() {
    std::vector<std::uint8_t> texels(static_cast<std::size_t>(kGroundPatternSize) *
                                     kGroundPatternSize * 2);
    for (int y = 0; y < kGroundPatternSize; ++y) {
        for (int x = 0; x < kGroundPatternSize; ++x) {
            const float u = static_cast<float>(x) / kGroundPatternSize,
                        v = static_cast<float>(y) / kGroundPatternSize;
            const float shade = 0.55f * tiling_noise(u, v, 4, 1) + 0.3f * tiling_noise(u, v, 9, 2) +
                                0.15f * tiling_noise(u, v, 21, 3);
            const float patch = tiling_noise(u, v, 3, 4);
            const float soil = std::clamp((patch - 0.55f) / 0.25f, 0.0f, 1.0f);
            const std::size_t k = (static_cast<std::size_t>(y) * kGroundPatternSize + x) * 2;
            texels[k] = static_cast<std::uint8_t>(std::lround(255.0f * shade));
            texels[k + 1] =
                static_cast<std::uint8_t>(std::lround(255.0f * soil * soil * (3 - 2 * soil)));
        }
    }
    return texels;
}

// A floret drawn as a cap (florets.hpp floret_cap) is one flat triangle where the floret
// is lobes sloping every way round a throat: seen from above, the lobes take less of the
// sun and the sky. Measured on the sunflower's disc (tests/render.cpp, the caps' case),
// level 2's florets, with the receptacle's dark floor between them, show 0.75 of the
// caps' brightness.
constexpr float kFloretCapShade = 0.75f;

// Each floret instance: foot xyz and radius, axis xyz and openness, brightness.
constexpr int kFloretInstance = 9;

// A floret's stage index (openness 0, 0.25, …, 2).
int floret_stage_index(double openness) {
    return std::clamp(static_cast<int>(std::lround(openness * 4.0)), 0, kFloretStages - 1);
}

void texture_filters(GLint min_filter, GLint wrap) {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min_filter);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
}

}  // namespace

glm::vec3 srgb_to_linear(const glm::vec3& c) {
    auto one = [](float x) {
        return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
    };
    return {one(c.r), one(c.g), one(c.b)};
}

float floret_brightness(std::size_t i) {
    auto x = static_cast<std::uint32_t>(i) * 747796405u + 2891336453u;
    x = ((x >> ((x >> 28u) + 4u)) ^ x) * 277803737u;
    x = (x >> 22u) ^ x;
    return 0.88f + 0.24f * static_cast<float>(x & 0xffffu) / 65535.0f;
}

glm::vec3 sun_direction(const NaturalLook& look) {
    const float az = glm::radians(look.sun_azimuth_deg);
    const float el = glm::radians(std::clamp(look.sun_elevation_deg, 1.0f, 90.0f));
    return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

void Renderer::init_natural() {
    natural_program_ =
        compile_program(anthesis_shader_natural_vert,
                        natural_fragment(anthesis_shader_natural_frag).c_str(), "natural");
    solid_program_ =
        compile_program(anthesis_shader_natural_vert,
                        natural_fragment(anthesis_shader_natural_frag, kSolid).c_str(), "solid");
    ground_program_ =
        compile_program(anthesis_shader_natural_vert,
                        natural_fragment(anthesis_shader_natural_frag, kGround).c_str(), "ground");
    natural_seed_program_ = compile_program(
        anthesis_shader_natural_seed_vert,
        natural_fragment(anthesis_shader_natural_frag, kSolid).c_str(), "natural seed");
    sky_program_ = compile_program(anthesis_shader_sky_vert,
                                   natural_fragment(anthesis_shader_sky_frag).c_str(), "sky");
    shadow_program_ =
        compile_program(anthesis_shader_shadow_vert, anthesis_shader_shadow_frag, "shadow");
    ground_shadow_program_ = compile_program(anthesis_shader_shadow_vert,
                                             anthesis_shader_ground_shadow_frag, "ground shadow");
    glGenVertexArrays(1, &empty_vao_);

    // The stem and the receptacle: the petal layout, rewritten with each flower.
    glGenVertexArrays(1, &organ_vao_);
    glGenBuffers(1, &organ_vbo_);
    glGenBuffers(1, &organ_ebo_);
    glBindVertexArray(organ_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, organ_vbo_);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, organ_ebo_);
    petal_vertex_layout();

    // The florets: every stage at every level of detail in one buffer (position, normal,
    // part, shade), and the instances (foot and radius, axis and openness) beside it.
    floret_program_ = compile_program(
        anthesis_shader_natural_floret_vert,
        natural_fragment(anthesis_shader_natural_frag, kFloret).c_str(), "natural floret");
    std::vector<float> floret_vertices;
    std::vector<std::uint32_t> floret_indices;
    for (int detail = 0; detail < kFloretDetails; ++detail) {
        for (int stage = 0; stage < kFloretStages; ++stage) {
            const SolidMesh mesh = floret_mesh(0.25 * stage, detail);
            const auto first_vertex = static_cast<std::uint32_t>(floret_vertices.size() / 8);
            for (std::size_t k = 0; k < mesh.vertices.size(); ++k) {
                for (const Vec3* v : {&mesh.vertices[k], &mesh.normals[k]}) {
                    floret_vertices.push_back(static_cast<float>(v->x()));
                    floret_vertices.push_back(static_cast<float>(v->y()));
                    floret_vertices.push_back(static_cast<float>(v->z()));
                }
                // (A cap's apex takes as much of the pollen's colour as the floret shows,
                // and the cap the floret's shade.)
                const float part = k < mesh.part.size() ? mesh.part[k] : 0.0f;
                const bool cap = detail == kFloretCapDetail;
                floret_vertices.push_back(
                    cap ? part * static_cast<float>(floret_cap_pollen(0.25 * stage)) : part);
                floret_vertices.push_back(cap ? kFloretCapShade : 1.0f);
            }
            const int first = static_cast<int>(floret_indices.size());
            for (const auto& t : mesh.triangles) {
                for (std::uint32_t i : t) {
                    floret_indices.push_back(first_vertex + i);
                }
            }
            floret_meshes_[static_cast<std::size_t>(detail)][static_cast<std::size_t>(stage)] = {
                first, static_cast<int>(floret_indices.size()) - first};
        }
    }
    glGenVertexArrays(1, &floret_vao_);
    glGenBuffers(1, &floret_vbo_);
    glGenBuffers(1, &floret_ebo_);
    glGenBuffers(1, &floret_instances_);
    glBindVertexArray(floret_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, floret_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(floret_vertices.size() * sizeof(float)),
                 floret_vertices.data(), GL_STATIC_DRAW);
    for (GLuint a : {0u, 1u}) {
        glEnableVertexAttribArray(a);
        glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, 8 * sizeof(float),
                              reinterpret_cast<const void*>(3 * a * sizeof(float)));
    }
    for (GLuint a : {2u, 3u}) {  // part, shade
        glEnableVertexAttribArray(a);
        glVertexAttribPointer(a, 1, GL_FLOAT, GL_FALSE, 8 * sizeof(float),
                              reinterpret_cast<const void*>((4 + a) * sizeof(float)));
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, floret_ebo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(floret_indices.size() * sizeof(std::uint32_t)),
                 floret_indices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, floret_instances_);
    for (GLuint a : {4u, 5u, 6u}) {
        glEnableVertexAttribArray(a);
        glVertexAttribDivisor(a, 1);
    }
    glBindVertexArray(0);

    glGenTextures(1, &ground_pattern_texture_);
    glBindTexture(GL_TEXTURE_2D, ground_pattern_texture_);
    const std::vector<std::uint8_t> pattern = ground_pattern();
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG8, kGroundPatternSize, kGroundPatternSize, 0, GL_RG,
                 GL_UNSIGNED_BYTE, pattern.data());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glGenerateMipmap(GL_TEXTURE_2D);
    texture_filters(GL_LINEAR_MIPMAP_LINEAR, GL_REPEAT);

    glGenTextures(1, &ground_shadow_texture_);
    glBindTexture(GL_TEXTURE_2D, ground_shadow_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kGroundShadowSize, kGroundShadowSize, 0, GL_RED,
                 GL_UNSIGNED_BYTE, nullptr);
    // The ground reads it at level 2.5 only: no levels past 3 to make again with each map.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, kGroundShadowLevels);
    glGenerateMipmap(GL_TEXTURE_2D);
    texture_filters(GL_LINEAR_MIPMAP_LINEAR, GL_CLAMP_TO_EDGE);
    glGenFramebuffers(1, &ground_shadow_fbo_);
    glBindFramebuffer(GL_FRAMEBUFFER, ground_shadow_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           ground_shadow_texture_, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);

    // The shadow map: a depth texture compared in the shader (sampler2DShadow), whose
    // linear filter blends the 2×2 comparisons; outside it, lit.
    glGenTextures(1, &shadow_texture_);
    glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, 1, 1, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glGenFramebuffers(1, &shadow_fbo_);
    shadow_texture_size_ = 0;

    // No veins until a map is given: one texel of zero.
    glGenTextures(1, &veins_texture_);
    glBindTexture(GL_TEXTURE_2D, veins_texture_);
    const float zero[2] = {0.0f, 0.0f};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, 1, 1, 0, GL_RG, GL_FLOAT, zero);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    shadow_dirty_ = true;
}

void Renderer::shutdown_natural() {
    for (GLuint program : {natural_program_, solid_program_, ground_program_, natural_seed_program_,
                           sky_program_, shadow_program_, ground_shadow_program_, floret_program_,
                           lowered_petal_program_, lowered_solid_program_}) {
        glDeleteProgram(program);
    }
    natural_program_ = solid_program_ = ground_program_ = natural_seed_program_ = sky_program_ =
        shadow_program_ = ground_shadow_program_ = floret_program_ = lowered_petal_program_ =
            lowered_solid_program_ = 0;
    glDeleteVertexArrays(1, &empty_vao_);
    glDeleteFramebuffers(1, &shadow_fbo_);
    const GLuint textures[] = {shadow_texture_, veins_texture_};
    glDeleteTextures(2, textures);
    empty_vao_ = shadow_fbo_ = shadow_texture_ = veins_texture_ = 0;
}

void Renderer::set_veins(int width, int height, const std::vector<float>& values,
                         const std::vector<float>& spots) {
    const std::size_t texels = static_cast<std::size_t>(std::max(width, 0)) *
                               static_cast<std::size_t>(std::max(height, 0));
    if (width < 1 || height < 1 || values.size() != texels) {
        throw RenderError("vein map: " + std::to_string(values.size()) + " values for " +
                          std::to_string(width) + " x " + std::to_string(height));
    }
    if (!spots.empty() && spots.size() != texels) {
        throw RenderError("spot map: " + std::to_string(spots.size()) + " values for " +
                          std::to_string(width) + " x " + std::to_string(height));
    }
    // One texture, one read a pixel: the veins in red, the spots in green.
    std::vector<float> marks(2 * texels, 0.0f);
    for (std::size_t k = 0; k < texels; ++k) {
        marks[2 * k] = values[k];
        marks[2 * k + 1] = spots.empty() ? 0.0f : spots[k];
    }
    glBindTexture(GL_TEXTURE_2D, veins_texture_);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, width, height, 0, GL_RG, GL_FLOAT, marks.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glBindTexture(GL_TEXTURE_2D, 0);
}

void Renderer::set_organs(const Organs& organs) {
    std::vector<float> vertices;
    std::vector<std::uint32_t> indices;
    // (The receptacle in two: its green, and the floor under the disc's florets.)
    const SolidMesh receptacle = triangles_of_part(organs.receptacle, kReceptacleFloor, false);
    const SolidMesh floor = triangles_of_part(organs.receptacle, kReceptacleFloor);
    const std::array<const SolidMesh*, kOrganParts> solids{
        &organs.stem, &receptacle, &organs.filaments, &organs.anthers, &organs.pistil, &floor};
    for (std::size_t k = 0; k < solids.size(); ++k) {
        const int first = static_cast<int>(indices.size());
        append_solid(*solids[k], vertices, indices);
        organ_indices_[k] = {first, static_cast<int>(indices.size()) - first};
    }
    glBindVertexArray(organ_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, organ_vbo_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(float)),
                 vertices.data(), GL_DYNAMIC_DRAW);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
                 GL_DYNAMIC_DRAW);

    // The florets sorted by stage, so each stage is one instanced draw.
    std::array<std::vector<float>, kFloretStages> by_stage;
    largest_floret_ = 0.0f;
    floret_feet_.clear();
    for (std::size_t i = 0; i < organs.florets.size(); ++i) {
        const Floret& f = organs.florets[i];
        std::vector<float>& out =
            by_stage[static_cast<std::size_t>(floret_stage_index(f.openness))];
        for (double v : {f.position.x(), f.position.y(), f.position.z(), f.radius, f.axis.x(),
                         f.axis.y(), f.axis.z(), f.openness}) {
            out.push_back(static_cast<float>(v));
        }
        out.push_back(floret_brightness(i));
        largest_floret_ = std::max(largest_floret_, static_cast<float>(f.radius));
        floret_feet_.emplace_back(static_cast<float>(f.position.x()),
                                  static_cast<float>(f.position.y()),
                                  static_cast<float>(f.position.z()));
    }
    std::vector<float> instances;
    for (int k = 0; k < kFloretStages; ++k) {
        const auto& stage = by_stage[static_cast<std::size_t>(k)];
        floret_stage_instances_[static_cast<std::size_t>(k)] = {
            static_cast<int>(instances.size() / kFloretInstance),
            static_cast<int>(stage.size() / kFloretInstance)};
        instances.insert(instances.end(), stage.begin(), stage.end());
    }
    glBindBuffer(GL_ARRAY_BUFFER, floret_instances_);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instances.size() * sizeof(float)),
                 instances.data(), GL_DYNAMIC_DRAW);
    glBindVertexArray(0);
    floret_count_ = static_cast<int>(organs.florets.size());
    shadow_dirty_ = true;
}

void Renderer::draw_organs_depth() {
    const int count = organ_indices_.back().first + organ_indices_.back().second;
    if (count > 0) {
        glBindVertexArray(organ_vao_);
        glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
    }
}

void Renderer::draw_florets(const Camera& camera, int height, bool coarser) {
    // The level of detail by the nearest floret's radius on screen: under 4 pixels level 2,
    // under 10 level 1, else the finest; a lowered picture (drawn smaller while the view
    // changes, and scaled up) two levels coarser, down to level 3 (five sides, only there),
    // and its florets under 3 pixels (6 across: their lobes a pixel or two) as caps.
    const glm::mat4 to_view = camera.view();
    float nearest = std::numeric_limits<float>::infinity();
    for (const glm::vec3& foot : floret_feet_) {
        nearest = std::min(nearest, -(to_view * glm::vec4(foot, 1.0f)).z);
    }
    const float pixels = nearest > 0.0f
                             ? largest_floret_ * 0.5f * static_cast<float>(height) /
                                   (std::tan(0.5f * glm::radians(camera.fov_deg)) * nearest)
                             : std::numeric_limits<float>::infinity();
    const int by_size = pixels < 4.0f ? 2 : pixels < 10.0f ? 1 : 0;
    const int detail = !coarser        ? by_size
                       : pixels < 3.0f ? kFloretCapDetail
                                       : std::min(kFloretCapDetail - 1, by_size + 2);
    floret_detail_ = detail;
    floret_pixels_ = pixels;
    glBindVertexArray(floret_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, floret_instances_);
    for (int k = 0; k < kFloretStages; ++k) {
        const auto [first, count] = floret_stage_instances_[static_cast<std::size_t>(k)];
        if (count == 0) {
            continue;
        }
        const auto offset = static_cast<std::uintptr_t>(first) * kFloretInstance * sizeof(float);
        constexpr GLsizei stride = kFloretInstance * sizeof(float);
        glVertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offset));
        glVertexAttribPointer(5, 4, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offset + 4 * sizeof(float)));
        glVertexAttribPointer(6, 1, GL_FLOAT, GL_FALSE, stride,
                              reinterpret_cast<const void*>(offset + 8 * sizeof(float)));
        const auto [index, indices] =
            floret_meshes_[static_cast<std::size_t>(detail)][static_cast<std::size_t>(k)];
        glDrawElementsInstanced(GL_TRIANGLES, indices, GL_UNSIGNED_INT,
                                reinterpret_cast<const void*>(static_cast<std::uintptr_t>(index) *
                                                              sizeof(std::uint32_t)),
                                count);
    }
}

float Renderer::ground_height(const RenderOptions& options) const {
    return ground_.enabled ? static_cast<float>(ground_.height) : options.natural.ground_height;
}

void Renderer::render_shadow_map(const NaturalLook& look, float ground, bool lowered_picture) {
    const glm::vec3 sun = sun_direction(look);
    // A lowered picture, drawn at half the size or less while the view changes, takes a map
    // of half the side: a texel covers as many of its pixels as in the full picture, and on
    // llvmpipe the map's depth fill is a quarter (the flower covers much of the map).
    const int size =
        std::clamp(lowered_picture ? look.shadow_size / 2 : look.shadow_size, 64, 4096);
    const bool lowered = lowered_picture && lowered_index_count_ > 0;  // the coarser petals
    if (!shadow_dirty_ && sun == shadow_sun_ && ground == shadow_ground_ &&
        size == shadow_texture_size_ && lowered == shadow_lowered_) {
        return;
    }
    GLint previous_fbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous_fbo);
    GLint viewport[4];
    glGetIntegerv(GL_VIEWPORT, viewport);

    glBindTexture(GL_TEXTURE_2D, shadow_texture_);
    if (size != shadow_texture_size_) {
        glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size, size, 0, GL_DEPTH_COMPONENT,
                     GL_FLOAT, nullptr);
        shadow_texture_size_ = size;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_texture_, 0);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);

    // An orthographic view along the sun that holds the flower and the obstacles, deep
    // enough to reach the ground they shadow.
    Box3 box = bounds();
    if (box.isEmpty()) {
        box = Box3(Vec3::Zero(), Vec3::Zero());
    }
    const Vec3 c = box.center();
    const glm::vec3 centre(static_cast<float>(c.x()), static_cast<float>(c.y()),
                           static_cast<float>(c.z()));
    const float radius = std::max(0.5f * static_cast<float>(box.diagonal().norm()), 0.5f) * 1.05f;
    const glm::vec3 up = std::abs(sun.z) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 0, 1);
    const glm::mat4 view = glm::lookAt(centre + sun * (radius + 1.0f), centre, up);
    const float below = std::max(0.0f, centre.z - ground) / std::max(sun.z, 0.05f);
    const glm::mat4 projection =
        glm::ortho(-radius, radius, -radius, radius, 0.0f, 2.0f * radius + 1.0f + below + 1.0f);
    const glm::mat4 light = projection * view;
    const glm::mat4 to_unit = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) *
                              glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    shadow_matrix_ = to_unit * light;
    shadow_texel_ = 1.0f / static_cast<float>(size);

    glViewport(0, 0, size, size);
    glClearDepth(1.0);
    glClear(GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    // Slope-scaled bias against self-shadowing stripes on the lit side.
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 8.0f);
    glUseProgram(shadow_program_);
    glUniformMatrix4fv(uniform(shadow_program_, "u_light_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(light));
    glUniform1i(uniform(shadow_program_, "u_instanced"), 0);
    if (index_count_ > 0) {
        draw_surface(lowered);
    }
    draw_organs_depth();  // (the florets' shadow is the receptacle's top, just below them)
    if (obstacle_index_count_ > 0) {
        glBindVertexArray(obstacle_vao_);
        glDrawElements(GL_TRIANGLES, obstacle_index_count_, GL_UNSIGNED_INT, nullptr);
    }
    if (seed_count_ > 0 && floret_count_ == 0) {
        glUniform1i(uniform(shadow_program_, "u_instanced"), 1);
        draw_seeds(static_cast<int>(kSeedDetails.size()) - 1);  // the coarsest: a shadow
    }
    glDisable(GL_POLYGON_OFFSET_FILL);

    // The ground's shadow: everything projected along the sun onto the ground plane z = g,
    // q = p − sun·(p.z − g)/sun.z, in a square round where the flower's shadow falls.
    const float sz = std::max(sun.z, 0.05f);
    const glm::vec3 foot = centre - sun * ((centre.z - ground) / sz);
    const float reach = 1.3f * radius / sz;
    glm::mat4 oblique(0.0f);  // glm: [column][row]
    oblique[0][0] = 1.0f / reach;
    oblique[1][1] = 1.0f / reach;
    oblique[2][0] = -sun.x / sz / reach;
    oblique[2][1] = -sun.y / sz / reach;
    oblique[3][0] = (sun.x * ground / sz - foot.x) / reach;
    oblique[3][1] = (sun.y * ground / sz - foot.y) / reach;
    oblique[3][3] = 1.0f;
    ground_shadow_matrix_ = to_unit * oblique;
    glBindFramebuffer(GL_FRAMEBUFFER, ground_shadow_fbo_);
    glDrawBuffer(GL_COLOR_ATTACHMENT0);
    glViewport(0, 0, kGroundShadowSize, kGroundShadowSize);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(ground_shadow_program_);
    glUniformMatrix4fv(uniform(ground_shadow_program_, "u_light_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(oblique));
    glUniform1i(uniform(ground_shadow_program_, "u_instanced"), 0);
    if (index_count_ > 0) {
        draw_surface(lowered);
    }
    draw_organs_depth();
    if (obstacle_index_count_ > 0) {
        glBindVertexArray(obstacle_vao_);
        glDrawElements(GL_TRIANGLES, obstacle_index_count_, GL_UNSIGNED_INT, nullptr);
    }
    if (seed_count_ > 0 && floret_count_ == 0) {
        glUniform1i(uniform(ground_shadow_program_, "u_instanced"), 1);
        draw_seeds(static_cast<int>(kSeedDetails.size()) - 1);
    }
    glEnable(GL_DEPTH_TEST);
    glBindTexture(GL_TEXTURE_2D, ground_shadow_texture_);
    glGenerateMipmap(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, 0);
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
    shadow_dirty_ = false;
    shadow_lowered_ = lowered;
    shadow_sun_ = sun;
    shadow_ground_ = ground;
    ++shadow_renders_;
}

void Renderer::draw_natural(const Camera& camera, int width, int height,
                            const RenderOptions& options) {
    const NaturalLook& look = options.natural;
    const float ground = ground_height(options);
    const bool shadows = look.shadow_size > 0;
    if (shadows && options.surface) {
        render_shadow_map(look, ground, options.lowered_surface);
    }

    glViewport(0, 0, width, height);
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDisable(GL_CULL_FACE);  // petals are two-sided
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);

    const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
    const glm::mat4 view_projection = camera.projection(aspect) * camera.view();
    const glm::vec3 eye = camera.eye();
    const glm::vec3 sun = sun_direction(look);
    const glm::vec3 sun_colour = look.sun_intensity * glm::vec3(1.0f, 0.95f, 0.86f);
    const glm::vec3 zenith = srgb_to_linear(look.sky_zenith);
    const glm::vec3 horizon = srgb_to_linear(look.sky_horizon);
    const glm::vec3 bounce = 0.5f * srgb_to_linear(look.ground);
    const bool shadowed = shadows && options.surface && shadow_texture_size_ > 0;

    const std::pair<int, GLuint> textures[] = {{kShadowUnit, shadow_texture_},
                                               {kVeinUnit, veins_texture_},
                                               {kGroundPatternUnit, ground_pattern_texture_},
                                               {kGroundShadowUnit, ground_shadow_texture_}};
    for (const auto& [unit, texture] : textures) {
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + unit));
        glBindTexture(GL_TEXTURE_2D, texture);
    }
    glActiveTexture(GL_TEXTURE0);

    auto use = [&](GLuint program) {
        glUseProgram(program);
        glUniformMatrix4fv(uniform(program, "u_view_projection"), 1, GL_FALSE,
                           glm::value_ptr(view_projection));
        set_vec3(program, "u_eye", eye);
        set_vec3(program, "u_sun_dir", sun);
        set_vec3(program, "u_sun_colour", sun_colour);
        set_vec3(program, "u_sky_zenith", zenith);
        set_vec3(program, "u_sky_horizon", horizon);
        set_vec3(program, "u_ground_bounce", bounce);
        glUniform1f(uniform(program, "u_exposure"), look.exposure);
        glUniform1i(uniform(program, "u_shadow_map"), kShadowUnit);
        glUniform1i(uniform(program, "u_veins"), kVeinUnit);
        glUniform1i(uniform(program, "u_ground_pattern"), kGroundPatternUnit);
        glUniform1i(uniform(program, "u_ground_shadow"), kGroundShadowUnit);
        glUniform1i(uniform(program, "u_shadows"), shadowed ? 1 : 0);
        glUniformMatrix4fv(uniform(program, "u_shadow_matrix"), 1, GL_FALSE,
                           glm::value_ptr(shadow_matrix_));
        glUniform1f(uniform(program, "u_shadow_texel"), shadow_texel_);
    };

    // A lowered picture's petals and solids take the sun's shadow in one tap (programs of
    // their own, compiled when the first is drawn): a quarter of the shadow map's reads, in
    // a picture that is moving and scaled up.
    const bool lowered_picture = options.lowered_surface;
    if (lowered_picture && lowered_petal_program_ == 0) {
        lowered_petal_program_ =
            compile_program(anthesis_shader_natural_vert,
                            natural_fragment(anthesis_shader_natural_frag, kPetal, true).c_str(),
                            "lowered natural");
        lowered_solid_program_ = compile_program(
            anthesis_shader_natural_vert,
            natural_fragment(anthesis_shader_natural_frag, kSolid, true).c_str(), "lowered solid");
    }
    const GLuint petal_program = lowered_picture ? lowered_petal_program_ : natural_program_;
    const GLuint solid_program = lowered_picture ? lowered_solid_program_ : solid_program_;

    if (options.surface) {
        glVertexAttrib1f(3, 1.0f);  // no occlusion given: open to the sky
        use(petal_program);
        glUniform1i(uniform(petal_program, "u_vertices_per_petal"), 0);

        // The petals first: nearest the eye, they hide most of what is drawn after.
        if (index_count_ > 0) {
            const bool lowered = options.lowered_surface && lowered_index_count_ > 0;
            glUniform1i(uniform(petal_program, "u_vertices_per_petal"),
                        lowered ? lowered_vertices_per_petal_ : vertices_per_petal_);
            set_vec3(petal_program, "u_petal_base", srgb_to_linear(look.petal_base));
            set_vec3(petal_program, "u_petal_middle", srgb_to_linear(look.petal_middle));
            set_vec3(petal_program, "u_petal_tip", srgb_to_linear(look.petal_tip));
            set_vec3(petal_program, "u_petal_margin", srgb_to_linear(look.petal_margin));
            set_vec3(petal_program, "u_petal_eye", srgb_to_linear(look.petal_eye));
            glUniform1f(uniform(petal_program, "u_eye_size"), look.eye_size);
            glUniform1f(uniform(petal_program, "u_margin_width"), look.margin_width);
            glUniform1f(uniform(petal_program, "u_vein_contrast"), look.veins);
            glUniform1f(uniform(petal_program, "u_translucency"), look.translucency);
            glUniform1f(uniform(petal_program, "u_back_paler"), look.back);
            glUniform1f(uniform(petal_program, "u_hue_variation"), look.hue_variation);
            glUniform1i(uniform(petal_program, "u_variation_seed"),
                        static_cast<GLint>(look.variation_seed % 65536u));
            set_vec3(petal_program, "u_midrib", srgb_to_linear(look.midrib));
            glUniform1f(uniform(petal_program, "u_midrib_width"), look.midrib_width);
            glUniform1f(uniform(petal_program, "u_midrib_length"),
                        std::max(look.midrib_length, 0.01f));
            set_vec3(petal_program, "u_spot", srgb_to_linear(look.spot));
            set_vec3(petal_program, "u_bud", srgb_to_linear(look.bud));
            glUniform1f(uniform(petal_program, "u_bud_amount"), look.bud_amount);
            // The sepals: the bract colour, no eye, their own paler back; or as petals.
            set_vec3(petal_program, "u_bract", srgb_to_linear(look.bract));
            glUniform1f(uniform(petal_program, "u_petaloid"),
                        options.petaloid_sepals ? 1.0f : 0.0f);
            glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + kWhorlUnit));
            glBindTexture(GL_TEXTURE_2D, whorl_texture_);
            glActiveTexture(GL_TEXTURE0);
            glUniform1i(uniform(petal_program, "u_whorls"), kWhorlUnit);
            draw_surface(options.lowered_surface);
            glUniform1i(uniform(petal_program, "u_vertices_per_petal"), 0);
        }

        // Obstacles: grey solids.
        use(solid_program);
        glUniform1i(uniform(solid_program, "u_vertices_per_petal"), 0);
        if (obstacle_index_count_ > 0) {
            glBindVertexArray(obstacle_vao_);
            for (std::size_t k = 0; k < obstacle_indices_.size(); ++k) {
                set_vec3(solid_program, "u_albedo",
                         srgb_to_linear(static_cast<int>(k) == options.highlight_obstacle
                                            ? options.highlight_obstacle_colour
                                            : options.obstacle_colour));
                const auto [first, count] = obstacle_indices_[k];
                glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT,
                               reinterpret_cast<const void*>(static_cast<std::uintptr_t>(first) *
                                                             sizeof(std::uint32_t)));
            }
        }

        // The stem, the receptacle, and the stamens and pistil.
        glBindVertexArray(organ_vao_);
        const std::array<glm::vec3, kOrganParts> colours{
            look.stem,   look.receptacle, look.filament,
            look.anther, look.pistil,     receptacle_floor(look, floret_count_ > 0)};
        for (std::size_t k = 0; k < organ_indices_.size(); ++k) {
            const std::pair<int, int>& range = organ_indices_[k];
            const glm::vec3& colour = colours[k];
            if (range.second > 0) {
                set_vec3(solid_program, "u_albedo", srgb_to_linear(colour));
                glDrawElements(
                    GL_TRIANGLES, range.second, GL_UNSIGNED_INT,
                    reinterpret_cast<const void*>(static_cast<std::uintptr_t>(range.first) *
                                                  sizeof(std::uint32_t)));
            }
        }

        // The disc florets, or else the seeds as closed spheres, their far sides culled.
        if (floret_count_ > 0) {
            use(floret_program_);
            set_vec3(floret_program_, "u_floret_bud", srgb_to_linear(look.floret_bud));
            set_vec3(floret_program_, "u_floret_open", srgb_to_linear(look.floret_open));
            set_vec3(floret_program_, "u_floret_spent", srgb_to_linear(look.floret_spent));
            set_vec3(floret_program_, "u_floret_pollen", srgb_to_linear(look.floret_pollen));
            draw_florets(camera, height, options.lowered_surface);
        } else if (seed_count_ > 0) {
            use(natural_seed_program_);
            set_vec3(natural_seed_program_, "u_albedo", srgb_to_linear(look.seed));
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
            draw_seeds(choose_seed_detail(camera, height));
            glDisable(GL_CULL_FACE);
        }

        // The ground after everything on it (its pixels under the flower are never shaded),
        // fading into the haze with distance from the flower.
        Box3 box = bounds();
        if (box.isEmpty()) {
            box = Box3(Vec3::Zero(), Vec3::Zero());
        }
        const Vec3 c = box.center();
        const float size = std::max(static_cast<float>(box.diagonal().norm()), 1.0f);
        use(ground_program_);
        glUniform1i(uniform(ground_program_, "u_vertices_per_petal"), 0);
        set_vec3(ground_program_, "u_albedo", srgb_to_linear(look.ground));
        set_vec3(ground_program_, "u_soil", srgb_to_linear(glm::vec3(0.30f, 0.24f, 0.16f)));
        glUniformMatrix4fv(uniform(ground_program_, "u_ground_shadow_matrix"), 1, GL_FALSE,
                           glm::value_ptr(shadowed ? ground_shadow_matrix_ : glm::mat4(0.0f)));
        set_vec3(ground_program_, "u_focus",
                 glm::vec3(static_cast<float>(c.x()), static_cast<float>(c.y()), ground));
        const float haze_far = std::max(kHazeFar * size, kHazeFarCm);
        glUniform1f(uniform(ground_program_, "u_haze_near"),
                    std::max(kHazeNear * size, kHazeNearCm));
        glUniform1f(uniform(ground_program_, "u_haze_far"), haze_far);
        // Wide enough that its edge is lost in the haze.
        draw_ground_square(ground, 1.3 * haze_far / 10.0);
    }

    // The sky last, only where nothing else was drawn (its depth is the far plane's).
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    use(sky_program_);
    glUniformMatrix4fv(uniform(sky_program_, "u_inverse_view_projection"), 1, GL_FALSE,
                       glm::value_ptr(glm::inverse(view_projection)));
    glBindVertexArray(empty_vao_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
    glBindVertexArray(0);
    glUseProgram(0);
}

}  // namespace anthesis::render
