// The Collision detection section: detection, the GA's settings, and what the GA did in the
// frame shown (its fitness plot and the genome grid).
#include "app/panel/sections.hpp"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace anthesis::app {

namespace {

// The exact checker's intersecting petal pairs for the frame shown, computed once per frame
// (and again after an edit); kept while a point is dragged, to keep the drag smooth.
void update_exact_pairs(AppState& state, const Flower& flower) {
    const SceneFrame* drawn = state.snapshot.frame.get();
    if (state.exact_of == drawn) {
        return;
    }
    if (state.drag && state.exact_of != nullptr) {
        return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    // At kExactCheckSteps a side: the surfaces sampled as the hierarchy samples them, the
    // resolution at which "no collision" is claimed.
    state.exact_pairs = exact_collisions(flower);
    state.exact_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.exact_of = drawn;
}

// "0-1, 2-4, ..." for a list of petal pairs, at most `limit` of them.
std::string pair_list(const std::vector<std::pair<int, int>>& pairs, std::size_t limit = 24) {
    std::string text;
    for (std::size_t k = 0; k < pairs.size() && k < limit; ++k) {
        if (k > 0) {
            text += ", ";
        }
        text += std::to_string(pairs[k].first) + "-" + std::to_string(pairs[k].second);
    }
    if (pairs.size() > limit) {
        text += std::string(", ... (") + std::to_string(pairs.size() - limit) + " more)";
    }
    return text;
}

// Best and mean fitness per generation of one petal's GA run this frame, overlaid on one
// scale: best in orange, mean in blue.
void fitness_plot(const PetalState& petal) {
    std::vector<float> best, mean;
    best.reserve(petal.ga_best.size() + 1);
    mean.reserve(petal.ga_mean.size() + 1);
    for (double f : petal.ga_best) {
        best.push_back(static_cast<float>(f));
    }
    for (double f : petal.ga_mean) {
        mean.push_back(static_cast<float>(f));
    }
    if (best.size() == 1) {  // the initial population only: a flat line
        best.push_back(best.front());
    }
    if (mean.size() == 1) {
        mean.push_back(mean.front());
    }
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (const std::vector<float>* v : {&best, &mean}) {
        for (float f : *v) {
            if (std::isfinite(f)) {
                lo = std::min(lo, f);
                hi = std::max(hi, f);
            }
        }
    }
    if (!(lo <= hi)) {
        lo = 0.0f;
        hi = 1.0f;
    }
    const bool flat = hi - lo <= 1e-6f * std::max(1.0f, std::abs(hi));
    const float shown_lo = lo, shown_hi = hi;
    // A flat run sits in the middle; otherwise a small margin above and below.
    const float pad = flat ? 0.01f * std::max(1.0f, std::abs(hi)) : 0.06f * (hi - lo);
    lo -= pad;
    hi += pad;
    const ImVec4 best_colour(1.0f, 0.62f, 0.18f, 1.0f), mean_colour(0.45f, 0.7f, 1.0f, 1.0f);
    const ImVec2 size(ImGui::GetContentRegionAvail().x, 120.0f);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const int n = static_cast<int>(std::max(best.size(), mean.size()));
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "F per generation, %d generations", n - 1);
    ImGui::PushStyleColor(ImGuiCol_PlotLines, mean_colour);
    ImGui::PlotLines("##ga_mean", mean.data(), static_cast<int>(mean.size()), 0, overlay, lo, hi,
                     size);
    ImGui::PopStyleColor();
    ImGui::SetCursorScreenPos(at);
    ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_PlotLines, best_colour);
    ImGui::PlotLines("##ga_best", best.data(), static_cast<int>(best.size()), 0, nullptr, lo, hi,
                     size);
    ImGui::PopStyleColor(2);
    tooltip(
        "The fitness F = k1*S1 + k2*S2 + k3*S3 (to minimise) of the population's best "
        "genome (orange) and its mean (blue) per generation; generation 0 is the initial "
        "population, which holds the all-ones genome 'grow everywhere'. Survival is elitist, "
        "so the best never rises.");
    ImGui::TextColored(best_colour, "best %.7g -> %.7g",
                       petal.ga_best.empty() ? 0.0 : petal.ga_best.front(),
                       petal.ga_best.empty() ? 0.0 : petal.ga_best.back());
    ImGui::SameLine();
    ImGui::TextColored(mean_colour, "  mean %.7g -> %.7g",
                       petal.ga_mean.empty() ? 0.0 : petal.ga_mean.front(),
                       petal.ga_mean.empty() ? 0.0 : petal.ga_mean.back());
    if (flat) {
        ImGui::TextDisabled("flat: every generation's best and mean are %.6g", shown_lo);
    } else {
        ImGui::TextDisabled("scale: F from %.6g (bottom) to %.6g (top)", shown_lo, shown_hi);
    }
}

// The genome the GA chose for one petal, per control point: four characters, length,
// width, curvature, opening, 1 = grows this frame, 0 = held. Cells with a held channel are
// shaded amber; colliding points are written in red.
void genome_grid(const PetalState& petal) {
    if (!begin_patch_table("genome")) {
        return;
    }
    const char* channels[4] = {"length", "width", "curvature", "opening"};
    for (int i = 3; i >= 0; --i) {  // tip at the top, as the petal stands
        patch_row(i);
        for (int j = 0; j < 4; ++j) {
            const std::size_t k = static_cast<std::size_t>(i * 4 + j);
            ImGui::TableSetColumnIndex(j + 1);
            char code[5] = "1111";
            bool held = false;
            for (std::size_t c = 0; c < 4; ++c) {
                const std::size_t bit = k * 4 + c;
                if (bit < petal.genome.size() && petal.genome[bit] == 0) {
                    code[c] = '0';
                    held = true;
                }
            }
            if (held) {
                ImGui::TableSetBgColor(ImGuiTableBgTarget_CellBg, IM_COL32(150, 105, 20, 150));
            }
            if (petal.colliding[k]) {
                ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s !", code);
            } else {
                ImGui::TextUnformatted(code);
            }
            if (ImGui::IsItemHovered()) {
                ImGui::BeginTooltip();
                ImGui::Text("P%d%d%s", i, j, petal.colliding[k] ? ": its region collides" : "");
                const std::array<double, 4> lag =
                    k < petal.lag.size() ? petal.lag[k] : std::array<double, 4>{};
                for (std::size_t c = 0; c < 4; ++c) {
                    ImGui::Text("%-9s %s, held %.3f s in all", channels[c],
                                code[c] == '1' ? "grows" : "held ", lag[c]);
                }
                ImGui::EndTooltip();
            }
        }
    }
    ImGui::EndTable();
}
}  // namespace

// Collision detection and avoidance (MODEL.md §11–§12; the thesis interface's "Enable
// collision detection"): the switches, the GA's parameters, and what it did in the frame shown.
namespace {

// The shipped defaults the tooltips name (Parameters{} is the default preset).
const CollisionParams kDefaults{};

std::string shown_default(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
}

}  // namespace

void collision_section(AppState& state) {
    CollisionParams& col = state.params.collision;
    GaParams& ga = col.ga;
    bool changed = false;
    // In a scene, the scene's switch turns detection on for every flower.
    const bool scene_detects = state.is_scene() && state.doc.scene.collision;
    changed |= ImGui::Checkbox(state.is_scene() ? "Collision detection for this flower##ga"
                                                : "Enable collision detection (K)##ga",
                               &col.enabled);
    tooltip(
        "Each frame, petals in priority order try to grow; where one would meet a petal "
        "already placed, the genetic algorithm chooses which growth directions (4 bits per "
        "control point) it may use this frame (thesis ch. 7). Key: K");
    if ((col.enabled || scene_detects) && !state.params.physics.enabled) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f),
                           "Avoidance needs the physics model (Physics > Model): with the "
                           "kinematic model, detection still runs and marks colliding points, "
                           "but nothing holds growth.");
        ImGui::PopTextWrapPos();
    }

    const Flower& flower = state.edited();
    update_exact_pairs(state, flower);
    const ImVec4 bad(1.0f, 0.4f, 0.35f, 1.0f), good(0.6f, 0.9f, 0.6f, 1.0f);
    ImGui::TextColored(state.exact_pairs.empty() ? good : bad,
                       "Intersecting petal pairs (exact): %zu", state.exact_pairs.size());
    tooltip(("The ground truth for the frame shown: every pair of petals whose surfaces (" +
             std::to_string(kExactCheckSteps) +
             " forward-differencing steps a side) intersect, by an exact triangle test. Computed "
             "once per frame shown.")
                .c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("(%.1f ms)", state.exact_ms);
    if (!state.exact_pairs.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextColored(bad, "  %s", pair_list(state.exact_pairs).c_str());
        ImGui::PopTextWrapPos();
    }
    if (col.enabled || scene_detects) {
        ImGui::Text("Touching pairs (hierarchy): %zu", flower.collisions.size());
        tooltip(
            "Petal pairs the detection hierarchy found touching in this frame: convex hulls of "
            "control points (GJK), de Casteljau subdivision to the depth below, triangle "
            "leaves. It is conservative: hulls can touch where the surfaces do not.");
        if (!flower.collisions.empty()) {
            ImGui::PushTextWrapPos(0.0f);
            ImGui::TextDisabled("  %s", pair_list(flower.collisions).c_str());
            ImGui::PopTextWrapPos();
        }
    } else {
        ImGui::TextDisabled("Touching pairs (hierarchy): detection is off");
    }

    subheading("Response");
    int response = col.response == CollisionResponse::GeneticAlgorithm ? 0 : 1;
    changed |= ImGui::RadioButton("genetic algorithm", &response, 0);
    tooltip(
        "Thesis ch. 7: a GA over genomes of 64 bits (length, width, curvature, opening per "
        "control point; 1 = grows this frame) minimising F = k1*S1 + k2*S2 + k3*S3");
    ImGui::SameLine();
    changed |= ImGui::RadioButton("penalty springs", &response, 1);
    tooltip(
        "For comparison: no GA; penalty springs push the offending points apart, with the "
        "stiffness below");
    col.response = response == 0 ? CollisionResponse::GeneticAlgorithm : CollisionResponse::Penalty;
    const bool is_ga = col.response == CollisionResponse::GeneticAlgorithm;

    subheading("Genetic algorithm");
    if (!is_ga) {
        ImGui::BeginDisabled();
    }
    ImGui::PushItemWidth(200.0f);
    auto int_slider = [&](const char* label, int& value, ranges::IntRange range, bool logarithmic,
                          const char* help) {
        const int lo = range.lo, hi = range.hi;
        int edited = value;
        ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
        if (logarithmic) {
            flags |= ImGuiSliderFlags_Logarithmic;
        }
        const bool moved = ImGui::SliderInt(label, &edited, lo, hi, "%d", flags);
        tooltip(help);
        if (moved) {
            value = std::clamp(edited, lo, hi);
            changed = true;
        }
    };
    int_slider("Population", ga.population, ranges::kPopulation, true,
               ("Genomes in the population, 2 to 4096. The GA runs per petal per frame, so "
                "it is kept small (default " +
                shown_default(kDefaults.ga.population) + ").")
                   .c_str());
    int_slider("Generations", ga.generations, ranges::kGenerations, true,
               ("At most this many generations per run, 1 to 100000 (default " +
                shown_default(kDefaults.ga.generations) + ")")
                   .c_str());
    changed |= slider("Crossover", ga.crossover, ranges::kProbability, "%.3f", false,
                      "Probability that a pair of parents is crossed (single-point crossover: "
                      "the children swap tails after a random cut)");
    changed |= slider("Mutation (per bit)", ga.mutation, ranges::kProbability, "%.4f", true,
                      "Probability per bit of a flip (bit-flip mutation); 1/64 = one bit per "
                      "genome on average");
    changed |= slider("Opposite direction", ga.opposite, ranges::kProbability, "%.3f", false,
                      "Probability per child of the thesis's perturbation 'to the opposite "
                      "growth direction': one control point's four bits all turned over");
    int selection = ga.selection == Selection::Tournament ? 0 : 1;
    const char* selections[2] = {"tournament", "roulette"};
    if (ImGui::Combo("Selection", &selection, selections, 2)) {
        ga.selection = selection == 0 ? Selection::Tournament : Selection::Roulette;
        changed = true;
    }
    tooltip(
        "How parents are chosen: the best of a few random contestants (tournament), or "
        "with probability growing with fitness (roulette wheel)");
    if (ga.selection != Selection::Tournament) {
        ImGui::BeginDisabled();
    }
    int_slider("Tournament size", ga.tournament, ranges::kTournament, false,
               "Contestants per tournament, 1 to 64: more is greedier (1: random parents)");
    if (ga.selection != Selection::Tournament) {
        ImGui::EndDisabled();
    }
    int_slider("Stall", ga.stall, ranges::kStall, true,
               "Stop after this many generations without a better best (0: never; run all "
               "the generations)");
    changed |= slider("Stall tolerance", ga.tolerance, ranges::kStallTolerance, "%.3g", true,
                      ("A best better by no more than this (in F) counts as no better for the "
                       "stall rule (default " +
                       shown_default(kDefaults.ga.tolerance) + "; 0: any gain resets it)")
                          .c_str());
    ImGui::PopItemWidth();

    subheading("Fitness F = k1*S1 + k2*S2 + k3*S3 (minimised)");
    ImGui::PushItemWidth(200.0f);
    changed |= slider("k1 (collisions)", col.k1, ranges::kFitnessWeight, "%.4g", true,
                      ("Weight of S1, the number of colliding control points: large, so "
                       "collisions are avoided at all costs (default " +
                       shown_default(kDefaults.k1) + ")")
                          .c_str());
    changed |= slider("k2 (velocity match)", col.k2, ranges::kFitnessWeight, "%.4g", true,
                      ("Weight of S2 = sum |D_i - D_j|, per cm: each point moves as far as the "
                       "matching point of the adjacent petal (velocity matching, default " +
                       shown_default(kDefaults.k2) + ")")
                          .c_str());
    changed |= slider("k3 (centring)", col.k3, ranges::kFitnessWeight, "%.4g", true,
                      ("Weight of S3 = sum |V_i . V_c|, per cm: points move perpendicular to "
                       "the horizontal line through the flower centre, so bases stay close and "
                       "tops open along it (flower centring, very small, default " +
                       shown_default(kDefaults.k3) + ")")
                          .c_str());
    changed |= slider("Catch-up", col.catch_up, ranges::kCatchUp, "%.2f", false,
                      "Growth the GA held back is made up: a held point's clock runs this much "
                      "faster than the flower's while it is free, until it has caught up (1 = "
                      "up to twice as fast, default; 0 = a petal held early stays behind)");
    changed |= ImGui::Checkbox("Keep a clear genome", &col.keep_genome);
    tooltip(
        "A petal whose last frame's genome still keeps it clear keeps it, with no search "
        "(resting contact); off, the GA runs every frame the petal meets something, as in "
        "the thesis (about twice the time on head-21 and sunflower)");
    ImGui::PopItemWidth();
    if (!is_ga) {
        ImGui::EndDisabled();
    }

    subheading("Detection");
    ImGui::PushItemWidth(200.0f);
    changed |= slider("Clearance (cm)", col.clearance, ranges::kClearance, "%.3f", false,
                      "Avoidance keeps petals at least this far apart, 0 to 1 cm");
    int_slider("Hierarchy depth", col.depth, ranges::kDepth, false,
               "De Casteljau subdivisions of each patch in the detection hierarchy, 0 to 6: "
               "deeper is tighter and slower (each level splits a patch in four)");
    int_slider("Leaf steps", col.leaf_steps, ranges::kLeafSteps, false,
               "Forward-differencing steps per side of a leaf, whose triangles are tested "
               "exactly, 1 to 32");
    if (is_ga) {
        ImGui::BeginDisabled();
    }
    changed |= slider("Penalty (dyn/cm)", col.penalty, ranges::kPenalty, "%.4g", true,
                      "The penalty response's stiffness: dyn per cm of penetration (with the "
                      "penalty response only)");
    if (is_ga) {
        ImGui::EndDisabled();
    }
    ImGui::PopItemWidth();
    if (reset_button("Reset collision settings to preset",
                     "Put back the collision settings of the preset the app started with.")) {
        col = state.defaults.collision;
        changed = true;
    }
    if (changed) {
        state.commit();
    }

    subheading("This frame");
    if (!col.enabled && !scene_detects) {
        ImGui::TextDisabled("Collision detection is off: the GA does not run");
        return;
    }
    const Flower& shown = state.edited();
    std::vector<int> ran;
    for (std::size_t p = 0; p < shown.petals.size(); ++p) {
        if (!shown.petals[p].ga_best.empty()) {
            ran.push_back(static_cast<int>(p));
        }
    }
    int colliding = 0;
    for (const PetalState& petal : shown.petals) {
        colliding +=
            static_cast<int>(std::count(petal.colliding.begin(), petal.colliding.end(), true));
    }
    ImGui::Text("Colliding control points: %d", colliding);
    tooltip(
        "Control points whose regions of the hierarchy collide; with Show control points "
        "(C) their markers are red");
    std::string kept;
    for (std::size_t p = 0; p < shown.petals.size(); ++p) {
        if (shown.petals[p].ga_best.empty() && shown.petals[p].genome.size() == 64) {
            kept += (kept.empty() ? "" : ", ") + std::to_string(p);
        }
    }
    if (!kept.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled("Kept the last frame's genome, still clear (no search): petal %s",
                            kept.c_str());
        ImGui::PopTextWrapPos();
        if (ran.empty()) {
            return;
        }
    }
    if (ran.empty()) {
        ImGui::PushTextWrapPos(0.0f);
        ImGui::TextDisabled(!(col.enabled || scene_detects)
                                ? "Collision detection is off: the GA does not run"
                            : !is_ga ? "The penalty response is chosen: the GA does not run"
                                     : "The GA did not run this frame: nothing would collide");
        ImGui::PopTextWrapPos();
        return;
    }
    if (std::find(ran.begin(), ran.end(), state.ga_petal) == ran.end()) {
        state.ga_petal = ran.front();
    }
    auto petal_name = [&shown](int p) {
        const PetalState& q = shown.petals[static_cast<std::size_t>(p)];
        return std::string("petal ") + std::to_string(p) + " (" +
               std::to_string(std::max<std::size_t>(q.ga_best.size(), 1) - 1) + " gen.)";
    };
    const std::string preview = petal_name(state.ga_petal);
    ImGui::SetNextItemWidth(170.0f);
    if (ImGui::BeginCombo("Petal", preview.c_str())) {
        for (int p : ran) {
            const std::string name = petal_name(p);
            if (ImGui::Selectable(name.c_str(), p == state.ga_petal)) {
                state.ga_petal = p;
            }
        }
        ImGui::EndCombo();
    }
    tooltip("The petals the GA ran for in this frame (those that would have collided), by index");
    ImGui::SameLine();
    ImGui::TextDisabled("GA ran for %zu of %zu petals", ran.size(), shown.petals.size());
    const PetalState& petal = shown.petals[static_cast<std::size_t>(state.ga_petal)];
    fitness_plot(petal);
    ImGui::TextUnformatted("Chosen genome: length, width, curvature, opening");
    tooltip(
        "Per control point (rows i from base to tip, columns j across), the genome's four "
        "bits: 1 = that channel grows this frame, 0 = held (shaded). A red '!' marks a "
        "colliding point. Hover a cell for how long each channel has been held.");
    genome_grid(petal);
}

}  // namespace anthesis::app
