// Every user-settable parameter, with its default and unit. Presets (src/io) read and
// write this struct; the library never touches files.
#pragma once

#include "anthesis/bezier_patch.hpp"
#include "anthesis/petal_shape.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace anthesis {

// One growth channel: the thesis's "initial", "final" and "constant" (THESIS.md app. A).
struct ChannelParams {
    double initial = 1.0;
    double final_value = 1.0;
    double rate = 0.5;  // logistic rate l, per second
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
        {1.0, 1.6, 1.2},     // length factor
        {1.0, 1.45, 1.1},    // width factor
        {1.0, 0.45, 1.0},    // curvature (depth) factor: below 1, the petal flattens
        {-12.0, 70.0, 1.1},  // opening angle, degrees
        {0.2, 1.0, 1.0},     // mass, g
    }};
    ChannelParams& operator[](PetalChannel c) { return channels[static_cast<std::size_t>(c)]; }
    const ChannelParams& operator[](PetalChannel c) const {
        return channels[static_cast<std::size_t>(c)];
    }
};

struct PetalParams {
    int count = 5;                         // petals, placed by phyllotaxis, 1..89
    PetalShape shape = PetalShape::Ovate;  // the shape the control points came from
    // The bud petal's 16 control points, row by row from the base, in centimetres, in the
    // petal's frame: x across the width, y the depth (towards the axis), z along the length.
    BezierPatch control_points = petal_shape(PetalShape::Ovate);
    PetalGrowthParams growth;
};

// The flower centre (THESIS.md ch. 3): seeds by θ = k·137.5°, r = D·√k, rising to a cone
// of height h·k at the centre; D, h and the seed radius grow on their own channels.
enum class CentreChannel { Spacing, ConeHeight, SeedRadius };
inline constexpr std::array<std::string_view, 3> kCentreChannelNames{"spacing", "cone_height",
                                                                     "seed_radius"};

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
};

// The thesis's "Animation frames": how many, and the time between them.
struct AnimationParams {
    int frames = 240;        // 1..100000
    double interval = 0.05;  // seconds of growth between frames
};

struct RenderParams {
    int tessellation = 32;        // forward-differencing steps per side, 1..512
    bool control_net = false;     // the thesis's "Bicubic patch": the control net as lines
    bool control_points = false;  // the thesis's "show control points": markers
};

struct Parameters {
    std::string description;  // one line for people: what the preset shows
    std::uint64_t seed = 1;   // every random choice comes from this
    AnimationParams animation;
    PetalParams petal;
    CentreParams centre;
    RenderParams render;
};

}  // namespace anthesis
