// The bounded frame history (animation.history) and a long soak run with it.
//
// - A bounded history keeps no more frames than its bound, and a frame it dropped comes
//   back, recomputed from the nearest kept frame before it, in the identical state (every
//   field but the wall-clock cost), with and without a push; after changes of growth and
//   physics at frames before and after earlier ones, and a drag settled, each frame as
//   with every frame kept.
// - Presets read, write and check the setting; --set sets it.
// - Soak: the default flower with collision detection (and so the GA) on for 100,000
//   integration steps (100,000 / substeps frames), the history bounded to 64 frames: never
//   more than 64 kept, the bytes they hold in the last quarter of the run no more than in
//   the first quarter plus 25 %, the process's resident memory (/proc/self/statm) at the
//   end no more than at the end of the first quarter plus 32 MiB; no NaN and every point
//   within a bound derived from the flower's growth, throughout. Under AddressSanitizer
//   (__SANITIZE_ADDRESS__) 6,000 steps, and the memory measured is the heap in use
//   (__sanitizer_get_current_allocated_bytes): ASan holds freed blocks in a quarantine of
//   up to 256 MiB, so resident memory grows there by design and says nothing of a leak.
//   ANTHESIS_SOAK_STEPS overrides the step count.
#include "anthesis/simulation.hpp"
#include "io/preset.hpp"
#include "support/sanitizer.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace anthesis;

constexpr int kSoakSteps = anthesis::testing::sample_size(100000, 6000);
constexpr bool kAsan = anthesis::testing::kSanitized;

int soak_steps() {
    if (const char* v = std::getenv("ANTHESIS_SOAK_STEPS")) {
        return std::max(1000, std::atoi(v));
    }
    return kSoakSteps;
}

// Two frames hold the same state: everything but the wall-clock cost, bit for bit.
void require_same(const Flower& a, const Flower& b) {
    REQUIRE(a.frame == b.frame);
    REQUIRE(a.time == b.time);
    REQUIRE(a.physics == b.physics);
    REQUIRE(a.gravity == b.gravity);
    REQUIRE(a.collisions == b.collisions);
    REQUIRE(a.seeds.size() == b.seeds.size());
    for (std::size_t k = 0; k < a.seeds.size(); ++k) {
        REQUIRE(a.seeds[k].position == b.seeds[k].position);
        REQUIRE(a.seeds[k].radius == b.seeds[k].radius);
    }
    REQUIRE(a.petals.size() == b.petals.size());
    for (std::size_t i = 0; i < a.petals.size(); ++i) {
        const PetalState &p = a.petals[i], &q = b.petals[i];
        INFO("frame " << a.frame << ", petal " << i);
        REQUIRE(p.index == q.index);
        REQUIRE(p.base_angle_deg == q.base_angle_deg);
        for (std::size_t k = 0; k < 16; ++k) {
            REQUIRE(p.patch.p[k] == q.patch.p[k]);
            REQUIRE(p.velocity[k] == q.velocity[k]);
        }
        REQUIRE(p.progress == q.progress);
        REQUIRE(p.value == q.value);
        REQUIRE(p.strain == q.strain);
        REQUIRE(p.step_time == q.step_time);
        REQUIRE(p.detached == q.detached);
        REQUIRE(p.time_held == q.time_held);
        REQUIRE(p.lag == q.lag);
        REQUIRE(p.genome == q.genome);
        REQUIRE(p.colliding == q.colliding);
        REQUIRE(p.ga_best == q.ga_best);
        REQUIRE(p.ga_mean == q.ga_mean);
    }
}

Parameters default_with_collisions(int frames, int history) {
    Parameters p = io::load_preset("");
    p.collision.enabled = true;
    p.animation.frames = frames;
    p.animation.history = history;
    return p;
}

#if defined(__SANITIZE_ADDRESS__)
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

// The memory the soak watches: resident memory, or under ASan the heap in use.
std::size_t rss_bytes() {
#if defined(__SANITIZE_ADDRESS__)
    return __sanitizer_get_current_allocated_bytes();
#else
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (f == nullptr) {
        return 0;
    }
    unsigned long size = 0, resident = 0;
    const int read = std::fscanf(f, "%lu %lu", &size, &resident);
    std::fclose(f);
    return read == 2 ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
#endif
}

}  // namespace

TEST_CASE("history: a bounded history keeps its bound, and a dropped frame comes back the same",
          "[history][slow]") {
    const int frames = 48, bound = 6;
    Simulation all(default_with_collisions(frames, 0));
    Simulation bounded(default_with_collisions(frames, bound));
    // A push from frame 12 to 24, as the app's drag sets it while playing.
    const Push push{1, 14, Vec3(0.5, -0.3, 4.0), 3000.0};
    for (Simulation* s : {&all, &bounded}) {
        s->frame(11);
        s->set_push(push);
        s->frame(23);
        s->set_push(std::nullopt);
        s->frame(frames - 1);
    }
    REQUIRE(all.kept_frames() == frames);
    REQUIRE(bounded.kept_frames() == bound);
    REQUIRE(bounded.computed_frames() == frames);
    REQUIRE(bounded.is_kept(0));
    REQUIRE(bounded.is_kept(frames - 1));
    REQUIRE_FALSE(bounded.is_kept(20));
    // Scrub back through the dropped frames, then forward again: each the same as kept.
    for (int k : {20, 5, 30, 1, 12, 13, 24, 47, 46, 0, 40}) {
        require_same(bounded.frame(k), all.frame(k));
        REQUIRE(bounded.kept_frames() <= bound);
        REQUIRE(bounded.is_kept(k));
    }
    REQUIRE(bounded.history_bytes() * frames < all.history_bytes() * bound * 2);

    SECTION("changes after a gap take effect from their frame, as with every frame kept") {
        // Each change is made to both; the frames before it stay as they were computed,
        // and a dropped one comes back computed with the parameters it had first.
        auto both = [&](auto change) {
            const int a = change(all), b = change(bounded);
            REQUIRE(a == b);
            return b;
        };
        auto require_all_same = [&](std::initializer_list<int> order) {
            for (int k : order) {
                require_same(bounded.frame(k), all.frame(k));
                REQUIRE(bounded.kept_frames() <= bound);
            }
        };
        Parameters next = bounded.parameters();
        next.petal.growth[PetalChannel::Opening].final_value = 50.0;
        REQUIRE(both([&](Simulation& s) { return s.update(next, 40); }) == 40);
        REQUIRE(bounded.computed_frames() == 40);
        require_all_same({47, 20, 39, 40, 5, 13, 24, 41, 46, 1});

        // An earlier physics change (the push from frame 12 on is replayed), then a later
        // growth change, then frame 30 settled under a drag.
        next.physics.structural.stiffness *= 0.5;
        REQUIRE(both([&](Simulation& s) { return s.update(next, 18); }) == 18);
        require_all_same({30, 10, 17, 18, 23, 24, 47, 2});
        next.petal.growth[PetalChannel::Length].rate *= 2.0;
        REQUIRE(both([&](Simulation& s) { return s.update(next, 36); }) == 36);
        require_all_same({47, 12, 19, 35, 36, 3, 44});
        both([&](Simulation& s) {
            s.set_push(Push{2, 15, Vec3(-0.4, 0.2, 3.0), 2000.0});
            s.relax(30);
            s.set_push(std::nullopt);
            return s.computed_frames();
        });
        require_all_same({47, 30, 29, 31, 9, 17, 18, 36, 40, 0, 25});
        // Parameters that change nothing change no frame; a change before every earlier
        // one drops the settings recorded for the frames after it.
        REQUIRE(both([&](Simulation& s) { return s.update(next, 0); }) == frames);
        next.petal.growth[PetalChannel::Width].final_value *= 0.8;
        REQUIRE(both([&](Simulation& s) { return s.update(next, 8); }) == 8);
        require_all_same({47, 7, 8, 30, 31, 22, 1});
    }
    SECTION("history 0 keeps every frame again") {
        Parameters next = bounded.parameters();
        next.animation.history = 0;
        bounded.update(next, 0);
        for (int k = 0; k < frames; ++k) {
            bounded.frame(k);
        }
        REQUIRE(bounded.kept_frames() == frames);
    }
}

TEST_CASE("history: the kinematic model and a bound of 2", "[history]") {
    Parameters p = io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/fig-4-11.json");
    p.animation.frames = 30;
    Simulation all(p);
    p.animation.history = 2;
    Simulation two(p);
    two.frame(29);
    REQUIRE(two.kept_frames() == 2);
    for (int k : {3, 17, 29, 0}) {
        require_same(two.frame(k), all.frame(k));
        REQUIRE(two.kept_frames() <= 2);
    }
}

TEST_CASE("history: presets read, write and check animation.history", "[history][preset]") {
    REQUIRE(io::load_preset("").animation.history == 0);
    REQUIRE(io::load_preset("", {"animation.history=64"}).animation.history == 64);
    Parameters p;
    p.animation.history = 128;
    const nlohmann::json doc = io::parameters_to_json(p);
    REQUIRE(doc["animation"]["history"] == 128);
    REQUIRE(io::parameters_from_json(doc, "doc").animation.history == 128);
    for (const char* bad : {"-1", "1", "2.5", "100001", "\"all\""}) {
        INFO(bad);
        try {
            io::load_preset("", {std::string("animation.history=") + bad});
            FAIL("accepted animation.history=" << bad);
        } catch (const io::PresetError& e) {
            const std::string what = e.what();
            REQUIRE(what.find("'animation.history'") != std::string::npos);
            REQUIRE(what.find("expected") != std::string::npos);
        }
    }
}

TEST_CASE("soak: 100,000 steps of the default flower with collision detection, history 64",
          "[soak][slow]") {
    const int bound = 64;
    Parameters p = default_with_collisions(1, bound);
    const int steps = soak_steps();
    const int frames = steps / p.physics.substeps;
    p.animation.frames = frames;
    REQUIRE(frames <= 100000);
    Simulation sim(p);

    // The bound on coordinates: as in tests/properties.cpp, from the targets (the flower's
    // kinematic growth) over the run: the reach from the origin plus six springs stretched
    // to their limit, doubled.
    double reach = 0.0, size = 0.0;
    for (int s = 0; s <= 64; ++s) {
        const double t = sim.time_of(frames - 1) * s / 64.0;
        for (int k = 0; k < p.petal.count; ++k) {
            const PetalTargets tg = petal_targets(p, sim.growth(), static_cast<std::size_t>(k), t);
            for (std::size_t a = 0; a < 16; ++a) {
                reach = std::max(reach, tg.position[a].norm());
                for (std::size_t b = a + 1; b < 16; ++b) {
                    size = std::max(size, (tg.position[a] - tg.position[b]).norm());
                }
            }
        }
    }
    const double coordinate_bound = 2.0 * (reach + 6.0 * (1.0 + p.physics.stretch_limit) * size);

    const int quarter = frames / 4;
    std::size_t bytes_first = 0, bytes_last = 0, rss_quarter = 0, rss_start = 0;
    int most_kept = 0;
    double farthest = 0.0;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < frames; ++k) {
        const Flower& f = sim.frame(k);
        REQUIRE(sim.error().empty());
        REQUIRE(f.frame == k);
        for (const PetalState& petal : f.petals) {
            for (std::size_t q = 0; q < 16; ++q) {
                REQUIRE(petal.patch.p[q].allFinite());
                REQUIRE(petal.velocity[q].allFinite());
                farthest = std::max(farthest, petal.patch.p[q].norm());
            }
        }
        REQUIRE(farthest <= coordinate_bound);
        most_kept = std::max(most_kept, sim.kept_frames());
        REQUIRE(sim.kept_frames() <= bound);
        const std::size_t bytes = sim.history_bytes();
        if (k == bound) {
            rss_start = rss_bytes();
        }
        if (k < quarter) {
            bytes_first = std::max(bytes_first, bytes);
        } else if (k >= frames - quarter) {
            bytes_last = std::max(bytes_last, bytes);
        }
        if (k == quarter) {
            rss_quarter = rss_bytes();
        }
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t rss_end = rss_bytes();
    WARN("soak: " << steps << " steps (" << frames << " frames) in " << seconds
                  << " s; frames kept at most " << most_kept << "; history bytes, most in the "
                  << "first quarter " << bytes_first << ", in the last " << bytes_last
                  << (kAsan ? "; heap in use after " : "; RSS after ") << bound << " frames "
                  << rss_start / 1024 << " KiB, after "
                  << "a quarter " << rss_quarter / 1024 << " KiB, at the end " << rss_end / 1024
                  << " KiB; farthest point " << farthest << " cm (bound " << coordinate_bound
                  << ")");
    REQUIRE(most_kept == bound);
    REQUIRE(bytes_last <= bytes_first + bytes_first / 4);
    REQUIRE(rss_end <= rss_quarter + (std::size_t{32} << 20));
}
