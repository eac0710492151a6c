// POV-Ray 3.7 scenes: every petal as POV-Ray's own bicubic_patch with the same 16 control
// points, so POV-Ray evaluates the very surfaces Anthesis draws; seeds as spheres; the
// camera, light and image size of the headless render of that frame; obstacles as
// POV-Ray spheres and boxes.
#pragma once

#include "anthesis/florets.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/obstacle.hpp"
#include "anthesis/solid_mesh.hpp"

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
    Vec3 bract{0.30, 0.45, 0.16};     // the plain look's sepals: a fixed green
};

// The natural look in POV-Ray (MODEL.md §18): what the OpenGL renderer's natural look
// draws, in POV-Ray's own terms. Colours sRGB.
struct PovNatural {
    bool enabled = false;
    Vec3 sun_dir{0, 0, 1};  // towards the sun
    double sun_intensity = 2.0;
    Vec3 sky_zenith{0.38, 0.58, 0.86}, sky_horizon{0.82, 0.87, 0.92};
    Vec3 ground{0.24, 0.29, 0.15};
    double ground_height = -8.0;  // cm
    double haze_far = 140.0;      // cm: the distance at which the ground is lost in the haze
    // The petal's colour map over its (s, t) (uv_mapping on each bicubic_patch: u = t,
    // v = s), its veins and its light through from behind (back-side diffuse).
    Vec3 base, middle, tip, margin, eye;
    double eye_size = 0.0, margin_width = 0.06, veins = 0.35, translucency = 0.5;
    // The vein map, `vein_width` × `vein_height` values 0..1 with s down the rows: written
    // beside the scene as <scene>.veins.png (none when empty).
    int vein_width = 0, vein_height = 0;
    std::vector<float> vein_values;
    // The band along the midrib (none at width 0) and the spots: a map of the vein map's
    // size, written beside the scene as <scene>.spots.png (none when empty).
    Vec3 midrib{0.72, 0.80, 0.35}, spot{0.42, 0.05, 0.12};
    double midrib_width = 0.0, midrib_length = 0.5;
    // The petals' green in the bud (PetalBud): a layer of it over each petal by its
    // amount times petal_bud_fade (none at 0).
    Vec3 bud{0.47, 0.60, 0.26};
    double bud_amount = 0.0;
    std::vector<float> spot_values;
    bool petaloid_sepals = false;  // the sepals take the petals' texture (tepals)
    // The other organs: florets (each a floret_mesh of its stage), stem and receptacle.
    std::vector<Floret> florets;
    Vec3 floret_bud, floret_open, floret_pollen, floret_spent;
    SolidMesh stem, receptacle, receptacle_floor;  // (the floor under the disc's florets)
    Vec3 stem_colour, receptacle_colour, receptacle_floor_colour;
    SolidMesh filaments, anthers, pistil;  // stamens.hpp, when the preset has them
    Vec3 filament_colour, anther_colour, pistil_colour;
    Vec3 bract{0.30, 0.45, 0.16};  // the sepals (or bracts)
    bool radiosity = false;        // POV-Ray's global illumination: slower, softer
};

// `veins_file`, `spots_file`: the names the scene reads the vein and spot maps from (beside
// it), when there are any.
std::string pov_text(const Flower& flower, const PovCamera& camera, const PovColours& colours,
                     const std::vector<Obstacle>& obstacles = {}, const PovNatural& natural = {},
                     const std::string& veins_file = "", const std::string& spots_file = "");
// Writes the scene, and with the natural look's vein and spot maps the PNGs beside it
// (<path without .pov>.veins.png, .spots.png), each atomically: all of them or none.
void write_pov(const std::string& path, const Flower& flower, const PovCamera& camera,
               const PovColours& colours, const std::vector<Obstacle>& obstacles = {},
               const PovNatural& natural = {});

}  // namespace anthesis::io
