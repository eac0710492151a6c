// Property test (docs/RELIABILITY.md): random parameter sets drawn across the range of
// every parameter (include/anthesis/parameter_ranges.hpp, the table the preset validator
// and the panel's sliders use), each run through a short life-cycle (the animation cut to a
// few frames), checked after every frame:
//   - no NaN or infinity anywhere in the state (control points, velocities, strain, lags,
//     seeds);
//   - every coordinate within a bound derived from the parameters (bound_of below);
//   - with physics and Provot's limit τ on, no spring longer than (1 + τ)·L0 beyond the
//     tolerance kStretchSlack (why: see there).
// A failing set is written as a preset (io::save_preset) to properties-failure-<seed>.json
// in the working directory (the build folder under CTest) and named in the message:
// `anthesis-render --preset FILE --frame last` runs it again.
//
// Four test cases, each with its own seed, so CTest runs them in parallel: 100 sets each
// in the Release suite (under 3 minutes of CPU in all, the slowest set near one), 3 under
// AddressSanitizer (GCC defines __SANITIZE_ADDRESS__); ANTHESIS_PROPERTY_SETS (sets per
// case) overrides either: ANTHESIS_PROPERTY_SETS=2500 runs the 10,000 (docs/RELIABILITY.md:
// 500 to 900 s of CPU a seed; GA lives with large populations are the slow sets),
// printing how far it has got every 250 sets, and the slowest set at the end;
// ANTHESIS_PROPERTY_FROM=K starts at set K, to split or resume a run.
#include "anthesis/parameter_ranges.hpp"
#include "anthesis/simulation.hpp"
#include "io/preset.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <sstream>
#include <string>

namespace {

using namespace anthesis;
namespace R = anthesis::ranges;

constexpr int kSetsPerCase = anthesis::testing::sample_size(100, 3);

// ANTHESIS_PROPERTY_FROM: the first set to run (those before it are drawn, not run), so a
// long run can be split across processes or resumed: sets FROM to FROM + SETS − 1.
int first_set() {
    if (const char* v = std::getenv("ANTHESIS_PROPERTY_FROM")) {
        return std::max(0, std::atoi(v));
    }
    return 0;
}

// A run of more sets than this prints how far it has got every this many sets.
constexpr int kProgressEvery = 250;

int sets_per_case() {
    if (const char* v = std::getenv("ANTHESIS_PROPERTY_SETS")) {
        return std::max(1, std::atoi(v));
    }
    return kSetsPerCase;
}

// ---- drawing from the ranges -----------------------------------------------------------

double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * unit_random(rng);
}

bool chance(std::mt19937_64& rng, double p) {
    return unit_random(rng) < p;
}

// A value in the range: its ends now and then (5 % each), else uniform, or log-uniform over
// [max(lo, hi·1e-6), hi] for the quantities the panel slides logarithmically (spanning
// decades: stiffnesses, weights).
double draw(std::mt19937_64& rng, const R::Range& r, bool logarithmic = false) {
    const double u = unit_random(rng);
    double x;
    if (u < 0.05) {
        x = r.lo;
    } else if (u < 0.10) {
        x = r.hi;
    } else if (logarithmic && r.hi > 0.0) {
        const double lo = std::max(r.lo, r.hi * 1e-6);
        x = lo > 0.0 ? lo * std::pow(r.hi / lo, unit_random(rng)) : uniform(rng, r.lo, r.hi);
    } else {
        x = uniform(rng, r.lo, r.hi);
    }
    if (!r.contains(x)) {  // an open low end
        x = r.hi;
    }
    return x;
}

// An integer in [lo, hi], skewed towards lo (those whose cost grows with them: counts,
// substeps): log-uniform, its ends now and then.
int draw_count(std::mt19937_64& rng, int lo, int hi) {
    const double u = unit_random(rng);
    if (u < 0.03) {
        return hi;
    }
    if (u < 0.08) {
        return lo;
    }
    const double a = std::max(1, lo), b = hi + 1.0;
    const int x = static_cast<int>(std::floor(a * std::pow(b / a, unit_random(rng))));
    return std::clamp(x, lo, hi);
}
int draw_count(std::mt19937_64& rng, const R::IntRange& r) {
    return draw_count(rng, r.lo, r.hi);
}

void draw_channel(std::mt19937_64& rng, const R::ChannelRange& r, ChannelParams& ch) {
    ch.initial = draw(rng, r.initial());
    ch.final_value = draw(rng, r.final_value());
    ch.rate = draw(rng, R::kChannelRate, true);
}

// The frames of each life: the bud and a few more over the whole animation.
constexpr int kLifeFrames = 6;

// Work a set may take: petals × substeps × frames (one petal step is some 6 µs), and the
// GA's trials (population × generations × substeps). Each parameter reaches its range's
// ends, but not all the costly ones at once.
constexpr double kMostPetalSteps = 12000;
constexpr double kMostGaSteps = 3000;

Parameters random_parameters(std::mt19937_64& rng) {
    Parameters p;
    p.seed = rng() >> 1;
    p.description = "property test set";

    // Petals and centre.
    p.petal.count = chance(rng, 0.8) ? draw_count(rng, 1, 13) : draw_count(rng, R::kPetals);
    // Nesting steps the bud's scale down by `nesting` until it is clear: tiny steps cost
    // 0.8 / nesting exact checks per petal, so it is drawn from [0.01, 0.5] (or 0).
    p.petal.nesting = chance(rng, 0.6) ? 0.0 : uniform(rng, 0.01, R::kNesting.hi);
    // The thesis's six shapes by the stream (so the sets found wanting stay the sets they
    // were), the ligulate ray and the outline by bits of the set's seed, drawn already.
    const int shape = index_random(rng, 6);
    p.petal.shape = kPetalShapeNames[static_cast<std::size_t>(shape)].first;
    if (p.petal.shape == PetalShape::Ovate && ((p.seed >> 5) & 1U) != 0) {
        p.petal.shape = PetalShape::Ligulate;
    }
    p.petal.outline.kind = anthesis::kOutlineNames[(p.seed >> 7) & 3U].first;
    p.petal.outline.teeth = 1 + static_cast<int>((p.seed >> 9) % R::kOutlineTeeth.hi);
    p.petal.outline.depth = R::kOutlineDepth.hi * static_cast<double>((p.seed >> 16) % 101) / 100.0;
    if (p.petal.shape == PetalShape::User) {
        // A named shape, moved by up to a random amount (to the editor's ±100 cm).
        const auto from = kPetalShapeNames[static_cast<std::size_t>(index_random(rng, 5))].first;
        p.petal.control_points = petal_shape(from == PetalShape::User ? PetalShape::Ovate : from);
        const double a = 1e-3 * std::pow(1e5, unit_random(rng));
        for (Vec3& q : p.petal.control_points.p) {
            for (int c = 0; c < 3; ++c) {
                q[c] = std::clamp(q[c] + uniform(rng, -a, a), -R::kControlPoint, R::kControlPoint);
            }
        }
    } else {
        p.petal.control_points = petal_shape(p.petal.shape);
    }
    for (std::size_t c = 0; c < 5; ++c) {
        draw_channel(rng, R::kPetalChannels[c], p.petal.growth.channels[c]);
    }
    p.centre.seeds = draw_count(rng, R::kSeeds);
    for (std::size_t c = 0; c < 3; ++c) {
        draw_channel(rng, R::kCentreChannels[c], p.centre.channels[c]);
    }
    p.render.tessellation = draw_count(rng, R::kTessellation);

    // Physics.
    PhysicsParams& ph = p.physics;
    ph.enabled = chance(rng, 0.9);
    ph.integrator = chance(rng, 0.85) ? Integrator::Implicit : Integrator::Symplectic;
    for (SpringTypeParams* s : {&ph.structural, &ph.shear, &ph.flexion}) {
        s->enabled = chance(rng, 0.85);
        s->stiffness = draw(rng, R::kSpringStiffness, true);
        s->damping = draw(rng, R::kSpringDamping, true);
    }
    ph.hinge = draw(rng, R::kHinge, true);
    Vec3 dir(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    if (chance(rng, 0.5)) {
        dir = Vec3(0, 0, -1);
    }
    ph.gravity =
        R::clamp_gravity(dir.normalized() * draw(rng, R::Range{0.0, R::kGravityLength}, true));
    ph.damping = draw(rng, R::kDamping, true);
    ph.stretch_limit = chance(rng, 0.1) ? 0.0 : draw(rng, R::kStretchLimit, true);
    ph.mass_bias = draw(rng, R::kMassBias);
    for (bool& on : ph.growth_forces) {
        on = chance(rng, 0.8);
    }

    // The animation: kLifeFrames frames; half the sets with the interval that spans the bud
    // to the open flower (ten time constants of the slowest petal channel), half with one
    // drawn over its whole range.
    p.animation.frames = kLifeFrames;
    if (chance(rng, 0.5)) {
        double slowest = 1e9;
        for (const ChannelParams& ch : p.petal.growth.channels) {
            slowest = std::min(slowest, std::max(ch.rate, 0.01));
        }
        p.animation.interval =
            std::clamp(10.0 / slowest / (kLifeFrames - 1), 1e-3, R::kInterval.hi);
    } else {
        p.animation.interval = 1e-4 * std::pow(R::kInterval.hi / 1e-4, unit_random(rng));
    }
    const double life = p.animation.interval * (kLifeFrames - 1);

    // End of life: ages mostly within this life, now and then anywhere in their range.
    ph.wilt.enabled = chance(rng, 0.3);
    ph.wilt.age = chance(rng, 0.8) ? uniform(rng, 0.0, life) : draw(rng, R::kWiltAge);
    ph.wilt.rate = draw(rng, R::kWiltRate, true);
    ph.wilt.stiffness = draw(rng, R::kWiltLeft);
    ph.wilt.curvature = draw(rng, R::kWiltLeft);
    ph.fall.enabled = chance(rng, 0.3);
    ph.fall.age = chance(rng, 0.8) ? uniform(rng, 0.0, life) : draw(rng, R::kFallAge);
    ph.fall.stagger = chance(rng, 0.8) ? uniform(rng, 0.0, life / 4) : draw(rng, R::kFallStagger);
    ph.fall.drag = draw(rng, R::kFallDrag, true);
    ph.fall.ground = draw(rng, R::kFallGround);
    ph.fall.friction = draw(rng, R::kFallFriction);

    ph.substeps = chance(rng, 0.85) ? draw_count(rng, 1, 16) : draw_count(rng, R::kSubsteps);
    const double most = kMostPetalSteps / (p.petal.count * kLifeFrames);
    ph.substeps = std::clamp(ph.substeps, 1, std::max(1, static_cast<int>(most)));

    // Collision detection for a share of them, the GA its usual response.
    CollisionParams& col = p.collision;
    col.enabled = chance(rng, 0.3);
    const double r = unit_random(rng);
    col.response = r < 0.7    ? CollisionResponse::GeneticAlgorithm
                   : r < 0.85 ? CollisionResponse::Penalty
                              : CollisionResponse::Detect;
    // Steps per side of the hierarchy's leaves, 2^depth · leaf_steps, at most 64.
    col.depth = draw_count(rng, R::kDepth);
    col.leaf_steps = std::min(draw_count(rng, R::kLeafSteps), std::max(1, 64 >> col.depth));
    col.clearance = chance(rng, 0.5) ? 0.0 : draw(rng, R::kClearance);
    col.k1 = draw(rng, R::kFitnessWeight, true);
    col.k2 = draw(rng, R::kFitnessWeight, true);
    col.k3 = draw(rng, R::kFitnessWeight, true);
    col.penalty = draw(rng, R::kPenalty, true);
    col.ga.population = draw_count(rng, R::kPopulation);
    col.ga.generations = draw_count(rng, R::kGenerations);
    const double ga_most = kMostGaSteps / (col.ga.population * std::max(1, ph.substeps));
    col.ga.generations = std::clamp(col.ga.generations, 1, std::max(1, static_cast<int>(ga_most)));
    col.ga.crossover = draw(rng, R::kProbability);
    col.ga.mutation = draw(rng, R::kProbability, true);
    col.ga.opposite = draw(rng, R::kProbability);
    col.ga.selection = chance(rng, 0.5) ? Selection::Tournament : Selection::Roulette;
    col.ga.tournament = draw_count(rng, R::kTournament);
    col.ga.stall = draw_count(rng, R::kStall);
    // Drawn from a copy of the stream, so the sets drawn before catch-up existed (the ones
    // a long run found, by their index) stay as they were.
    std::mt19937_64 side = rng;
    col.catch_up = chance(side, 0.5) ? 1.0 : draw(side, R::kCatchUp);
    col.keep_genome = chance(side, 0.7);
    col.ga.tolerance = chance(side, 0.5) ? 0.1 : draw(side, R::kStallTolerance, true);
    return p;
}

// ---- what must hold --------------------------------------------------------------------

// Provot's limit is a guarantee (limit_stretch, include/anthesis/implicit_euler.hpp): no
// spring ends a step longer than (1 + τ)·L0, whatever the time step, the load or the
// ground, but for rounding; this is the most a strain (|L|/L0 − 1) may pass τ by.
constexpr double kStretchSlack = 1e-9;

// The extent of the flower the parameters give without physics: the largest distance from
// the origin of any petal's target points (its kinematic growth) and of any seed's sphere
// at every frame and half-frame, and the largest size of one petal (the distance between
// two of its targets). The physics moves points away from their targets by no more than
// its springs allow: with Provot's limit and the structural springs on, a point is joined
// to a pinned base point (at its target) by at most 6 structural springs (i + j along the
// net, from the cordate corner P00), each at most (1 + τ)·size long. Without that tie (no
// limit, no structural springs, or a petal that has fallen off) nothing but the forces
// holds a point: it may also fall freely for the whole life, |g|·T²/2, and carry its
// largest target speed on, V·T. The bound is twice the sum, plus 1 cm, so that it speaks
// of gross escapes, not of the limit's slack.
struct Extent {
    double reach = 0.0, size = 0.0, speed = 0.0;
};

Extent extent_of(const Parameters& p, const FlowerGrowth& growth) {
    Extent e;
    const int frames = p.animation.frames;
    const double dt = p.animation.interval;
    for (int h = 0; h <= 2 * (frames - 1); ++h) {
        const double t = 0.5 * h * dt;
        for (int k = 0; k < p.petal.count; ++k) {
            const PetalTargets tg = petal_targets(p, growth, static_cast<std::size_t>(k), t);
            for (std::size_t a = 0; a < 16; ++a) {
                e.reach = std::max(e.reach, tg.position[a].norm());
                e.speed = std::max(e.speed, tg.velocity[a].norm());
                for (std::size_t b = a + 1; b < 16; ++b) {
                    e.size = std::max(e.size, (tg.position[a] - tg.position[b]).norm());
                }
            }
        }
    }
    return e;
}

double bound_of(const Parameters& p, const Extent& e, bool tied) {
    const double tau = p.physics.stretch_limit;
    double b = e.reach + 6.0 * (1.0 + tau) * e.size;
    if (!tied) {
        const double life = p.animation.interval * (p.animation.frames - 1);
        b += 0.5 * p.physics.gravity.norm() * life * life + e.speed * life;
    }
    if (p.physics.fall.enabled) {  // rest_on_ground lifts any point below it to the ground
        b += std::abs(p.physics.fall.ground);
    }
    return 2.0 * b + 1.0;
}

bool finite(const Vec3& v) {
    return v.allFinite();
}

// The largest strain beyond (1 + τ) of any spring of a petal, its rest lengths from its
// targets at its last step (as advance_petal set them), or from where it fell.
// The one exception the model makes: collision avoidance's last resort holds points where
// the frame found them (grow_avoiding_collisions, hold_in_place), and a spring between two
// points that did not move — both held, or one held and the other a base point on the
// growing receptacle — is as long as growth made it: no free end to draw in. The limit and
// the promise that no frame intersects cannot then both hold, and no intersection wins.
// Those springs (both ends where `before`, the petal's state in the frame before, had
// them, or on the base) are counted in `exempt`, not checked.
double stretch_excess(const Parameters& p, const FlowerGrowth& growth, std::size_t index,
                      const PetalState& s, const PetalState* before, long& exempt) {
    NetParams np = net_params(p.physics, 1.0);
    PetalNet net;
    net.springs = PetalNet::springs_of(np);
    if (s.detached) {
        const int order = static_cast<int>(index);
        net.set_rest_lengths(petal_targets(p, growth, index, fall_time(p.physics, order)).position);
    } else {
        const PointLag lag = lag_of(s);
        net.set_rest_lengths(
            petal_targets(p, growth, index, s.step_time, kTargetStep, &lag).position);
    }
    net.x = s.patch.p;
    // A spring's length is known to the rounding of its ends' coordinates, some ε·|x|: a
    // petal shrunk to nothing far from the origin (a bud of size 1e-13 cm fallen onto a
    // ground at 735 cm, found by this test) has springs shorter than that, whose strain is
    // noise. Lengths are compared to the limit with that much allowed.
    const double tau = p.physics.stretch_limit;
    double worst = -tau;
    for (const Spring& sp : net.springs) {
        const Vec3& a = net.x[static_cast<std::size_t>(sp.a)];
        const Vec3& b = net.x[static_cast<std::size_t>(sp.b)];
        const double len = (b - a).norm();
        const double rounding = 16.0 * std::numeric_limits<double>::epsilon() *
                                (a.cwiseAbs().sum() + b.cwiseAbs().sum());
        if (sp.rest > 0.0 && len > (1.0 + tau) * sp.rest + rounding) {
            const PetalSupport support = petal_support(p.petal.shape);
            auto fixed = [&](int k) {
                const auto u = static_cast<std::size_t>(k);
                return (!s.detached && support.pinned[u]) ||
                       (before != nullptr && s.genome.size() == 64 &&
                        s.patch.p[u] == before->patch.p[u]);
            };
            if (fixed(sp.a) && fixed(sp.b)) {
                ++exempt;
                continue;
            }
            worst = std::max(worst, len / sp.rest - 1.0 - tau);
        }
    }
    return worst;
}

std::string save_failure(const Parameters& p, std::uint64_t case_seed, int set) {
    const std::string path =
        "properties-failure-" + std::to_string(case_seed) + "-" + std::to_string(set) + ".json";
    try {
        io::save_preset(path, p);
    } catch (const std::exception& e) {
        return "(could not save " + path + ": " + e.what() + ")";
    }
    return path;
}

// One set's life; an empty string when every property held, else what failed.
std::string check_life(const Parameters& p, double& worst_excess, long& exempt) {
    Simulation sim(p);
    const FlowerGrowth& growth = sim.growth();
    const Extent e = extent_of(p, growth);
    const bool limited = p.physics.enabled && p.physics.stretch_limit > 0.0;
    const bool tied_net = limited && p.physics.structural.enabled;
    // An explicit integrator can gain energy without bound short of diverging (the app
    // reports that as divergence at 100 m, Simulation::bounded): no bound of its own.
    const bool explicit_steps = p.physics.integrator == Integrator::Symplectic;
    const double free_bound = bound_of(p, e, false);
    std::ostringstream why;
    for (int k = 0; k < p.animation.frames; ++k) {
        const Flower& f = sim.frame(k);
        if (!sim.error().empty()) {
            // An explicit integrator may diverge (the simulation says so and stops); the
            // implicit one only where the flower may in fact leave Simulation::bounded's
            // 100 m (a free fall over a long life).
            if (p.physics.integrator == Integrator::Implicit && free_bound < 1e4) {
                why << "frame " << k << ": " << sim.error();
                return why.str();
            }
            return {};
        }
        if (f.frame != k) {
            why << "frame " << k << " came back as frame " << f.frame;
            return why.str();
        }
        for (std::size_t i = 0; i < f.petals.size(); ++i) {
            const PetalState& s = f.petals[i];
            const bool tied = tied_net && !s.detached;
            const double bound = tied ? bound_of(p, e, true) : free_bound;
            for (std::size_t q = 0; q < 16; ++q) {
                if (!finite(s.patch.p[q]) || !finite(s.velocity[q])) {
                    why << "frame " << k << ", petal " << i << ", point " << q << ": not finite (x "
                        << s.patch.p[q].transpose() << ", v " << s.velocity[q].transpose() << ")";
                    return why.str();
                }
                if (!explicit_steps && s.patch.p[q].norm() > bound) {
                    why << "frame " << k << ", petal " << i << ", point " << q << " at "
                        << s.patch.p[q].norm() << " cm from the origin, beyond the bound " << bound
                        << " cm (reach " << e.reach << ", size " << e.size
                        << (tied ? ", tied" : ", free") << ")";
                    return why.str();
                }
            }
            if (!std::isfinite(s.strain)) {
                why << "frame " << k << ", petal " << i << ": strain not finite";
                return why.str();
            }
            for (const auto& l : s.lag) {
                for (double x : l) {
                    if (!std::isfinite(x)) {
                        why << "frame " << k << ", petal " << i << ": lag not finite";
                        return why.str();
                    }
                }
            }
            if (limited && f.physics) {
                const PetalState* before = nullptr;
                if (k > 0) {  // (the previous frame, by reference, is still kept)
                    for (const PetalState& q : sim.frame(k - 1).petals) {
                        before = q.index == s.index ? &q : before;
                    }
                }
                const double excess = stretch_excess(p, growth, i, s, before, exempt);
                worst_excess = std::max(worst_excess, excess);
                if (!(excess <= kStretchSlack)) {
                    why << "frame " << k << ", petal " << i << ": a spring at strain "
                        << excess + p.physics.stretch_limit << ", beyond the limit tau "
                        << p.physics.stretch_limit << " by more than " << kStretchSlack
                        << " (the strain the step left, by its own rest lengths: " << s.strain
                        << (s.detached ? "; fallen" : "")
                        << (s.genome.empty() ? "" : "; growth held by collision avoidance") << ")";
                    return why.str();
                }
            }
        }
        for (const Seed& seed : f.seeds) {
            if (!finite(seed.position) || !std::isfinite(seed.radius)) {
                why << "frame " << k << ": a seed not finite";
                return why.str();
            }
        }
    }
    return {};
}

void run_sets(std::uint64_t case_seed) {
    std::mt19937_64 rng(case_seed);
    const int from = first_set();
    for (int set = 0; set < from; ++set) {
        (void)random_parameters(rng);  // drawn, not run: the same sets from `from` on
    }
    const int n = from + sets_per_case();
    double worst_excess = -1e300;
    long exempt = 0;
    int failures = 0;
    const auto began = std::chrono::steady_clock::now();
    double slowest = 0.0;
    int slowest_set = -1;
    for (int set = from; set < n; ++set) {
        const Parameters p = random_parameters(rng);
        const auto set_began = std::chrono::steady_clock::now();
        const std::string failure = check_life(p, worst_excess, exempt);
        const double took =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - set_began).count();
        if (took > slowest) {
            slowest = took;
            slowest_set = set;
        }
        if (!failure.empty()) {
            ++failures;
            const std::string path = save_failure(p, case_seed, set);
            FAIL_CHECK("set " << set << " of seed " << case_seed << ": " << failure
                              << "; the set is saved as " << path << " (anthesis-render --preset "
                              << path << " --frame last)");
            if (failures >= 5) {
                break;
            }
        }
        // A long run shows it is alive.
        if ((set + 1 - from) % kProgressEvery == 0 && set + 1 < n) {
            const std::chrono::duration<double> so_far = std::chrono::steady_clock::now() - began;
            std::fprintf(stderr, "seed %llu: sets %d-%d of %d-%d done, %.0f s, %d failed\n",
                         static_cast<unsigned long long>(case_seed), from, set, from, n - 1,
                         so_far.count(), failures);
        }
    }
    CHECK(failures == 0);
    WARN("seed " << case_seed << ": sets " << from << " to " << n - 1 << ", lives of "
                 << kLifeFrames
                 << " frames; the most a spring passed its limit by (strain): " << worst_excess
                 << "; springs between points held in place past it (not checked): " << exempt
                 << "; slowest set " << slowest_set << " (" << slowest << " s)");
}

}  // namespace

// Sets the long runs found wanting, each run again from its seed. Seed 3's set 869 (47
// petals, the symplectic integrator at a 30 s step, the penalty response) diverges within
// its first frame; libccd's MPR then looked for a portal between nets 1e18 and 1e33 cm out
// forever (collision.hpp, kMostSupports): the life never ended. Now the frame reports the
// divergence, which the test accepts of an explicit integrator.
TEST_CASE("property: the sets a long run found wanting pass now", "[properties]") {
    struct Found {
        std::uint64_t seed;
        int set;
    };
    for (const Found& found : {Found{3, 869}}) {
        std::mt19937_64 rng(found.seed);
        for (int set = 0; set < found.set; ++set) {
            (void)random_parameters(rng);
        }
        const Parameters p = random_parameters(rng);
        INFO("set " << found.set << " of seed " << found.seed);
        double worst_excess = -1e300;
        long exempt = 0;
        CHECK(check_life(p, worst_excess, exempt).empty());
        Simulation sim(p);
        (void)sim.frame(p.animation.frames - 1);
        CHECK(sim.error().find("diverged at frame 1") != std::string::npos);
    }
}

// Every set is valid by the preset validator's own reading: the ranges are its ranges.
TEST_CASE("property: random parameter sets are valid presets", "[properties]") {
    std::mt19937_64 rng(99);
    for (int set = 0; set < 200; ++set) {
        const Parameters p = random_parameters(rng);
        const nlohmann::json doc = io::parameters_to_json(p);
        REQUIRE_NOTHROW(io::parameters_from_json(doc, "random set " + std::to_string(set)));
    }
}

// The panel's gravity (three fields, each to ±kGravityLength) is brought within the
// validator's |g| ≤ kGravityLength by clamp_gravity, its direction kept: every one of
// 20,000 random vectors, up to √3 times too long, then passes the validator.
TEST_CASE("property: the panel's gravity, clamped, always passes the validator", "[properties]") {
    std::mt19937_64 rng(7);
    int shortened = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 g(uniform(rng, -R::kGravityLength, R::kGravityLength),
                     uniform(rng, -R::kGravityLength, R::kGravityLength),
                     uniform(rng, -R::kGravityLength, R::kGravityLength));
        const Vec3 c = R::clamp_gravity(g);
        INFO("gravity " << g.transpose());
        REQUIRE(c.norm() <= R::kGravityLength);
        if (g.norm() > R::kGravityLength) {
            ++shortened;
            REQUIRE(c.norm() >= R::kGravityLength * (1.0 - 1e-12));
            REQUIRE(c.normalized().dot(g.normalized()) >= 1.0 - 1e-12);
        } else {
            REQUIRE(c == g);
        }
        Parameters p;
        p.physics.gravity = c;
        REQUIRE_NOTHROW(io::parameters_from_json(io::parameters_to_json(p), "gravity"));
    }
    CHECK(shortened > 8000);  // 48 % of the cube lies outside the ball
}

TEST_CASE("property: random parameter sets, seed 1", "[properties][slow]") {
    run_sets(1);
}
TEST_CASE("property: random parameter sets, seed 2", "[properties][slow]") {
    run_sets(2);
}
TEST_CASE("property: random parameter sets, seed 3", "[properties][slow]") {
    run_sets(3);
}
TEST_CASE("property: random parameter sets, seed 4", "[properties][slow]") {
    run_sets(4);
}

// One saved failing set again (ANTHESIS_PROPERTY_PRESET=properties-failure-….json), with
// the same checks: hidden, for reproducing what a run above reported.
TEST_CASE("property: the set saved in ANTHESIS_PROPERTY_PRESET", "[properties][.]") {
    const char* path = std::getenv("ANTHESIS_PROPERTY_PRESET");
    REQUIRE(path != nullptr);
    double worst_excess = -1e300;
    long exempt = 0;
    const std::string failure = check_life(io::load_preset(path), worst_excess, exempt);
    WARN("the most a spring passed its limit by (strain): " << worst_excess);
    CHECK(failure == "");
}
