#include "render/image_target.hpp"

#include "render/gl.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace anthesis::render {

ImageTarget::~ImageTarget() {
    if (draw_fbo_ != 0) {
        const GLuint fbos[] = {draw_fbo_, big_fbo_, resolve_fbo_};
        const GLuint rbos[] = {draw_colour_, draw_depth_, big_colour_, resolve_colour_};
        glDeleteFramebuffers(3, fbos);
        glDeleteRenderbuffers(4, rbos);
    }
}

void ImageTarget::ensure(int width, int height, int samples) {
    if (width == width_ && height == height_ && samples == samples_) {
        return;
    }
    if (draw_fbo_ == 0) {
        glGenFramebuffers(1, &draw_fbo_);
        glGenFramebuffers(1, &big_fbo_);
        glGenFramebuffers(1, &resolve_fbo_);
        glGenRenderbuffers(1, &draw_colour_);
        glGenRenderbuffers(1, &draw_depth_);
        glGenRenderbuffers(1, &big_colour_);
        glGenRenderbuffers(1, &resolve_colour_);
    }
    width_ = height_ = samples_ = 0;  // until every buffer below is made
    GLint max_samples = 1, max_side = kMaxImageSide;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_side);
    const GLsizei multisamples = samples == 1 ? 0 : std::clamp(max_samples, 1, 4);
    const int scale = samples == 16 ? 2 : 1;
    if (width * scale > max_side || height * scale > max_side) {
        throw RenderError("antialiasing 16 at " + std::to_string(width) + "x" +
                          std::to_string(height) + " draws " + std::to_string(width * scale) + "x" +
                          std::to_string(height * scale) + ", over this OpenGL's " +
                          std::to_string(max_side) + " a side (use 4)");
    }
    if (!attach_renderbuffers(draw_fbo_, draw_colour_, draw_depth_, multisamples, width * scale,
                              height * scale)) {
        throw RenderError("the offscreen framebuffer is incomplete");
    }
    if (scale > 1 &&
        !attach_renderbuffers(big_fbo_, big_colour_, 0, 0, width * scale, height * scale)) {
        throw RenderError("the offscreen supersampled framebuffer is incomplete");
    }
    if (!attach_renderbuffers(resolve_fbo_, resolve_colour_, 0, 0, width, height)) {
        throw RenderError("the offscreen resolve framebuffer is incomplete");
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    width_ = width;
    height_ = height;
    samples_ = samples;
    scale_ = scale;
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
                              const RenderOptions& options, int width, int height, int samples) {
    check_image_size(width, height);
    if (!valid_antialiasing(samples)) {
        throw RenderError("antialiasing " + std::to_string(samples) +
                          ": expected 1 (none), 4 (4x multisampling) or 16 (4x multisampling "
                          "at twice the size, averaged down)");
    }
    ensure(width, height, samples);
    const int w = width * scale_, h = height * scale_;
    glBindFramebuffer(GL_FRAMEBUFFER, draw_fbo_);
    if (scale_ > 1) {
        RenderOptions larger = options;  // markers keep their size in the image
        larger.point_size = options.point_size * static_cast<float>(scale_);
        renderer.draw(camera, w, h, larger);
    } else {
        renderer.draw(camera, w, h, options);
    }
    GLuint read_from = draw_fbo_;
    auto blit = [&](GLuint to, int to_w, int to_h, GLenum filter) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, read_from);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, to);
        glBlitFramebuffer(0, 0, w, h, 0, 0, to_w, to_h, GL_COLOR_BUFFER_BIT, filter);
        read_from = to;
    };
    if (samples > 1 && scale_ > 1) {
        blit(big_fbo_, w, h, GL_NEAREST);  // the multisamples resolved, at twice the size
    }
    if (scale_ > 1) {
        // Linear at exactly half the size: each pixel the mean of its 2 × 2.
        blit(resolve_fbo_, width, height, GL_LINEAR);
    } else if (samples > 1) {
        blit(resolve_fbo_, width, height, GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, read_from);
    io::Image image = read_back(width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const GLenum error = glGetError();
    if (error != GL_NO_ERROR) {
        throw RenderError("OpenGL error " + std::to_string(error) + " while rendering offscreen");
    }
    return image;
}

}  // namespace anthesis::render
