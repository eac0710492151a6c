#include "anthesis/collision_avoidance.hpp"
#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "io/exporters.hpp"
#include "io/preset.hpp"
#include "support/head.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

using anthesis::Flower;
using anthesis::Parameters;
using anthesis::Simulation;
using anthesis::Vec3;
using anthesis::testing::preset;

namespace {

// How far the petals have opened: the mean angle of base-to-tip from the flower's axis.
double opening_deg(const Flower& f) {
    double sum = 0;
    for (const auto& p : f.petals) {
        const Vec3 d = p.patch.p[13] - p.patch.p[0];
        sum += std::atan2(d.head<2>().norm(), d.z()) * 180.0 / M_PI;
    }
    return sum / static_cast<double>(f.petals.size());
}

struct Run {
    int colliding_frames = 0, checked_frames = 0;
    double opening = 0;
    double into_head = 0;  // the deepest any petal went into the head, in the frames checked
    std::vector<Flower> frames;
};

// `check` false: the frames alone, not searched for intersections; else every
// `every`-th frame searched (and the last).
Run run(const Parameters& p, bool check = true, int every = 1) {
    Simulation sim(p);
    Run r;
    for (int f = 0; f < sim.frame_count(); ++f) {
        const Flower& flower = sim.frame(f);
        if (check && (f % every == 0 || f == sim.frame_count() - 1)) {
            // The exact checker at the hierarchy's resolution (depth 3, 4-step leaves: 32
            // steps).
            ++r.checked_frames;
            r.colliding_frames += anthesis::exact_collisions(flower).empty() ? 0 : 1;
            r.into_head = std::max(r.into_head, anthesis::testing::deepest_into_head(flower));
        }
        r.frames.push_back(flower);
    }
    r.opening = opening_deg(r.frames.back());
    return r;
}

// Mean distance of every control point from where it was in another run, over all frames.
double deviation(const Run& a, const Run& b) {
    double sum = 0;
    long n = 0;
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
        for (std::size_t q = 0; q < a.frames[f].petals.size(); ++q) {
            for (std::size_t k = 0; k < 16; ++k) {
                sum += (a.frames[f].petals[q].patch.p[k] - b.frames[f].petals[q].patch.p[k]).norm();
                ++n;
            }
        }
    }
    return sum / static_cast<double>(n);
}

}  // namespace

// Figs. 7.4 and 7.5 at one petal count: crossing without, none with, still open.
void check_figs_7_4_and_7_5(int petals) {
    const std::string count = "petals.count=" + std::to_string(petals);
    const Parameters loose = preset("fig-7-4", {count});
    const Parameters tight = preset("fig-7-5", {count});
    REQUIRE_FALSE(loose.collision.enabled);
    REQUIRE(tight.collision.enabled);
    // Under the sanitizers every other frame is searched.
    const int every = anthesis::testing::sample_size(1, 2);
    const Run without = run(loose, true, every), with = run(tight, true, every);
    INFO(petals << " petals: intersecting in " << without.colliding_frames << " of "
                << without.checked_frames << " frames without, " << with.colliding_frames
                << " with; opening " << without.opening << " deg without, " << with.opening
                << " with");
    CHECK(without.colliding_frames >= without.checked_frames / 5);
    CHECK(with.colliding_frames == 0);
    CHECK(with.opening == Approx(without.opening).epsilon(0.15));
    // The bud started clean: it is nested.
    CHECK(anthesis::exact_collisions(with.frames.front()).empty());
    // The GA did run, and its genomes held some growth.
    int ran = 0;
    for (const Flower& f : with.frames) {
        for (const auto& p : f.petals) {
            ran += p.ga_best.empty() ? 0 : 1;
        }
    }
    CHECK(ran > 10);
}

TEST_CASE("collision_avoidance: figs. 7.4 and 7.5 with 5 petals", "[slow]") {
    check_figs_7_4_and_7_5(5);
}
TEST_CASE("collision_avoidance: figs. 7.4 and 7.5 with 8 petals", "[slow][release-only]") {
    check_figs_7_4_and_7_5(8);
}
TEST_CASE("collision_avoidance: figs. 7.4 and 7.5 with 13 petals", "[slow][release-only]") {
    check_figs_7_4_and_7_5(13);
}

TEST_CASE("collision_avoidance: the default flower, with gravity, grows clean with detection on") {
    // Its bud is nested (petals.nesting), so pressing K in the app starts from a clean
    // bud, and its petals are stiff enough in bending to carry their weight: what the GA
    // holds back is growth, and gravity alone does not push one petal into another.
    const Parameters loose = preset("default");
    const Parameters tight = preset("default", {"collision.enabled=true"});
    REQUIRE(loose.physics.gravity.z() < 0.0);
    // Under the sanitizers every 4th frame is searched.
    const Run without = run(loose, false),
              with = run(tight, true, anthesis::testing::sample_size(1, 4));
    INFO("intersecting in " << with.colliding_frames << " of " << with.checked_frames
                            << " frames with; opening " << without.opening << " deg without, "
                            << with.opening << " with");
    CHECK(anthesis::exact_collisions(with.frames.front()).empty());
    CHECK(with.colliding_frames == 0);
    CHECK(with.opening == Approx(without.opening).epsilon(0.05));
}

TEST_CASE("collision_avoidance: the GA keeps nearer the intended shape than penalty springs",
          "[slow][release-only]") {
    const Run intended = run(preset("fig-7-4"));
    const Run ga = run(preset("fig-7-5"));
    const Run penalty = run(preset("fig-7-5", {"collision.response=penalty"}));
    const double dev_ga = deviation(ga, intended), dev_penalty = deviation(penalty, intended);
    INFO("mean control-point deviation from the unconstrained run: GA "
         << dev_ga << " cm, penalty " << dev_penalty << " cm; penalty leaves "
         << penalty.colliding_frames << " frames crossing");
    CHECK(dev_ga < dev_penalty);
    CHECK(penalty.colliding_frames > 0);  // and pushing apart after the fact does not prevent
    CHECK(ga.colliding_frames == 0);
}

TEST_CASE("collision_avoidance: the same seed gives the same flower, another seed another",
          "[slow][release-only]") {
    const Parameters p = preset("fig-7-5");
    Parameters other = p;
    other.seed = p.seed + 1;
    Simulation a(p), b(p), c(other);
    auto text = [](Simulation& sim, int f) {
        return anthesis::io::state_text(sim.frame(f), sim.parameters(), sim.growth());
    };
    bool differs = false;
    for (int f = 0; f < a.frame_count(); ++f) {
        REQUIRE(text(a, f) == text(b, f));
        differs = differs || text(a, f) != text(c, f);
    }
    CHECK(differs);
    // Each is collision-free all the same.
    for (int f = 0; f < c.frame_count(); f += 5) {
        CHECK(anthesis::exact_collisions(c.frame(f)).empty());
    }
}

TEST_CASE("collision_avoidance: the state carries genomes, colliding points and pairs") {
    const Parameters loose = preset("fig-7-4", {"collision.enabled=true", "physics.enabled=false"});
    Simulation detect(loose);  // kinematic: detection only
    int frames_with_pairs = 0;
    for (int f = 0; f < detect.frame_count(); f += 10) {
        const Flower& fl = detect.frame(f);
        // The hierarchy (depth 3, 4-step leaves) samples the surfaces as the exact checker
        // does at 32 steps, so at that resolution they find the same pairs.
        CHECK(fl.collisions == anthesis::exact_collisions(fl));
        frames_with_pairs += fl.collisions.empty() ? 0 : 1;
    }
    CHECK(frames_with_pairs > 0);
    const Parameters tight = preset("fig-7-5");
    Simulation sim(tight);
    bool genome = false;
    for (int f = 0; f < sim.frame_count() && !genome; ++f) {
        // The frame's cost profile counts what avoidance did: a GA run steps trial states
        // and queries the hierarchy, whose pairs run hull tests; the parts fit in the whole.
        const Flower& fl = sim.frame(f);
        const bool ran = std::any_of(fl.petals.begin(), fl.petals.end(),
                                     [](const auto& p) { return !p.ga_best.empty(); });
        if (f > 0) {
            CHECK(fl.cost.pair_tests >= 0);
            CHECK(fl.cost.query_ms + fl.cost.trial_ms <= fl.cost.avoid_ms + 1e-9);
        }
        if (ran) {
            CHECK(fl.cost.trials > 1);
            CHECK(fl.cost.pair_tests > 0);
            CHECK(fl.cost.hull_tests > 0);
        }
        const std::string text = anthesis::io::state_text(fl, tight, sim.growth());
        genome = text.find("\"genome\"") != std::string::npos &&
                 text.find("\"ga\"") != std::string::npos;
        CHECK(text.find("\"collisions\"") != std::string::npos);
        CHECK(text.find("\"colliding_points\"") != std::string::npos);
    }
    CHECK(genome);
}

TEST_CASE(
    "collision_avoidance: a petal whose last genome still keeps it clear keeps it, and "
    "with keep_genome off the GA runs every time",
    "[slow]") {
    // fig-7-5's whole life (the GA first runs at frame 124); under the sanitizers with
    // keep_genome on only.
    const int frames = 240;
    const std::vector<bool> keeps =
        anthesis::testing::kSanitized ? std::vector<bool>{true} : std::vector<bool>{true, false};
    for (const bool keep : keeps) {
        INFO("keep_genome " << keep);
        const Parameters p =
            preset("fig-7-5", {"animation.frames=" + std::to_string(frames),
                               std::string("collision.keep_genome=") + (keep ? "true" : "false")});
        Simulation sim(p);
        long kept = 0, searched = 0;
        for (int f = 1; f < sim.frame_count(); ++f) {
            const Flower& before = sim.frame(f - 1);
            const Flower& fl = sim.frame(f);
            long kept_here = 0;
            for (std::size_t q = 0; q < fl.petals.size(); ++q) {
                const auto& petal = fl.petals[q];
                if (petal.genome.size() != 64) {
                    continue;
                }
                if (!petal.ga_best.empty()) {
                    ++searched;
                    continue;
                }
                // Kept: last frame's genome, and it left the petal clear of everything.
                ++kept_here;
                CHECK(petal.genome == before.petals[q].genome);
                CHECK(std::none_of(petal.colliding.begin(), petal.colliding.end(),
                                   [](bool b) { return b; }));
            }
            CHECK(fl.cost.kept == kept_here);
            kept += kept_here;
        }
        CHECK(searched > 0);
        if (keep) {
            CHECK(kept > 0);
        } else {
            CHECK(kept == 0);  // the thesis's way: every genome from a search
        }
    }
}

namespace {

// The least growth progress of any point of any petal in any moving channel (length,
// width, curvature, opening) at frame f: its clock held back by its lag.
double least_progress(const anthesis::FlowerGrowth& growth, const Flower& f) {
    double least = 1.0;
    for (const auto& petal : f.petals) {
        const anthesis::PointLag lag = anthesis::lag_of(petal);
        // A sepal (after the petals) grows on its whorl's functions.
        const anthesis::FlowerGrowth& whorl = petal.whorl == 1 ? growth.sepals.front() : growth;
        for (std::size_t c = 0; c < 4; ++c) {
            const anthesis::GrowthFunction& g = whorl.petal[c];
            if (g.at(0.0).value == g.at(1e9).value) {
                continue;
            }
            for (std::size_t k = 0; k < 16; ++k) {
                least = std::min(least, g.progress(f.time - lag[k][c]));
            }
        }
    }
    return least;
}

// A flower pressed K: no frame of its life intersects (the exact checker at 32 steps,
// every frame) nor enters the head, every point has grown at least 90% of the way in every channel
// at the last frame, and it opens within 10° of the same flower without detection. `whole` false:
// only the first frames, none intersecting (the sanitizers' sample).
void check_flower_with_k(const Parameters& flower, bool whole) {
    Parameters with_k = flower, without_k = flower;
    with_k.collision.enabled = true;
    without_k.collision.enabled = false;
    const Run with = run(with_k), without = run(without_k, false);
    const double least = least_progress(anthesis::make_growth(with_k), with.frames.back());
    INFO("intersecting in " << with.colliding_frames << " frames with K; opening " << with.opening
                            << " deg with, " << without.opening << " without; least progress "
                            << least << "; " << with.into_head << " cm into the head");
    CHECK(with.colliding_frames == 0);
    CHECK(with.into_head <= 1e-6);
    if (whole) {
        CHECK(least >= 0.9);
        CHECK(std::abs(with.opening - without.opening) <= 10.0);
    }
}

// A shipped preset pressed K, its whole life or its first `frames`.
void check_preset_with_k(const std::string& name, int frames = 240) {
    INFO(name);
    check_flower_with_k(preset(name, {"animation.frames=" + std::to_string(frames)}),
                        frames == 240);
}

}  // namespace

TEST_CASE(
    "collision_avoidance: daisy-13 pressed K opens as far, with no intersecting frame "
    "and every point grown",
    "[slow]") {
    // Under the sanitizers, its first 20 frames: the imbricate bud held and opening.
    check_preset_with_k("daisy-13", anthesis::testing::sample_size(240, 20));
}

TEST_CASE(
    "collision_avoidance: rudbeckia and head-21 pressed K open as far, with no "
    "intersecting frame and every point grown",
    "[slow][release-only]") {
    check_preset_with_k("rudbeckia");
    check_preset_with_k("head-21");
}

TEST_CASE(
    "collision_avoidance: cosmos and the lily pressed K open as far, with no intersecting "
    "frame and every point grown",
    "[slow][release-only]") {
    // 8 broad rays that overlap in the bud, each with its own length, twist and droop; and
    // two whorls of three tepals, the outer (the sepals) closed over the inner in the bud.
    check_preset_with_k("cosmos");
    check_preset_with_k("lily");
}

TEST_CASE(
    "collision_avoidance: sunflower pressed K opens as far, with no intersecting frame and "
    "every point grown",
    "[slow][release-only]") {
    // 34 rays that must layer: petals the GA holds in the bud fall behind, and only
    // catching up (collision.catch_up) lets them open as far as the rest. With catch-up 0
    // this flower ends at 82° against 97.6° without K.
    check_preset_with_k("sunflower");
}

TEST_CASE(
    "collision_avoidance: a frame that starts with a petal inside another comes clear "
    "within a few frames, and the flower grows on",
    "[slow][release-only]") {
    // daisy-13 pressed K at frame 100, with petal 5 put across its neighbour about the axis
    // (its rows above the base moved onto the neighbour's, one edge raised and the other
    // lowered, so the two surfaces cross along the middle): as a drag or typed points leave
    // a start. Avoidance must not freeze it where it is.
    const Parameters p = preset("daisy-13", {"collision.enabled=true"});
    Simulation sim(p);
    Flower f = sim.frame(100);
    const std::size_t a = 5;
    std::size_t b = 0;
    double nearest = 360.0;
    for (std::size_t q = 0; q < f.petals.size(); ++q) {
        const double gap = std::abs(
            std::remainder(f.petals[q].base_angle_deg - f.petals[a].base_angle_deg, 360.0));
        if (q != a && gap < nearest) {
            nearest = gap;
            b = q;
        }
    }
    for (std::size_t k = 4; k < 16; ++k) {
        f.petals[a].patch.p[k] =
            f.petals[b].patch.p[k] + Vec3(0, 0, 0.1 * (static_cast<double>(k % 4) - 1.5));
    }
    REQUIRE_FALSE(anthesis::exact_collisions(f).empty());
    const anthesis::FlowerGrowth& growth = sim.growth();
    Flower cur = f;
    int clear_from = -1;
    for (int k = 101; k <= 140; ++k) {
        std::string error;  // (the one rule for a frame: the rays, then the bracts)
        cur = anthesis::flower_frame(p, growth, k, k * p.animation.interval, &cur, nullptr, error);
        const bool clear = anthesis::exact_collisions(cur).empty();
        if (clear && clear_from < 0) {
            clear_from = k;
        }
        if (clear_from > 0) {
            INFO("frame " << k);
            CHECK(clear);  // once clear, it stays clear
        }
    }
    CHECK(clear_from > 0);
    CHECK(clear_from <= 105);
    // It grows on: its opening goes on as the untouched flower's does.
    const anthesis::PointLag lag = anthesis::lag_of(cur.petals[a]);
    for (const auto& point : lag) {
        CHECK(point[3] < 0.5);  // opening held for under half a second in all
    }
    CHECK(opening_deg(cur) == Approx(opening_deg(sim.frame(140))).margin(5.0));
}

TEST_CASE(
    "collision_avoidance: random flowers pressed K open as far, with no intersecting "
    "frame and every point grown",
    "[slow][release-only]") {
    // Flowers a user might make from daisy-13 with no bud setting: any count, shape,
    // growth rates, opening initial from −30° to 30° and seeds; 6 of them, each over its
    // whole life (120 frames of 0.1 s, every frame checked). The sanitizers run the same
    // bud and avoidance through daisy-13 pressed K.
    const int flowers = 6, frames = 120;
    const char* shapes[] = {"ovate", "lanceolate", "cordate", "spatulate", "asymmetrical"};
    std::mt19937 rng(2026);
    auto uniform = [&](double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    auto fixed = [](double v) {  // a JSON number with two decimals
        char text[32];
        std::snprintf(text, sizeof text, "%.2f", v);
        return std::string(text);
    };
    for (int i = 0; i < flowers; ++i) {
        const int count = std::uniform_int_distribution<int>(3, 34)(rng);
        const std::vector<std::string> set = {
            "petals.count=" + std::to_string(count),
            std::string("petals.shape=\"") + shapes[rng() % 5] + "\"",
            "petals.growth.opening.initial=" + fixed(uniform(-30.0, 30.0)),
            "petals.growth.length.rate=" + fixed(uniform(0.8, 1.6)),
            "petals.growth.width.rate=" + fixed(uniform(0.8, 1.6)),
            "petals.growth.opening.rate=" + fixed(uniform(0.8, 1.6)),
            "centre.seeds=" + std::to_string(std::uniform_int_distribution<int>(50, 450)(rng)),
            "petals.nesting=0",
            "animation.frames=" + std::to_string(frames),
            "animation.interval=0.1",
        };
        std::string described;
        for (const std::string& s : set) {
            described += s + " ";
        }
        INFO("flower " << i << ": " << described);
        check_flower_with_k(preset("daisy-13", set), true);
    }
}
