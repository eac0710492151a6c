// The OpenGL 3.3 core renderer shared by the app (a GLFW window) and the headless tool
// (OSMesa). It draws into whatever framebuffer is bound and owns no context, so both
// front ends give the same picture of the same geometry.
#pragma once

#include "anthesis/flower.hpp"
#include "render/camera.hpp"

#include <glm/glm.hpp>

#include <stdexcept>

namespace anthesis::render {

struct RenderError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct RenderOptions {
    bool surface = true;          // the petals themselves
    bool control_net = false;     // the thesis's "Bicubic patch": the control net as lines
    bool control_points = false;  // the thesis's "show control points": markers
    glm::vec3 background{0.13f, 0.14f, 0.17f};   // sRGB
    glm::vec3 base_colour{0.93f, 0.88f, 0.55f};  // petal colour at its base (s = 0)
    glm::vec3 tip_colour{0.92f, 0.38f, 0.55f};   // petal colour at its tip (s = 1)
    glm::vec3 net_colour{0.30f, 0.85f, 1.00f};
    glm::vec3 point_colour{1.00f, 0.80f, 0.15f};
    glm::vec3 seed_colour{0.62f, 0.42f, 0.10f};  // the seed head's golden brown
    float point_size = 9.0f;                     // marker diameter, pixels
};

// The key light (above and to the side of the viewer) and the fill light (the other side),
// as directions towards them, so the side facing the camera is always lit. The POV-Ray
// export places its lights the same way.
struct Lights {
    glm::vec3 key;
    glm::vec3 fill;
};
Lights lights_for(const Camera& camera);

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

    // Uploads the tessellated petals and their control nets.
    void set_flower(const Flower& flower, const FlowerMesh& mesh);

    // Clears and draws the flower in a width × height viewport of the bound framebuffer.
    void draw(const Camera& camera, int width, int height, const RenderOptions& options);

  private:
    unsigned petal_program_ = 0;
    unsigned overlay_program_ = 0;
    unsigned mesh_vao_ = 0, mesh_vbo_ = 0, mesh_ebo_ = 0;
    unsigned net_vao_ = 0, net_vbo_ = 0;
    unsigned points_vao_ = 0, points_vbo_ = 0;
    unsigned seed_program_ = 0;
    unsigned seed_vao_ = 0, sphere_vbo_ = 0, sphere_ebo_ = 0, seed_instances_ = 0;
    int sphere_index_count_ = 0;
    int seed_count_ = 0;
    int index_count_ = 0;
    int net_vertex_count_ = 0;
    int point_count_ = 0;
    float line_width_ = 1.0f;
};

}  // namespace anthesis::render
