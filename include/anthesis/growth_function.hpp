// Growth functions (MODEL.md §4; the equation numbers below are the thesis's), each with its
// value, rate and change rate (the second derivative, which becomes the growth force) in
// closed form.
//
// - LogisticGrowth: Verhulst's dz/dt = l·z·(1 − z/z_max) (eq. 5.6).
// - CubicGrowth: Prusinkiewicz et al. 1993, x(t) = −2Δx/T³·t³ + 3Δx/T²·t² + x_min on [0, T]
//   (eqs. 5.7–5.9), x_max after T. Kept for comparison: its change rate jumps at T.
// - GrowthFunction: the thesis's function with perturbations (eq. 5.10),
//   dz/dt = l·Δz·(1 − Δz/Δz_max), Δz = z − z_min, Δz_max = z_max − z_min, as a chain of
//   logistic segments: growth cycles (each starting where the last ended) and changes of
//   rate or final value at any moment, which continue from the current value.
//
// Time is animation seconds; a rate l is per second.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace anthesis {

struct GrowthSample {
    double value = 0.0;
    double rate = 0.0;         // dz/dt
    double change_rate = 0.0;  // d²z/dt², the growth change rate of fig. 5.8
};

// Δz = 0 is a fixed point of the logistic equation, so a cycle starts from this fraction
// of its increment. At 0.1 % the rate at the start of a cycle is 0.4 % of the cycle's peak
// rate l·Δz_max/4, so chained cycles join without a visible kink in the rate.
inline constexpr double kSeedFraction = 1e-3;

namespace detail {

// Δz(τ) = Δz_max / (1 + (Δz_max/Δz₀ − 1)·e^(−l·τ)): the solution of
// dΔz/dτ = l·Δz·(1 − Δz/Δz_max) from Δz₀; valid for Δz₀ between 0 and Δz_max (growth) and
// beyond Δz_max on the same side (decline towards it).
inline GrowthSample logistic(double dz0, double dz_max, double l, double tau) {
    GrowthSample out;
    if (dz_max == 0.0 || dz0 == 0.0) {
        out.value = dz0;
        return out;
    }
    const double a = dz_max / dz0 - 1.0;
    const double dz = dz_max / (1.0 + a * std::exp(-l * tau));
    out.value = dz;
    out.rate = l * dz * (1.0 - dz / dz_max);
    out.change_rate = l * out.rate * (1.0 - 2.0 * dz / dz_max);
    return out;
}

inline void require_finite(double v, const char* what) {
    if (!std::isfinite(v)) {
        throw std::invalid_argument(std::string("growth function: ") + what + " must be finite");
    }
}

}  // namespace detail

// Verhulst's logistic, eq. 5.6: z grows from z0 towards z_max at rate l.
class LogisticGrowth {
  public:
    LogisticGrowth(double z0, double z_max, double l) : z0_(z0), z_max_(z_max), l_(l) {
        detail::require_finite(z0, "z0");
        detail::require_finite(z_max, "z_max");
        detail::require_finite(l, "rate");
        if (z0 == 0.0 && z_max != 0.0) {
            throw std::invalid_argument("logistic growth: z0 = 0 is a fixed point; start above 0");
        }
    }
    GrowthSample at(double t) const { return detail::logistic(z0_, z_max_, l_, t); }
    // The right-hand side dz/dt = l·z·(1 − z/z_max), for checks against integration.
    double derivative(double z) const { return z_max_ == 0.0 ? 0.0 : l_ * z * (1.0 - z / z_max_); }

  private:
    double z0_, z_max_, l_;
};

// Prusinkiewicz et al.'s cubic, eqs. 5.7–5.9: from x_min at 0 to x_max at T with zero rate
// at both ends; constant x_max after T. Its change rate is 6Δx/T² at 0, −6Δx/T² at T⁻ and 0
// after: the jump the thesis criticises.
class CubicGrowth {
  public:
    CubicGrowth(double x_min, double x_max, double T) : x_min_(x_min), dx_(x_max - x_min), T_(T) {
        detail::require_finite(x_min, "x_min");
        detail::require_finite(x_max, "x_max");
        if (!(T > 0.0) || !std::isfinite(T)) {
            throw std::invalid_argument("cubic growth: the duration T must be positive");
        }
    }
    GrowthSample at(double t) const {
        GrowthSample out;
        if (t <= 0.0) {
            out.value = x_min_;
            out.change_rate = t == 0.0 ? 6.0 * dx_ / (T_ * T_) : 0.0;
            return out;
        }
        if (t >= T_) {
            out.value = x_min_ + dx_;
            return out;
        }
        const double T2 = T_ * T_, T3 = T2 * T_;
        out.value = -2.0 * dx_ / T3 * t * t * t + 3.0 * dx_ / T2 * t * t + x_min_;
        out.rate = -6.0 * dx_ / T3 * t * t + 6.0 * dx_ / T2 * t;
        out.change_rate = -12.0 * dx_ / T3 * t + 6.0 * dx_ / T2;
        return out;
    }
    double duration() const { return T_; }

  private:
    double x_min_, dx_, T_;
};

// The thesis's growth function with cycles and changes (eq. 5.10). A channel with initial
// value, final value and rate l is one logistic cycle from the initial value (seeded ε of
// the way up, see cycle()); a final value below the initial one declines the same way
// (Δz_max < 0).
class GrowthFunction {
  public:
    // One logistic piece: from t0 on, z = z_min + Δz with Δz(t0) = dz0 → Δz_max at rate l.
    struct Segment {
        double t0 = 0.0;
        double z_min = 0.0;
        double dz0 = 0.0;
        double dz_max = 0.0;
        double rate = 0.0;
        double target = 0.0;  // the final value it was asked to grow to
    };

    GrowthFunction() : GrowthFunction(0.0, 0.0, 0.0) {}

    // Grows from `initial` to `final_value` at `rate` (per second), starting at `start`.
    GrowthFunction(double initial, double final_value, double rate, double start = 0.0)
        : initial_(initial) {
        detail::require_finite(initial, "initial value");
        detail::require_finite(final_value, "final value");
        detail::require_finite(rate, "rate");
        detail::require_finite(start, "start time");
        if (rate < 0.0) {
            throw std::invalid_argument("growth function: the rate must not be negative");
        }
        segments_.push_back(cycle(start, initial, final_value - initial, rate, final_value));
    }

    // A new growth cycle from time t: this cycle's minimum is the value the last one reached,
    // and it grows by `increment` more at `rate` (the thesis's days or seasons, fig. 5.7).
    void add_cycle(double t, double increment, double rate) {
        detail::require_finite(t, "cycle start");
        detail::require_finite(increment, "cycle increment");
        detail::require_finite(rate, "cycle rate");
        truncate(t);
        const double z = at(t).value;
        segments_.push_back(cycle(t, z, increment, rate, z + increment));
    }

    // Changes the final value and the rate from time t on; the value goes on from where it
    // is at t, without a jump. Growth continues within the current cycle where the new final
    // value lies on the same side of the cycle's minimum; otherwise a new cycle starts from
    // the current value towards the new final value.
    void change(double t, double final_value, double rate) {
        detail::require_finite(t, "change time");
        detail::require_finite(final_value, "final value");
        detail::require_finite(rate, "rate");
        if (rate < 0.0) {
            throw std::invalid_argument("growth function: the rate must not be negative");
        }
        truncate(t);
        const Segment& current = segment_at(t);
        if (t >= current.t0 && current.target == final_value && current.rate == rate) {
            return;  // already so (an edit undone at the frame it was made): the same curve
        }
        const double z = at(t).value;
        const double dz = z - current.z_min;
        const double dz_max = final_value - current.z_min;
        if (t >= current.t0 && dz != 0.0 && dz_max != 0.0 && (dz > 0.0) == (dz_max > 0.0)) {
            segments_.push_back({t, current.z_min, dz, dz_max, rate, final_value});
        } else {
            segments_.push_back(cycle(t, z, final_value - z, rate, final_value));
        }
    }

    GrowthSample at(double t) const {
        const Segment& s = segment_at(t);
        if (t < s.t0) {  // before growth starts: the initial value, at rest
            GrowthSample rest;
            rest.value = initial_;
            return rest;
        }
        GrowthSample out = detail::logistic(s.dz0, s.dz_max, s.rate, t - s.t0);
        out.value += s.z_min;
        return out;
    }

    // dz/dt as eq. 5.10 states it, for the segment in force at t.
    double derivative(double t, double z) const {
        const Segment& s = segment_at(t);
        if (s.dz_max == 0.0) {
            return 0.0;
        }
        const double dz = z - s.z_min;
        return s.rate * dz * (1.0 - dz / s.dz_max);
    }

    double initial() const { return initial_; }
    // The value the last segment tends to.
    double final_value() const { return segments_.back().z_min + segments_.back().dz_max; }
    const std::vector<Segment>& segments() const { return segments_; }

    // How far from initial to final the value is at t, 0..1 (0 when they are equal).
    double progress(double t) const {
        const double span = final_value() - initial_;
        if (span == 0.0) {
            return 0.0;
        }
        return std::clamp((at(t).value - initial_) / span, 0.0, 1.0);
    }

  private:
    // A cycle that starts at value z at time t and adds exactly `increment`. The logistic
    // cannot start at Δz = 0, so the cycle's minimum sits ε·D below z, with D chosen so that
    // z_min + D = z + increment: the value is continuous and the increment exact.
    static Segment cycle(double t, double z, double increment, double rate, double target) {
        const double d = increment / (1.0 - kSeedFraction);
        return {t, z - kSeedFraction * d, kSeedFraction * d, d, rate, target};
    }

    const Segment& segment_at(double t) const {
        // Segments are few and ordered by t0: the last one that has started.
        for (auto it = segments_.rbegin(); it != segments_.rend(); ++it) {
            if (it->t0 <= t) {
                return *it;
            }
        }
        return segments_.front();
    }

    // Drops the segments that start at or after t: a change rewrites the future only.
    void truncate(double t) {
        while (segments_.size() > 1 && segments_.back().t0 >= t) {
            segments_.pop_back();
        }
    }

    double initial_ = 0.0;
    std::vector<Segment> segments_;
};

}  // namespace anthesis
