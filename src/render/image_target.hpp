// Renders into a multisampled framebuffer object and reads the pixels back: the part of
// offscreen rendering that needs only a current GL context, so the app (GLFW) and the
// headless tool (OSMesa) make images the same way.
//
// Antialiasing, in samples a pixel (anthesis-render --aa): 1 none; 4 (the default) 4×
// multisampling, each pixel's coverage and depth at 4 points, shaded once; 16 the same of
// a picture twice as wide and as high, averaged 2 × 2 down (a box filter): what keeps a
// petal's tip or a floret's lobe thinner than a pixel whole instead of broken into dots,
// for some 3× the time of a natural-look picture.
#pragma once

#include "io/exporters.hpp"
#include "render/renderer.hpp"

namespace anthesis::render {

inline constexpr int kMaxImageSide = 8192;

inline constexpr int kDefaultAntialiasing = 4;
// Whether `samples` is one of the antialiasing levels: 1, 4 or 16.
inline bool valid_antialiasing(int samples) {
    return samples == 1 || samples == 4 || samples == 16;
}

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

    // Draws with `renderer` at width × height, antialiased with `samples` a pixel (1, 4 or
    // 16; where the GL gives fewer than 4 multisamples, as many as it gives); the image's
    // top row comes first. Leaves the default framebuffer bound. Throws RenderError for a
    // bad size, a bad number of samples or a GL failure.
    io::Image render(Renderer& renderer, const Camera& camera, const RenderOptions& options,
                     int width, int height, int samples = kDefaultAntialiasing);

    // Reads back what is in the bound framebuffer's colour buffer (e.g. a window).
    static io::Image read_back(int width, int height);

  private:
    void ensure(int width, int height, int samples);

    // Drawn into (multisampled but at samples 1), at the image's size times scale_; the
    // multisamples resolved at that size (samples 16); the image at its own size.
    unsigned draw_fbo_ = 0, draw_colour_ = 0, draw_depth_ = 0;
    unsigned big_fbo_ = 0, big_colour_ = 0;
    unsigned resolve_fbo_ = 0, resolve_colour_ = 0;
    int width_ = 0, height_ = 0, samples_ = 0, scale_ = 1;
};

}  // namespace anthesis::render
