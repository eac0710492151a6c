// A generic genetic algorithm over bit strings (MODEL.md §12.5; the thesis's app. A.3): a random
// initial population, a fitness to minimise, tournament or roulette selection,
// single-point crossover, bit-flip mutation and the thesis's "opposite direction"
// perturbation (a whole group of bits — one control point's growth directions — turned
// over), and elitist survival P = survive(P, P′): the best of parents and children
// together. It stops after G generations, when the best has stalled, or at a target.
// All randomness comes from the generator passed in, so a seed gives one run, bit for bit.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace anthesis {

using Genome = std::vector<std::uint8_t>;  // one 0/1 per bit

enum class Selection { Tournament, Roulette };

// The defaults are those of collision avoidance (CollisionParams::ga, the one GA Anthesis
// runs, and so the presets' collision.ga), given here once. It runs per petal per frame, so
// it is kept small: 16 genomes, at most 12 generations, stopping after 4 without a best
// better by more than 0.1 (a tenth of a cm of S2, a thousandth of one colliding point's
// k1: once the petal is clear, the generations after only polish the velocity matching by
// hundredths).
struct GaParams {
    int population = 16;           // individuals, 2..4096
    int generations = 12;          // at most, per run, 1..100000
    double crossover = 0.9;        // probability that a pair of parents is crossed
    double mutation = 1.0 / 64.0;  // probability per bit of a flip
    double opposite = 0.1;         // probability per child of turning one group over
    int group = 4;                 // bits per group (a control point's four channels)
    Selection selection = Selection::Tournament;
    int tournament = 2;      // contestants per tournament
    int stall = 4;           // stop after this many generations without a better
                             // best (0: never)
    double tolerance = 0.1;  // a best better by no more than this counts as stalled
    double target = -std::numeric_limits<double>::infinity();  // stop once reached
    bool operator==(const GaParams&) const = default;
};

// Uniform numbers from the generator's raw output (the standard distributions are not
// the same on every library, which would break determinism across platforms).
inline double unit_random(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
}
inline int index_random(std::mt19937_64& rng, int n) {  // [0, n)
    return static_cast<int>(unit_random(rng) * n);
}

// Single-point crossover: the children swap tails after a cut in 1..n−1.
inline void crossover(Genome& a, Genome& b, std::mt19937_64& rng) {
    if (a.size() < 2) {
        return;
    }
    const auto cut =
        static_cast<std::size_t>(1 + index_random(rng, static_cast<int>(a.size()) - 1));
    std::swap_ranges(a.begin() + static_cast<std::ptrdiff_t>(cut), a.end(),
                     b.begin() + static_cast<std::ptrdiff_t>(cut));
}

// Bit-flip mutation, each bit with probability p; returns how many flipped.
inline int mutate(Genome& g, double p, std::mt19937_64& rng) {
    int flips = 0;
    for (std::uint8_t& bit : g) {
        if (unit_random(rng) < p) {
            bit ^= 1U;
            ++flips;
        }
    }
    return flips;
}

// The thesis's perturbation "to the opposite growth direction": one random group of
// `group` bits (a control point's channels) inverted.
inline void turn_over(Genome& g, int group, std::mt19937_64& rng) {
    const int groups = static_cast<int>(g.size()) / std::max(1, group);
    if (groups == 0) {
        return;
    }
    const auto first = static_cast<std::size_t>(index_random(rng, groups) * group);
    for (std::size_t k = first; k < first + static_cast<std::size_t>(group); ++k) {
        g[k] ^= 1U;
    }
}

struct GaResult {
    Genome best;
    double best_fitness = std::numeric_limits<double>::infinity();
    std::vector<double> best_per_generation;  // index 0: the initial population
    std::vector<double> mean_per_generation;
    int generations = 0;  // run, after the initial population
    int evaluations = 0;
};

// A fitness that may stop early: fitness(genome, cutoff) is the genome's fitness, or, once
// it knows that fitness to be at least `cutoff`, any value v with cutoff ≤ v ≤ the
// fitness. A child is given the worst parent's fitness as its cutoff: one that does not
// beat it cannot survive (survival keeps the best n of parents and children, parents
// first on ties), and every value the run keeps is a survivor's, so a run with early
// stops is the same, bit for bit, as one without. The initial population is evaluated
// whole (cutoff +∞).
using BoundedFitness = std::function<double(const Genome&, double cutoff)>;

// Minimises fitness(genome) over genomes of `bits` bits. `seeds` join the initial
// population (the rest is random), e.g. the all-ones genome "grow everywhere".
inline GaResult run_ga(int bits, const GaParams& p, const BoundedFitness& fitness,
                       std::mt19937_64& rng, const std::vector<Genome>& seeds = {});

inline GaResult run_ga(int bits, const GaParams& p,
                       const std::function<double(const Genome&)>& fitness, std::mt19937_64& rng,
                       const std::vector<Genome>& seeds = {}) {
    return run_ga(bits, p, BoundedFitness([&](const Genome& g, double) { return fitness(g); }), rng,
                  seeds);
}

inline GaResult run_ga(int bits, const GaParams& p, const BoundedFitness& fitness,
                       std::mt19937_64& rng, const std::vector<Genome>& seeds) {
    const int n = std::max(2, p.population);
    std::vector<Genome> pop;
    pop.reserve(static_cast<std::size_t>(n));
    for (const Genome& s : seeds) {
        if (static_cast<int>(pop.size()) < n && static_cast<int>(s.size()) == bits) {
            pop.push_back(s);
        }
    }
    while (static_cast<int>(pop.size()) < n) {
        Genome g(static_cast<std::size_t>(bits));
        for (std::uint8_t& bit : g) {
            bit = static_cast<std::uint8_t>(rng() >> 63);
        }
        pop.push_back(std::move(g));
    }
    GaResult result;
    std::vector<double> fit(pop.size());
    auto evaluate = [&](const Genome& g, double cutoff) {
        ++result.evaluations;
        return fitness(g, cutoff);
    };
    for (std::size_t i = 0; i < pop.size(); ++i) {
        fit[i] = evaluate(pop[i], std::numeric_limits<double>::infinity());
    }
    auto record = [&]() {
        const auto best = std::min_element(fit.begin(), fit.end()) - fit.begin();
        if (fit[static_cast<std::size_t>(best)] < result.best_fitness) {
            result.best_fitness = fit[static_cast<std::size_t>(best)];
            result.best = pop[static_cast<std::size_t>(best)];
        }
        result.best_per_generation.push_back(result.best_fitness);
        result.mean_per_generation.push_back(std::accumulate(fit.begin(), fit.end(), 0.0) /
                                             static_cast<double>(fit.size()));
    };
    record();

    auto select = [&]() -> std::size_t {
        if (p.selection == Selection::Tournament) {
            std::size_t winner = static_cast<std::size_t>(index_random(rng, n));
            for (int k = 1; k < std::max(1, p.tournament); ++k) {
                const auto c = static_cast<std::size_t>(index_random(rng, n));
                if (fit[c] < fit[winner]) {
                    winner = c;
                }
            }
            return winner;
        }
        // Roulette for a minimum: each individual's share is how far it is below the worst.
        const double worst = *std::max_element(fit.begin(), fit.end());
        double total = 0.0;
        for (double f : fit) {
            total += worst - f + 1e-12;
        }
        double spin = unit_random(rng) * total;
        for (std::size_t i = 0; i < fit.size(); ++i) {
            spin -= worst - fit[i] + 1e-12;
            if (spin <= 0.0) {
                return i;
            }
        }
        return fit.size() - 1;
    };

    int stalled = 0;
    for (int gen = 1; gen <= p.generations; ++gen) {
        if (result.best_fitness <= p.target) {
            break;
        }
        std::vector<Genome> children;
        children.reserve(static_cast<std::size_t>(n));
        while (static_cast<int>(children.size()) < n) {
            Genome a = pop[select()], b = pop[select()];
            if (unit_random(rng) < p.crossover) {
                crossover(a, b, rng);
            }
            for (Genome* c : {&a, &b}) {
                mutate(*c, p.mutation, rng);
                if (unit_random(rng) < p.opposite) {
                    turn_over(*c, p.group, rng);
                }
            }
            children.push_back(std::move(a));
            if (static_cast<int>(children.size()) < n) {
                children.push_back(std::move(b));
            }
        }
        // survive(P, P′): the best n of parents and children, parents first on ties.
        std::vector<double> child_fit(children.size());
        const double worst_parent = *std::max_element(fit.begin(), fit.end());
        for (std::size_t i = 0; i < children.size(); ++i) {
            child_fit[i] = evaluate(children[i], worst_parent);
        }
        std::vector<std::size_t> order(pop.size() + children.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        auto fit_of = [&](std::size_t i) {
            return i < pop.size() ? fit[i] : child_fit[i - pop.size()];
        };
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return fit_of(a) < fit_of(b); });
        std::vector<Genome> next;
        std::vector<double> next_fit;
        for (int i = 0; i < n; ++i) {
            const std::size_t k = order[static_cast<std::size_t>(i)];
            next.push_back(k < pop.size() ? pop[k] : children[k - pop.size()]);
            next_fit.push_back(fit_of(k));
        }
        pop = std::move(next);
        fit = std::move(next_fit);
        const double before = result.best_fitness;
        record();
        result.generations = gen;
        stalled = result.best_fitness < before - p.tolerance ? 0 : stalled + 1;
        if (p.stall > 0 && stalled >= p.stall) {
            break;
        }
    }
    return result;
}

}  // namespace anthesis
