#include "app/headless.hpp"

#include "io/command_line.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace anthesis::app {

namespace {

double now_ms() {
    return std::chrono::duration<double, std::milli>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

// The p-th percentile (0..100) of the values, by the nearest rank.
double percentile(std::vector<double> v, double p) {
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    const auto rank =
        static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
    return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

}  // namespace

int print_hash(AppState& state, const std::string& frame_text) {
    std::string error;
    const int k = io::parse_frame(frame_text, state.frame_count(), error);
    if (!error.empty()) {
        std::fprintf(stderr, "anthesis: --print-hash: %s\n", error.c_str());
        return 2;
    }
    SimWorker& worker = state.editor.worker();
    worker.show(k);
    worker.wait_for(k);
    const FrameSnapshot shot = worker.frame(k);
    if (shot.index() != k) {
        std::fprintf(stderr, "anthesis: %s\n", worker.status().error.c_str());
        return 1;
    }
    // A preset's hash is its flower's, as anthesis-render --hash prints it; a scene's the
    // whole scene frame's.
    const std::uint64_t hash =
        state.is_scene() ? state_hash(*shot.frame) : state_hash(shot.frame->flowers.front());
    std::printf("%s\n", state_hash_line(k, hash).c_str());
    return 0;
}

void Benchmark::start(AppState& state) {
    if (!on()) {
        return;
    }
    state.playing = mode_ == "play";
    if (mode_ == "slider" || mode_ == "orbit") {
        state.set_frame(state.frame_count() / 2);
    }
    wall_start_ = now_ms();
}

void Benchmark::before_frame(AppState& state, int& orbit_frames) {
    if (!on()) {
        return;
    }
    if (mode_ == "step") {
        state.set_frame(state.frame + 1 < state.frame_count() ? state.frame + 1 : 0);
    } else if (mode_ == "slider" || mode_ == "orbit") {
        orbit_frames = 1;  // the camera turns every frame, as under a dragging hand
        if (mode_ == "slider" && frame_ % kSliderEvery == 0 && state.selected >= 0) {
            // The opening's final value, up and down a degree: a growth slider dragged.
            ChannelParams& open = state.params.petal.growth.channels[3];
            open.final_value += (frame_ / kSliderEvery) % 2 == 0 ? 1.0 : -1.0;
            state.commit();
        }
    }
}

bool Benchmark::after_frame(const AppState& state, const StageTimes& times, int width, int height,
                            const ViewQuality& quality) {
    if (!on()) {
        return false;
    }
    if (++frame_ > kBenchmarkWarmup) {
        totals_.add(times);
        frame_ms_.push_back(times[static_cast<std::size_t>(Stage::Frame)]);
    }
    if (totals_.frames < frames_) {
        return false;
    }
    std::printf("anthesis benchmark: %ld frames (after %d to warm up), %s, %dx%d, %s\n",
                totals_.frames, kBenchmarkWarmup, mode_.c_str(), width, height,
                counted(state.scene().flowers.size(), "flower").c_str());
    std::printf("%-12s %10s %10s\n", "stage", "mean ms", "worst ms");
    for (std::size_t k = 0; k < kStages; ++k) {
        const auto stage = static_cast<Stage>(k);
        std::printf("%-12s %10.3f %10.3f\n", kStageNames[k], totals_.mean(stage),
                    totals_.max(stage));
    }
    std::printf("frame p50 %.3f ms, p99 %.3f ms\n", percentile(frame_ms_, 50.0),
                percentile(frame_ms_, 99.0));
    std::printf("fps %.1f\n", totals_.fps());
    // How the view was rendered over the whole run (view_quality.hpp), finest first.
    std::printf("view renders:");
    for (int level = 0; level < ViewQuality::kLevels; ++level) {
        const ViewLevel& how = kViewLevels[static_cast<std::size_t>(level)];
        std::printf("%s %ld at %dx %d%%", level > 0 ? "," : "", quality.renders(level), how.samples,
                    static_cast<int>(std::lround(100.0 * how.scale)));
        if (quality.mean_ms(level) >= 0.0) {
            std::printf(" (%.1f ms)", quality.mean_ms(level));
        }
    }
    std::printf("\n");
    std::printf("at frame %d of %d, %d computed, %.1f s in all\n", state.frame, state.frame_count(),
                state.computed_frames(), (now_ms() - wall_start_) / 1000.0);
    std::fflush(stdout);
    return true;
}

}  // namespace anthesis::app
