// The flower as the simulation hands it to the renderer and the exporters: its petals as
// Bezier patches in world coordinates and its seeds as spheres, at one frame.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_outline.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace anthesis {

struct PetalState {
    int index = 0;  // phyllotactic order, which is also the priority order
    // Which whorl: 0 a petal, 1 a sepal (or bract). A flower's petals come first in
    // Flower::petals (indices 0..count − 1), its sepals after them (MODEL.md §6.6).
    int whorl = 0;
    double base_angle_deg = 0.0;  // the base's angle about the flower axis (+z)
    BezierPatch patch;            // world coordinates, row 0 at the base
    PetalOutline outline;         // how its tip is trimmed (what is drawn and collides)
    // Per channel (length, width, curvature, opening, mass): how far from initial to final
    // the channel has grown, 0..1, and its current value.
    std::array<double, 5> progress{};
    std::array<double, 5> value{};

    // The physics model's state (zero in the kinematic model): each point's velocity
    // (cm/s); the largest spring strain |L|/L0 − 1; whether the petal has fallen off; and
    // the time of the net's last step, s, and whether that step held time (a frame that
    // physics_relax settled). The masses, the growth forces and the user's push on the
    // points are not kept (a frame's history is most of the memory an animation holds):
    // point_masses(), growth_forces() and push_force() in petal_physics.hpp work out what
    // the last step applied from these.
    std::array<Vec3, kPatchPoints> velocity = zero_points();
    double strain = 0.0;
    double step_time = 0.0;
    bool detached = false;
    bool time_held = false;

    // Collision avoidance (MODEL.md §12.2–12.3): per point and channel (length, width,
    // curvature, opening), how long its growth has been held, s (its clock runs that much
    // behind the flower's): empty while no point has ever been held, else 16 entries (see
    // lag_of()); the genome chosen for the last frame (4 bits per point, 1 = grows; empty:
    // everything grew); the control points found colliding; and the GA's best and mean
    // fitness per generation (empty when it did not run).
    std::vector<std::array<double, 4>> lag;
    std::vector<std::uint8_t> genome;
    std::array<bool, kPatchPoints> colliding{};
    std::vector<double> ga_best, ga_mean;
};

// How much of its bud green (PetalBud) a petal still shows, 1 closed to 0 open: 1 − the
// smoothstep of its opening's progress from 0.05 to 0.6 (its colour comes through as it
// opens, before it is fully open).
inline double petal_bud_fade(const PetalState& petal) {
    const double p = petal.progress[static_cast<std::size_t>(PetalChannel::Opening)];
    const double x = std::clamp((p - 0.05) / 0.55, 0.0, 1.0);
    return 1.0 - x * x * (3.0 - 2.0 * x);
}

// A genome (PetalState::genome): one bit per control point and growing channel (length,
// width, curvature, opening), point k's channel c at k · kGenomeChannels + c.
inline constexpr int kGenomeChannels = 4;
inline constexpr int kGenomeBits = kPatchPoints * kGenomeChannels;

// Each point's lag per channel (PetalState::lag), zeros while none was ever held.
using PointLag = std::array<std::array<double, 4>, kPatchPoints>;

inline PointLag lag_of(const PetalState& state) {
    PointLag lag{};
    if (state.lag.size() == lag.size()) {
        std::copy(state.lag.begin(), state.lag.end(), lag.begin());
    }
    return lag;
}

// Keeps `lag` in `state`: nothing while it is all zero, else its 16 entries.
inline void set_lag(PetalState& state, const PointLag& lag) {
    bool any = false;
    for (const auto& l : lag) {
        any = any || l[0] != 0.0 || l[1] != 0.0 || l[2] != 0.0 || l[3] != 0.0;
    }
    if (any) {
        state.lag.assign(lag.begin(), lag.end());
    } else {
        state.lag.clear();
    }
}

// What the physics model's last step applied to one petal's masses, which a frame does not
// keep (flower_forces() in petal_physics.hpp works it out): each point's mass (g), the
// growth forces u·a_grow of the length, width, curvature and opening channels and the
// user's push (dyn). All zero in the kinematic model.
struct PetalForces {
    std::array<double, kPatchPoints> mass{};
    std::array<std::array<Vec3, kPatchPoints>, 4> growth{zero_points(), zero_points(),
                                                         zero_points(), zero_points()};
    std::array<Vec3, kPatchPoints> push = zero_points();
};

struct Seed {
    Vec3 position;  // cm
    double radius = 0.0;
};

struct Flower {
    int frame = 0;
    double time = 0.0;
    std::vector<PetalState> petals;
    std::vector<Seed> seeds;  // k = 1..N, phyllotactic order
    bool physics = false;     // computed by the mass-spring model (else kinematic)
    std::vector<std::pair<int, int>> collisions;  // petal pairs the hierarchy found touching
    Vec3 gravity = Vec3::Zero();                  // the physics model's gravity, cm/s²
    // What computing this frame cost, wall-clock ms: the petals' growth and physics, and the
    // collision avoidance on top of it (hierarchy tests, the GA's trial steps, holding).
    // Within avoid_ms, its profile: query_ms in the hierarchy's queries and trial_ms
    // stepping the GA's (and holding's) trial states; the queries' pairs past the box test
    // (pair_tests), their sub-patch hull tests and leaf triangle tests, and the trial
    // states stepped. Diagnostics for the app's read-out and the benchmarks; nothing
    // depends on them.
    struct Cost {
        double simulate_ms = 0.0, avoid_ms = 0.0;
        double query_ms = 0.0, trial_ms = 0.0;
        long pair_tests = 0, hull_tests = 0, triangle_tests = 0, trials = 0;
        long kept = 0;  // petals that kept the last frame's genome (still clear): no search
    } cost;

    // The stretch read-out: the largest spring strain of any petal.
    double max_strain() const {
        double worst = 0.0;
        for (const PetalState& p : petals) {
            worst = std::max(worst, p.strain);
        }
        return worst;
    }

    // What the flower occupies: the petals' control points (by the convex-hull property
    // the surfaces lie inside) and the seeds' spheres.
    Box3 bounds() const {
        Box3 box;
        for (const PetalState& petal : petals) {
            box.extend(petal.patch.bounds());
        }
        for (const Seed& seed : seeds) {
            box.extend(Vec3(seed.position - Vec3::Constant(seed.radius)));
            box.extend(Vec3(seed.position + Vec3::Constant(seed.radius)));
        }
        return box;
    }
};

}  // namespace anthesis
