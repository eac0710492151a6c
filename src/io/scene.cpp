#include "io/scene.hpp"

#include "anthesis/parameter_ranges.hpp"
#include "io/atomic_file.hpp"
#include "io/exporters.hpp"
#include "io/json_fields.hpp"

#include <cstdio>
#include <filesystem>
#include <set>

namespace anthesis::io {

using nlohmann::json;
using namespace fields;

namespace {

constexpr std::array<std::pair<GardenLayout, std::string_view>, 3> kLayoutNames{{
    {GardenLayout::Grid, "grid"},
    {GardenLayout::Random, "random"},
    {GardenLayout::Phyllotaxis, "phyllotaxis"},
}};

constexpr std::array<std::pair<ObstacleShape, std::string_view>, 2> kShapeNames{{
    {ObstacleShape::Sphere, "sphere"},
    {ObstacleShape::Box, "box"},
}};

json vec_json(const Vec3& v) {
    return {v.x(), v.y(), v.z()};
}

// Reads one preset reference ("default", a path from the scene's folder, or a preset
// object) and its "set" overrides. Errors name the scene, the key, then what the preset
// itself said. `name` gets what SceneFlower::preset records.
Parameters read_preset(const json* preset, const json* set, const std::string& path,
                       const std::string& source, const std::string& folder, std::string& name) {
    const std::string key = join(path, "preset");
    const bool builtin =
        preset == nullptr || (preset->is_string() && preset->get<std::string>() == "default");
    if (!builtin && !preset->is_object() &&
        !(preset->is_string() && !preset->get<std::string>().empty())) {
        fail(source, key, "\"default\", a preset file or a preset object", *preset);
    }
    Parameters params;
    std::string preset_source;
    try {
        if (builtin) {
            name = "default";
            preset_source = "built-in default preset";
            params = parameters_from_json(parse_json(default_preset_text(), preset_source),
                                          preset_source);
        } else if (preset->is_string()) {
            name = preset->get<std::string>();
            std::filesystem::path file(name);
            if (file.is_relative() && !folder.empty()) {
                file = std::filesystem::path(folder) / file;
            }
            preset_source = file.string();
            std::string text;
            try {
                text = read_file(preset_source);
            } catch (const IoError& e) {
                throw PresetError(e.what());
            }
            params = parameters_from_json(parse_json(text, preset_source), preset_source);
        } else {
            name = "inline";
            preset_source = "inline preset";
            params = parameters_from_json(*preset, preset_source);
        }
    } catch (const PresetError& e) {
        // What the preset itself said, after where the scene refers to it.
        throw PresetError(source + ": '" + key + "': " + e.what());
    }
    if (set == nullptr) {
        return params;
    }
    const std::string set_key = join(path, "set");
    if (!set->is_array()) {
        fail(source, set_key, "an array of \"KEY=VALUE\" strings", *set);
    }
    // Each override on the whole preset (defaults filled in, as --set does), checked at once
    // so an error names the override that caused it.
    json doc = parameters_to_json(params);
    for (std::size_t k = 0; k < set->size(); ++k) {
        const json& entry = (*set)[k];
        const std::string entry_key = element(set_key, k);
        if (!entry.is_string() || entry.get<std::string>().find('=') == std::string::npos ||
            entry.get<std::string>().front() == '=') {
            fail(source, entry_key, "\"KEY=VALUE\", e.g. \"petals.count=8\"", entry);
        }
        const std::string assignment = entry.get<std::string>();
        try {
            apply_override(doc, assignment, preset_source);
            params = parameters_from_json(doc, preset_source + " with " + assignment);
        } catch (const PresetError& e) {
            throw PresetError(source + ": '" + entry_key + "': " + e.what());
        }
    }
    return params;
}

Placement read_placement(Fields& f, const std::string& source) {
    Placement at;
    if (const json* v = f.optional("position")) {
        at.offset = read_vec3(*v, f.key("position"), source);
        for (int k = 0; k < 3; ++k) {
            read_range((*v)[static_cast<std::size_t>(k)],
                       f.key("position") + "[" + std::to_string(k) + "]", source,
                       ranges::kSceneCoordinate);
        }
    }
    read_range_field(f, "yaw", source, ranges::kYaw, at.yaw_deg);
    read_range_field(f, "scale", source, ranges::kFlowerScale, at.scale);
    return at;
}

SceneFlower read_flower(const json& v, const std::string& path, const std::string& source,
                        const std::string& folder) {
    Fields f(v, path, source);
    SceneFlower flower;
    std::string name;
    flower.params =
        read_preset(f.optional("preset"), f.optional("set"), path, source, folder, name);
    flower.preset = name;
    if (const json* s = f.optional("source")) {
        // What inline parameters came from (scene_to_json writes it), kept as the name.
        const std::string from = read_string(*s, f.key("source"), source);
        if (flower.preset != "inline") {
            fail(source, f.key("source"), "no \"source\" beside a preset name or file", *s);
        }
        flower.preset = from;
    }
    flower.placement = read_placement(f, source);
    read_range_field(f, "delay", source, ranges::kDelay, flower.delay);
    if (const json* s = f.optional("seed")) {
        flower.params.seed = read_seed(*s, f.key("seed"), source);
    }
    f.finish();
    return flower;
}

std::vector<SceneFlower> read_garden(const json& v, const std::string& source,
                                     const std::string& folder) {
    Fields f(v, "garden", source);
    GardenParams g;
    if (const json* x = f.optional("layout")) {
        g.layout = read_enum(*x, f.key("layout"), source, kLayoutNames);
    }
    read_range_field(f, "count", source, ranges::kGardenCount, g.count);
    read_range_field(f, "spacing", source, ranges::kGardenSpacing, g.spacing);
    read_range_field(f, "width", source, ranges::kGardenArea, g.width);
    read_range_field(f, "depth", source, ranges::kGardenArea, g.depth);
    if (const json* x = f.optional("scale")) {
        const std::string key = f.key("scale");
        if (!x->is_array() || x->size() != 2) {
            fail(source, key, "[smallest, largest]", *x);
        }
        g.scale_min = read_range((*x)[0], key + "[0]", source, ranges::kFlowerScale);
        g.scale_max = read_range((*x)[1], key + "[1]", source, ranges::kFlowerScale);
        if (g.scale_max < g.scale_min) {
            fail(source, key + "[1]", "a number at least " + shown((*x)[0]) + " (the smallest)",
                 (*x)[1]);
        }
    }
    read_range_field(f, "delay", source, ranges::kDelay, g.delay_max);
    read_range_field(f, "dome", source, ranges::kGardenDome, g.dome);
    read_bool_field(f, "turn", source, g.turn);
    if (const json* x = f.optional("seed")) {
        g.seed = read_seed(*x, f.key("seed"), source);
    }
    SceneFlower flower;
    flower.params = read_preset(f.optional("preset"), f.optional("set"), "garden", source, folder,
                                flower.preset);
    f.finish();
    std::vector<SceneFlower> out = garden(g, flower);
    if (static_cast<int>(out.size()) < g.count) {
        char why[256];
        std::snprintf(why, sizeof why,
                      "only %zu of %d flowers fit in %g x %g cm at spacing %g cm (make "
                      "garden.width and garden.depth larger or garden.spacing smaller)",
                      out.size(), g.count, g.width, g.depth, g.spacing);
        throw PresetError(source + ": '" + f.key("count") + "': " + why);
    }
    return out;
}

Obstacle read_obstacle(const json& v, const std::string& path, const std::string& source) {
    Fields f(v, path, source);
    Obstacle o;
    o.shape = read_enum(f.require("shape"), f.key("shape"), source, kShapeNames);
    o.centre = read_vec3(f.require("centre"), f.key("centre"), source);
    for (int k = 0; k < 3; ++k) {
        read_range(f.require("centre")[static_cast<std::size_t>(k)],
                   f.key("centre") + "[" + std::to_string(k) + "]", source,
                   ranges::kSceneCoordinate);
    }
    if (o.shape == ObstacleShape::Sphere) {
        o.radius = read_range(f.require("radius"), f.key("radius"), source, ranges::kSphereRadius);
    } else {
        const json& size = f.require("size");
        const std::string key = f.key("size");
        if (!size.is_array() || size.size() != 3) {
            fail(source, key, "[width, depth, height]", size);
        }
        for (int k = 0; k < 3; ++k) {
            o.half[k] =
                0.5 * read_range(size[static_cast<std::size_t>(k)],
                                 key + "[" + std::to_string(k) + "]", source, ranges::kBoxSize);
        }
        read_range_field(f, "yaw", source, ranges::kYaw, o.yaw_deg);
    }
    f.finish();
    return o;
}

// Sets `key` of `object` to `value` where it is absent (and `object` is an object).
void fill(json& object, const std::string& key, const json& value) {
    if (object.is_object() && !object.contains(key)) {
        object[key] = value;
    }
}

// The document with every optional key written out at its default, so --set can reach a
// key the file leaves out (as for presets), without expanding the garden or inlining the
// presets. `loaded` is the scene as the document gives it: a flower's seed defaults to
// its preset's (after its "set").
json filled(json doc, const SceneParams& loaded) {
    const SceneParams scene;
    const GardenParams g;
    fill(doc, "animation", json::object());
    fill(doc["animation"], "frames", scene.frames);
    fill(doc["animation"], "interval", scene.interval);
    fill(doc["animation"], "history", scene.history);
    fill(doc, "collision", json::object());
    fill(doc["collision"], "enabled", scene.collision);
    fill(doc, "threads", scene.threads);
    fill(doc, "ground", json::object());
    fill(doc["ground"], "enabled", scene.ground.enabled);
    fill(doc["ground"], "height", scene.ground.height);
    fill(doc, "obstacles", json::array());
    if (doc.contains("garden")) {
        json& garden_doc = doc["garden"];
        fill(garden_doc, "layout", enum_name(g.layout, kLayoutNames));
        fill(garden_doc, "count", g.count);
        fill(garden_doc, "spacing", g.spacing);
        fill(garden_doc, "width", g.width);
        fill(garden_doc, "depth", g.depth);
        fill(garden_doc, "scale", {g.scale_min, g.scale_max});
        fill(garden_doc, "delay", g.delay_max);
        fill(garden_doc, "dome", g.dome);
        fill(garden_doc, "turn", g.turn);
        fill(garden_doc, "seed", g.seed);
        fill(garden_doc, "preset", "default");
        fill(garden_doc, "set", json::array());
    }
    if (doc.contains("flowers") && doc["flowers"].is_array()) {
        const Placement at;
        for (std::size_t k = 0; k < doc["flowers"].size(); ++k) {
            json& flower = doc["flowers"][k];
            fill(flower, "preset", "default");
            fill(flower, "set", json::array());
            fill(flower, "position", vec_json(at.offset));
            fill(flower, "yaw", at.yaw_deg);
            fill(flower, "scale", at.scale);
            fill(flower, "delay", 0.0);
            fill(flower, "seed", loaded.flowers[k].params.seed);  // the explicit flowers come first
        }
    }
    for (json& o : doc["obstacles"]) {
        if (o.is_object() && o.value("shape", "") == "box") {
            fill(o, "yaw", 0.0);
        }
    }
    return doc;
}

}  // namespace

SceneParams scene_from_json(const json& doc, const std::string& source, const std::string& folder) {
    SceneParams scene;
    Fields top(doc, "", source);
    const json& version = top.require("version");
    check_version(source, version, kSceneVersion, "scene");
    if (const json* v = top.optional("description")) {
        scene.description = read_string(*v, "description", source);
    }
    if (const json* v = top.optional("animation")) {
        Fields anim(*v, "animation", source);
        read_range_field(anim, "frames", source, ranges::kFrames, scene.frames);
        read_range_field(anim, "interval", source, ranges::kInterval, scene.interval);
        if (const json* x = anim.optional("history")) {
            // As a preset's animation.history: 0 or absent keeps every frame.
            const int history = read_range(*x, anim.key("history"), source, ranges::kHistory);
            if (history != 0 && history < ranges::kHistoryLeast) {
                fail(source, anim.key("history"),
                     "0 (keep every frame) or an integer in " +
                         std::to_string(ranges::kHistoryLeast) + ".." +
                         std::to_string(ranges::kHistory.hi) + " (the bud and the frame shown)",
                     *x);
            }
            scene.history = history;
        }
        anim.finish();
    }
    if (const json* v = top.optional("collision")) {
        Fields c(*v, "collision", source);
        read_bool_field(c, "enabled", source, scene.collision);
        c.finish();
    }
    if (const json* v = top.optional("threads")) {
        scene.threads = read_range(*v, "threads", source, ranges::kThreads);
    }
    if (const json* v = top.optional("ground")) {
        Fields g(*v, "ground", source);
        read_bool_field(g, "enabled", source, scene.ground.enabled);
        read_range_field(g, "height", source, ranges::kGroundHeight, scene.ground.height);
        g.finish();
    }
    const json* flowers = top.optional("flowers");
    const json* garden_json = top.optional("garden");
    if (flowers == nullptr && garden_json == nullptr) {
        throw PresetError(source +
                          ": 'flowers': required field is missing (give \"flowers\", a "
                          "\"garden\" or both)");
    }
    if (flowers != nullptr) {
        if (!flowers->is_array() || (flowers->empty() && garden_json == nullptr)) {
            fail(source, "flowers", "an array of at least one flower (or a \"garden\")", *flowers);
        }
        for (std::size_t k = 0; k < flowers->size(); ++k) {
            scene.flowers.push_back(
                read_flower((*flowers)[k], element("flowers", k), source, folder));
        }
    }
    if (const json* v = top.optional("obstacles")) {
        if (!v->is_array()) {
            fail(source, "obstacles", "an array of spheres and boxes", *v);
        }
        for (std::size_t k = 0; k < v->size(); ++k) {
            scene.obstacles.push_back(read_obstacle((*v)[k], element("obstacles", k), source));
        }
    }
    top.finish();  // before the garden's flowers are generated: a typo costs nothing
    if (garden_json != nullptr) {
        for (SceneFlower& f : read_garden(*garden_json, source, folder)) {
            scene.flowers.push_back(std::move(f));
        }
    }
    return scene;
}

json scene_to_json(const SceneParams& scene) {
    json flowers = json::array();
    for (const SceneFlower& f : scene.flowers) {
        flowers.push_back({{"preset", parameters_to_json(f.params)},
                           {"source", f.preset},
                           {"position", vec_json(f.placement.offset)},
                           {"yaw", f.placement.yaw_deg},
                           {"scale", f.placement.scale},
                           {"delay", f.delay}});
    }
    json obstacles = json::array();
    for (const Obstacle& o : scene.obstacles) {
        if (o.shape == ObstacleShape::Sphere) {
            obstacles.push_back(
                {{"shape", "sphere"}, {"centre", vec_json(o.centre)}, {"radius", o.radius}});
        } else {
            obstacles.push_back({{"shape", "box"},
                                 {"centre", vec_json(o.centre)},
                                 {"size", vec_json(Vec3(2.0 * o.half))},
                                 {"yaw", o.yaw_deg}});
        }
    }
    const json animation{
        {"frames", scene.frames}, {"interval", scene.interval}, {"history", scene.history}};
    return json{{"version", kSceneVersion},
                {"description", scene.description},
                {"animation", animation},
                {"collision", {{"enabled", scene.collision}}},
                {"threads", scene.threads},
                {"ground", {{"enabled", scene.ground.enabled}, {"height", scene.ground.height}}},
                {"flowers", flowers},
                {"obstacles", obstacles}};
}

SceneParams load_scene(const std::string& path, const std::vector<std::string>& overrides) {
    std::string text;
    try {
        text = read_file(path);
    } catch (const IoError& e) {
        throw PresetError(e.what());
    }
    return parse_scene(text, path, std::filesystem::path(path).parent_path().string(), overrides);
}

SceneParams parse_scene(const std::string& text, const std::string& path, const std::string& folder,
                        const std::vector<std::string>& overrides) {
    const json doc = parse_json(text, path);
    // Check the file itself first, so an error names the file and not an override.
    SceneParams scene = scene_from_json(doc, path, folder);
    if (overrides.empty()) {
        return scene;
    }
    json changed = filled(doc, scene);
    std::set<std::string> assigned;
    for (const std::string& assignment : overrides) {
        assign(changed, assignment, path, "scene");
        assigned.insert(assignment.substr(0, assignment.find('=')));
    }
    // A seed filled in but not set goes again, so a flower given another preset by --set
    // takes that preset's seed.
    // (--set may have made "flowers" something else, or a shorter array: that is for
    // scene_from_json to judge.)
    if (doc.contains("flowers") && changed["flowers"].is_array()) {
        json& now = changed["flowers"];
        for (std::size_t k = 0; k < doc["flowers"].size() && k < now.size(); ++k) {
            if (!doc["flowers"][k].contains("seed") &&
                assigned.count(element("flowers", k) + ".seed") == 0 && now[k].is_object()) {
                now[k].erase("seed");
            }
        }
    }
    return scene_from_json(changed, path + " with --set", folder);
}

void save_scene(const std::string& path, const SceneParams& scene) {
    write_file_atomically(path, scene_to_json(scene).dump(2) + "\n");
}

std::string scene_state_text(const SceneSimulation& sim, const SceneFrame& frame) {
    const SceneParams& scene = sim.parameters();
    json flowers = json::array();
    for (std::size_t i = 0; i < frame.flowers.size(); ++i) {
        const SceneFlower& f = scene.flowers[i];
        flowers.push_back(
            {{"placement",
              {{"position", vec_json(f.placement.offset)},
               {"yaw", f.placement.yaw_deg},
               {"scale", f.placement.scale},
               {"delay", f.delay}}},
             {"state", state_json(frame.flowers[i], sim.flower_parameters(i), sim.growth(i))}});
    }
    json contacts = json::array();
    for (const SceneContact& c : frame.contacts) {
        contacts.push_back({c.flower, c.petal, c.other_flower, c.other});
    }
    const json doc{
        {"frame", frame.frame}, {"time", frame.time}, {"flowers", flowers}, {"contacts", contacts}};
    return doc.dump(1) + "\n";
}

}  // namespace anthesis::io
