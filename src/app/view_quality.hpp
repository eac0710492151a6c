// How the window's 3-D view is rendered from one frame to the next, so the window stays
// live however costly the flower (the frame-time target: MODEL.md §15). A software OpenGL
// (llvmpipe) pays for every sample it shades: 4× multisampling doubles the cost of a
// 9-flower bed, and at 1280×800 such a picture takes some 100 ms beside a busy worker.
//
// The policy, as modelling and CAD viewports have it: the picture of a still view is always
// the full one (4× multisampled, full size). While the view changes from one frame to the
// next (the camera turned, a new frame published, a slider dragged), and only when the
// full picture costs more than the budget, it is drawn single-sampled, and smaller still
// (scaled up when copied, the petals tessellated as much coarser) if that too is over the
// budget. Once the view has been still
// for a moment and nothing is held, the full picture is drawn once and then kept.
//
// ViewQuality knows no OpenGL: the view (ViewTarget) asks plan() what to draw, draws it,
// and reports the time it took with rendered().
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace anthesis::app {

// One way of rendering the view: samples a pixel and the side of the picture rendered,
// as a fraction of the view's (scaled up to the view when copied).
struct ViewLevel {
    int samples;
    float scale;
    // The petals' steps a side at this level, for a view tessellated at `steps`: as many
    // fewer as the picture is smaller, so a step covers as many of its pixels (and at
    // least 4).
    int petal_steps(int steps) const {
        return scale >= 1.0f
                   ? steps
                   : std::min(steps, std::max(4, static_cast<int>(std::lround(
                                                     scale * static_cast<float>(steps)))));
    }
    // The same, where the longest petal spans `petal_pixels` pixels of the full-size view:
    // a smaller picture also takes no more than one step to kLoweredStepPixels of its own
    // pixels along that petal (and at least 4), so a flower small on screen costs fewer
    // triangles. On llvmpipe the moving picture's cost goes by its triangles as much as by
    // its pixels (each is drawn three times: the shadow map, the ground's shadow, the view).
    int petal_steps(int steps, float petal_pixels) const;
};

// A lowered picture's petal step along the longest petal, in its own pixels: a moving
// picture scaled up from half the size shows no facet of a step that long (the sunflower at
// the default view, its longest petal's box 115 pixels across at half size, takes 12 steps
// instead of 16; the picture looks the same and draws in some 4 ms less).
inline constexpr float kLoweredStepPixels = 10.0f;

inline int ViewLevel::petal_steps(int steps, float petal_pixels) const {
    const int by_scale = petal_steps(steps);
    if (scale >= 1.0f || !(petal_pixels > 0.0f)) {
        return by_scale;
    }
    const float along = scale * petal_pixels / kLoweredStepPixels;
    const int by_size =
        along < static_cast<float>(by_scale) ? static_cast<int>(std::ceil(along)) : by_scale;
    return std::min(by_scale, std::max(std::min(4, steps), by_size));
}

// Finest first: level 0 is the full picture.
inline constexpr std::array<ViewLevel, 4> kViewLevels{
    {{4, 1.0f}, {1, 1.0f}, {1, 0.75f}, {1, 0.5f}}};

class ViewQuality {
  public:
    // What a render at the next finer level is expected to cost against one at a level,
    // until the two are measured: multisampling four samples against one (llvmpipe: 2 to 5×),
    // then the pixel counts.
    static constexpr std::array<double, kViewLevels.size()> kNominalRatio{1.0, 2.0, 1.0 / 0.5625,
                                                                          0.5625 / 0.25};
    static constexpr int kLevels = static_cast<int>(kViewLevels.size());

    struct Settings {
        bool adaptive = true;          // false: the full picture always (never lowered)
        double budget_ms = 22.0;       // a changing view's render; the rest of the frame beside
        double settle_s = 0.3;         // still this long (and nothing held): the full picture
        int frames_before_finer = 30;  // renders at a level before a finer one is tried again
    };

    struct Plan {
        bool render = false;  // false: the last picture stands (copy it)
        int level = 0;        // index into kViewLevels
    };

    ViewQuality() = default;
    explicit ViewQuality(Settings settings) : settings_(settings) {}

    const Settings& settings() const { return settings_; }
    // Switching adaptivity off (or on) takes effect at the next change; switching it off
    // also draws a lowered picture in full at once.
    void set_adaptive(bool on) {
        if (on != settings_.adaptive) {
            settings_.adaptive = on;
            stale_ = true;
        }
    }

    // What to render now. `changed`: something the picture shows changed since it was last
    // rendered (or there is no picture yet). `held`: a pointer button or a widget is held,
    // so more change is coming. `now_s`: a steady clock, seconds.
    Plan plan(bool changed, bool held, double now_s) {
        if (changed || stale_) {
            stale_ = false;
            last_change_s_ = now_s;
            return {true, settings_.adaptive ? moving_level_ : 0};
        }
        if (shown_level_ > 0 && !held && now_s - last_change_s_ >= settings_.settle_s) {
            return {true, 0};  // still: the full picture, once
        }
        if (held) {
            last_change_s_ = now_s;  // a held button or widget: not still yet
        }
        return {false, shown_level_};
    }

    // The picture at `level` took `ms` to render (until the GL had finished it).
    void rendered(int level, double ms) {
        shown_level_ = level;
        // A running mean over the renders at one level in a row; a level come back to
        // starts afresh (its old mean was of another zoom, or a busier machine).
        double& mean = mean_ms_[static_cast<std::size_t>(level)];
        mean = mean < 0.0 || level != previous_level_ ? ms : 0.7 * mean + 0.3 * ms;
        ++renders_[static_cast<std::size_t>(level)];
        // Two renders at neighbouring levels one after the other tell what a level costs
        // against the next finer one: a property of the driver and the picture that
        // outlasts a zoom or a busier machine better than either time does.
        if (std::abs(level - previous_level_) == 1) {
            const bool finer_now = level < previous_level_;
            const double fine = finer_now ? ms : previous_ms_,
                         coarse = finer_now ? previous_ms_ : ms;
            if (fine > 0.0 && coarse > 0.0) {
                ratio_[static_cast<std::size_t>(std::max(level, previous_level_))] =
                    std::clamp(fine / coarse, 1.0, 8.0);
            }
        }
        previous_level_ = level;
        previous_ms_ = ms;
        if (!settings_.adaptive) {
            moving_level_ = 0;
            return;
        }
        // A moving render follows the level it was drawn at; the full picture drawn once a
        // view is still tells what a moving one at level 0 would cost.
        if (level != moving_level_ && level != 0) {
            return;
        }
        const int at = moving_level_;
        if (level == 0 && at > 0) {
            // The full picture within the budget again (a smaller view, a closed panel):
            // draw moving views in full from now on.
            if (ms <= settings_.budget_ms) {
                moving_level_ = 0;
                since_change_ = 0;
            }
            return;
        }
        ++since_change_;
        const double cost = mean_ms_[static_cast<std::size_t>(at)];
        if (cost > settings_.budget_ms && at + 1 < kLevels) {
            moving_level_ = at + 1;
            since_change_ = 0;
        } else if (at > 0 && since_change_ >= settings_.frames_before_finer &&
                   finer_estimate(at) < 0.75 * settings_.budget_ms) {
            moving_level_ = at - 1;
            since_change_ = 0;
        }
    }

    // The level of the picture shown now, and the one a changing view gets next.
    int shown_level() const { return shown_level_; }
    int moving_level() const { return moving_level_; }
    // The recent mean render time at a level (ms), or −1 while none was measured.
    double mean_ms(int level) const { return mean_ms_[static_cast<std::size_t>(level)]; }
    // How many pictures were rendered at a level so far.
    long renders(int level) const { return renders_[static_cast<std::size_t>(level)]; }

  private:
    // What the next finer level than `at` would cost: this level's mean times the ratio
    // of the two.
    double finer_estimate(int at) const {
        const auto k = static_cast<std::size_t>(at);
        return mean_ms_[k] * ratio_[k];
    }

    Settings settings_;
    int moving_level_ = 0;  // the full picture until it is measured over the budget
    int shown_level_ = 0;
    bool stale_ = false;
    int since_change_ = 0;
    double last_change_s_ = 0.0;
    std::array<double, kViewLevels.size()> mean_ms_{-1.0, -1.0, -1.0, -1.0};
    std::array<long, kViewLevels.size()> renders_{};
    // ratio_[k]: a render at level k − 1 over one at level k, nominal until measured.
    std::array<double, kViewLevels.size()> ratio_ = kNominalRatio;
    int previous_level_ = -2;  // the last render's level and time, for ratio_
    double previous_ms_ = 0.0;
};

}  // namespace anthesis::app
