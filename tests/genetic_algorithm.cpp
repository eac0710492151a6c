#include "anthesis/genetic_algorithm.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>

using anthesis::GaParams;
using anthesis::Genome;

namespace {

double zeros(const Genome& g) {  // OneMax as a minimum: the number of 0 bits
    double z = 0;
    for (auto b : g) {
        z += b == 0;
    }
    return z;
}

}  // namespace

TEST_CASE("genetic_algorithm: OneMax on 64 bits at population 32 within 200 generations") {
    GaParams p;
    p.population = 32;
    p.generations = 200;
    p.stall = 0;
    p.target = 0;
    int solved = 0;
    const int seeds = 100;
    for (int seed = 0; seed < seeds; ++seed) {
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
        const auto r = anthesis::run_ga(64, p, zeros, rng);
        solved += r.best_fitness == 0;
        CHECK(r.best.size() == 64);
        // Elitism: the best never gets worse from one generation to the next.
        for (std::size_t g = 1; g < r.best_per_generation.size(); ++g) {
            CHECK(r.best_per_generation[g] <= r.best_per_generation[g - 1]);
            CHECK(r.mean_per_generation[g] >= r.best_per_generation[g]);
        }
    }
    INFO(solved << " of " << seeds << " seeds solved");
    CHECK(solved >= 95);
}

TEST_CASE("genetic_algorithm: roulette selection solves OneMax too") {
    GaParams p;
    p.population = 32;
    p.generations = 400;
    p.selection = anthesis::Selection::Roulette;
    p.stall = 0;
    p.target = 0;
    int solved = 0;
    for (int seed = 0; seed < 20; ++seed) {
        std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
        solved += anthesis::run_ga(64, p, zeros, rng).best_fitness == 0;
    }
    CHECK(solved >= 18);
}

TEST_CASE("genetic_algorithm: crossover and mutation keep the length and obey their rates") {
    std::mt19937_64 rng(7);
    // Single-point crossover of all-0 and all-1: each child is a prefix of one parent and
    // the suffix of the other, with the cut in 1..n−1, spread evenly.
    std::vector<int> cuts(64, 0);
    for (int trial = 0; trial < 20000; ++trial) {
        Genome a(64, 0), b(64, 1);
        anthesis::crossover(a, b, rng);
        REQUIRE(a.size() == 64);
        REQUIRE(b.size() == 64);
        std::size_t cut = 0;
        while (cut < 64 && a[cut] == 0) {
            ++cut;
        }
        REQUIRE(cut >= 1);
        REQUIRE(cut <= 63);
        for (std::size_t k = 0; k < 64; ++k) {
            REQUIRE(a[k] == (k < cut ? 0 : 1));
            REQUIRE(b[k] == (k < cut ? 1 : 0));
        }
        ++cuts[cut];
    }
    const double expected = 20000.0 / 63;
    for (int c = 1; c < 64; ++c) {
        CHECK(std::abs(cuts[static_cast<std::size_t>(c)] - expected) < 5 * std::sqrt(expected));
    }
    // Bit-flip mutation: flips ~ Binomial(n·trials, p), within 5 standard deviations.
    for (double p : {0.01, 0.1, 0.5}) {
        long flips = 0;
        const int trials = 2000;
        for (int t = 0; t < trials; ++t) {
            Genome g(64, 1);
            const int f = anthesis::mutate(g, p, rng);
            REQUIRE(g.size() == 64);
            REQUIRE(zeros(g) == f);
            flips += f;
        }
        const double n = 64.0 * trials, mean = n * p, sd = std::sqrt(n * p * (1 - p));
        INFO("p " << p << ": " << flips << " flips, expected " << mean);
        CHECK(std::abs(static_cast<double>(flips) - mean) < 5 * sd);
    }
    // The opposite-direction perturbation turns one whole group over.
    Genome g(64, 1);
    anthesis::turn_over(g, 4, rng);
    CHECK(zeros(g) == 4);
    std::size_t first = 0;
    while (g[first] == 1) {
        ++first;
    }
    CHECK(first % 4 == 0);
    for (std::size_t k = first; k < first + 4; ++k) {
        CHECK(g[k] == 0);
    }
}

TEST_CASE("genetic_algorithm: the crossover probability is obeyed") {
    // With a fitness that rewards nothing, count how many children differ from both
    // parents' patterns: population of all-0 / all-1 genomes, one generation.
    GaParams p;
    p.population = 2;
    p.generations = 1;
    p.mutation = 0;
    p.opposite = 0;
    p.stall = 0;
    for (double pc : {0.0, 0.3, 1.0}) {
        p.crossover = pc;
        int crossed = 0, pairs = 0;
        for (int seed = 0; seed < 3000; ++seed) {
            std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
            std::vector<Genome> seen;
            auto record = [&](const Genome& g) {
                seen.push_back(g);
                return 0.0;
            };
            anthesis::run_ga(16, p, record, rng, {Genome(16, 0), Genome(16, 1)});
            // evaluations: 2 parents, then 2 children
            REQUIRE(seen.size() == 4);
            for (std::size_t c = 2; c < 4; ++c) {
                const double z = zeros(seen[c]);
                crossed += (z != 0 && z != 16) ? 1 : 0;
            }
            ++pairs;
        }
        // Parents are drawn with replacement: a pair of two different parents (p = 1/2)
        // crossed gives mixed children.
        const double rate = crossed / (2.0 * pairs);
        INFO("crossover " << pc << ": mixed children " << rate);
        CHECK(std::abs(rate - pc * 0.5) < 0.03);
    }
}

TEST_CASE("genetic_algorithm: the same seed gives the same run, another seed another") {
    GaParams p;
    p.population = 16;
    p.generations = 30;
    p.stall = 0;
    auto fitness = [](const Genome& g) {  // a rugged one: pairs of bits must differ
        double f = 0;
        for (std::size_t k = 0; k + 1 < g.size(); k += 2) {
            f += g[k] == g[k + 1];
        }
        return f;
    };
    std::mt19937_64 a(42), b(42), c(43);
    const auto ra = anthesis::run_ga(48, p, fitness, a);
    const auto rb = anthesis::run_ga(48, p, fitness, b);
    const auto rc = anthesis::run_ga(48, p, fitness, c);
    CHECK(ra.best == rb.best);
    CHECK(ra.best_per_generation == rb.best_per_generation);
    CHECK(ra.mean_per_generation == rb.mean_per_generation);
    CHECK(ra.mean_per_generation != rc.mean_per_generation);
}

TEST_CASE("genetic_algorithm: stops when the best stalls or the target is reached") {
    GaParams p;
    p.population = 8;
    p.generations = 1000;
    p.stall = 5;
    p.tolerance = 0.0;  // any gain resets the stall count
    std::mt19937_64 rng(1);
    const auto flat = anthesis::run_ga(
        8, p, [](const Genome&) { return 1.0; }, rng);
    CHECK(flat.generations == 5);
    p.stall = 0;
    p.target = 0;
    const auto seeded = anthesis::run_ga(8, p, zeros, rng, {Genome(8, 1)});
    CHECK(seeded.generations == 0);  // the seed already meets the target
    CHECK(seeded.best == Genome(8, 1));
    CHECK(seeded.evaluations == 8);
}

TEST_CASE("genetic_algorithm: gains within the stall tolerance count as stalled") {
    // Fitness: a thousandth per set bit. Every generation finds a slightly better best, so
    // with no tolerance the stall rule never fires early; with a tolerance of 1 no gain
    // counts and the run stops after `stall` generations, as on a flat fitness.
    GaParams p;
    p.population = 16;
    p.generations = 40;
    p.stall = 5;
    const auto tiny = [](const Genome& g) {
        return 1e-3 * static_cast<double>(std::count(g.begin(), g.end(), 1));
    };
    std::mt19937_64 a(3), b(3);
    p.tolerance = 0.0;
    const auto strict = anthesis::run_ga(64, p, tiny, a);
    p.tolerance = 1.0;
    const auto loose = anthesis::run_ga(64, p, tiny, b);
    CHECK(strict.generations > 5);
    CHECK(loose.generations == 5);
    CHECK(loose.best_fitness >= strict.best_fitness);
}

TEST_CASE("genetic_algorithm: a fitness that stops at the cutoff gives the same run") {
    // BoundedFitness: a child gets the worst parent's fitness as its cutoff and may answer
    // any value between the cutoff and its fitness once it knows it is no better. The run
    // must be the same bit for bit: best, every generation's best and mean, generations.
    // Checked for both selections and with a stall rule, against the plain fitness, with
    // the cutoff answered as low as allowed (the cutoff itself).
    auto rugged = [](const Genome& g) {  // pairs of bits must differ, weighted by position
        double f = 0;
        for (std::size_t k = 0; k + 1 < g.size(); k += 2) {
            f += (g[k] == g[k + 1]) * (1.0 + 0.01 * static_cast<double>(k));
        }
        return f;
    };
    int cut = 0, children = 0;
    for (auto selection : {anthesis::Selection::Tournament, anthesis::Selection::Roulette}) {
        for (int seed = 0; seed < 40; ++seed) {
            GaParams p;
            p.population = 12;
            p.generations = 25;
            p.stall = seed % 2 == 0 ? 0 : 5;
            p.tolerance = 0.0;  // the stall rule counts every gain, however small
            p.selection = selection;
            std::mt19937_64 a(static_cast<std::uint64_t>(seed)), b(a);
            const auto plain = anthesis::run_ga(48, p, rugged, a, {Genome(48, 1)});
            int evaluated = 0;
            const anthesis::BoundedFitness bounded = [&](const Genome& g, double cutoff) {
                // The initial population is evaluated whole; the cutoff is finite after.
                if (++evaluated <= p.population) {
                    REQUIRE(std::isinf(cutoff));
                } else {
                    REQUIRE(std::isfinite(cutoff));
                    ++children;
                }
                const double f = rugged(g);
                if (f >= cutoff) {
                    ++cut;
                    return cutoff;
                }
                return f;
            };
            const auto early = anthesis::run_ga(48, p, bounded, b, {Genome(48, 1)});
            REQUIRE(early.best == plain.best);
            REQUIRE(early.best_fitness == plain.best_fitness);
            REQUIRE(early.best_per_generation == plain.best_per_generation);
            REQUIRE(early.mean_per_generation == plain.mean_per_generation);
            REQUIRE(early.generations == plain.generations);
        }
    }
    INFO(cut << " of " << children << " children answered with the cutoff");
    CHECK(cut > children / 4);  // the case is exercised, often
}
