#include "cli/offscreen.hpp"

#include "render/gl.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace anthesis::render {

struct OffscreenContext::Impl {
    OSMesaContext context = nullptr;
    std::vector<std::uint8_t> buffer;  // OSMesa's own colour buffer (drawing goes to the FBO)
    int buffer_width = 0, buffer_height = 0;
    std::unique_ptr<ImageTarget> target;
    Renderer renderer;
    bool renderer_ready = false;
};

GlVersion requested_gl_version() {
    // ANTHESIS_GL_VERSION: a testing aid (see offscreen.hpp), read here and nowhere else.
    const char* text = std::getenv("ANTHESIS_GL_VERSION");
    if (text == nullptr || *text == '\0') {
        return {};
    }
    GlVersion version;
    char rest = 0;
    if (std::sscanf(text, "%d.%d%c", &version.major, &version.minor, &rest) != 2 ||
        version.major < 1 || version.minor < 0) {
        throw RenderError(std::string("ANTHESIS_GL_VERSION='") + text +
                          "': expected MAJOR.MINOR, e.g. 3.3");
    }
    return version;
}

OffscreenContext::OffscreenContext(GlVersion version) : impl_(std::make_unique<Impl>()) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           version.major,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           version.minor,
                           0};
    impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->context == nullptr) {
        throw RenderError("OSMesa cannot create an OpenGL " + std::to_string(version.major) + "." +
                          std::to_string(version.minor) +
                          " core context (needs Mesa's OSMesa with llvmpipe, libosmesa6, "
                          "giving OpenGL 3.3 core or later)");
    }
    make_current(16, 16);
    impl_->target = std::make_unique<ImageTarget>();
}

OffscreenContext::~OffscreenContext() {
    if (impl_->context != nullptr) {
        make_current(std::max(impl_->buffer_width, 1), std::max(impl_->buffer_height, 1));
        impl_->renderer.shutdown();
        impl_->target.reset();
        OSMesaDestroyContext(impl_->context);
    }
}

void OffscreenContext::make_current(int width, int height) {
    if (width != impl_->buffer_width || height != impl_->buffer_height) {
        impl_->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
        impl_->buffer_width = width;
        impl_->buffer_height = height;
    }
    if (OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height) ==
        0) {
        throw RenderError("OSMesa cannot make its context current at " + std::to_string(width) +
                          "x" + std::to_string(height));
    }
}

Renderer& OffscreenContext::renderer() {
    if (!impl_->renderer_ready) {
        impl_->renderer.init();
        impl_->renderer_ready = true;
    }
    return impl_->renderer;
}

io::Image OffscreenContext::render(const Camera& camera, const RenderOptions& options, int width,
                                   int height, int samples) {
    check_image_size(width, height);  // before OSMesa allocates a buffer of that size
    make_current(width, height);
    return impl_->target->render(renderer(), camera, options, width, height, samples);
}

}  // namespace anthesis::render
