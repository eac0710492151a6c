// The range of every user-settable parameter, in one place: the preset and scene validators
// (src/io/preset.cpp, src/io/scene.cpp) refuse a value outside it, the app's panel
// (src/app/panel.cpp) clamps its sliders to it, and the property test (tests/properties.cpp)
// draws random parameter sets across it. Units as in parameters.hpp.
#pragma once

#include "anthesis/parameters.hpp"
#include "anthesis/surface_walk.hpp"

#include <array>

namespace anthesis::ranges {

// A closed interval [lo, hi] (open_low: (lo, hi]).
struct Range {
    double lo, hi;
    bool open_low = false;
    constexpr bool contains(double x) const { return x <= hi && (open_low ? x > lo : x >= lo); }
};
struct IntRange {
    int lo, hi;
    constexpr bool contains(int x) const { return x >= lo && x <= hi; }
};

// One growth channel's initial and final values: [lo, hi]; with initial_positive (the
// factors, where the initial value is the bud) the initial value is in (0, hi].
struct ChannelRange {
    double lo, hi;
    bool initial_positive;
    constexpr Range initial() const {
        return initial_positive ? Range{0.0, hi, true} : Range{lo, hi, false};
    }
    constexpr Range final_value() const { return Range{lo, hi, false}; }
};

// ---- animation --------------------------------------------------------------------------
inline constexpr IntRange kFrames{1, 100000};
inline constexpr Range kInterval{0.0, 3600.0, true};  // s between frames
// AnimationParams::history: 0 (keep every frame) or at least 2 (the bud and one more).
inline constexpr IntRange kHistory{0, 100000};
inline constexpr int kHistoryLeast = 2;

// ---- petals and centre ------------------------------------------------------------------
inline constexpr IntRange kPetals{1, 89};
inline constexpr Range kNesting{0.0, 0.5};
inline constexpr IntRange kSeeds{0, 5000};
// The petal's outline (PetalOutline) and its variation (PetalVariation).
inline constexpr IntRange kOutlineTeeth{1, kOutlineTeethMax};
inline constexpr Range kOutlineDepth{0.0, kOutlineDepthMax};  // of the length
inline constexpr Range kVariationLength{0.0, 0.5};            // ± share of the growth
inline constexpr Range kVariationTwist{0.0, 45.0};            // ± degrees
inline constexpr Range kVariationDroop{0.0, 60.0};            // degrees
// The panel's matrix editor clamps a control point coordinate to ±this (cm); presets take
// any finite number.
inline constexpr double kControlPoint = 100.0;
inline constexpr std::array<ChannelRange, 5> kPetalChannels{{
    {0.0, 10.0, true},      // length factor
    {0.0, 10.0, true},      // width factor
    {-10.0, 10.0, true},    // curvature factor (negative bends the cup the other way)
    {-90.0, 180.0, false},  // opening, degrees
    {0.0, 1000.0, false},   // mass, g
}};
// The sepal whorl (SepalParams): its count, nesting and channels as the petals'; its turn
// of the petals' divergence, and how far out and down it stands, cm.
inline constexpr IntRange kSepals{1, 89};
inline constexpr Range kSepalTurn{-1.0, 1.0};
inline constexpr Range kSepalOutset{0.0, 5.0};
inline constexpr Range kSepalDrop{0.0, 5.0};
inline constexpr std::array<ChannelRange, 3> kCentreChannels{{
    {0.0, 10.0, true},   // spacing D, cm
    {-1.0, 1.0, false},  // cone height per seed, cm
    {0.0, 5.0, true},    // seed radius, cm
}};
inline constexpr Range kChannelRate{0.0, 100.0};  // the logistic rate l, per s
// The florets' wave (FloretParams), s.
inline constexpr Range kFloretStart{0.0, 1000.0};
inline constexpr Range kFloretDuration{0.0, 1000.0};
inline constexpr Range kFloretOpenTime{0.01, 1000.0};

// ---- stem -------------------------------------------------------------------------------
inline constexpr ChannelRange kStemLength{0.0, 100.0, false};  // cm, initial and final
inline constexpr Range kStemRadius{0.01, 5.0};                 // cm
inline constexpr Range kStemBend{0.0, 90.0};                   // degrees
// ---- stamens ----------------------------------------------------------------------------
inline constexpr IntRange kStamens{1, 2000};
inline constexpr Range kStamenRing{0.0, 1.0};        // of the petals' ring radius
inline constexpr Range kStamenLength{0.01, 20.0};    // cm
inline constexpr Range kStamenSpread{0.0, 90.0};     // degrees
inline constexpr Range kFilamentRadius{0.001, 0.5};  // cm
inline constexpr Range kAntherSize{0.001, 1.0};      // cm
inline constexpr Range kPistilHeight{0.0, 20.0};     // cm

// ---- look -------------------------------------------------------------------------------
inline constexpr Range kColourChannel{0.0, 1.0};  // each of a colour's r, g, b
inline constexpr Range kEyeSize{0.0, 1.0};        // of the petal's length
inline constexpr Range kMarginWidth{0.0, 0.5};    // of the half-width
inline constexpr Range kVeins{0.0, 1.0};
inline constexpr Range kTranslucency{0.0, 1.0};
inline constexpr Range kBackPaler{0.0, 1.0};
inline constexpr Range kHueVariation{0.0, 0.5};
inline constexpr IntRange kSpots{0, 2000};
inline constexpr Range kSpotSize{0.001, 0.1};     // of the petal's length
inline constexpr Range kBudAmount{0.0, 1.0};      // look.petal.bud.amount
inline constexpr Range kSpotExtent{0.0, 1.0};     // from, to (of the length), spread
inline constexpr Range kMidribWidth{0.0, 1.0};    // of the half-width
inline constexpr Range kMidribLength{0.01, 1.0};  // of the length

// ---- render -----------------------------------------------------------------------------
inline constexpr IntRange kTessellation{kMinSteps, kMaxSteps};

// ---- physics ----------------------------------------------------------------------------
inline constexpr IntRange kSubsteps{1, 1000};
inline constexpr Range kSpringStiffness{0.0, 1e7};  // dyn/cm
inline constexpr Range kSpringDamping{0.0, 1e5};    // dyn·s/cm
inline constexpr Range kHinge{0.0, 1e7};            // dyn/cm
inline constexpr double kGravityLength = 1e5;       // |gravity| at most, cm/s²
inline constexpr Range kDamping{0.0, 1000.0};       // per s
// A gravity vector brought within kGravityLength, its direction kept (the panel's three
// fields can together exceed it). Scaling a vector to a length L can come out a last bit
// longer than L, which the validator would refuse: it is then shortened until it is not.
inline Vec3 clamp_gravity(Vec3 g) {
    const double n = g.norm();
    if (!(n > kGravityLength)) {
        return g;
    }
    g *= kGravityLength / n;
    while (g.norm() > kGravityLength) {
        g *= 1.0 - 1e-15;
    }
    return g;
}
inline constexpr Range kStretchLimit{0.0, 10.0};  // Provot's τ; 0 = off
inline constexpr Range kMassBias{0.0, 10.0};
inline constexpr Range kWiltAge{0.0, 1e6};  // s
inline constexpr Range kWiltRate{0.0, 100.0};
inline constexpr Range kWiltLeft{0.0, 1.0};  // stiffness and curvature left
inline constexpr Range kFallAge{0.0, 1e6};   // s
inline constexpr Range kFallStagger{0.0, 1e4};
inline constexpr Range kFallDrag{0.0, 1000.0};
inline constexpr Range kFallGround{-1000.0, 1000.0};  // cm
inline constexpr Range kFallFriction{0.0, 1.0};

// ---- collision --------------------------------------------------------------------------
inline constexpr IntRange kDepth{0, 6};
inline constexpr IntRange kLeafSteps{1, 32};
inline constexpr Range kClearance{0.0, 1.0};      // cm
inline constexpr Range kFitnessWeight{0.0, 1e9};  // k1, k2, k3
inline constexpr Range kPenalty{0.0, 1e8};        // dyn/cm
inline constexpr Range kCatchUp{0.0, 10.0};       // extra clock speed while behind
inline constexpr IntRange kPopulation{2, 4096};
inline constexpr IntRange kGenerations{1, 100000};
inline constexpr Range kProbability{0.0, 1.0};  // crossover, mutation, opposite
inline constexpr IntRange kTournament{1, 64};
inline constexpr IntRange kStall{0, 100000};
inline constexpr Range kStallTolerance{0.0, 1e9};  // fitness units

// ---- scenes -----------------------------------------------------------------------------
// What a scene file may hold (src/io/scene.cpp refuses a value outside it), and the spans of
// the panel's scene section (src/app/panel/scene.cpp), named ...Slider (sliders and drags alike):
// each inside the file's range, narrower so that a slider stays usable. A value read from a
// file may lie beyond its slider (a phyllotaxis garden turns its flowers 137.5° apart, far
// past one turn); the panel clamps it only when that slider is moved.
// The scene's timeline: animation.frames, .interval and .history as a preset's (kFrames,
// kInterval, kHistory, kHistoryLeast).
inline constexpr IntRange kThreads{0, 256};  // worker threads; 0: every core
// cm: each coordinate of a flower's position and of an obstacle's centre.
inline constexpr Range kSceneCoordinate{-1e5, 1e5};
inline constexpr Range kSceneCoordinateSlider{-1000.0, 1000.0};  // Position, Centre
// Degrees: a flower's turn about the vertical and a box's.
inline constexpr Range kYaw{-1e6, 1e6};
inline constexpr Range kYawSlider{-180.0, 180.0};
// A flower's scale, and each end of a garden's scale range.
inline constexpr Range kFlowerScale{0.0, 100.0, true};
inline constexpr Range kFlowerScaleSlider{0.1, 10.0};  // Scale, the garden's Scale range
// s: a flower's delay and a garden's largest delay. The panel's Delay slider spans the
// scene's duration (0 .. interval·(frames − 1), at least one interval), so has no constant.
inline constexpr Range kDelay{0.0, 1e6};
inline constexpr Range kGardenDelaySlider{0.0, 3600.0};  // the garden's Delay up to
// cm: a sphere's radius, and each of a box's width, depth and height.
inline constexpr Range kSphereRadius{0.0, 1e5, true};
inline constexpr Range kSphereRadiusSlider{0.05, 100.0};
inline constexpr Range kBoxSize{0.0, 1e5, true};
inline constexpr Range kBoxSizeSlider{0.05, 200.0};  // the panel keeps each half at least 0.025
// cm: the ground plane's height (world z).
inline constexpr Range kGroundHeight{-1e5, 1e5};
inline constexpr Range kGroundHeightSlider{-1000.0, 1000.0};
// The garden generator: how many flowers, how far apart, the random layout's area and the
// phyllotaxis layout's dome (cm), the layout's seed.
inline constexpr IntRange kGardenCount{1, 1000};
inline constexpr IntRange kGardenCountSlider{1, 100};
inline constexpr Range kGardenSpacing{0.0, 1e5, true};
inline constexpr Range kGardenSpacingSlider{0.5, 200.0};
inline constexpr Range kGardenArea{0.0, 1e5, true};  // width and depth
inline constexpr Range kGardenAreaSlider{1.0, 1000.0};
inline constexpr Range kGardenDome{-1e5, 1e5};  // no slider: a file's only
// A file takes any non-negative 64-bit seed; the panel's integer field, 0 to a million.
inline constexpr IntRange kGardenSeedSlider{0, 1000000};

}  // namespace anthesis::ranges
