// The Timeline section (play, scrub, the frames computed) and the growth curves.
#include "app/panel/sections.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace anthesis::app {

void timeline(AppState& state) {
    const int last = state.frame_count() - 1;
    if (ImGui::Button("|<")) {
        state.set_frame(0);
    }
    tooltip("First frame: the bud (Home)");
    ImGui::SameLine();
    if (ImGui::Button("<")) {
        state.set_frame(state.frame - 1);
    }
    tooltip("One frame back (Left arrow)");
    ImGui::SameLine();
    if (ImGui::Button(state.playing ? "Pause" : "Play", ImVec2(60, 0))) {
        state.playing = !state.playing;
        if (state.playing && state.frame == last && !state.loop) {
            state.set_frame(0);
        }
    }
    tooltip("Play the animation at its own pace, one frame per time interval (Space)");
    ImGui::SameLine();
    if (ImGui::Button(">")) {
        state.set_frame(state.frame + 1);
    }
    tooltip("One frame on (Right arrow)");
    ImGui::SameLine();
    if (ImGui::Button(">|")) {
        state.set_frame(last);
    }
    tooltip("Last frame: the open flower (End)");
    ImGui::SameLine();
    ImGui::Checkbox("Loop", &state.loop);
    tooltip("Start again from the bud after the last frame");
    int frame = state.frame;
    ImGui::SetNextItemWidth(-1.0f);
    if (ImGui::SliderInt("##frame", &frame, 0, last, "frame %d")) {
        state.set_frame(frame);
    }
    tooltip(
        "Scrub through the animation. Frames are computed in the background, from the bud on; "
        "a frame not computed yet shows the newest one before it until it is there");
    // Which frames are computed: the bar under the slider fills as the worker goes on.
    const int computed = std::min(state.computed_frames(), state.frame_count());
    const float done = static_cast<float>(computed) / static_cast<float>(std::max(1, last + 1));
    char progress[96];
    if (!state.shown_is_asked() && state.sim_error().empty()) {
        std::snprintf(progress, sizeof progress, "computing %d / %d (showing frame %d)",
                      std::max(0, computed), state.frame + 1, state.shown_index());
        ImGui::ProgressBar(
            static_cast<float>(computed) / static_cast<float>(std::max(1, state.frame + 1)),
            ImVec2(-1.0f, 0.0f), progress);
    } else {
        std::snprintf(progress, sizeof progress, "%d of %d frames computed%s", computed,
                      state.frame_count(), state.status.busy() && computed <= last ? "..." : "");
        ImGui::ProgressBar(done, ImVec2(-1.0f, 0.0f), progress);
    }
    tooltip(
        "The frames the simulation has computed (on its own thread: the window never waits "
        "for it). Play stops at the last one computed and goes on when the next is there.");
    ImGui::Text("t = %.2f s of %.2f s", state.time_of(state.shown_index()), state.time_of(last));
    if (!state.sim_error().empty()) {
        simulation_error(state);
    }
    int frames = state.params.animation.frames;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Frames", &frames, 10, 100)) {
        state.params.animation.frames = std::clamp(frames, ranges::kFrames.lo, ranges::kFrames.hi);
        state.commit();
    }
    tooltip("Number of animation frames (thesis: \"Animation frames\"), 1 to 100000");
    double interval = state.params.animation.interval;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputDouble("Time interval (s)", &interval, 0.01, 0.1, "%.3f") &&
        std::isfinite(interval) && ranges::kInterval.contains(interval)) {
        state.params.animation.interval = interval;
        state.commit();
    }
    tooltip("Seconds of growth between two frames; also the playback pace");
    int history = state.params.animation.history;
    ImGui::SetNextItemWidth(120.0f);
    if (ImGui::InputInt("Frames kept", &history, 1, 64)) {
        history = std::clamp(history, ranges::kHistory.lo, ranges::kHistory.hi);
        if (history == 1) {  // 1 is not a bound: stepping down goes to 0, up to 2
            history = state.params.animation.history == 0 ? ranges::kHistoryLeast : 0;
        }
        state.params.animation.history = history;
        state.commit();
    }
    tooltip(
        "The most frames kept in memory (0: every frame, the default; else at least 2). "
        "Beyond it the frame farthest from the one computed is dropped (never the bud) and "
        "recomputed, to the same state, when it is shown again.");
}

// The thesis's "graphical representation of the growth function" (ch. 5): value, rate and
// change rate of one channel over the animation, next to Prusinkiewicz's cubic with the
// same end values, the current frame marked.
void growth_curves(AppState& state) {
    const char* names[5] = {"length", "width", "curvature", "open", "mass"};
    ImGui::SetNextItemWidth(140.0f);
    ImGui::Combo("Channel", &state.curve_channel, names, 5);
    tooltip("Which petal growth channel to draw");
    const std::size_t c = static_cast<std::size_t>(state.curve_channel);
    const GrowthFunction& thesis = state.edited_growth().petal[c];
    const ChannelParams& ch = state.params.petal.growth.channels[c];
    const int n = std::max(2, std::min(state.frame_count(), 400));
    const double duration = state.time_of(state.frame_count() - 1);
    // The cubic ends when the thesis curve is 99% of the way: both finish together.
    double T = duration;
    for (int k = 0; k < n; ++k) {
        const double t = duration * k / (n - 1);
        if (thesis.progress(t) >= 0.99) {
            T = std::max(t, 1e-3);
            break;
        }
    }
    const CubicGrowth cubic(ch.initial, ch.final_value, std::max(T, 1e-3));
    std::vector<float> curves[6];
    for (auto& v : curves) {
        v.resize(static_cast<std::size_t>(n));
    }
    for (int k = 0; k < n; ++k) {
        const double t = duration * k / (n - 1);
        const GrowthSample a = thesis.at(t), b = cubic.at(t);
        const std::size_t i = static_cast<std::size_t>(k);
        curves[0][i] = static_cast<float>(a.value);
        curves[1][i] = static_cast<float>(a.rate);
        curves[2][i] = static_cast<float>(a.change_rate);
        curves[3][i] = static_cast<float>(b.value);
        curves[4][i] = static_cast<float>(b.rate);
        curves[5][i] = static_cast<float>(b.change_rate);
    }
    const float marker =
        duration > 0 ? static_cast<float>(state.time_of(state.frame) / duration) : 0.0f;
    const char* rows[3] = {"value", "rate", "change rate"};
    const float width = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    ImGui::TextUnformatted("thesis (eq. 5.10)");
    ImGui::SameLine(width + ImGui::GetStyle().ItemSpacing.x + ImGui::GetStyle().WindowPadding.x);
    ImGui::TextUnformatted("Prusinkiewicz (eq. 5.7)");
    for (int r = 0; r < 3; ++r) {
        for (int side = 0; side < 2; ++side) {
            const std::vector<float>& v = curves[side * 3 + r];
            // Both sides of a row share one scale, so the curves compare.
            const auto [lo_a, hi_a] = std::minmax_element(curves[r].begin(), curves[r].end());
            const auto [lo_b, hi_b] =
                std::minmax_element(curves[3 + r].begin(), curves[3 + r].end());
            float lo = std::min(*lo_a, *lo_b), hi = std::max(*hi_a, *hi_b);
            if (hi - lo < 1e-9f) {
                hi = lo + 1.0f;
            }
            ImGui::PushID(r * 2 + side);
            if (side == 1) {
                ImGui::SameLine();
            }
            ImGui::PlotLines("##curve", v.data(), n, 0, side == 0 ? rows[r] : nullptr, lo, hi,
                             ImVec2(width, 48.0f));
            const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
            const float x = a.x + marker * (b.x - a.x);
            ImGui::GetWindowDrawList()->AddLine(ImVec2(x, a.y), ImVec2(x, b.y),
                                                IM_COL32(255, 200, 60, 220), 1.5f);
            ImGui::PopID();
        }
    }
    tooltip(
        "The change rate (second derivative) is what becomes the growth force. The cubic's "
        "is largest at both ends and jumps at its end; the thesis curve's is smooth.");
}

}  // namespace anthesis::app
