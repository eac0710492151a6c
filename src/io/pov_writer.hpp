// POV-Ray 3.7 scenes: every petal as POV-Ray's own bicubic_patch with the same 16 control
// points, so POV-Ray evaluates the very surfaces Anthesis draws; seeds as spheres; the
// camera, light and image size of the headless render of that frame; obstacles as
// POV-Ray spheres and boxes.
#pragma once

#include "anthesis/flower.hpp"
#include "anthesis/obstacle.hpp"

#include <string>
#include <vector>

namespace anthesis::io {

struct PovCamera {
    Vec3 eye;
    Vec3 target;
    double vertical_fov_deg = 35.0;
    Vec3 key_dir{0, 0, 1};   // towards the key light (the renderer's lights_for)
    Vec3 fill_dir{0, 0, 1};  // towards the fill light
    int width = 960;         // the image the scene is framed for
    int height = 720;
};

struct PovColours {
    Vec3 background{0.13, 0.14, 0.17};  // sRGB, as the OpenGL renderer's
    Vec3 base{0.93, 0.88, 0.55};
    Vec3 tip{0.92, 0.38, 0.55};
    Vec3 seed{0.62, 0.42, 0.10};
    Vec3 obstacle{0.62, 0.64, 0.68};  // the renderer's obstacle grey
};

std::string pov_text(const Flower& flower, const PovCamera& camera, const PovColours& colours,
                     const std::vector<Obstacle>& obstacles = {});
void write_pov(const std::string& path, const Flower& flower, const PovCamera& camera,
               const PovColours& colours, const std::vector<Obstacle>& obstacles = {});

}  // namespace anthesis::io
