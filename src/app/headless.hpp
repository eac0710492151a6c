// The app's hidden command-line paths, for the tests and the benchmarks: --print-hash
// (the state the window would show, without a window) and --benchmark-frames (the frame
// rate, stage by stage, in a mode).
#pragma once

#include "app/app_state.hpp"
#include "app/frame_stats.hpp"
#include "app/view_quality.hpp"

#include <string>
#include <vector>

namespace anthesis::app {

// Computes up to `frame_text` (a number or "last") as the window would, prints its state
// hash as anthesis-render --hash does; the exit status.
int print_hash(AppState& state, const std::string& frame_text);

// Frames the benchmark draws before it measures (the shaders compile on first use).
inline constexpr int kBenchmarkWarmup = 10;

// The benchmark (scripts/app-fps.sh): `frames` app frames measured after the warm-up, in
// one of the modes: play (the animation at its pace), paused, step (a new animation frame
// every app frame), slider (paused mid-animation, the camera orbiting, a growth slider
// changed every kSliderEvery app frames: the worker re-simulates while the window draws),
// orbit (the same without the slider: its baseline, the worker idle once it is done).
class Benchmark {
  public:
    static constexpr int kSliderEvery = 5;
    Benchmark(int frames, std::string mode) : frames_(frames), mode_(std::move(mode)) {}
    bool on() const { return frames_ > 0; }
    // Before the first frame: the mode's starting point.
    void start(AppState& state);
    // At the top of each app frame: what the mode does to the state.
    void before_frame(AppState& state, int& orbit_frames);
    // After it, with its times; returns true once the run is over (the report printed).
    bool after_frame(const AppState& state, const StageTimes& times, int width, int height,
                     const ViewQuality& quality);

  private:
    int frames_ = 0;
    std::string mode_;
    int frame_ = 0;
    StageTotals totals_;
    std::vector<double> frame_ms_;  // each measured frame's time, for the percentiles
    double wall_start_ = 0.0;
};

}  // namespace anthesis::app
