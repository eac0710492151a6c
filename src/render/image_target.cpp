#include "render/image_target.hpp"

#include "render/gl.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace anthesis::render {

ImageTarget::~ImageTarget() {
    if (msaa_fbo_ != 0) {
        const GLuint fbos[] = {msaa_fbo_, resolve_fbo_};
        const GLuint rbos[] = {msaa_colour_, msaa_depth_, resolve_colour_};
        glDeleteFramebuffers(2, fbos);
        glDeleteRenderbuffers(3, rbos);
    }
}

void ImageTarget::ensure(int width, int height) {
    if (width == width_ && height == height_) {
        return;
    }
    if (msaa_fbo_ == 0) {
        glGenFramebuffers(1, &msaa_fbo_);
        glGenFramebuffers(1, &resolve_fbo_);
        glGenRenderbuffers(1, &msaa_colour_);
        glGenRenderbuffers(1, &msaa_depth_);
        glGenRenderbuffers(1, &resolve_colour_);
    }
    GLint max_samples = 1;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    const GLsizei samples = std::clamp(max_samples, 1, 4);
    if (!attach_renderbuffers(msaa_fbo_, msaa_colour_, msaa_depth_, samples, width, height)) {
        throw RenderError("the multisampled offscreen framebuffer is incomplete");
    }
    if (!attach_renderbuffers(resolve_fbo_, resolve_colour_, 0, 0, width, height)) {
        throw RenderError("the offscreen resolve framebuffer is incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    width_ = width;
    height_ = height;
}

bool attach_renderbuffers(unsigned fbo, unsigned colour, unsigned depth, int samples, int width,
                          int height) {
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    if (depth != 0) {
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width,
                                         height);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    }
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    return glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
}

void check_image_size(int width, int height) {
    if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide) {
        throw RenderError("image size " + std::to_string(width) + "x" + std::to_string(height) +
                          " is outside 1x1.." + std::to_string(kMaxImageSide) + "x" +
                          std::to_string(kMaxImageSide));
    }
}

io::Image ImageTarget::read_back(int width, int height) {
    io::Image image;
    image.width = width;
    image.height = height;
    image.rgba.resize(static_cast<std::size_t>(width) * height * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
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
    for (std::size_t k = 3; k < image.rgba.size(); k += 4) {
        image.rgba[k] = 255;  // opaque, whatever the window's alpha held
    }
    return image;
}

io::Image ImageTarget::render(Renderer& renderer, const Camera& camera,
                              const RenderOptions& options, int width, int height) {
    check_image_size(width, height);
    ensure(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
    renderer.draw(camera, width, height, options);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    io::Image image = read_back(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        throw RenderError("OpenGL error " + std::to_string(error) + " while rendering offscreen");
    }
    return image;
}

}  // namespace anthesis::render
