// The view both front ends start from, so the app's first frame and anthesis-render's
// image of the same preset match.
#pragma once

#include "anthesis/bud_nesting.hpp"
#include "anthesis/florets.hpp"
#include "anthesis/flower.hpp"
#include "anthesis/parameters.hpp"
#include "anthesis/petal_spots.hpp"
#include "anthesis/scene.hpp"
#include "anthesis/simulation.hpp"
#include "anthesis/stamens.hpp"
#include "anthesis/stem.hpp"
#include "anthesis/venation.hpp"
#include "io/pov_writer.hpp"
#include "render/camera.hpp"
#include "render/renderer.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace anthesis::render {

inline Camera default_camera(const Flower& flower) {
    Camera camera;
    camera.frame(flower.bounds());
    return camera;
}

// Frames the whole animation — the bud and the open flower together — so the camera holds
// still over a sequence and a single frame looks as it does within the sequence.
inline Camera default_camera(Simulation& sim) {
    Box3 box = sim.frame(0).bounds();
    box.extend(sim.frame(sim.frame_count() - 1).bounds());
    Camera camera;
    camera.frame(box);
    return camera;
}

// The box of every obstacle (the ground, unbounded, is left out).
inline Box3 obstacle_bounds(const std::vector<Obstacle>& obstacles) {
    Box3 box;
    for (const Obstacle& o : obstacles) {
        box.extend(o.bounds());
    }
    return box;
}

// What a scene covers over its whole animation, without simulating it: each flower's bud
// and its open flower by the kinematic model (closed-form, so a garden frames at once; the
// physics model's droop stays well inside the margin Camera::frame leaves), where it
// stands, and the obstacles.
inline Box3 scene_bounds(const SceneParams& scene) {
    Box3 box = obstacle_bounds(scene.obstacles);
    const double last = (scene.frames - 1) * scene.interval;
    for (const SceneFlower& f : scene.flowers) {
        Parameters p = f.params;
        p.physics.enabled = false;
        const FlowerGrowth growth = make_growth(p);
        const double delay = std::lround(f.delay / scene.interval) * scene.interval;
        for (double t : {0.0, std::max(0.0, last - delay)}) {
            const Box3 b = to_world(grow_kinematic(p, growth, t), f.placement).bounds();
            if (!b.isEmpty()) {
                box.extend(b);
            }
        }
    }
    return box;
}

// A scene's first view: the whole garden over its whole animation, and its obstacles.
inline Camera default_camera(const SceneParams& scene) {
    Camera camera;
    camera.frame(scene_bounds(scene));
    return camera;
}

// The same view for POV-Ray: its scene is framed like the OpenGL image of that size.
inline io::PovCamera pov_camera(const Camera& camera, int width, int height) {
    const glm::vec3 eye = camera.eye();
    io::PovCamera out;
    out.eye = Vec3(eye.x, eye.y, eye.z);
    out.target = Vec3(camera.target.x, camera.target.y, camera.target.z);
    out.vertical_fov_deg = camera.fov_deg;
    const Lights lights = lights_for(camera);
    out.key_dir = Vec3(lights.key.x, lights.key.y, lights.key.z);
    out.fill_dir = Vec3(lights.fill.x, lights.fill.y, lights.fill.z);
    out.width = width;
    out.height = height;
    return out;
}

inline io::PovColours pov_colours(const RenderOptions& o) {
    auto v = [](const glm::vec3& c) { return Vec3(c.r, c.g, c.b); };
    return {v(o.background), v(o.base_colour), v(o.tip_colour), v(o.seed_colour),
            v(o.obstacle_colour)};
}

// A flower's other organs as the renderer draws them (MODEL.md §19): its florets, where
// the preset has them and the head has seeds, the stem where it has one, and the
// receptacle under the head.
inline Organs organs_of(const Flower& flower, const Parameters& params) {
    Organs organs;
    if (params.centre.florets.enabled && !flower.seeds.empty()) {
        organs.florets = florets_of(flower, params.centre.florets);
    }
    if (params.stem.enabled) {
        organs.stem = stem_mesh(flower, params.stem, flower.time, params.seed, 24, 12);
    }
    organs.receptacle = receptacle_mesh(flower, params.stem, flower.time, 10, 32);
    if (params.stamens.enabled) {
        StamenMeshes stamens = stamen_meshes(flower, params.stamens, params.seed);
        organs.filaments = std::move(stamens.filaments);
        organs.anthers = std::move(stamens.anthers);
        organs.pistil = std::move(stamens.pistil);
    }
    return organs;
}

// A solid moved to where a scene's flower stands.
inline SolidMesh placed(SolidMesh mesh, const Placement& at) {
    const Eigen::Matrix3d turn = at.rotation();
    for (Vec3& v : mesh.vertices) {
        v = at.apply(v);
    }
    for (Vec3& n : mesh.normals) {
        n = turn * n;
    }
    return mesh;
}

// `more` appended to `all`, its triangles' indices moved past all's vertices, and its
// parts kept (0 where either side has none).
inline void append_solid_mesh(SolidMesh& all, const SolidMesh& more) {
    const auto first = static_cast<std::uint32_t>(all.vertices.size());
    const bool parts = !all.part.empty() || !more.part.empty();
    all.vertices.insert(all.vertices.end(), more.vertices.begin(), more.vertices.end());
    all.normals.insert(all.normals.end(), more.normals.begin(), more.normals.end());
    if (parts) {
        all.part.resize(first, 0);
        all.part.insert(all.part.end(), more.part.begin(), more.part.end());
        all.part.resize(all.vertices.size(), 0);
    }
    for (const auto& t : more.triangles) {
        all.triangles.push_back({t[0] + first, t[1] + first, t[2] + first});
    }
}

// A scene frame's petals' names in the merged flower's order, as the OBJ and the glTF name
// them: flower_<i>_petal_<index>.
inline std::vector<std::string> scene_petal_names(const SceneFrame& frame) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        for (const PetalState& p : frame.flowers[i].petals) {
            names.push_back("flower_" + std::to_string(i) + "_petal_" + std::to_string(p.index));
        }
    }
    return names;
}

// A scene frame's organs flower by flower: each flower's (organs_of, from its own
// parameters and in its own frame) moved to where it stands, in the order of the merged
// flower. The heads keep their florets only where every flower with seeds has them (the
// renderer draws either florets or seeds).
inline std::vector<Organs> scene_organs_each(const SceneParams& scene, const SceneFrame& frame) {
    bool florets = true;
    for (std::size_t i = 0; i < frame.flowers.size() && i < scene.flowers.size(); ++i) {
        florets = florets && (frame.flowers[i].seeds.empty() ||
                              scene.flowers[i].params.centre.florets.enabled);
    }
    std::vector<Organs> each;
    for (std::size_t i = 0; i < frame.flowers.size() && i < scene.flowers.size(); ++i) {
        const Placement& at = scene.flowers[i].placement;
        const Organs one = organs_of(frame.flowers[i], scene.flowers[i].params);
        Organs placed_one;
        if (florets) {
            const Eigen::Matrix3d turn = at.rotation();
            for (Floret f : one.florets) {
                f.position = at.apply(f.position);
                f.axis = turn * f.axis;
                f.radius *= at.scale;
                placed_one.florets.push_back(f);
            }
        }
        placed_one.stem = placed(one.stem, at);
        placed_one.receptacle = placed(one.receptacle, at);
        placed_one.filaments = placed(one.filaments, at);
        placed_one.anthers = placed(one.anthers, at);
        placed_one.pistil = placed(one.pistil, at);
        each.push_back(std::move(placed_one));
    }
    return each;
}

// A scene frame's organs as one (scene_organs_each joined), what the renderer draws.
inline Organs scene_organs(const SceneParams& scene, const SceneFrame& frame) {
    Organs all;
    for (const Organs& one : scene_organs_each(scene, frame)) {
        all.florets.insert(all.florets.end(), one.florets.begin(), one.florets.end());
        append_solid_mesh(all.stem, one.stem);
        append_solid_mesh(all.receptacle, one.receptacle);
        append_solid_mesh(all.filaments, one.filaments);
        append_solid_mesh(all.anthers, one.anthers);
        append_solid_mesh(all.pistil, one.pistil);
    }
    return all;
}

// The vein pattern of a flower's open petal (MODEL.md §17): grown in a blade of the open
// petal's proportions — the bud petal's width over its length, each times its growth
// factor's final value — from the preset's seed.
inline VenationParams venation_for(const Parameters& params) {
    double width = 0.0, length = 0.0;
    for (const Vec3& q : params.petal.control_points.p) {
        width = std::max(width, std::abs(q.x()));
        length = std::max(length, std::abs(q.z()));
    }
    const PetalGrowthParams& g = params.petal.growth;
    const double grown = (2.0 * width * g[PetalChannel::Width].final_value) /
                         std::max(1e-9, length * g[PetalChannel::Length].final_value);
    VenationParams v;
    v.seed = params.seed;
    v.aspect = std::clamp(std::isfinite(grown) ? grown : 0.35, 0.1, 1.2);
    return v;
}

// What is drawn on every petal, grown once per shape: its veins and its spots (MODEL.md
// §17, §20.4), the spots in the same blade and on a map of the same size as the veins'.
struct PetalMarks {
    Venation veins;
    VeinMap spots;  // empty: no spots
};

inline PetalMarks petal_marks(const Parameters& params) {
    const VenationParams v = venation_for(params);
    PetalMarks marks;
    marks.veins = grow_venation(v);
    const PetalSpots& spots = params.look.petal.spots;
    if (spots.count > 0) {
        marks.spots = spot_map(spots, ovate_half_width(v.aspect), params.seed,
                               marks.veins.map.width, marks.veins.map.height);
    }
    return marks;
}

// The natural look for POV-Ray (io::PovNatural): the options' colours and sun, the
// organs, the vein map (or none) and where the ground lies; disabled in the plain look.
inline io::PovNatural pov_natural(const RenderOptions& o, const Organs& organs,
                                  const PetalMarks* marks, const Ground& scene_ground) {
    io::PovNatural n;
    n.enabled = o.look == Look::Natural;
    if (!n.enabled) {
        return n;
    }
    auto v = [](const glm::vec3& c) { return Vec3(c.r, c.g, c.b); };
    const NaturalLook& l = o.natural;
    const glm::vec3 sun = sun_direction(l);
    n.sun_dir = v(sun);
    n.sun_intensity = l.sun_intensity;
    n.sky_zenith = v(l.sky_zenith);
    n.sky_horizon = v(l.sky_horizon);
    n.ground = v(l.ground);
    n.ground_height = scene_ground.enabled ? scene_ground.height : l.ground_height;
    n.base = v(l.petal_base);
    n.middle = v(l.petal_middle);
    n.tip = v(l.petal_tip);
    n.margin = v(l.petal_margin);
    n.eye = v(l.petal_eye);
    n.eye_size = l.eye_size;
    n.margin_width = l.margin_width;
    n.veins = l.veins;
    n.translucency = l.translucency;
    n.midrib = v(l.midrib);
    n.midrib_width = l.midrib_width;
    n.midrib_length = l.midrib_length;
    n.spot = v(l.spot);
    n.bud = v(l.bud);
    n.bud_amount = l.bud_amount;
    n.petaloid_sepals = o.petaloid_sepals;
    if (marks != nullptr) {
        n.vein_width = marks->veins.map.width;
        n.vein_height = marks->veins.map.height;
        n.vein_values = marks->veins.map.value;
        n.spot_values = marks->spots.value;
    }
    n.florets = organs.florets;
    n.floret_bud = v(l.floret_bud);
    n.floret_open = v(l.floret_open);
    n.floret_pollen = v(l.floret_pollen);
    n.floret_spent = v(l.floret_spent);
    n.stem = organs.stem;
    n.receptacle = triangles_of_part(organs.receptacle, kReceptacleFloor, false);
    n.receptacle_floor = triangles_of_part(organs.receptacle, kReceptacleFloor);
    n.receptacle_floor_colour = v(receptacle_floor(l, !organs.florets.empty()));
    n.stem_colour = v(l.stem);
    n.receptacle_colour = v(l.receptacle);
    n.filaments = organs.filaments;
    n.anthers = organs.anthers;
    n.pistil = organs.pistil;
    n.filament_colour = v(l.filament);
    n.anther_colour = v(l.anther);
    n.pistil_colour = v(l.pistil);
    n.bract = v(l.bract);
    return n;
}

inline RenderOptions options_from(const RenderParams& params) {
    RenderOptions options;
    options.look = params.look == RenderLook::Plain ? Look::Plain : Look::Natural;
    options.control_net = params.control_net;
    options.control_points = params.control_points;
    return options;
}

// Grows the vein and spot maps and gives them to the renderer when the petal's shape, the
// seed or the spots changed since the last call (a pattern costs some 10 ms).
class VeinUpload {
  public:
    // True when it uploaded new maps (the view is drawn again).
    bool update(Renderer& renderer, const Parameters& params) {
        const VenationParams v = venation_for(params);
        const PetalSpots& spots = params.look.petal.spots;
        if (uploaded_ && v.seed == last_.seed && v.aspect == last_.aspect && spots == last_spots_) {
            return false;
        }
        const PetalMarks marks = petal_marks(params);
        renderer.set_veins(marks.veins.map.width, marks.veins.map.height, marks.veins.map.value,
                           marks.spots.value);
        last_ = v;
        last_spots_ = spots;
        uploaded_ = true;
        return true;
    }

  private:
    VenationParams last_;
    PetalSpots last_spots_;
    bool uploaded_ = false;
};

// The options a preset asks for: its display settings and, for the natural look, its
// colours (sRGB), its seed (the petals' variation) and the ground at the stem's foot.
inline void apply_preset_look(NaturalLook& n, const Parameters& params) {
    auto c = [](const Colour& v) {
        return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]),
                         static_cast<float>(v[2]));
    };
    const PetalLook& p = params.look.petal;
    n.petal_base = c(p.base);
    n.petal_middle = c(p.middle);
    n.petal_tip = c(p.tip);
    n.petal_margin = c(p.margin);
    n.petal_eye = c(p.eye);
    n.eye_size = static_cast<float>(p.eye_size);
    n.margin_width = static_cast<float>(p.margin_width);
    n.veins = static_cast<float>(p.veins);
    n.translucency = static_cast<float>(p.translucency);
    n.back = static_cast<float>(p.back);
    n.hue_variation = static_cast<float>(p.hue_variation);
    n.midrib = c(p.midrib.colour);
    n.midrib_width = static_cast<float>(p.midrib.width);
    n.midrib_length = static_cast<float>(p.midrib.length);
    n.spot = c(p.spots.colour);
    n.bud = c(p.bud.colour);
    n.bud_amount = static_cast<float>(p.bud.amount);
    n.variation_seed = static_cast<unsigned>(params.seed);
    n.floret_bud = c(params.look.florets.bud);
    n.floret_open = c(params.look.florets.open);
    n.floret_pollen = c(params.look.florets.pollen);
    n.floret_spent = c(params.look.florets.spent);
    n.stem = c(params.look.stem);
    n.receptacle = c(params.look.receptacle);
    n.filament = c(params.look.filament);
    n.anther = c(params.look.anther);
    n.pistil = c(params.look.pistil);
    n.bract = c(params.look.bract);
    if (params.stem.enabled) {  // the stem's foot stands on the ground
        n.ground_height = -static_cast<float>(std::max(params.stem.length.final_value,
                                                       params.stem.length.initial)) *
                          0.95f;
    }
}

inline RenderOptions options_from(const Parameters& params) {
    RenderOptions options = options_from(params.render);
    apply_preset_look(options.natural, params);
    options.petaloid_sepals = params.look.petaloid_sepals;
    return options;
}

// The --look option ("natural" or "plain"; empty keeps what the preset asked for).
inline void apply_look_option(RenderOptions& options, const std::string& look) {
    if (look == "plain") {
        options.look = Look::Plain;
    } else if (look == "natural") {
        options.look = Look::Natural;
    }
}

}  // namespace anthesis::render
