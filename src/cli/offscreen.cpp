#include "cli/offscreen.hpp"

#include "render/gl.hpp"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace anthesis::render {

struct OffscreenContext::Impl {
    OSMesaContext context = nullptr;
    std::vector<std::uint8_t> buffer;  // OSMesa's own colour buffer (unused for drawing)
    int buffer_width = 0, buffer_height = 0;
    GLuint msaa_fbo = 0, msaa_colour = 0, msaa_depth = 0;
    GLuint resolve_fbo = 0, resolve_colour = 0;
    int fbo_width = 0, fbo_height = 0;
    Renderer renderer;
    bool renderer_ready = false;
};

OffscreenContext::OffscreenContext() : impl_(std::make_unique<Impl>()) {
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
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    impl_->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (impl_->context == nullptr) {
        throw RenderError("OSMesa cannot create an OpenGL 3.3 core context");
    }
    make_current(16, 16);
}

OffscreenContext::~OffscreenContext() {
    if (impl_->context != nullptr) {
        make_current(std::max(impl_->buffer_width, 1), std::max(impl_->buffer_height, 1));
        impl_->renderer.shutdown();
        const GLuint fbos[] = {impl_->msaa_fbo, impl_->resolve_fbo};
        const GLuint rbos[] = {impl_->msaa_colour, impl_->msaa_depth, impl_->resolve_colour};
        glDeleteFramebuffers(2, fbos);
        glDeleteRenderbuffers(3, rbos);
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

void OffscreenContext::ensure_framebuffers(int width, int height) {
    if (width == impl_->fbo_width && height == impl_->fbo_height) {
        return;
    }
    if (impl_->msaa_fbo == 0) {
        glGenFramebuffers(1, &impl_->msaa_fbo);
        glGenFramebuffers(1, &impl_->resolve_fbo);
        glGenRenderbuffers(1, &impl_->msaa_colour);
        glGenRenderbuffers(1, &impl_->msaa_depth);
        glGenRenderbuffers(1, &impl_->resolve_colour);
    }
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const GLsizei samples = std::clamp(max_samples, 1, 4);

    glBindRenderbuffer(GL_RENDERBUFFER, impl_->msaa_colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, impl_->msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->msaa_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              impl_->msaa_colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                              impl_->msaa_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw RenderError("the multisampled offscreen framebuffer is incomplete");
    }
    glBindRenderbuffer(GL_RENDERBUFFER, impl_->resolve_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->resolve_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                              impl_->resolve_colour);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw RenderError("the offscreen resolve framebuffer is incomplete");
    }
    impl_->fbo_width = width;
    impl_->fbo_height = height;
}

io::Image OffscreenContext::render(const Camera& camera, const RenderOptions& options, int width,
                                   int height) {
    if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
        throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                          " is outside 1x1.." + std::to_string(kMaxImageSide) + "x" +
                          std::to_string(kMaxImageSide));
    }
    make_current(width, height);
    Renderer& r = renderer();
    ensure_framebuffers(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->msaa_fbo);
    r.draw(camera, width, height, options);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->msaa_fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, impl_->resolve_fbo);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->resolve_fbo);
    io::Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        throw RenderError("OpenGL error " + std::to_string(error) + " while rendering offscreen");
    }
    // GL's rows run bottom-up; images are top row first.
    const std::size_t row = static_cast<std::size_t>(width) * 4;
    std::vector<std::uint8_t> tmp(row);
    for (int y = 0; y < height / 2; ++y) {
        std::uint8_t* a = image.rgba.data() + static_cast<std::size_t>(y) * row;
        std::uint8_t* b = image.rgba.data() + static_cast<std::size_t>(height - 1 - y) * row;
        std::memcpy(tmp.data(), a, row);
        std::memcpy(a, b, row);
        std::memcpy(b, tmp.data(), row);
    }
    return image;
}

}  // namespace anthesis::render
