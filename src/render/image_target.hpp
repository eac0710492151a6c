// Renders into a multisampled framebuffer object and reads the pixels back: the part of
// offscreen rendering that needs only a current GL context, so the app (GLFW) and the
// headless tool (OSMesa) make images the same way.
#pragma once

#include "io/exporters.hpp"
#include "render/renderer.hpp"

namespace anthesis::render {

inline constexpr int kMaxImageSide = 8192;

// Gives framebuffer `fbo` the colour renderbuffer `colour` and, where `depth` is not 0, the
// depth renderbuffer `depth`, of `samples` samples (0: single-sampled) at width × height,
// and leaves it bound; whether it is complete. (ImageTarget's buffers, and the app's view.)
bool attach_renderbuffers(unsigned fbo, unsigned colour, unsigned depth, int samples, int width,
                          int height);

// Throws RenderError unless both sides are in 1..kMaxImageSide.
void check_image_size(int width, int height);

class ImageTarget {
  public:
    ImageTarget() = default;
    ~ImageTarget();  // the context must still be current
    ImageTarget(const ImageTarget&) = delete;
    ImageTarget& operator=(const ImageTarget&) = delete;

    // Draws with `renderer` at width × height; the image's top row comes first. Leaves the
    // default framebuffer bound. Throws RenderError for a bad size or a GL failure.
    io::Image render(Renderer& renderer, const Camera& camera, const RenderOptions& options,
                     int width, int height);

    // Reads back what is in the bound framebuffer's colour buffer (e.g. a window).
    static io::Image read_back(int width, int height);

  private:
    void ensure(int width, int height);

    unsigned msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0;
    unsigned resolve_fbo_ = 0, resolve_colour_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace anthesis::render
