// Headless rendering: an OSMesa (llvmpipe) OpenGL 3.3 core context and a multisampled
// framebuffer, drawn into by the same Renderer the app uses.
#pragma once

#include "io/exporters.hpp"
#include "render/image_target.hpp"
#include "render/renderer.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace anthesis::render {

// The OpenGL version of a core context.
struct GlVersion {
    int major = 3;
    int minor = 3;
};

// The version an OffscreenContext asks OSMesa for by default: 3.3 core, or, as a testing
// aid, ANTHESIS_GL_VERSION=MAJOR.MINOR (e.g. 9.9, which no OSMesa gives, so that a test
// sees context creation fail for real). Throws RenderError on a malformed value.
GlVersion requested_gl_version();

class OffscreenContext {
  public:
    // Creates the context; throws RenderError when OSMesa cannot give a core context of
    // that version (3.3 or later: what the renderer's shaders need).
    explicit OffscreenContext(GlVersion version = requested_gl_version());
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    // The renderer living in this context (initialised on first use).
    Renderer& renderer();

    // Draws the renderer's current geometry at width × height, antialiased with `samples` a
    // pixel (ImageTarget: 1, 4 or 16), and reads the pixels back.
    io::Image render(const Camera& camera, const RenderOptions& options, int width, int height,
                     int samples = kDefaultAntialiasing);

  private:
    void make_current(int width, int height);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace anthesis::render
