// The bud (bud_nesting.hpp imbricate_bud, README "The bud"): clear of intersections
// for any petal count, shape and opening, without petals.nesting; closed and compact; and
// the open flower the same with or without the bud's pose.
#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "support/head.hpp"
#include "support/presets.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using anthesis::BudPose;
using anthesis::Flower;
using anthesis::FlowerGrowth;
using anthesis::make_growth;
using anthesis::Parameters;
using anthesis::PetalChannel;
using anthesis::Vec3;
using anthesis::testing::preset;

namespace {

// The bud as the preset's shape alone gives it: no pose.
Flower unposed_bud(const Parameters& p) {
    FlowerGrowth g = make_growth(p);
    g.clear_pose();
    return anthesis::grow_kinematic(p, g, 0.0);
}

// How far a petal's tip (the middle of its top row) stands from the axis, and how high.
double tip_radius(const anthesis::PetalState& petal) {
    const Vec3 tip = 0.5 * (petal.patch.p[13] + petal.patch.p[14]);
    return std::hypot(tip.x(), tip.y());
}

// How many pairs of the bud have a later petal outside an earlier one: a horizontal ray
// from a point of the earlier petal, outwards from the axis, crosses the later one (beyond
// 0.01 cm), the later one taken down by how much higher its base stands (the lift, which
// opening keeps: petals that differ by it alone open alike). In an imbricate bud each
// later petal lies inside the earlier ones it overlaps, so opening never has to take one
// petal through another.
int later_outside_earlier(const Flower& bud) {
    std::vector<anthesis::TriangleMesh> meshes;
    std::vector<anthesis::Box3> boxes;
    for (const auto& petal : bud.petals) {
        meshes.push_back(anthesis::patch_mesh(petal.patch, 16));
        boxes.push_back(petal.patch.bounds());
    }
    int pairs = 0;
    for (std::size_t i = 0; i < bud.petals.size(); ++i) {
        for (std::size_t j = i + 1; j < bud.petals.size(); ++j) {
            bool outside = false;
            for (double s : {0.3, 0.5, 0.7, 0.9}) {
                for (double t : {0.2, 0.5, 0.8}) {
                    const Vec3 x = bud.petals[i].patch.evaluate(s, t);
                    const Vec3 out(x.x(), x.y(), 0.0);
                    if (outside || out.norm() < 1e-9) {
                        continue;
                    }
                    const Vec3 lift(0.0, 0.0,
                                    bud.petals[j].patch.p[0].z() - bud.petals[i].patch.p[0].z());
                    const Vec3 near = x + lift + 0.01 * out.normalized();
                    const Vec3 far = x + lift + 50.0 * out.normalized();
                    anthesis::Box3 ray;
                    ray.extend(near);
                    ray.extend(far);
                    if (!ray.intersects(boxes[j])) {
                        continue;
                    }
                    const anthesis::TriangleMesh& m = meshes[j];
                    for (const auto& tri : m.triangles) {
                        if (anthesis::detail::segment_hits_triangle(
                                near, far, m.vertices[static_cast<std::size_t>(tri[0])],
                                m.vertices[static_cast<std::size_t>(tri[1])],
                                m.vertices[static_cast<std::size_t>(tri[2])])) {
                            outside = true;
                            break;
                        }
                    }
                }
            }
            pairs += outside ? 1 : 0;
        }
    }
    return pairs;
}

}  // namespace

TEST_CASE("bud: clear for every petal count, shape and opening, without petals.nesting",
          "[bud][slow]") {
    // Release: counts from 1 to 89 (the Fibonacci ones and their neighbours), every shape,
    // openings from −30° (leaning over the centre) to 90°. Under the sanitizers, a few.
    const std::vector<int> counts = anthesis::testing::kSanitized
                                        ? std::vector<int>{13, 34}
                                        : std::vector<int>{1, 2, 3, 5, 8, 12, 13, 21, 34, 55, 89};
    const std::vector<std::string> shapes =
        anthesis::testing::kSanitized ? std::vector<std::string>{"lanceolate", "cordate"}
                                      : std::vector<std::string>{"ovate", "lanceolate", "cordate",
                                                                 "spatulate", "asymmetrical"};
    const std::vector<int> openings = anthesis::testing::kSanitized
                                          ? std::vector<int>{-30, 0}
                                          : std::vector<int>{-30, -12, 0, 30, 90};
    int posed = 0, crossing = 0;
    for (int n : counts) {
        for (const std::string& shape : shapes) {
            for (int opening : openings) {
                const Parameters p =
                    preset("default", {"petals.count=" + std::to_string(n), "petals.shape=" + shape,
                                       "petals.growth.opening.initial=" + std::to_string(opening),
                                       "petals.nesting=0"});
                INFO(n << " " << shape << " petals opening at " << opening << " deg");
                const FlowerGrowth g = make_growth(p);
                const Flower bud = anthesis::grow_kinematic(p, g, 0.0);
                // The exact checker at the hierarchy's resolution finds no pair.
                CHECK(anthesis::exact_collisions(bud).empty());
                const bool was_crossing = !anthesis::exact_collisions(unposed_bud(p)).empty();
                crossing += was_crossing ? 1 : 0;
                if (!was_crossing) {
                    // A bud clear as it stands is left as it is.
                    CHECK(g.lean.empty());
                    CHECK(g.wrap.empty());
                    CHECK(g.narrow == 0.0);
                    continue;
                }
                ++posed;
                // Imbricate: no later petal outside an earlier one (the bud before, leaning a
                // later petal out past the earlier ones' tips, had 17 such pairs at 13
                // petals, 90 at 89, and they could not open). Flat petals (90°) lie along
                // the rays: they nest by their scale alone.
                CHECK((opening > 30 || later_outside_earlier(bud) == 0));
                // Compact: a bud (an opening up to 30°) has at most a third of its petals
                // shrunk below 0.6 of their size and none below 0.35 (flat open petals, at
                // 90°, nest by their scale alone), none leaning out past upright by more
                // than the opening it started at.
                int small = 0;
                for (std::size_t k = 0; k < g.nest.size(); ++k) {
                    small += g.nest[k] < 0.6 ? 1 : 0;
                    CHECK((opening > 30 || g.nest[k] >= 0.35));
                    CHECK(g.nest[k] >= 0.2 - 1e-9);
                    CHECK(g.nest[k] <= 1.0);
                    CHECK(g.lean[k] >= 0.0);
                    CHECK(opening + g.lean[k] <= std::max(opening, 0) + 66.0);
                }
                CHECK((opening > 30 || small * 3 <= n));
            }
        }
    }
    // The cases really needed the pose: most of these buds cross as the shape gives them.
    CHECK(posed == crossing);
    CHECK(crossing * 2 > static_cast<int>(counts.size() * shapes.size() * openings.size()));
}

TEST_CASE("bud: every shipped preset's bud is clear and closed", "[bud]") {
    for (const char* name : {"default", "daisy-13", "head-21", "rudbeckia", "life-cycle", "fig-7-5",
                             "fig-4-11", "fig-6-4", "sunflower", "cosmos", "anemone", "lily"}) {
        INFO(name);
        const Parameters p = preset(name);
        const Flower bud = anthesis::grow_kinematic(p, make_growth(p), 0.0);
        CHECK(anthesis::exact_collisions(bud).empty());
        // Closed: the petals' tips stand no further from the axis than their bases and
        // the length of a petal leaning out at 40 degrees.
        for (const auto& petal : bud.petals) {
            const Vec3& base = petal.patch.p[0];
            const double length = (0.5 * (petal.patch.p[13] + petal.patch.p[14]) - base).norm();
            CHECK(tip_radius(petal) <= std::hypot(base.x(), base.y()) + length * std::sin(0.7));
        }
    }
}

TEST_CASE(
    "bud: daisy-13 is imbricate: a petal over another is inside it, and the tips close "
    "over the centre",
    "[bud]") {
    const Parameters p = preset("daisy-13");
    REQUIRE(p.petal.nesting == 0.0);
    const FlowerGrowth g = make_growth(p);
    const Flower bud = anthesis::grow_kinematic(p, g, 0.0);
    REQUIRE_FALSE(anthesis::exact_collisions(unposed_bud(p)).empty());  // as given: crossed
    CHECK(anthesis::exact_collisions(bud).empty());
    int inside = 0;
    for (std::size_t k = 1; k < g.nest.size(); ++k) {
        inside += g.nest[k] < 1.0 ? 1 : 0;
    }
    CHECK(inside >= 6);  // shingles: the later petals inside the earlier ones
    CHECK(later_outside_earlier(anthesis::whorl_of(bud, 0)) == 0);  // the rays (not the bracts)
    // The tips lean in over the centre (the preset's −12°): nearer the axis than the bases.
    for (const auto& petal : anthesis::whorl_of(bud, 0).petals) {
        const Vec3& base = petal.patch.p[0];
        CHECK(tip_radius(petal) < std::hypot(base.x(), base.y()));
    }
}

TEST_CASE("bud: the pose fades as the petal opens, and the open flower is as without it", "[bud]") {
    using anthesis::bud_opening;
    CHECK(bud_opening(20.0, -12.0, 82.0, -12.0) == Approx(8.0));    // the bud: all of it
    CHECK(bud_opening(20.0, -12.0, 82.0, 35.0) == Approx(45.0));    // half open: half
    CHECK(bud_opening(20.0, -12.0, 82.0, 82.0) == Approx(82.0));    // open: none
    CHECK(bud_opening(20.0, -12.0, 82.0, 100.0) == Approx(100.0));  // beyond: none
    CHECK(bud_opening(0.0, -12.0, 82.0, 10.0) == 10.0);
    // A petal drawn at its final opening with the fullest pose is the unposed petal.
    const Parameters p = preset("daisy-13");
    const FlowerGrowth g = make_growth(p);
    const auto base = anthesis::petal_base_at(p, g, 3, 0.0);
    anthesis::ShapeValues open = anthesis::shape_values(g, 0.0);
    open[static_cast<std::size_t>(PetalChannel::Opening)] =
        p.petal.growth[PetalChannel::Opening].final_value;
    const auto posed = anthesis::petal_points(p, base, open, 1.0, BudPose{0.6, 30.0, 1.0, 0.5});
    const auto plain = anthesis::petal_points(p, base, open);
    for (std::size_t k = 0; k < 16; ++k) {
        CHECK((posed[k] - plain[k]).norm() < 1e-12);
    }
    // Half way the pose is half gone: the point lies between bud pose and open.
    open[static_cast<std::size_t>(PetalChannel::Opening)] = 35.0;
    const auto half = anthesis::petal_points(p, base, open, 1.0, BudPose{0.6, 0.0, 0.0, 0.0});
    const auto half_plain = anthesis::petal_points(p, base, open);
    CHECK((half[13] - Vec3(0, 0, base.origin.z())).norm() ==
          Approx(0.8 * (half_plain[13] - Vec3(0, 0, base.origin.z())).norm()));
}

TEST_CASE("head: no petal enters a seed or the receptacle, in any frame of the shipped presets",
          "[bud][slow]") {
    // The seed head is scaled to lie inside the ring where the petals stand
    // (kinematic_growth.hpp head_fit): the spiral's seed N reaches past the petals' place
    // N + 1 once the seeds are larger than its step there, and the nested bud draws its
    // inner petals in. Before, the default flower's base rows sank 0.55 mm into the outer
    // seeds at frame 152, daisy-13's and head-21's 0.3 mm. Pressed K, the presets are
    // checked with their avoidance runs (collision_avoidance.cpp). Under the sanitizers:
    // every 8th frame of two presets.
    const std::vector<std::string> names =
        anthesis::testing::kSanitized
            ? std::vector<std::string>{"default", "head-21"}
            : std::vector<std::string>{
                  "default",    "daisy-13",  "head-21",    "rudbeckia", "sunflower", "cosmos",
                  "life-cycle", "fig-4-11",  "fig-4-12",   "fig-6-4",   "fig-6-5",   "fig-7-4",
                  "fig-7-5",    "fig-7-5-8", "fig-7-5-13", "anemone",   "lily"};
    const int stride = anthesis::testing::sample_size(1, 8);
    for (const std::string& name : names) {
        anthesis::Simulation sim(preset(name));
        double deepest = 0.0;
        int at = -1;
        for (int f = 0; f < sim.frame_count(); f += stride) {
            const double d = anthesis::testing::deepest_into_head(sim.frame(f));
            if (d > deepest) {
                deepest = d;
                at = f;
            }
        }
        INFO(name << ": " << deepest << " cm deep at frame " << at);
        CHECK(deepest <= 1e-6);
    }
}
