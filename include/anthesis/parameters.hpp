// Every user-settable parameter, with its default and unit. Presets (src/io) read and
// write this struct; the library never touches files. The defaults are the shipped default
// preset's (assets/presets/default.json, every field but the description: tests/preset.cpp
// compares them field by field), so a preset's left-out field means what the default
// flower has.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/genetic_algorithm.hpp"
#include "anthesis/petal_outline.hpp"
#include "anthesis/petal_shape.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace anthesis {

// One growth channel: the thesis interface's "initial", "final" and "constant" (MODEL.md §4.5).
struct ChannelParams {
    double initial = 1.0;
    double final_value = 1.0;
    double rate = 0.5;  // logistic rate l, per second
    bool operator==(const ChannelParams&) const = default;
};

// The five petal channels. Length, width and curvature are factors of the bud petal's
// extent (1 = the bud as drawn); opening is the hinge angle at the base in degrees
// (negative leans the petal in over the centre, 0 upright, positive open outwards); mass
// is the petal's mass in grams (used by the physics model).
enum class PetalChannel { Length, Width, Curvature, Opening, Mass };
inline constexpr std::array<std::string_view, 5> kPetalChannelNames{"length", "width", "curvature",
                                                                    "opening", "mass"};

struct PetalGrowthParams {
    std::array<ChannelParams, 5> channels{{
        {1.0, 1.6, 1.2},   // length factor
        {1.0, 2.9, 1.1},   // width factor
        {1.0, 0.9, 1.0},   // curvature (depth) factor: below 1, the petal flattens
        {0.0, 70.0, 1.1},  // opening angle, degrees
        {0.2, 1.0, 1.0},   // mass, g
    }};
    ChannelParams& operator[](PetalChannel c) { return channels[static_cast<std::size_t>(c)]; }
    const ChannelParams& operator[](PetalChannel c) const {
        return channels[static_cast<std::size_t>(c)];
    }
};

// The default bud petal (the default preset's): the ovate shape at half its width and depth,
// a slender petal that nests in the bud. The merged base's −0 is written 0, as in the file.
inline BezierPatch slender_ovate_petal() {
    BezierPatch patch = petal_shape(PetalShape::Ovate);
    for (Vec3& q : patch.p) {
        q.x() = q.x() == 0.0 ? 0.0 : 0.5 * q.x();
        q.y() = q.y() == 0.0 ? 0.0 : 0.5 * q.y();
    }
    return patch;
}

// Seeded variation between the petals (MODEL.md §20.2), so that no two are alike: each
// petal draws its own numbers from Parameters::seed and its index, the same every run.
// All of it grows in as the petal opens (the bud is as the shape gives it): the length's
// share of the growth, a twist of the tip about the petal's midline, and a droop that
// bends it further out towards the tip.
struct PetalVariation {
    double length = 0.0;     // ± this share of the growth in length, 0..0.5
    double twist_deg = 0.0;  // ± degrees the tip turns about the midline, 0..45
    double droop_deg = 0.0;  // 0 to this many degrees the tip bends further out, 0..60
    bool operator==(const PetalVariation&) const = default;
};

struct PetalParams {
    int count = 5;                         // petals, placed by phyllotaxis, 1..89
    PetalShape shape = PetalShape::Ovate;  // the shape the control points came from
    // The bud is nested in priority order: each later petal is scaled about the
    // receptacle's centre at least this much smaller than the one before it, and further in
    // steps of this size until it meets none of the earlier ones. 0 (no nesting)..0.5.
    // The scale fades as the petal opens (kinematic_growth.hpp nest_at). It needs a bud
    // that can nest (narrow petals that do not lean over the axis); the default and the
    // collision presets use it.
    double nesting = 0.02;
    // The bud petal's 16 control points, row by row from the base, in centimetres, in the
    // petal's frame: x across the width, y the depth (towards the axis), z along the length.
    BezierPatch control_points = slender_ovate_petal();
    PetalGrowthParams growth;
    PetalOutline outline;  // the tip's trim: entire (none), notched, toothed, fringed
    PetalVariation variation;
};

// The default sepal (MODEL.md §6.6): an ovate patch with a pointed tip, its middle
// bellied out (−y, away from the axis) and its tip curled in over the petals' bud (+y),
// narrow enough that five of them stand apart in the bud.
inline BezierPatch ovate_sepal() {
    return detail::symmetric_patch({detail::RowSpec{0, 0, 0, 0, 0, 0},
                                    detail::RowSpec{0.42, 0.18, -0.05, -0.15, 1.0, 1.1},
                                    detail::RowSpec{0.4, 0.18, -0.1, -0.25, 2.5, 2.7},
                                    detail::RowSpec{0.03, 0.01, 0.4, 0.4, 4.1, 4.2}});
}

// A composite head's involucral bract: long, narrow and pointed (a merged tip), bellied
// out a little and its tip curled in over the rays.
inline BezierPatch lanceolate_bract() {
    return detail::symmetric_patch({detail::RowSpec{0, 0, 0, 0, 0, 0},
                                    detail::RowSpec{0.28, 0.11, -0.02, -0.1, 1.0, 1.05},
                                    detail::RowSpec{0.24, 0.1, -0.05, -0.14, 2.4, 2.5},
                                    detail::RowSpec{0, 0, 0.35, 0.35, 3.9, 3.9}});
}

// The bud control points a named shape gives a sepal: the ovate sepal, the lanceolate
// bract, or the petal's shape of that name for the others.
inline BezierPatch sepal_shape(PetalShape shape) {
    switch (shape) {
        case PetalShape::Ovate:
        case PetalShape::User:
            return ovate_sepal();
        case PetalShape::Lanceolate:
            return lanceolate_bract();
        default:
            return petal_shape(shape);
    }
}

// The sepals' growth (MODEL.md §6.6): they open first — their opening channel runs
// faster than the petals' and bends them back past horizontal — and grow little.
inline PetalGrowthParams sepal_growth() {
    PetalGrowthParams g;
    g.channels = {{
        {1.0, 1.2, 1.2},   // length factor
        {1.0, 1.6, 1.2},   // width factor
        {1.0, 0.5, 1.2},   // curvature (depth) factor: the curled tip straightens
        {0.0, 95.0, 1.8},  // opening angle, degrees: past horizontal, bent back
        {0.1, 0.3, 1.0},   // mass, g
    }};
    return g;
}

// The sepals, or a composite head's involucral bracts (phyllaries): a second whorl of
// green patches outside the petals (MODEL.md §6.6). Every field of PetalParams means
// for a sepal what it means for a petal (count 1..89, the shape its control points came
// from, the bud's nesting, the bud control points in the sepal's frame, the five growth
// channels), so every per-petal function serves the sepals through sepal_whorl(). The
// whorl stands `outset` cm outside the petal ring and `drop` cm below it, turned about
// the axis by `turn` of the petals' divergence (0.5: between successive petals).
struct SepalParams : PetalParams {
    bool enabled = false;
    double turn = 0.5;    // of the petals' divergence, −1..1
    double outset = 0.1;  // cm outside the petal ring, 0..5
    double drop = 0.06;   // cm below it, 0..5

    SepalParams() {
        count = 5;
        shape = PetalShape::Ovate;
        nesting = 0.0;
        control_points = ovate_sepal();
        growth = sepal_growth();
    }
};

// Where a whorl's organs stand against the petal ring (kinematic_growth.hpp
// petal_base_at): turned about the axis by `turn_deg`, `outset` cm further out and `drop`
// cm lower. Zero for the petals; sepal_whorl() sets it from SepalParams.
struct WhorlPlacement {
    double turn_deg = 0.0;
    double outset = 0.0;
    double drop = 0.0;
    bool operator==(const WhorlPlacement&) const = default;
};

// The flower centre (MODEL.md §3.2–3.3): seeds by θ = k·137.5°, r = D·√k, rising to a cone
// of height h·N at the centre (seed k at h·(N + 1 − k)); D, h and the seed radius grow on
// their own channels.
enum class CentreChannel { Spacing, ConeHeight, SeedRadius };
inline constexpr std::array<std::string_view, 3> kCentreChannelNames{"spacing", "cone_height",
                                                                     "seed_radius"};

// The disc florets (MODEL.md §19.1) open in a wave from the rim inwards: the floret at
// normalised radius ρ = r/r_rim (seed k of N: ρ = √(k/N)) opens at start + (1 − ρ)·duration
// seconds of animation, sheds pollen for open_time, then is spent. Drawing only: the seeds
// and the petals do not depend on it.
struct FloretParams {
    bool enabled = true;     // false: the head is drawn as seeds
    double start = 4.0;      // s, when the outermost florets open, 0..1000
    double duration = 6.0;   // s the wave takes from the rim to the centre, 0..1000
    double open_time = 3.0;  // s a floret stays open (pollen) before it is spent, 0.01..1000
    bool operator==(const FloretParams&) const = default;
};

struct CentreParams {
    int seeds = 150;  // 0..5000
    std::array<ChannelParams, 3> channels{{
        {0.05, 0.11, 1.1},     // spacing D, cm
        {0.0005, 0.002, 1.1},  // cone height h per seed, cm
        {0.04, 0.09, 1.1},     // seed radius, cm
    }};
    ChannelParams& operator[](CentreChannel c) { return channels[static_cast<std::size_t>(c)]; }
    const ChannelParams& operator[](CentreChannel c) const {
        return channels[static_cast<std::size_t>(c)];
    }
    FloretParams florets;
};

// The stem (MODEL.md §19.3): a tube from its foot up to the underside of the head, which it
// meets vertically. Its length grows on a channel of its own like the petals' (cm); its foot
// leans bend_deg away from under the head, in a direction drawn from Parameters::seed.
// Drawing only: the petals and seeds do not depend on it.
struct StemParams {
    bool enabled = true;
    ChannelParams length{2.0, 8.0, 0.8};  // cm, initial and final 0..100
    double radius = 0.15;                 // cm, the grown stem's, 0.01..5
    double bend_deg = 12.0;               // degrees the foot leans from under the head, 0..90
    bool operator==(const StemParams&) const = default;
};

// Stamens and the pistil (MODEL.md §19.5), for flowers that are not composite heads: a
// ring of filaments between the pistil and the petals, each with an anther, leaning out
// and lengthening as the petals open. Drawing only, like the stem.
struct StamenParams {
    bool enabled = false;
    int count = 60;            // 1..2000
    double inner = 0.3;        // the ring they stand in, shares of the petals' ring radius,
    double outer = 0.75;       //   0..1, inner ≤ outer
    double length = 0.8;       // cm, a grown filament, 0.01..20
    double spread_deg = 40.0;  // degrees the outer ones lean out once open, 0..90
    double filament = 0.012;   // cm, a filament's radius, 0.001..0.5
    double anther = 0.05;      // cm, an anther's half-length, 0.001..1
    double pistil = 0.5;       // cm, the pistil's height (0: none), 0..20
    // Each anther hinged at its middle across the filament's tip (a lily's), instead of
    // standing on it along the filament.
    bool versatile = false;
    bool operator==(const StamenParams&) const = default;
};

// How the organs are coloured (MODEL.md §19.4): sRGB, each channel 0..1. Plain data for
// the renderer and the exporters; nothing simulated depends on it.
using Colour = std::array<double, 3>;

// One channel to the nearest k/255 (0..255), and a colour of three: what a preset's
// "#rrggbb" holds, so that a colour saved and loaded again is the same, the defaults too.
inline constexpr int colour_byte(double x) {
    return x <= 0.0 ? 0 : x >= 1.0 ? 255 : static_cast<int>(x * 255.0 + 0.5);
}
inline constexpr Colour srgb(double r, double g, double b) {
    return {colour_byte(r) / 255.0, colour_byte(g) / 255.0, colour_byte(b) / 255.0};
}

// A petal's spots (MODEL.md §20.4), as a lily's tepals carry them: `count` seeded marks
// scattered over the inner face between `from` and `to` of its length and within `spread`
// of its half-width, thinning out and shrinking towards the tip; the largest has radius
// `size` (of the petal's length), a little longer along the petal than across.
struct PetalSpots {
    int count = 0;  // about how many, 0 (none)..2000
    Colour colour = srgb(0.42, 0.05, 0.12);
    double size = 0.014;           // radius of the largest, of the length, 0.001..0.1
    double from = 0.08, to = 0.6;  // along the length, 0..1, from < to
    double spread = 0.7;           // of the half-width, 0..1
    bool operator==(const PetalSpots&) const = default;
};

// A band of colour along the midrib from the base (a lily's green nectary furrow): `width`
// of the half-width at the base (0: none), narrowing to a point at `length` of the petal.
struct PetalMidrib {
    Colour colour = srgb(0.72, 0.80, 0.35);
    double width = 0.0;   // 0..1
    double length = 0.5;  // 0.01..1
    bool operator==(const PetalMidrib&) const = default;
};

// A petal's green while it is in the bud (MODEL.md §20.5): mixed over its colour map by
// `amount` (0 none, 1 all green) while it is closed, fading as it opens (petal_bud_fade in
// flower.hpp), as a lily's or an anemone's bud is green before it colours.
struct PetalBud {
    Colour colour = srgb(0.47, 0.60, 0.26);
    double amount = 0.0;
    bool operator==(const PetalBud&) const = default;
};

struct PetalLook {
    Colour base = srgb(0.9529, 0.9059, 0.6353);    // at the petal's base
    Colour middle = srgb(0.9490, 0.6431, 0.7686);  // half way along
    Colour tip = srgb(0.8863, 0.4039, 0.6039);
    Colour margin = srgb(0.8980, 0.4353, 0.6353);  // the rim
    Colour eye = srgb(0.45, 0.20, 0.05);           // the basal blotch
    double eye_size = 0.0;                         // of the length the blotch covers, 0..1
    double margin_width = 0.06;                    // of the half-width the rim takes, 0..0.5
    double veins = 0.45;                           // vein contrast, 0..1
    double translucency = 0.55;                    // light through the petal from behind, 0..1
    double back = 0.18;                            // how much paler the outer side is, 0..1
    double hue_variation = 0.02;                   // seeded hue spread between petals, 0..0.5
    PetalMidrib midrib;
    PetalSpots spots;
    PetalBud bud;
    bool operator==(const PetalLook&) const = default;
};

struct FloretLook {
    Colour bud = srgb(0.4902, 0.6039, 0.1961);
    Colour open = srgb(0.9412, 0.7529, 0.1647);
    Colour pollen = srgb(0.9725, 0.8627, 0.3137);
    Colour spent = srgb(0.5412, 0.4157, 0.1020);
    bool operator==(const FloretLook&) const = default;
};

struct LookParams {
    PetalLook petal;
    FloretLook florets;
    Colour bract = srgb(0.30, 0.45, 0.16);
    // The sepal whorl coloured as the petals, with their colour map, midrib and spots
    // (tepals: a lily's outer three) instead of the bract's green.
    bool petaloid_sepals = false;
    Colour filament = srgb(0.93, 0.90, 0.62);
    Colour anther = srgb(0.96, 0.76, 0.12);
    Colour pistil = srgb(0.62, 0.74, 0.25);
    Colour stem = srgb(0.3333, 0.5412, 0.2078);
    Colour receptacle = srgb(0.3725, 0.5412, 0.2000);
    bool operator==(const LookParams&) const = default;
};

// The thesis's "Animation frames": how many, and the time between them.
struct AnimationParams {
    int frames = 240;        // 1..100000
    double interval = 0.05;  // seconds of growth between frames
    // The most frames the simulation keeps (its history): 0 keeps every frame computed (the
    // default); else at least 2. Beyond it the frame farthest from the one computed is
    // dropped (never the bud, frame 0), and a frame asked for again is recomputed from the
    // nearest kept frame before it, to the same state (Simulation::frame).
    int history = 0;
};

// How the renderer lights and colours the flower: natural (sky, sun and shadow, the
// petals' colour map and veins) or plain (the thesis's figures: a gradient on slate).
enum class RenderLook { Natural, Plain };
inline constexpr std::array<std::pair<RenderLook, std::string_view>, 2> kRenderLookNames{{
    {RenderLook::Natural, "natural"},
    {RenderLook::Plain, "plain"},
}};

struct RenderParams {
    RenderLook look = RenderLook::Natural;
    int tessellation = 32;        // forward-differencing steps per side, 1..512
    bool control_net = false;     // the thesis's "Bicubic patch": the control net as lines
    bool control_points = false;  // the thesis's "show control points": markers
};

// The physics model (MODEL.md §7–§8): the petal's control points as masses on springs,
// driven by growth forces and gravity, integrated with implicit Euler. Units: g, cm, s
// (forces in dyn = g·cm/s²).
enum class Integrator { Implicit, Symplectic };
inline constexpr std::array<std::pair<Integrator, std::string_view>, 2> kIntegratorNames{{
    {Integrator::Implicit, "implicit"},
    {Integrator::Symplectic, "symplectic"},
}};

// One type of spring (structural, shear or flexion): on or off, its stiffness and the
// damping along it.
struct SpringTypeParams {
    bool enabled = true;
    double stiffness = 400.0;  // dyn per cm of stretch, 0..1e7
    double damping = 2.0;      // dyn per cm/s of stretching speed, 0..1e5
    bool operator==(const SpringTypeParams&) const = default;
};

// The growth forces u·a_grow of the length, width, curvature and opening channels: which
// act (the thesis's fig. 6.4 keeps only the length force).
inline constexpr std::array<std::string_view, 4> kGrowthForceNames{"length", "width", "curvature",
                                                                   "opening"};

// End of the life-cycle: from `age` seconds the petal wilts — its springs soften towards
// `stiffness` of their strength and its cup flattens towards `curvature` of its depth, both
// at `rate` per second — and gravity makes it droop.
struct WiltParams {
    bool enabled = false;
    double age = 14.0;       // s, when wilting starts
    double rate = 0.6;       // per s
    double stiffness = 0.3;  // what is left of the springs' stiffness, 0..1
    double curvature = 0.3;  // what is left of the cup's depth, 0..1
    bool operator==(const WiltParams&) const = default;
};

// At `age` (plus `stagger` per petal, in phyllotactic order) a petal detaches and falls
// under gravity, slowed by air (`drag`, per second), to the ground plane, where it rests.
struct FallParams {
    bool enabled = false;
    double age = 20.0;      // s
    double stagger = 0.6;   // s between successive petals
    double drag = 6.0;      // per s
    double ground = -4.0;   // cm, the height of the ground plane
    double friction = 0.8;  // of the sliding speed lost per contact step, 0..1
    bool operator==(const FallParams&) const = default;
};

struct PhysicsParams {
    bool enabled = true;  // false: the kinematic model (MODEL.md §5.4)
    Integrator integrator = Integrator::Implicit;
    int substeps = 4;  // integration steps per frame; time step = interval / substeps
    SpringTypeParams structural{true, 4000.0, 20.0};
    SpringTypeParams shear{true, 2000.0, 10.0};
    SpringTypeParams flexion{true, 6000.0, 10.0};
    // The points next to the base are held at their targets by this stiffness: the petal's
    // attachment, which carries the opening angle (dyn/cm).
    double hinge = 3000.0;
    Vec3 gravity{0.0, 0.0, -981.0};  // cm/s²
    double damping = 2.0;            // viscous, per s (−damping·m·v on every mass)
    double stretch_limit = 0.1;      // Provot's τ: no spring ends longer than (1 + τ)·L0
    // The petal's mass is shared over its 16 points with the four inner points weighing
    // (1 + mass_bias) times the others (the thesis: "biased towards the centre").
    double mass_bias = 0.5;
    std::array<bool, 4> growth_forces{true, true, true, true};  // kGrowthForceNames
    WiltParams wilt;
    FallParams fall;
    bool operator==(const PhysicsParams&) const = default;
};

// Collision detection and avoidance (MODEL.md §11–§12): each frame, petals in priority
// order try to grow; where a petal would meet another (MODEL.md §12.1), a genetic algorithm
// chooses which growth components (4 bits per control point) it may use, minimising
// F = k1·S1 + k2·S2 + k3·S3; or, for comparison, penalty springs push offending points
// apart.
// Detect only finds and flags collisions (to see where petals cross) without avoiding them.
enum class CollisionResponse { GeneticAlgorithm, Penalty, Detect };
inline constexpr std::array<std::pair<CollisionResponse, std::string_view>, 3> kResponseNames{{
    {CollisionResponse::GeneticAlgorithm, "ga"},
    {CollisionResponse::Penalty, "penalty"},
    {CollisionResponse::Detect, "detect"},
}};

struct CollisionParams {
    bool enabled = false;
    CollisionResponse response = CollisionResponse::GeneticAlgorithm;
    int depth = 3;            // de Casteljau subdivisions of each patch in the hierarchy, 0..6
    int leaf_steps = 4;       // forward-differencing steps per side of a leaf, 1..32
    double clearance = 0.0;   // cm: avoidance keeps petals at least this far apart, 0..1
    double k1 = 100.0;        // weight of S1, the colliding points
    double k2 = 1.0;          // weight of S2, velocity matching with the adjacent petal (per cm)
    double k3 = 0.01;         // weight of S3, flower centring (per cm)
    double penalty = 2000.0;  // the penalty response's stiffness, dyn per cm of penetration
    // Held growth is made up: a point's clock that the GA held back runs this much faster
    // than the flower's while it is free (1: up to twice as fast), until it has caught up.
    // 0 keeps the thesis's plain delay, where a petal held early never reaches its goal.
    double catch_up = 1.0;
    // A petal whose last frame's genome still keeps it clear keeps it, with no search
    // (resting contact, where the GA would run every frame to find much the same); false
    // runs the GA every frame it meets something, as the thesis does.
    bool keep_genome = true;
    GaParams ga;  // the defaults of genetic_algorithm.hpp, which are this GA's
    bool operator==(const CollisionParams&) const = default;
};

struct Parameters {
    std::string description;  // one line for people: what the preset shows
    std::uint64_t seed = 1;   // every random choice comes from this
    AnimationParams animation;
    PetalParams petal;
    CentreParams centre;
    RenderParams render;
    PhysicsParams physics;
    CollisionParams collision;
    StemParams stem;
    StamenParams stamens;
    LookParams look;
    SepalParams sepals;
    // Set only in a sepal whorl's own parameters (sepal_whorl()): where its organs stand.
    WhorlPlacement placement;
};

// Whether going from parameters a to b changes the flower from its start (the bud,
// the counts, the outline and the petals' variation, initial values, the interval, the
// seed), not only from a later frame. The
// florets, the stem and the look are drawn from each frame as it is: none of them enters.
inline bool structure_differs(const Parameters& a, const Parameters& b) {
    if (a.seed != b.seed || a.animation.interval != b.animation.interval ||
        a.petal.count != b.petal.count || a.petal.shape != b.petal.shape ||
        a.petal.nesting != b.petal.nesting || a.centre.seeds != b.centre.seeds ||
        a.physics.enabled != b.physics.enabled || !(a.petal.outline == b.petal.outline) ||
        !(a.petal.variation == b.petal.variation)) {
        return true;
    }
    for (std::size_t k = 0; k < 16; ++k) {
        if (a.petal.control_points.p[k] != b.petal.control_points.p[k]) {
            return true;
        }
    }
    for (std::size_t c = 0; c < a.petal.growth.channels.size(); ++c) {
        if (a.petal.growth.channels[c].initial != b.petal.growth.channels[c].initial) {
            return true;
        }
    }
    for (std::size_t c = 0; c < a.centre.channels.size(); ++c) {
        if (a.centre.channels[c].initial != b.centre.channels[c].initial) {
            return true;
        }
    }
    // The sepals' bud and placement (their finals and rates change from a frame on).
    const SepalParams &sa = a.sepals, &sb = b.sepals;
    if (sa.enabled != sb.enabled) {
        return true;
    }
    if (sa.enabled) {
        if (sa.count != sb.count || sa.shape != sb.shape || sa.nesting != sb.nesting ||
            sa.turn != sb.turn || sa.outset != sb.outset || sa.drop != sb.drop ||
            sa.control_points.p != sb.control_points.p) {
            return true;
        }
        for (std::size_t c = 0; c < sa.growth.channels.size(); ++c) {
            if (sa.growth.channels[c].initial != sb.growth.channels[c].initial) {
                return true;
            }
        }
    }
    return false;
}

}  // namespace anthesis
