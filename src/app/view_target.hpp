// The window's 3-D view, rendered offscreen and copied into the window, which is
// single-sampled: the panel antialiases itself, and a multisampled window made llvmpipe
// (the software OpenGL) pay for four samples a pixel in the panel and at every swap.
//
// The full picture is 4× multisampled and resolved. The resolved picture is kept and only
// copied while nothing it shows changes (a paused flower, a frame played twice). While the
// view changes frame after frame and the full picture costs more than the window can
// spare, ViewQuality (view_quality.hpp) lowers it: single-sampled, then rendered smaller
// and scaled up as it is copied; the full picture follows once the view is still.
#pragma once

#include "app/view_quality.hpp"
#include "render/gl.hpp"
#include "render/image_target.hpp"
#include "render/renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace anthesis::app {

class ViewTarget {
  public:
    ViewTarget() = default;
    ~ViewTarget() { release(); }  // the context must still be current
    ViewTarget(const ViewTarget&) = delete;
    ViewTarget& operator=(const ViewTarget&) = delete;

    // Draws the view at width × height into the window (framebuffer 0, left bound).
    // `geometry_changed`: new geometry was uploaded; a change of camera, options or size
    // is seen here. `held`: a pointer button or widget is held (more change is coming, so
    // a lowered picture is not yet replaced). Without framebuffer objects it draws
    // straight into the window, in full.
    void draw(render::Renderer& renderer, const render::Camera& camera, int width, int height,
              const render::RenderOptions& options, bool geometry_changed, bool held) {
        if (width < 1 || height < 1 || !ensure(width, height)) {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            renderer.draw(camera, width, height, options);
            return;
        }
        // (Byte-wise: a difference in padding only costs a picture rendered again.)
        const bool same = drawn_ && !geometry_changed &&
                          std::memcmp(&camera, &camera_, sizeof camera) == 0 &&
                          std::memcmp(&options, &options_, sizeof options) == 0;
        const double now =
            std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
                .count();
        ViewQuality::Plan plan = quality_.plan(!same, held, now);
        if (full_requested_ && (plan.render || quality_.shown_level() > 0)) {
            plan = {true, 0};
        }
        full_requested_ = false;
        rendered_last_ = plan.render;
        if (plan.render) {
            const auto start = std::chrono::steady_clock::now();
            render(renderer, camera, width, height, options, plan.level);
            glFinish();  // llvmpipe renders when flushed: the time is the picture's
            quality_.rendered(plan.level, std::chrono::duration<double, std::milli>(
                                              std::chrono::steady_clock::now() - start)
                                              .count());
            std::memcpy(static_cast<void*>(&camera_), &camera, sizeof camera);
            std::memcpy(static_cast<void*>(&options_), &options, sizeof options);
            drawn_ = true;
        }
        glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                          GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
    }

    // Whether the last draw rendered the picture (false: it copied the one it had).
    bool rendered_last() const { return rendered_last_; }
    // The next draw shows the full picture, rendered now if the one shown is lowered (a
    // screenshot of the view).
    void request_full() { full_requested_ = true; }
    // Adaptive (the default) or always the full picture.
    void set_adaptive(bool on) { quality_.set_adaptive(on); }
    const ViewQuality& quality() const { return quality_; }
    // Frees the buffers; the context must be current (the destructor does it too).
    void release() {
        if (msaa_fbo_ != 0) {
            const GLuint fbos[] = {msaa_fbo_, resolve_fbo_, fast_fbo_};
            const GLuint rbos[] = {msaa_colour_, msaa_depth_, resolve_colour_, fast_colour_,
                                   fast_depth_};
            glDeleteFramebuffers(3, fbos);
            glDeleteRenderbuffers(5, rbos);
        }
        msaa_fbo_ = resolve_fbo_ = fast_fbo_ = 0;
        msaa_colour_ = msaa_depth_ = resolve_colour_ = fast_colour_ = fast_depth_ = 0;
        width_ = height_ = 0;
        usable_ = false;
        drawn_ = false;
    }

  private:
    // Renders the picture at a level into resolve_fbo_.
    void render(render::Renderer& renderer, const render::Camera& camera, int width, int height,
                const render::RenderOptions& options, int level) {
        const ViewLevel& how = kViewLevels[static_cast<std::size_t>(level)];
        if (how.samples > 1) {
            glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
            renderer.draw(camera, width, height, options);
            blit(msaa_fbo_, width, height, width, height, GL_NEAREST);
            return;
        }
        const int w = std::max(1, static_cast<int>(std::lround(how.scale * width)));
        const int h = std::max(1, static_cast<int>(std::lround(how.scale * height)));
        render::RenderOptions smaller = options;  // markers keep their size on screen
        smaller.point_size = std::max(1.0f, options.point_size * how.scale);
        smaller.lowered_surface = how.scale < 1.0f;  // ViewLevel::petal_steps (the app's)
        glBindFramebuffer(GL_FRAMEBUFFER, fast_fbo_);
        renderer.draw(camera, w, h, smaller);
        blit(fast_fbo_, w, h, width, height, w == width ? GL_NEAREST : GL_LINEAR);
    }

    void blit(GLuint from, int w, int h, int width, int height, GLenum filter) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, from);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
        glBlitFramebuffer(0, 0, w, h, 0, 0, width, height, GL_COLOR_BUFFER_BIT, filter);
    }

    // The buffers at width × height; false where they cannot be made.
    bool ensure(int width, int height) {
        if (width == width_ && height == height_) {
            return usable_;
        }
        release();
        glGenFramebuffers(1, &msaa_fbo_);
        glGenFramebuffers(1, &resolve_fbo_);
        glGenFramebuffers(1, &fast_fbo_);
        GLuint rbos[5] = {};
        glGenRenderbuffers(5, rbos);
        msaa_colour_ = rbos[0];
        msaa_depth_ = rbos[1];
        resolve_colour_ = rbos[2];
        fast_colour_ = rbos[3];
        fast_depth_ = rbos[4];
        GLint max_samples = 1;
        glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
        const GLsizei samples = std::clamp(max_samples, 1, kViewLevels[0].samples);
        usable_ =
            render::attach_renderbuffers(msaa_fbo_, msaa_colour_, msaa_depth_, samples, width,
                                         height) &&
            render::attach_renderbuffers(resolve_fbo_, resolve_colour_, 0, 0, width, height) &&
            render::attach_renderbuffers(fast_fbo_, fast_colour_, fast_depth_, 0, width, height);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        width_ = width;
        height_ = height;
        return usable_;
    }

    GLuint msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0;
    GLuint resolve_fbo_ = 0, resolve_colour_ = 0;
    GLuint fast_fbo_ = 0, fast_colour_ = 0, fast_depth_ = 0;  // single-sampled, lowered
    int width_ = 0, height_ = 0;
    bool usable_ = false;
    // What the picture in resolve_fbo_ shows.
    bool drawn_ = false;
    bool full_requested_ = false;
    bool rendered_last_ = false;
    render::Camera camera_;
    render::RenderOptions options_;
    ViewQuality quality_;
};

}  // namespace anthesis::app
