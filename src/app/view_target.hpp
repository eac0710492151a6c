// The window's 3-D view, drawn 4× multisampled offscreen, resolved, and copied into the
// window, which is single-sampled: the panel antialiases itself, and a multisampled window
// made llvmpipe (the software OpenGL) pay for four samples a pixel in the panel and at
// every swap. The resolved picture is kept and only copied while nothing it shows changes
// (a paused flower, a frame played twice): rendering the flower's some 50 000 triangles
// multisampled is the dearest part of a frame in llvmpipe (the app's 30 fps target,
// MODEL.md §15). The picture is the same as when the window itself was multisampled.
#pragma once

#include "render/gl.hpp"
#include "render/renderer.hpp"

#include <algorithm>
#include <cstring>

namespace anthesis::app {

class ViewTarget {
  public:
    ViewTarget() = default;
    ~ViewTarget() { release(); }  // the context must still be current
    ViewTarget(const ViewTarget&) = delete;
    ViewTarget& operator=(const ViewTarget&) = delete;

    // Draws the view at width × height into the window (framebuffer 0, left bound). The
    // picture is rendered again only when something it shows may have changed (new
    // geometry uploaded, the camera, the options, the size); otherwise the last one is
    // copied, which costs a fraction of rendering it with multisampling. Without framebuffer
    // objects it draws straight into the window.
    void draw(render::Renderer& renderer, const render::Camera& camera, int width, int height,
              const render::RenderOptions& options, bool geometry_changed) {
        if (width < 1 || height < 1 || !ensure(width, height)) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            renderer.draw(camera, width, height, options);
            return;
        }
        // (Byte-wise: a difference in padding only costs a picture rendered again.)
        const bool same = drawn_ && !geometry_changed &&
                          std::memcmp(&camera, &camera_, sizeof camera) == 0 &&
                          std::memcmp(&options, &options_, sizeof options) == 0;
        if (!same) {
            glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
            renderer.draw(camera, width, height, options);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
            glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
            glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                              GL_NEAREST);
            std::memcpy(static_cast<void*>(&camera_), &camera, sizeof camera);
            std::memcpy(static_cast<void*>(&options_), &options, sizeof options);
            drawn_ = true;
            ++renders_;
        }
        glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }
    // How many times the picture was rendered (not copied) so far.
    long renders() const { return renders_; }

    // Frees the buffers; the context must be current (the destructor does it too).
    void release() {
        if (msaa_fbo_ != 0) {
            const GLuint fbos[] = {msaa_fbo_, resolve_fbo_};
            const GLuint rbos[] = {msaa_colour_, msaa_depth_, resolve_colour_};
            glDeleteFramebuffers(2, fbos);
            glDeleteRenderbuffers(3, rbos);
        }
        msaa_fbo_ = resolve_fbo_ = msaa_colour_ = msaa_depth_ = resolve_colour_ = 0;
        width_ = height_ = 0;
        usable_ = false;
        drawn_ = false;
    }

  private:
    // The buffers at width × height; false where they cannot be made.
    bool ensure(int width, int height) {
        if (width == width_ && height == height_) {
            return usable_;
        }
        release();
        glGenFramebuffers(1, &msaa_fbo_);
        glGenFramebuffers(1, &resolve_fbo_);
        glGenRenderbuffers(1, &msaa_colour_);
        glGenRenderbuffers(1, &msaa_depth_);
        glGenRenderbuffers(1, &resolve_colour_);
        GLint max_samples = 1;
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
        const GLsizei samples = std::clamp(max_samples, 1, 4);
        glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width,
                                         height);
        glBindRenderbuffer(GL_RENDERBUFFER, resolve_colour_);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        glBindRenderbuffer(GL_RENDERBUFFER, 0);
        glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  msaa_colour_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                  msaa_depth_);
        usable_ = glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
        glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                  resolve_colour_);
        usable_ = usable_ && glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        width_ = width;
        height_ = height;
        return usable_;
    }

    GLuint msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0;
    GLuint resolve_fbo_ = 0, resolve_colour_ = 0;
    int width_ = 0, height_ = 0;
    bool usable_ = false;
    // What the picture in resolve_fbo_ shows.
    bool drawn_ = false;
    render::Camera camera_;
    render::RenderOptions options_;
    long renders_ = 0;
};

}  // namespace anthesis::app
