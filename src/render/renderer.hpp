// The OpenGL 3.3 core renderer shared by the app (a GLFW window) and the headless tool
// (OSMesa). It draws into whatever framebuffer is bound and owns no context, so both
// front ends give the same picture of the same geometry.
#pragma once

#include "anthesis/florets.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/flower_mesh.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/solid_mesh.hpp"
#include "render/camera.hpp"

#include <glm/glm.hpp>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis::render {

struct RenderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The forces "Show forces" draws as arrows at the masses, in this order: the growth forces
// u·a_grow of the length, width, curvature and opening channels (MODEL.md §7.5; the thesis's
// fig. 6.3), gravity m·g, and the user's pull on a dragged point.
enum class ForceKind { Length, Width, Curvature, Opening, Gravity, Pull };
inline constexpr std::size_t kForceKinds = 6;
inline constexpr std::array<const char*, kForceKinds> kForceKindNames{
    "length growth",  "width growth", "curvature growth",
    "opening growth", "gravity m*g",  "your pull"};

// How the flower is lit and coloured. Natural (the default): a colour map with veins over
// each petal, light through the petals, the sun's soft shadow, a sky and a ground, linear
// light with a filmic tone curve (MODEL.md §18). Plain: the thesis's own figures, a
// two-colour gradient on a flat slate background, no shadow (and what the diagnostic
// tests count pixels of).
enum class Look { Natural, Plain };

// The natural look's colours (sRGB, 0..1) and light. The petal's colour map runs along s
// from base through middle to tip, turns to the margin colour at the edges and has a basal
// eye (MODEL.md §18.2).
struct NaturalLook {
    glm::vec3 petal_base{0.95f, 0.80f, 0.25f};
    glm::vec3 petal_middle{0.98f, 0.90f, 0.45f};
    glm::vec3 petal_tip{0.99f, 0.95f, 0.70f};
    glm::vec3 petal_margin{0.99f, 0.96f, 0.80f};
    glm::vec3 petal_eye{0.45f, 0.20f, 0.05f};
    float eye_size = 0.0f;        // of the length, from the base
    float margin_width = 0.06f;   // of the half-width
    float veins = 0.35f;          // vein contrast, 0..1
    float translucency = 0.5f;    // 0..1
    float back = 0.15f;           // how much paler the outer side is, 0..1
    float hue_variation = 0.02f;  // seeded per-petal turn of hue, of the full circle
    // The band along the midrib from the base (none at width 0) and the spots' colour (the
    // spots themselves are the second channel of the vein map, set_veins).
    glm::vec3 midrib{0.72f, 0.80f, 0.35f};
    float midrib_width = 0.0f;   // of the half-width at the base
    float midrib_length = 0.5f;  // of the length
    glm::vec3 spot{0.42f, 0.05f, 0.12f};
    glm::vec3 bud{0.47f, 0.60f, 0.26f};  // the petals' green in the bud (PetalBud)
    float bud_amount = 0.0f;
    unsigned variation_seed = 1;
    glm::vec3 seed{0.40f, 0.26f, 0.08f};  // seeds drawn as spheres (no florets)
    glm::vec3 floret_bud{0.36f, 0.48f, 0.16f};
    glm::vec3 floret_open{0.80f, 0.52f, 0.08f};
    glm::vec3 floret_pollen{0.98f, 0.82f, 0.20f};
    glm::vec3 floret_spent{0.30f, 0.17f, 0.06f};
    glm::vec3 stem{0.33f, 0.50f, 0.20f};
    glm::vec3 receptacle{0.38f, 0.50f, 0.18f};
    glm::vec3 filament{0.93f, 0.90f, 0.62f};
    glm::vec3 anther{0.96f, 0.76f, 0.12f};
    glm::vec3 pistil{0.62f, 0.74f, 0.25f};
    glm::vec3 bract{0.30f, 0.45f, 0.16f};   // the sepals (or bracts): green, no eye
    glm::vec3 ground{0.24f, 0.29f, 0.15f};  // leaves and soil, seen out of focus
    glm::vec3 sky_zenith{0.38f, 0.58f, 0.86f};
    glm::vec3 sky_horizon{0.82f, 0.87f, 0.92f};
    // The sun, fixed in the world: its direction's azimuth about +z from +x and its
    // elevation, degrees; its strength (linear, before the tone curve).
    float sun_azimuth_deg = 115.0f;
    float sun_elevation_deg = 48.0f;
    float sun_intensity = 2.0f;
    float exposure = 0.85f;
    // The sun's shadow map: its size in texels a side, 0 for no shadows.
    int shadow_size = 1024;
    // Where a single flower's ground lies (a scene's ground, where it has one, wins), cm.
    float ground_height = -14.0f;
};

// The receptacle's floor between the disc's florets (stem.hpp kReceptacleFloor), sRGB: deep
// in their shade, it takes their open colour (or the seeds', drawn as spheres) at 0.62 of
// its value, about a third of its light.
inline glm::vec3 receptacle_floor(const NaturalLook& look, bool florets) {
    return 0.62f * (florets ? look.floret_open : look.seed);
}

// The flower's other organs as the natural look draws them (MODEL.md §19): the disc
// florets, instanced over the seeds instead of spheres, the stem and the receptacle.
struct Organs {
    std::vector<Floret> florets;
    SolidMesh stem, receptacle;
    SolidMesh filaments, anthers, pistil;  // stamens.hpp, when the preset has them
};

// The floret meshes the renderer keeps: openness 0, 0.25, …, 2 (each floret is drawn with
// the nearest), at kFloretDetails levels of detail.
// The whorl texture (Renderer::upload_whorls): petals a row, and the unit it is read from.
inline constexpr std::size_t kWhorlRow = 256;
inline constexpr int kWhorlUnit = 5;

// The organs drawn as solids, each in its own colour: stem, receptacle, filaments, anthers,
// pistil, and the receptacle's floor under the disc (stem.hpp kReceptacleFloor).
inline constexpr std::size_t kOrganParts = 6;

inline constexpr int kFloretStages = 9;
inline constexpr int kFloretDetails = kFloretCapDetail + 1;  // florets.hpp's levels

// An sRGB colour (0..1) in linear light.
glm::vec3 srgb_to_linear(const glm::vec3& c);

// No two florets alike: floret i of the flower (its seed, the same at every frame) a little
// lighter or darker, 0.88 to 1.12, from a hash of i (the same integer hash as the shaders').
float floret_brightness(std::size_t i);

// The direction towards the natural look's sun.
glm::vec3 sun_direction(const NaturalLook& look);

struct RenderOptions {
    Look look = Look::Natural;
    NaturalLook natural;
    bool surface = true;  // the petals themselves
    // The sepal whorl drawn as petals (tepals, as a lily's outer three), in either look,
    // rather than in the bract's green.
    bool petaloid_sepals = false;
    bool control_net = false;     // the thesis's "Bicubic patch": the control net as lines
    bool control_points = false;  // the thesis's "show control points": markers
    glm::vec3 background{0.13f, 0.14f, 0.17f};   // sRGB
    glm::vec3 base_colour{0.93f, 0.88f, 0.55f};  // petal colour at its base (s = 0)
    glm::vec3 tip_colour{0.92f, 0.38f, 0.55f};   // petal colour at its tip (s = 1)
    glm::vec3 net_colour{0.30f, 0.85f, 1.00f};
    glm::vec3 point_colour{1.00f, 0.80f, 0.15f};
    glm::vec3 seed_colour{0.62f, 0.42f, 0.10f};  // the seed head's golden brown
    // A scene's obstacles (set_obstacles) and ground (set_ground), drawn with the surface:
    // neutral greys, a little blue, so no test or eye takes them for a petal.
    glm::vec3 obstacle_colour{0.62f, 0.64f, 0.68f};
    glm::vec3 ground_colour{0.33f, 0.34f, 0.37f};
    // One obstacle drawn lighter (the one selected in the app), or −1 for none.
    int highlight_obstacle = -1;
    glm::vec3 highlight_obstacle_colour{0.80f, 0.83f, 0.90f};
    float point_size = 9.0f;  // marker diameter, pixels

    // "Show forces": arrows at every mass, one colour per ForceKind (physics frames only).
    bool forces = false;
    // false (default): each kind of force is scaled so that its longest arrow is a quarter
    // of the longest petal — the growth forces are some 10^4 times weaker than gravity, so
    // one scale would hide them; true: one scale for all kinds, fitted to the strongest
    // force, so arrow lengths compare across kinds.
    bool forces_one_scale = false;
    float force_scale = 1.0f;  // multiplies the fitted arrow lengths (1 = a quarter petal)
    std::array<glm::vec3, kForceKinds> force_colours{{
        {1.00f, 0.27f, 0.22f},  // length: red
        {0.30f, 0.95f, 0.35f},  // width: green
        {0.35f, 0.60f, 1.00f},  // curvature: blue
        {0.95f, 0.35f, 1.00f},  // opening: magenta
        {0.96f, 0.96f, 0.96f},  // gravity: white
        {1.00f, 0.60f, 0.05f},  // the user's pull: orange
    }};
    // One control point drawn larger, in highlight_colour (the point under the mouse, or
    // the one being dragged): petal × 16 + i × 4 + j, or −1 for none. Needs control_points.
    int highlight_point = -1;
    glm::vec3 highlight_colour{1.0f, 1.0f, 1.0f};
    // Collision detection (MODEL.md §11.3): the regions of the surface round the points
    // whose regions collide (PetalState::colliding) drawn in this colour, and with
    // control_points their markers over the others.
    bool collisions = true;
    glm::vec3 collision_colour{1.0f, 0.12f, 0.10f};
    // The petals from the coarser mesh given to set_lowered_surface (where one was given
    // for the flower uploaded): the app's lowered view while it changes.
    bool lowered_surface = false;
    // While a point is dragged: a line from the highlighted point to where it is pulled.
    bool show_drag_target = false;
    glm::vec3 drag_target{0.0f, 0.0f, 0.0f};  // world coordinates, cm
};

// Compiles a vertex and a fragment shader from GLSL source and links them into a program
// (what init() does with the embedded shaders); needs a current GL context. Throws
// RenderError naming the shader (`name`, vertex or fragment) with the GL compiler's or
// linker's info log, e.g. "shader petal (vertex) does not compile: 0:12(3): error: ...".
unsigned compile_program(const char* vertex_source, const char* fragment_source,
                         const std::string& name);

// The key light (above and to the side of the viewer) and the fill light (the other side),
// as directions towards them, so the side facing the camera is always lit. The POV-Ray
// export places its lights the same way.
struct Lights {
    glm::vec3 key;
    glm::vec3 fill;
};
Lights lights_for(const Camera& camera);

// The seed spheres' levels of detail, finest first: slices round the axis and stacks from
// pole to pole. A seed is drawn at the coarsest level whose outline strays at most
// kSeedOutlineError pixels from the true sphere's, so a seed head seen from afar (a bed of
// flowers) costs a tenth of its triangles and looks the same.
struct SphereDetail {
    int slices;
    int stacks;
};
inline constexpr std::array<SphereDetail, 3> kSeedDetails{{{14, 9}, {9, 6}, {6, 4}}};
inline constexpr float kSeedOutlineError = 0.35f;  // pixels
// How far a level's outline strays from a sphere of radius 1: the sagitta of the widest
// step round the axis or along a meridian.
float sphere_outline_error(const SphereDetail& detail);
// The level (an index into kSeedDetails) for a seed `radius_px` pixels across the picture.
int seed_detail_for(float radius_px);

class Renderer {
  public:
    Renderer() = default;
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Compiles the shaders and creates the buffers; needs a current GL 3.3 core context.
    // Throws RenderError with the compiler's log.
    void init();
    // Frees GL objects; the context must still be current.
    void shutdown();

    // Uploads the tessellated petals, their control nets, the colliding control points and
    // the arrows of their forces: `forces`, one per petal (flower_forces(), which needs the
    // flower's parameters and growth functions); none are drawn without them.
    void set_flower(const Flower& flower, const FlowerMesh& mesh,
                    const std::vector<PetalForces>& forces = {});

    // The other organs of the flower last given to set_flower (which drops those before),
    // drawn in the natural look.
    void set_organs(const Organs& organs);

    // A coarser tessellation of the flower last given to set_flower, drawn instead of its
    // mesh where RenderOptions::lowered_surface asks (until the next set_flower).
    void set_lowered_surface(const FlowerMesh& mesh);

    // A scene's obstacles, drawn as shaded grey solids: spheres, and boxes turned about +z
    // by their yaw. They stay until replaced (an empty list removes them).
    void set_obstacles(const std::vector<Obstacle>& obstacles);
    // The ground plane, drawn when enabled as a large flat grey square at its height under
    // the flower and the obstacles (it grows with them, so it never shrinks under the
    // camera while an animation plays; set_ground or set_obstacles starts it afresh).
    void set_ground(const Ground& ground);
    // The box of what was last uploaded: the flower and the obstacles (the ground, which
    // has no edge, is left out). What a camera frames.
    Box3 bounds() const;

    // The forces of the flower last uploaded: the largest of one kind (dyn), and how long
    // options make its arrows (cm per dyn; 0 when there is no force of that kind).
    double largest_force(ForceKind kind) const;
    double arrow_cm_per_dyn(ForceKind kind, const RenderOptions& options) const;
    // How many control points of the flower last uploaded collide.
    int colliding_points() const { return colliding_count_; }
    // The seeds' level of detail in the last picture drawn (kSeedDetails).
    int seed_detail() const { return seed_detail_; }
    // The florets' level of detail in the last picture drawn (floret_mesh's, 0 finest) and
    // the nearest one's radius in pixels.
    int floret_detail() const { return floret_detail_; }
    float floret_pixels() const { return floret_pixels_; }

    // A vein map over the petals' (s, t), `width` × `height` values in 0..1 row by row
    // (s down the rows, t along them), which the natural look darkens the petals along;
    // until one is given, no veins. Throws RenderError on a size that does not match.
    // `spots`, when not empty, is the petals' spot map of the same size and layout
    // (petal_spots.hpp), drawn in NaturalLook::spot on their inner face.
    void set_veins(int width, int height, const std::vector<float>& values,
                   const std::vector<float>& spots = {});

    // Clears and draws the flower in a width × height viewport of the bound framebuffer.
    void draw(const Camera& camera, int width, int height, const RenderOptions& options);

    // How many times the sun's shadow map was drawn (it is drawn again only when the
    // geometry or the sun changes, or a lowered picture follows a full one or the other way
    // round: a lowered picture's shadow is cast by its coarser petals).
    int shadow_renders() const { return shadow_renders_; }
    // The side of the sun's shadow map last drawn, texels: NaturalLook::shadow_size, half
    // that for a lowered picture (RenderOptions::lowered_surface); 0 before the first.
    int shadow_map_size() const { return shadow_texture_size_; }

  private:
    void init_natural();
    void draw_organs_depth();  // the stem and the receptacle into a bound shadow pass
    // `coarser`: coarser than the picture's size asks for (a lowered picture,
    // RenderOptions::lowered_surface).
    void draw_florets(const Camera& camera, int height, bool coarser);
    void shutdown_natural();
    void draw_natural(const Camera& camera, int width, int height, const RenderOptions& options);
    void draw_plain(const Camera& camera, int width, int height, const RenderOptions& options);
    void draw_overlays(const glm::mat4& view_projection, const RenderOptions& options);
    // `lowered_picture`: for a lowered picture (RenderOptions::lowered_surface), so a map of
    // half the side, from the coarser petals of set_lowered_surface where there are some.
    void render_shadow_map(const NaturalLook& look, float ground_height, bool lowered_picture);
    // The seeds' level of detail for this camera (kSeedDetails), also kept in seed_detail_.
    int choose_seed_detail(const Camera& camera, int height);
    void draw_seeds(int level);
    void draw_surface(bool lowered);
    // The ground square at `height` under everything uploaded so far, `scale` times the
    // plain look's size (in the bound program's vertex layout).
    void draw_ground_square(double height, double scale);
    float ground_height(const RenderOptions& options) const;

    // The natural look's programs: one a material (natural.frag), so each shades only its own.
    unsigned natural_program_ = 0, solid_program_ = 0, ground_program_ = 0;
    // The petals and solids of a lowered picture: one tap of the shadow map (made when first
    // needed).
    unsigned lowered_petal_program_ = 0, lowered_solid_program_ = 0;
    unsigned natural_seed_program_ = 0, sky_program_ = 0;
    unsigned shadow_program_ = 0, ground_shadow_program_ = 0;
    unsigned empty_vao_ = 0;
    // The ground's own shadow: the flower projected along the sun onto the ground plane,
    // blurred by its mipmaps; and the ground's pattern of leaves and soil.
    unsigned ground_shadow_fbo_ = 0, ground_shadow_texture_ = 0, ground_pattern_texture_ = 0;
    glm::mat4 ground_shadow_matrix_{1.0f};  // world to that map's (u, v)
    unsigned shadow_fbo_ = 0, shadow_texture_ = 0, veins_texture_ = 0;
    int shadow_texture_size_ = 0;
    bool shadow_dirty_ = true;
    bool shadow_lowered_ = false;  // the maps were drawn from the coarser petals
    glm::vec3 shadow_sun_{0.0f};
    float shadow_ground_ = 0.0f;
    glm::mat4 shadow_matrix_{1.0f};  // world to the map's [0, 1]³
    float shadow_texel_ = 0.0f;
    int shadow_renders_ = 0;
    int vertices_per_petal_ = 0, lowered_vertices_per_petal_ = 0;
    // Which whorl each petal of the flower is (PetalState::whorl): one byte a petal, 255
    // for a sepal, kWhorlRow petals a row, read by petal number in the vertex shaders.
    unsigned whorl_texture_ = 0;
    void upload_whorls(const Flower& flower);
    // Organs: the stem's and the receptacle's triangles (petal layout), and the florets:
    // one mesh per stage and level of detail, and the instances sorted by stage.
    unsigned organ_vao_ = 0, organ_vbo_ = 0, organ_ebo_ = 0;
    // first, count of each solid organ's triangles' indices: the stem, the receptacle, the
    // filaments, the anthers and the pistil (Organs' order).
    std::array<std::pair<int, int>, kOrganParts> organ_indices_{};
    unsigned floret_program_ = 0, floret_vao_ = 0, floret_vbo_ = 0, floret_ebo_ = 0;
    unsigned floret_instances_ = 0;
    std::array<std::array<std::pair<int, int>, kFloretStages>, kFloretDetails> floret_meshes_{};
    std::array<std::pair<int, int>, kFloretStages> floret_stage_instances_{};  // first, count
    int floret_count_ = 0;
    int floret_detail_ = 0;
    float floret_pixels_ = 0.0f;
    float largest_floret_ = 0.0f;
    std::vector<glm::vec3> floret_feet_;  // for the level of detail

    unsigned petal_program_ = 0;
    unsigned overlay_program_ = 0;
    unsigned mesh_vao_ = 0, mesh_vbo_ = 0, mesh_ebo_ = 0;
    unsigned lowered_vao_ = 0, lowered_vbo_ = 0, lowered_ebo_ = 0;
    int lowered_index_count_ = 0;
    unsigned net_vao_ = 0, net_vbo_ = 0;
    unsigned points_vao_ = 0, points_vbo_ = 0;
    unsigned colliding_vao_ = 0, colliding_vbo_ = 0;  // the colliding points' positions
    unsigned area_vao_ = 0, area_vbo_ = 0;            // triangles of the surface round those points
    int area_vertex_count_ = 0;
    unsigned force_vao_ = 0, force_vbo_ = 0;  // per vertex: the mass, then the force (dyn)
    unsigned drag_vao_ = 0, drag_vbo_ = 0;
    unsigned seed_program_ = 0;
    unsigned seed_vao_ = 0, sphere_vbo_ = 0, sphere_ebo_ = 0, seed_instances_ = 0;
    // Each level of detail's first index and index count in sphere_ebo_.
    std::array<std::pair<int, int>, kSeedDetails.size()> sphere_ranges_{};
    std::vector<glm::vec4> seeds_;  // centre, radius: what the level of detail is chosen by
    int seed_count_ = 0;
    int seed_detail_ = 0;  // the level last drawn
    int index_count_ = 0;
    int net_vertex_count_ = 0;
    int point_count_ = 0;
    int colliding_count_ = 0;
    std::vector<glm::vec3> points_;  // the control points as uploaded, for the drag line
    std::array<int, kForceKinds> force_first_{}, force_count_{};  // vertices of each kind
    std::array<double, kForceKinds> force_max_{};                 // dyn
    double arrow_reference_ = 1.0;  // cm: a quarter of the longest petal
    float line_width_ = 1.0f;
    // Obstacles and the ground: triangles in the petal shader's vertex layout.
    unsigned obstacle_vao_ = 0, obstacle_vbo_ = 0, obstacle_ebo_ = 0;
    int obstacle_index_count_ = 0;
    std::vector<std::pair<int, int>> obstacle_indices_;  // each obstacle's first index, count
    unsigned ground_vao_ = 0, ground_vbo_ = 0;
    Box3 flower_box_, obstacle_box_;
    Ground ground_;
    Box3 ground_extent_;  // what the ground square covers so far (x, y)
};

}  // namespace anthesis::render
