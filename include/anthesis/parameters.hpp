// Every user-settable parameter, with its default and unit. Presets (src/io) read and
// write this struct; the library never touches files.
#pragma once

#include "anthesis/bezier_patch.hpp"

namespace anthesis {

struct PetalParams {
    // The bud petal's 16 control points, row by row from the base, in centimetres, in the
    // petal's frame: x across the width, y the depth (curvature), z along the length.
    BezierPatch control_points;
};

struct RenderParams {
    int tessellation = 32;        // forward-differencing steps per side, 1..512
    bool control_net = false;     // the thesis's "Bicubic patch": the control net as lines
    bool control_points = false;  // the thesis's "show control points": markers
};

struct Parameters {
    PetalParams petal;
    RenderParams render;
};

}  // namespace anthesis
