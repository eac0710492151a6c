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

class OffscreenContext {
  public:
    // Creates the context; throws RenderError when OSMesa cannot give a 3.3 core context.
    OffscreenContext();
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext&) = delete;
    OffscreenContext& operator=(const OffscreenContext&) = delete;

    // The renderer living in this context (initialised on first use).
    Renderer& renderer();

    // Draws the renderer's current geometry at width × height and reads the pixels back.
    io::Image render(const Camera& camera, const RenderOptions& options, int width, int height);

  private:
    void make_current(int width, int height);

    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace anthesis::render
