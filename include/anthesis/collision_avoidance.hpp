// Collision avoidance in the growing flower (MODEL.md §12: the GA controls
// growth itself). Each frame the petals are decided one at a time in phyllotactic
// priority order, against the petals already decided (and those still to come, where they
// are): a petal first tries to grow everywhere; if the hierarchy (hull_hierarchy.hpp)
// finds it meeting another petal, a genetic algorithm chooses its genome — 4 bits per
// control point, 1 letting that point grow in that channel (length, width, curvature,
// opening) for the frame, 0 holding it — to minimise F = k1·S1 + k2·S2 + k3·S3 on a trial
// step:
//   S1 — the control points whose regions collide;
//   S2 — Σ |D_i − D_j|, D the distance a point moves over the frame and j the same point
//        of the adjacent decided petal (velocity matching);
//   S3 — Σ |V_i · V_c|, V_i the point's displacement and V_c the horizontal unit vector
//        from the point towards the flower's axis (flower centring).
// The penalty response instead pushes the offending points out along the separating
// direction, with a force proportional to the penetration (for comparison).
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/genetic_algorithm.hpp"
#include "anthesis/hull_hierarchy.hpp"
#include "anthesis/kinematic_growth.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_step.hpp"
#include "anthesis/petal_targets.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <unordered_map>
#include <utility>
#include <vector>

namespace anthesis {

// A seed for frame `frame`, petal `petal` from the preset's seed (splitmix64), so a frame
// re-computed alone draws the same numbers.
inline std::uint64_t frame_seed(std::uint64_t seed, int frame, int petal) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(frame) * 131 +
                                                      static_cast<std::uint64_t>(petal) + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

// What lies around a flower in a scene (scene.hpp), in the flower's own frame: the
// petals of other flowers (fixed while this flower is decided), obstacles and the ground.
struct Environment {
    std::vector<BezierPatch> patches;
    std::vector<Box3> patch_bounds;
    std::vector<std::pair<int, int>> patch_owner;  // (flower, petal) of each patch
    std::vector<PetalOutline> patch_outlines;      // each patch's petal's outline
    std::vector<Obstacle> obstacles;
    Ground ground;

    void add_patch(const BezierPatch& p, int flower, int petal, const PetalOutline& outline = {}) {
        patches.push_back(p);
        patch_bounds.push_back(p.bounds());
        patch_owner.emplace_back(flower, petal);
        patch_outlines.push_back(outline);
    }
    bool empty() const { return patches.empty() && obstacles.empty() && !ground.enabled; }
};

// What a petal's trial state meets among the other petals: those already decided this
// frame at their new states, the others where they were (they have not moved yet, and
// will be decided against this petal's new state in turn); and in a scene, what lies
// around the flower.
struct TrialCollision {
    int points = 0;  // S1: its control points whose regions collide
    std::array<bool, kPatchPoints> flags{};
    std::vector<int> with;  // the decided petals it meets
    // In a scene: the environment's patches (indices into Environment::patches) and
    // obstacles it meets, and whether it meets the ground.
    std::vector<int> with_patches, with_obstacles;
    bool ground = false;
    double depth = 0.0;  // the deepest penetration and the direction out of it
    Vec3 direction = Vec3::Zero();
    // False when the search stopped at the points asked for (`points` is then at least
    // that many, not all).
    bool complete = true;
    // What the search cost: pairs past the box test, sub-patch hull tests, leaf triangle
    // tests (Flower::Cost).
    long pair_tests = 0, hull_tests = 0, triangle_tests = 0;

    void count(const PatchCollision& pc) {
        ++pair_tests;
        hull_tests += pc.hull_tests;
        triangle_tests += pc.triangle_tests;
    }

    void add(const PatchCollision& pc, bool flags_of_b) {
        for (std::size_t k = 0; k < kPatchPoints; ++k) {
            flags[k] = flags[k] || (flags_of_b ? pc.points_b[k] : pc.points_a[k]);
        }
        if (pc.depth > depth) {
            depth = pc.depth;
            direction = flags_of_b ? pc.direction : Vec3(-pc.direction);
        }
    }
};

// The hierarchy's trees (hull_hierarchy.hpp PatchTree) of one frame's patches, kept while each
// patch stays as it is — a tree found to be of another patch (its petal has moved) is
// rebuilt. While one petal is decided the other petals and the environment stand still,
// so every trial of the GA splits and tessellates only the trial petal.
struct HierarchyCache {
    std::vector<PatchTree> petals, environment;
    PatchTree trial;

    static PatchTree& of(std::vector<PatchTree>& trees, std::size_t i, const BezierPatch& p,
                         const PetalOutline& outline = {}) {
        if (trees.size() <= i) {
            trees.resize(i + 1);
        }
        if (!trees[i].holds(p, outline)) {
            trees[i].reset(p, outline);
        }
        return trees[i];
    }
};

// What the GA's fitness asks of a trial: only S1, the flagged points (`points_only`: the
// regions flagged by one petal are not searched again in the next, so `with` and
// `with_patches` may miss petals met only where others were met too), or the whole answer.
enum class TrialQuery { Whole, PointsOnly };

// The pair (a, trial) by the hierarchy: with PointsOnly, the trial's points flagged so far
// are not searched again.
inline PatchCollision trial_pair(PatchTree& a, PatchTree& trial, const HierarchyParams& hp,
                                 const TrialCollision& so_far, TrialQuery query) {
    return query == TrialQuery::PointsOnly ? patch_collision(a, trial, hp, so_far.flags)
                                           : patch_collision(a, trial, hp);
}

// Adds what the patch of `tree` meets in the environment to `out` (flags and S1 not yet
// counted).
inline void collide_with_environment(PatchTree& tree, const Environment& env,
                                     const HierarchyParams& hp, TrialCollision& out,
                                     HierarchyCache& cache, TrialQuery query = TrialQuery::Whole) {
    const Box3 box = tree.node(0).box;
    for (std::size_t q = 0; q < env.patches.size(); ++q) {
        if (!box.intersects(env.patch_bounds[q])) {
            continue;
        }
        const PatchCollision pc = trial_pair(
            HierarchyCache::of(cache.environment, q, env.patches[q], env.patch_outlines[q]), tree,
            hp, out, query);
        out.count(pc);
        if (pc.collide) {
            out.with_patches.push_back(static_cast<int>(q));
            out.add(pc, true);
        }
        if (pc.stopped) {
            out.complete = false;
            return;
        }
    }
    for (std::size_t q = 0; q < env.obstacles.size(); ++q) {
        const PatchCollision pc = patch_obstacle_collision(tree, env.obstacles[q], hp);
        if (pc.collide) {
            out.with_obstacles.push_back(static_cast<int>(q));
            // points_a are the patch's here, and the direction already moves it out.
            PatchCollision as_b = pc;
            as_b.points_b = pc.points_a;
            out.add(as_b, true);
        }
    }
    const PatchCollision pg = patch_ground_collision(tree, env.ground, hp);
    if (pg.collide) {
        out.ground = true;
        PatchCollision as_b = pg;
        as_b.points_b = pg.points_a;
        out.add(as_b, true);
    }
}

inline void collide_with_environment(const BezierPatch& patch, const Environment& env,
                                     const HierarchyParams& hp, TrialCollision& out,
                                     const PetalOutline& outline = {}) {
    HierarchyCache cache;
    cache.trial.reset(patch, outline);
    collide_with_environment(cache.trial, env, hp, out, cache);
}

inline TrialCollision collide_with_decided(
    const PetalState& trial, const std::vector<PetalState>& decided, std::size_t petal,
    const CollisionParams& cp, const Environment* env = nullptr, HierarchyCache* cache = nullptr,
    TrialQuery query = TrialQuery::Whole, int stop_at = kPatchPoints + 1) {
    TrialCollision out;
    // Only the trial's points are wanted, unless the penalty response needs the depth;
    // with PointsOnly the search may stop once `stop_at` points are flagged.
    const bool penalty = cp.response == CollisionResponse::Penalty;
    if (penalty) {
        query = TrialQuery::Whole;
    }
    const HierarchyParams hp{
        cp.depth, cp.leaf_steps, cp.clearance,
        penalty,  !penalty,      query == TrialQuery::PointsOnly ? stop_at : kPatchPoints + 1};
    HierarchyCache local;
    HierarchyCache& trees = cache != nullptr ? *cache : local;
    trees.trial.reset(trial.patch, trial.outline);
    const Box3 box = trees.trial.node(0).box;
    for (std::size_t q = 0; q < decided.size(); ++q) {
        if (q == petal || !box.intersects(decided[q].patch.bounds())) {
            continue;
        }
        const PatchCollision pc =
            trial_pair(HierarchyCache::of(trees.petals, q, decided[q].patch, decided[q].outline),
                       trees.trial, hp, out, query);
        out.count(pc);
        if (!pc.collide) {
            continue;
        }
        out.with.push_back(static_cast<int>(q));
        out.add(pc, true);
        if (pc.stopped) {
            out.complete = false;
            break;
        }
    }
    if (env != nullptr && out.complete) {
        collide_with_environment(trees.trial, *env, hp, out, trees, query);
    }
    for (bool f : out.flags) {
        out.points += f ? 1 : 0;
    }
    return out;
}

// The decided petal next to `petal` about the axis (nearest base angle), or −1.
inline int adjacent_decided(const std::vector<PetalState>& petals, std::size_t petal) {
    int best = -1;
    double best_gap = 1e9;
    for (std::size_t q = 0; q < petal; ++q) {
        double gap =
            std::fmod(std::abs(petals[q].base_angle_deg - petals[petal].base_angle_deg), 360.0);
        gap = std::min(gap, 360.0 - gap);
        if (gap < best_gap) {
            best_gap = gap;
            best = static_cast<int>(q);
        }
    }
    return best;
}

// S2 and S3 of a trial state grown from `start` (no collision search), and
// F = k1·S1 + k2·S2 + k3·S3 for a given S1.
struct FitnessTerms {
    double s2 = 0.0, s3 = 0.0;

    double value(const CollisionParams& cp, int s1) const {
        return cp.k1 * s1 + cp.k2 * s2 + cp.k3 * s3;
    }
    // The least S1 that makes F at least `cutoff`, or kPatchPoints + 1 (more than a petal has) if
    // none does; F grows with S1 when k1 ≥ 0 (rounding keeps that order).
    int points_reaching(const CollisionParams& cp, double cutoff) const {
        if (!(cp.k1 >= 0.0)) {
            return kPatchPoints + 1;
        }
        for (int s1 = 0; s1 <= kPatchPoints; ++s1) {
            if (value(cp, s1) >= cutoff) {
                return s1;
            }
        }
        return kPatchPoints + 1;
    }
};

inline FitnessTerms fitness_terms(const PetalState& start, const PetalState& trial,
                                  const PetalState* adjacent_start,
                                  const PetalState* adjacent_now) {
    FitnessTerms t;
    double &s2 = t.s2, &s3 = t.s3;
    for (std::size_t k = 0; k < kPatchPoints; ++k) {
        const Vec3 moved = trial.patch.p[k] - start.patch.p[k];
        if (adjacent_start != nullptr && adjacent_now != nullptr) {
            const double other = (adjacent_now->patch.p[k] - adjacent_start->patch.p[k]).norm();
            s2 += std::abs(moved.norm() - other);
        }
        const Vec3& at = start.patch.p[k];
        const double r = std::hypot(at.x(), at.y());
        if (r > 1e-9) {
            s3 += std::abs(moved.dot(Vec3(-at.x() / r, -at.y() / r, 0.0)));
        }
    }
    return t;
}

// Grows every petal of `next` (a copy of `previous` with progress updated) over one frame
// of `steps` steps of h, deciding the petals in priority order as described above.
inline void grow_avoiding_collisions(const Parameters& params, const FlowerGrowth& growth,
                                     const Flower& previous, Flower& next, double h, int steps,
                                     const Push* push, const Environment* env = nullptr) {
    const CollisionParams& cp = params.collision;
    next.collisions.clear();
    using Clock = std::chrono::steady_clock;
    auto ms_since = [](Clock::time_point t) {
        return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
    };
    HierarchyCache trees;
    // The hierarchy's queries, timed and counted into the frame's cost.
    auto query = [&](const PetalState& state, std::size_t petal, TrialQuery q,
                     int stop_at = kPatchPoints + 1) {
        const Clock::time_point start = Clock::now();
        TrialCollision th =
            collide_with_decided(state, next.petals, petal, cp, env, &trees, q, stop_at);
        next.cost.query_ms += ms_since(start);
        next.cost.pair_tests += th.pair_tests;
        next.cost.hull_tests += th.hull_tests;
        next.cost.triangle_tests += th.triangle_tests;
        return th;
    };
    for (std::size_t p = 0; p < next.petals.size(); ++p) {
        const Clock::time_point simulate_start = Clock::now();
        const PetalState start = next.petals[p];
        // Made once the first trial collides: the targets every further trial shares.
        std::optional<TrialTargets> targets;
        auto step = [&](const Genome* genome, const std::array<Vec3, kPatchPoints>* extra) {
            PetalState s = start;
            advance_petal(params, growth, p, s, previous.time, h, steps, push, false, genome, extra,
                          targets ? &*targets : nullptr);
            return s;
        };
        // A trial state (the GA's, holding's, the penalty's): timed and counted.
        auto grow = [&](const Genome* genome, const std::array<Vec3, kPatchPoints>* extra) {
            const Clock::time_point t0 = Clock::now();
            PetalState s = step(genome, extra);
            next.cost.trial_ms += ms_since(t0);
            ++next.cost.trials;
            return s;
        };
        PetalState chosen = step(nullptr, nullptr);
        chosen.genome.clear();
        chosen.ga_best.clear();
        chosen.ga_mean.clear();
        const Clock::time_point avoid_start = Clock::now();
        next.cost.simulate_ms += ms_since(simulate_start);
        // Which petals it meets matters only where nothing is done about it (detection):
        // otherwise the points alone decide what follows, and a frame that ends with none
        // meets no petal.
        const TrialQuery first_query =
            cp.response == CollisionResponse::Detect ? TrialQuery::Whole : TrialQuery::PointsOnly;
        TrialCollision hit = query(chosen, p, first_query);
        if (hit.points > 0) {
            targets.emplace(params, growth, p, lag_of(start), previous.time, h, steps);
        }
        // Penalty springs on the offending points, out along the separating direction.
        auto penalty_of = [&](const TrialCollision& th) {
            std::array<Vec3, kPatchPoints> extra = zero_points();
            const Vec3 dir =
                th.direction.norm() > 0 ? Vec3(th.direction.normalized()) : Vec3::Zero();
            for (std::size_t k = 0; k < kPatchPoints; ++k) {
                if (th.flags[k]) {
                    extra[k] = cp.penalty * th.depth * dir;
                }
            }
            return extra;
        };
        // What holding growth cannot stop — the net's own motion (its lag behind the
        // targets, gravity) carrying points into another petal, flower or obstacle — is
        // stopped by holding those points where the frame found them: their channels
        // held and their positions and velocities those of the frame's start, widening
        // the set until the petal is clear. The frame started clear, and every petal
        // decided so far was decided against this one's start, so holding the whole
        // petal (the last resort) is clear too: no frame ever intersects.
        auto hold_in_place = [&](PetalState& state, TrialCollision& th) {
            const PetalSupport support = petal_support(params.petal.shape);
            Genome g = state.genome.size() == kGenomeBits ? state.genome : Genome(kGenomeBits, 1);
            std::array<bool, kPatchPoints> held{}, over{};
            bool stretched = false;
            for (int pass = 0; pass <= kPatchPoints && (th.points > 0 || stretched); ++pass) {
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    held[k] =
                        held[k] || th.flags[k] || over[k] || pass == kPatchPoints;  // last: all
                }
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    for (std::size_t c = 0; c < 4 && held[k]; ++c) {
                        g[k * kGenomeChannels + c] = 0;
                    }
                }
                PetalState s = grow(&g, nullptr);
                std::array<bool, kPatchPoints> put_back{};
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    // The last pass holds the base row too: it follows the receptacle
                    // as the head grows, and a petal held whole against an obstacle would
                    // be carried into it by its base (a 13-petal flower pressed against
                    // a wall crept 1e-5 cm a frame into it).
                    if (held[k] && (!support.pinned[k] || s.detached || pass == kPatchPoints)) {
                        s.patch.p[k] = start.patch.p[k];
                        s.velocity[k].setZero();
                        put_back[k] = true;
                    }
                }
                // Points put back must not leave the springs to the others past Provot's
                // limit: the others are drawn in; should that meet another petal, or a
                // spring between held points (or a held point and the base) still be too
                // long, those points are held too on the next pass.
                stretched = limit_held_points(params, growth, p, s, put_back, &over);
                s.genome = g;
                s.ga_best = std::move(state.ga_best);
                s.ga_mean = std::move(state.ga_mean);
                state = std::move(s);
                th = query(state, p, TrialQuery::PointsOnly);
            }
            if (th.points > 0) {  // still meeting something: which petals, in whole
                th = query(state, p, TrialQuery::Whole);
            }
        };
        if (hit.points > 0 && cp.response == CollisionResponse::Penalty) {
            const std::array<Vec3, kPatchPoints> extra = penalty_of(hit);
            chosen = grow(nullptr, &extra);
            hit = query(chosen, p, TrialQuery::Whole);
        }
        // Resting contact: a petal that lies on another keeps meeting it when free, frame
        // after frame, and the choice that cleared it last frame mostly clears it again.
        // That choice is tried first and kept if it does (collision.keep_genome); the GA
        // searches only when it no longer does.
        if (hit.points > 0 && cp.response == CollisionResponse::GeneticAlgorithm &&
            cp.keep_genome && start.genome.size() == kGenomeBits) {
            PetalState kept = grow(&start.genome, nullptr);
            TrialCollision th = query(kept, p, TrialQuery::PointsOnly);
            if (th.points == 0) {
                chosen = std::move(kept);
                chosen.genome = start.genome;
                chosen.ga_best.clear();  // no search this frame
                chosen.ga_mean.clear();
                hit = th;
                ++next.cost.kept;
            }
        }
        if (hit.points > 0 && cp.response == CollisionResponse::GeneticAlgorithm) {
            const int adjacent = adjacent_decided(next.petals, p);
            const PetalState* adj_start =
                adjacent >= 0 ? &previous.petals[static_cast<std::size_t>(adjacent)] : nullptr;
            const PetalState* adj_now =
                adjacent >= 0 ? &next.petals[static_cast<std::size_t>(adjacent)] : nullptr;
            // A genome met again (a child equal to a parent, an elite kept) is not stepped
            // again: its trial is a function of the genome alone within the frame. A child
            // (cutoff: the worst parent's F, genetic_algorithm.hpp BoundedFitness) stops
            // its collision search once the points found put F at the cutoff: it cannot
            // survive, and F so far is what it gets (kept as a bound, not as its F).
            struct Known {
                double f;
                bool exact;
            };
            std::unordered_map<std::uint64_t, Known> known;
            auto fitness = [&](const Genome& g, double cutoff) {
                std::uint64_t key = 0;
                for (std::size_t b = 0; b < g.size() && b < kGenomeBits; ++b) {
                    key |= static_cast<std::uint64_t>(g[b] & 1U) << b;
                }
                const auto it = known.find(key);
                if (it != known.end() && (it->second.exact || it->second.f >= cutoff)) {
                    return it->second.f;
                }
                const PetalState trial = grow(&g, nullptr);
                const FitnessTerms terms = fitness_terms(start, trial, adj_start, adj_now);
                const int stop_at = terms.points_reaching(cp, cutoff);
                Known k{terms.value(cp, 0), false};
                if (stop_at > 0) {
                    const TrialCollision th = query(trial, p, TrialQuery::PointsOnly, stop_at);
                    k = {terms.value(cp, th.points), th.complete};
                }
                known.insert_or_assign(key, k);
                return k.f;
            };
            std::mt19937_64 rng(frame_seed(params.seed, next.frame, static_cast<int>(p)));
            std::vector<Genome> seeds{Genome(kGenomeBits, 1)};
            if (start.genome.size() == kGenomeBits) {
                seeds.push_back(start.genome);
            }
            GaParams ga = cp.ga;
            ga.group = 4;
            const GaResult result = run_ga(kGenomeBits, ga, fitness, rng, seeds);
            chosen = grow(&result.best, nullptr);
            chosen.genome = result.best;
            chosen.ga_best = result.best_per_generation;
            chosen.ga_mean = result.mean_per_generation;
            hit = query(chosen, p, TrialQuery::PointsOnly);
            if (hit.points > 0) {
                hold_in_place(chosen, hit);
            }
        }
        chosen.colliding = hit.flags;
        for (int q : hit.with) {
            if (q < static_cast<int>(p)) {  // pairs with later petals are counted by them
                next.collisions.emplace_back(q, static_cast<int>(p));
            }
        }
        next.petals[p] = std::move(chosen);
        next.cost.avoid_ms += ms_since(avoid_start);
    }
}

// Frame `frame` at t1 from the one before it, with collision avoidance.
inline Flower physics_frame_avoiding(const Parameters& params, const FlowerGrowth& growth,
                                     const Flower& previous, double t1, int frame,
                                     const Push* push = nullptr, const Environment* env = nullptr) {
    const auto start = std::chrono::steady_clock::now();
    Flower flower = next_frame(params, growth, previous, t1, frame);
    flower.cost.simulate_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const int steps = std::max(1, params.physics.substeps);
    grow_avoiding_collisions(params, growth, previous, flower, (t1 - previous.time) / steps, steps,
                             push, env);
    return flower;
}

// Detection only (the kinematic model, or to report): every petal pair the hierarchy finds
// touching, and the points involved.
inline void detect_collisions(const CollisionParams& cp, Flower& flower,
                              const Environment* env = nullptr) {
    flower.collisions.clear();
    for (auto& petal : flower.petals) {
        petal.colliding.fill(false);
    }
    const HierarchyParams hp{cp.depth, cp.leaf_steps, cp.clearance, false};
    if (env != nullptr) {
        for (auto& petal : flower.petals) {
            TrialCollision hit;
            collide_with_environment(petal.patch, *env, hp, hit, petal.outline);
            petal.colliding = hit.flags;
        }
    }
    for (std::size_t a = 0; a < flower.petals.size(); ++a) {
        for (std::size_t b = a + 1; b < flower.petals.size(); ++b) {
            PetalState &pa = flower.petals[a], &pb = flower.petals[b];
            if (!pa.patch.bounds().intersects(pb.patch.bounds())) {
                continue;
            }
            const PatchCollision pc =
                patch_collision(pa.patch, pb.patch, hp, pa.outline, pb.outline);
            if (pc.collide) {
                flower.collisions.emplace_back(static_cast<int>(a), static_cast<int>(b));
                for (std::size_t k = 0; k < kPatchPoints; ++k) {
                    pa.colliding[k] = pa.colliding[k] || pc.points_a[k];
                    pb.colliding[k] = pb.colliding[k] || pc.points_b[k];
                }
            }
        }
    }
}

}  // namespace anthesis
