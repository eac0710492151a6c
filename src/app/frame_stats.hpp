// Where the app's frame time goes, stage by stage (the 30 fps target: MODEL.md §15):
// simulate, collision avoidance (the GA), tessellate, upload, draw, swap, and the rest. The
// panel shows each as an average over the last frames with the worst of them;
// --benchmark-frames prints the same over a whole run.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

namespace anthesis::app {

enum class Stage { Simulate, Avoid, Tessellate, Upload, Draw, Swap, Other, Frame };
inline constexpr std::size_t kStages = 8;
// As the panel and the benchmark name them.
inline constexpr std::array<const char*, kStages> kStageNames{
    "simulate", "GA", "tessellate", "upload", "draw", "swap", "other", "frame"};

// One app frame's times, ms, by Stage.
using StageTimes = std::array<double, kStages>;

inline double& at(StageTimes& t, Stage s) {
    return t[static_cast<std::size_t>(s)];
}

// Mean and worst of each stage over everything added.
struct StageTotals {
    StageTimes sum{}, worst{};
    long frames = 0;

    void add(const StageTimes& t) {
        for (std::size_t k = 0; k < kStages; ++k) {
            sum[k] += t[k];
            worst[k] = std::max(worst[k], t[k]);
        }
        ++frames;
    }
    double mean(Stage s) const {
        return frames > 0 ? sum[static_cast<std::size_t>(s)] / static_cast<double>(frames) : 0.0;
    }
    double max(Stage s) const { return worst[static_cast<std::size_t>(s)]; }
    // Frames per second from the mean frame time.
    double fps() const {
        const double ms = mean(Stage::Frame);
        return ms > 0.0 ? 1000.0 / ms : 0.0;
    }
};

// The same over the last kWindow frames only (a ring), for the live read-out.
class RecentStages {
  public:
    static constexpr std::size_t kWindow = 60;

    void add(const StageTimes& t) {
        ring_[next_] = t;
        next_ = (next_ + 1) % kWindow;
        count_ = std::min(count_ + 1, kWindow);
    }
    StageTotals totals() const {
        StageTotals out;
        for (std::size_t k = 0; k < count_; ++k) {
            out.add(ring_[k]);
        }
        return out;
    }
    std::size_t count() const { return count_; }

  private:
    std::array<StageTimes, kWindow> ring_{};
    std::size_t next_ = 0, count_ = 0;
};

}  // namespace anthesis::app
