// The targets the physics model draws a petal's control points to: each point's rest
// position — the kinematic growth of the bud petal, its clocks held back by collision
// avoidance's lags — and its velocity and its acceleration per growth channel, by central
// differences in time. The GA's trials share them (TrialTargets).
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/life_stage.hpp"
#include "anthesis/parameters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

namespace anthesis {

// The step, s, of the central differences in time that give the targets' velocities and
// accelerations.
inline constexpr double kTargetStep = 1e-3;

// Targets of one petal's 16 points at time t: positions, velocities, and the acceleration
// each of the length, width, curvature and opening channels gives them on its own, by
// central differences (one-sided at t = 0, where the accelerations are taken as zero).
struct PetalTargets {
    std::array<Vec3, kPatchPoints> position = zero_points(), velocity = zero_points();
    std::array<std::array<Vec3, kPatchPoints>, 4> acceleration{zero_points(), zero_points(),
                                                               zero_points(), zero_points()};
    // The part of each point's velocity that each channel's growth gives it.
    std::array<std::array<Vec3, kPatchPoints>, 4> channel_velocity{zero_points(), zero_points(),
                                                                   zero_points(), zero_points()};
};

// One point's target (PetalTargets, per point): a point's target depends on its own clocks
// only, so the GA's trials, which differ in which clocks they hold, share them (TrialTargets).
struct PointTarget {
    Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
    std::array<Vec3, 4> acceleration{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
    std::array<Vec3, 4> channel_velocity{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
};

// What every point's target at time t shares: the moments of the central differences, the
// petal's base and its cup's depth at each, its nest.
struct TargetTime {
    double t = 0, t0 = 0, t1 = 0, dt = 0, back = 0;
    PetalBase base{}, base0{}, base1{};
    double depth = 1, depth0 = 1, depth1 = 1;
    BudPose nest;
    PetalPointContext context;

    TargetTime(const Parameters& params, const FlowerGrowth& growth, std::size_t petal, double time,
               double step = kTargetStep)
        : t(time),
          t0(std::max(0.0, time - step)),
          t1(time + step),
          dt(step),
          back(time - t0),
          base(petal_base_at(params, growth, petal, time)),
          base0(petal_base_at(params, growth, petal, t0)),
          base1(petal_base_at(params, growth, petal, t1)),
          nest(growth.bud_of(static_cast<int>(petal))),
          context(params) {
        const int order = static_cast<int>(petal);
        depth = life_stage(params.physics, order, t).depth;
        depth0 = life_stage(params.physics, order, t0).depth;
        depth1 = life_stage(params.physics, order, t1).depth;
    }
};

// A free clock's lag after a step that makes up `by` seconds of it: none once what is
// left is rounding (the steps that held it added h each, the ones that free it take h·rate
// each, and the sums differ in the last bits), so a petal caught up keeps no lag.
inline double caught_up(double lag, double by) {
    return lag > by * (1.0 + 1e-9) ? lag - by : 0.0;
}

// A point channel's lag after one step of h: a held clock stands still (its lag grows by
// h), a free one makes up `rate`·h of it (collision.catch_up). advance_petal and the
// trials' tables both step clocks by this one rule.
inline double stepped_lag(double lag, bool held, double h, double rate) {
    return held ? lag + h : caught_up(lag, rate * h);
}

// Point k's target, its clocks `lag` (per channel, s) behind the flower's.
inline PointTarget point_target(const Parameters& params, const FlowerGrowth& growth,
                                const TargetTime& tt, std::size_t k,
                                const std::array<double, 4>& lag) {
    ShapeValues now{}, lo{}, hi{};
    for (std::size_t c = 0; c < 4; ++c) {
        now[c] = growth.petal[c].at(std::max(0.0, tt.t - lag[c])).value;
        lo[c] = growth.petal[c].at(std::max(0.0, tt.t0 - lag[c])).value;
        hi[c] = growth.petal[c].at(std::max(0.0, tt.t1 - lag[c])).value;
    }
    constexpr std::size_t kOpen = static_cast<std::size_t>(PetalChannel::Opening);
    const double open_now = deg_to_rad(drawn_opening(params, now, tt.nest));
    const double cos_now = std::cos(open_now), sin_now = std::sin(open_now);
    PointTarget out;
    out.position =
        petal_point(params, tt.context, tt.base, k, now, cos_now, sin_now, tt.depth, tt.nest);
    const Vec3 before = petal_point(params, tt.context, tt.base0, k, lo, tt.depth0, tt.nest);
    const Vec3 after = petal_point(params, tt.context, tt.base1, k, hi, tt.depth1, tt.nest);
    out.velocity = (after - before) / (tt.dt + tt.back);
    if (tt.back <= 0.0) {
        return out;
    }
    for (std::size_t c = 0; c < 4; ++c) {
        ShapeValues vl = now, vh = now;
        vl[c] = lo[c];
        vh[c] = hi[c];
        const Vec3 a = c == kOpen
                           ? petal_point(params, tt.context, tt.base, k, vl, tt.depth, tt.nest)
                           : petal_point(params, tt.context, tt.base, k, vl, cos_now, sin_now,
                                         tt.depth, tt.nest);
        const Vec3 b = c == kOpen
                           ? petal_point(params, tt.context, tt.base, k, vh, tt.depth, tt.nest)
                           : petal_point(params, tt.context, tt.base, k, vh, cos_now, sin_now,
                                         tt.depth, tt.nest);
        out.acceleration[c] = (b - 2.0 * out.position + a) / (tt.dt * tt.dt);
        out.channel_velocity[c] = (b - a) / (2.0 * tt.dt);
    }
    return out;
}

inline void set_point_target(PetalTargets& targets, std::size_t k, const PointTarget& pt) {
    targets.position[k] = pt.position;
    targets.velocity[k] = pt.velocity;
    for (std::size_t c = 0; c < 4; ++c) {
        targets.acceleration[c][k] = pt.acceleration[c];
        targets.channel_velocity[c][k] = pt.channel_velocity[c];
    }
}

inline PetalTargets petal_targets(const Parameters& params, const FlowerGrowth& growth,
                                  std::size_t petal, double t, double dt = kTargetStep,
                                  const PointLag* lag = nullptr) {
    const TargetTime tt(params, growth, petal, t, dt);
    PetalTargets out;
    const std::array<double, 4> none{};
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        set_point_target(out, k,
                         point_target(params, growth, tt, k, lag != nullptr ? (*lag)[k] : none));
    }
    return out;
}

// The targets of one frame's steps of one petal, for every choice of which of each point's
// clocks are held: the GA's trials of a frame differ only in that choice (4 bits per point),
// so each point's target at each step is worked out once per choice, when first asked for,
// and then shared by every trial. Equal to petal_targets() with the trial's lags.
class TrialTargets {
  public:
    TrialTargets(const Parameters& params, const FlowerGrowth& growth, std::size_t petal,
                 const PointLag& start_lag, double t0, double h, int steps)
        : params_(params),
          growth_(growth),
          petal_(petal),
          lag0_(start_lag),
          t0_(t0),
          h_(h),
          steps_(steps),
          known_(static_cast<std::size_t>(std::max(0, steps)) * kPatchPoints * kHeldChoices, false),
          table_(known_.size()) {
        times_.reserve(static_cast<std::size_t>(std::max(0, steps)));
        for (int n = 0; n < steps; ++n) {
            times_.emplace_back(params, growth, petal, t0 + (n + 1) * h);
        }
    }

    bool matches(std::size_t petal, const PointLag& start_lag, double t0, double h,
                 int steps) const {
        return petal == petal_ && start_lag == lag0_ && t0 == t0_ && h == h_ && steps == steps_;
    }

    // Point k's target after step n (0-based) with the channels in `held` (bit c: channel
    // c) held since the frame began.
    const PointTarget& at(int n, std::size_t k, unsigned held) {
        const std::size_t slot = (static_cast<std::size_t>(n) * kPatchPoints + k) * kHeldChoices +
                                 (held & (kHeldChoices - 1));
        if (!known_[slot]) {
            std::array<double, 4> lag = lag0_[k];
            for (std::size_t c = 0; c < 4; ++c) {
                for (int i = 0; i <= n; ++i) {  // as advance_petal does step by step
                    lag[c] = stepped_lag(lag[c], ((held >> c) & 1U) != 0, h_,
                                         params_.collision.catch_up);
                }
            }
            table_[slot] =
                point_target(params_, growth_, times_[static_cast<std::size_t>(n)], k, lag);
            known_[slot] = true;
        }
        return table_[slot];
    }

    // The targets at the frame's start with the start's lags.
    const PetalTargets& start() {
        if (!start_) {
            start_ = petal_targets(params_, growth_, petal_, t0_, kTargetStep, &lag0_);
        }
        return *start_;
    }

  private:
    // The choices of which of a point's channels are held: one bit a channel.
    static constexpr unsigned kHeldChoices = 1U << kGenomeChannels;

    const Parameters& params_;
    const FlowerGrowth& growth_;
    std::size_t petal_;
    PointLag lag0_;
    double t0_, h_;
    int steps_;
    std::vector<TargetTime> times_;
    std::vector<bool> known_;
    std::vector<PointTarget> table_;
    std::optional<PetalTargets> start_;
};

}  // namespace anthesis
