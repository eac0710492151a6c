#include "io/atomic_file.hpp"
#include "io/exporters.hpp"
#include "io/pov_writer.hpp"
#include "io/scene.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using anthesis::ObstacleShape;
using anthesis::SceneParams;
using anthesis::Vec3;
using anthesis::io::PresetError;
using nlohmann::json;

namespace {

// A folder of this run's files, removed when the tests end.
const fs::path& scratch_dir() {
    struct Folder {
        fs::path path =
            fs::temp_directory_path() / ("anthesis-scene-io-" + std::to_string(::getpid()));
        ~Folder() {
            std::error_code ec;
            fs::remove_all(path, ec);
        }
    };
    static const Folder folder;
    return folder.path;
}

fs::path scratch(const std::string& name) {
    fs::create_directories(scratch_dir());
    return scratch_dir() / name;
}

// Two flowers (one from the default with overrides and a seed, one from an inline preset,
// placed and delayed), a random garden of three, a sphere, a turned box and the ground.
json sample_doc() {
    json inline_preset = anthesis::io::parameters_to_json(anthesis::io::load_preset(""));
    inline_preset["petals"]["count"] = 8;
    inline_preset["seed"] = 11;
    json doc = json::parse(R"({
      "version": 1,
      "description": "a test scene",
      "animation": { "frames": 30, "interval": 0.04 },
      "collision": { "enabled": true },
      "threads": 2,
      "ground": { "enabled": true, "height": -1.5 },
      "flowers": [
        { "preset": "default", "set": ["petals.count=13", "physics.damping=3"], "seed": 3 },
        { "position": [6, -2, 0.5], "yaw": 30, "scale": 0.75, "delay": 0.4 }
      ],
      "garden": { "layout": "random", "count": 3, "spacing": 5, "width": 40, "depth": 40,
                  "scale": [0.5, 1.5], "delay": 1, "turn": true, "seed": 9 },
      "obstacles": [ { "shape": "sphere", "centre": [0, 8, 1], "radius": 2 },
                     { "shape": "box", "centre": [-8, 0, 2], "size": [1, 6, 4], "yaw": 20 } ]
    })");
    doc["flowers"][1]["preset"] = inline_preset;
    return doc;
}

std::string scene_error_of(const json& doc, const std::string& folder = "") {
    try {
        anthesis::io::scene_from_json(doc, "scene.json", folder);
    } catch (const PresetError& e) {
        return e.what();
    }
    return "";
}

void check_same(const SceneParams& a, const SceneParams& b) {
    CHECK(a.description == b.description);
    CHECK(a.frames == b.frames);
    CHECK(a.interval == b.interval);
    CHECK(a.collision == b.collision);
    CHECK(a.threads == b.threads);
    CHECK(a.ground == b.ground);
    CHECK(a.obstacles == b.obstacles);
    REQUIRE(a.flowers.size() == b.flowers.size());
    for (std::size_t i = 0; i < a.flowers.size(); ++i) {
        const anthesis::SceneFlower &x = a.flowers[i], &y = b.flowers[i];
        CHECK(x.placement == y.placement);
        CHECK(x.delay == y.delay);
        CHECK(x.params.seed == y.params.seed);
        CHECK(x.preset == y.preset);
        CHECK(x.params.petal.count == y.params.petal.count);
        CHECK(x.params.physics == y.params.physics);
        CHECK(x.params.petal.control_points.p == y.params.petal.control_points.p);
        CHECK(x == y);
    }
}

}  // namespace

TEST_CASE("scene_io: a scene reads as written, the garden appended after the flowers") {
    const SceneParams s = anthesis::io::scene_from_json(sample_doc(), "scene.json", "");
    CHECK(s.description == "a test scene");
    CHECK(s.frames == 30);
    CHECK(s.interval == 0.04);
    CHECK(s.collision);
    CHECK(s.threads == 2);
    CHECK(s.ground.enabled);
    CHECK(s.ground.height == -1.5);
    REQUIRE(s.flowers.size() == 5);
    CHECK(s.flowers[0].preset == "default");
    CHECK(s.flowers[0].params.petal.count == 13);
    CHECK(s.flowers[0].params.physics.damping == 3);
    CHECK(s.flowers[0].params.seed == 3);  // the flower's seed over its preset's
    CHECK(s.flowers[0].placement == anthesis::Placement{});
    CHECK(s.flowers[1].preset == "inline");
    CHECK(s.flowers[1].params.petal.count == 8);
    CHECK(s.flowers[1].params.seed == 11);
    CHECK(s.flowers[1].placement.offset == Vec3(6, -2, 0.5));
    CHECK(s.flowers[1].placement.yaw_deg == 30);
    CHECK(s.flowers[1].placement.scale == 0.75);
    CHECK(s.flowers[1].delay == 0.4);
    std::set<std::uint64_t> seeds;
    for (std::size_t i = 2; i < 5; ++i) {
        const anthesis::SceneFlower& f = s.flowers[i];
        CHECK(f.preset == "default");
        CHECK(f.params.petal.count == 5);
        CHECK(f.placement.scale >= 0.5);
        CHECK(f.placement.scale <= 1.5);
        CHECK(f.delay <= 1.0);
        seeds.insert(f.params.seed);
        for (std::size_t j = 2; j < i; ++j) {
            CHECK((f.placement.offset - s.flowers[j].placement.offset).norm() >= 5.0);
        }
    }
    CHECK(seeds.size() == 3);
    REQUIRE(s.obstacles.size() == 2);
    CHECK(s.obstacles[0].shape == ObstacleShape::Sphere);
    CHECK(s.obstacles[0].centre == Vec3(0, 8, 1));
    CHECK(s.obstacles[0].radius == 2);
    CHECK(s.obstacles[1].shape == ObstacleShape::Box);
    CHECK(s.obstacles[1].half == Vec3(0.5, 3, 2));
    CHECK(s.obstacles[1].yaw_deg == 20);
}

TEST_CASE("scene_io: scene_to_json and save_scene load back to the same scene") {
    const SceneParams s = anthesis::io::scene_from_json(sample_doc(), "scene.json", "");
    const json written = anthesis::io::scene_to_json(s);
    // Written whole: no garden, every flower's parameters inline.
    CHECK_FALSE(written.contains("garden"));
    REQUIRE(written["flowers"].size() == 5);
    for (const json& f : written["flowers"]) {
        CHECK(f["preset"].is_object());
    }
    check_same(anthesis::io::scene_from_json(written, "again", "/nowhere"), s);

    const fs::path file = scratch("saved.json");
    anthesis::io::save_scene(file.string(), s);
    check_same(anthesis::io::load_scene(file.string()), s);
    // A failed save names the file and leaves nothing.
    const fs::path missing = scratch("no-such-dir") / "x.json";
    CHECK_THROWS_WITH(anthesis::io::save_scene(missing.string(), s),
                      Catch::Contains(missing.string() + ": cannot write"));
    CHECK_FALSE(fs::exists(missing));
}

TEST_CASE("scene_io: gardens expand to their count, on each layout") {
    for (const char* layout : {"grid", "random", "phyllotaxis"}) {
        json doc{{"version", 1},
                 {"garden", {{"layout", layout}, {"count", 7}, {"spacing", 3}, {"seed", 4}}}};
        const SceneParams s = anthesis::io::scene_from_json(doc, "scene.json", "");
        CHECK(s.flowers.size() == 7);
        doc["flowers"] = json::array({json::object()});
        CHECK(anthesis::io::scene_from_json(doc, "scene.json", "").flowers.size() == 8);
    }
    // The garden's seed places it: another seed, another garden.
    json doc{{"version", 1}, {"garden", {{"layout", "random"}, {"count", 4}, {"seed", 1}}}};
    const SceneParams a = anthesis::io::scene_from_json(doc, "scene.json", "");
    doc["garden"]["seed"] = 2;
    const SceneParams b = anthesis::io::scene_from_json(doc, "scene.json", "");
    CHECK_FALSE(a.flowers[0].placement == b.flowers[0].placement);
}

TEST_CASE("scene_io: a preset path starts at the scene file's folder") {
    const fs::path dir = scratch("relative");
    fs::create_directories(dir / "presets");
    anthesis::Parameters p = anthesis::io::load_preset("");
    p.petal.count = 8;
    anthesis::io::save_preset((dir / "presets" / "eight.json").string(), p);
    anthesis::io::write_file_atomically(
        (dir / "scene.json").string(),
        R"({"version": 1, "flowers": [{"preset": "presets/eight.json", "set": ["seed=5"]}],
            "garden": {"count": 2, "preset": "presets/eight.json"}})");
    // From anywhere: the path is the scene's, not the working folder's.
    const SceneParams s = anthesis::io::load_scene((dir / "scene.json").string());
    REQUIRE(s.flowers.size() == 3);
    for (const anthesis::SceneFlower& f : s.flowers) {
        CHECK(f.params.petal.count == 8);
        CHECK(f.preset == "presets/eight.json");
    }
    CHECK(s.flowers[0].params.seed == 5);
    // scene_from_json takes the folder it is given.
    const json doc = anthesis::io::parse_json(
        anthesis::io::read_file((dir / "scene.json").string()), "scene.json");
    CHECK(anthesis::io::scene_from_json(doc, "scene.json", dir.string()).flowers.size() == 3);
    CHECK_THAT(
        scene_error_of(doc, "/nonexistent"),
        Catch::StartsWith("scene.json: 'flowers[0].preset': /nonexistent/presets/eight.json: "
                          "cannot read"));
    // An absolute path stays as it is.
    json absolute{{"version", 1}};
    absolute["flowers"] =
        json::array({json{{"preset", (dir / "presets" / "eight.json").string()}}});
    CHECK(anthesis::io::scene_from_json(absolute, "scene.json", "/elsewhere")
              .flowers[0]
              .params.petal.count == 8);
}

TEST_CASE("scene_io: --set reaches the scene's keys, defaults included, and array elements") {
    const fs::path file = scratch("set.json");
    anthesis::io::write_file_atomically(file.string(),
                                        R"({"version": 1, "flowers": [{}, {"position": [5, 0, 0]}],
                           "garden": {"count": 2},
                           "obstacles": [{"shape": "sphere", "centre": [0, 0, 9], "radius": 1}]})");
    const SceneParams s = anthesis::io::load_scene(
        file.string(),
        {"animation.frames=12", "flowers[1].yaw=45", "flowers[0].set=[\"petals.count=3\"]",
         "garden.count=3", "garden.seed=8", "flowers[1].seed=21", "obstacles[0].radius=2.5",
         "ground.enabled=true", "threads=1", "collision.enabled=true"});
    CHECK(s.frames == 12);
    CHECK(s.flowers.size() == 5);
    CHECK(s.flowers[1].placement.yaw_deg == 45);
    CHECK(s.flowers[1].params.seed == 21);
    CHECK(s.flowers[0].params.seed == anthesis::io::load_preset("").seed);
    CHECK(s.flowers[0].params.petal.count == 3);
    CHECK(s.obstacles[0].radius == 2.5);
    CHECK(s.ground.enabled);
    CHECK(s.threads == 1);
    CHECK(s.collision);
    // A flower given another preset takes that preset's seed, unless --set gives one.
    anthesis::Parameters other = anthesis::io::load_preset("");
    other.seed = 77;
    anthesis::io::save_preset(scratch("seed-77.json").string(), other);
    CHECK(anthesis::io::load_scene(file.string(), {"flowers[0].preset=seed-77.json"})
              .flowers[0]
              .params.seed == 77);
    CHECK(anthesis::io::load_scene(file.string(),
                                   {"flowers[0].preset=seed-77.json", "flowers[0].seed=4"})
              .flowers[0]
              .params.seed == 4);
    for (const auto& [assignment, message] : std::vector<std::pair<std::string, std::string>>{
             {"colour=red", "--set 'colour': no such key ('colour' is not in the scene)"},
             {"flowers[2].yaw=1", "no such key ('flowers[2]' is not in the scene)"},
             {"obstacles[0].size=[1,1,1]", "no such key ('obstacles[0].size' is not in the scene)"},
             {"garden.count=0",
              "with --set: 'garden.count': expected an integer in 1..1000, got 0"},
             {"threads", "expected KEY=VALUE"},
         }) {
        CAPTURE(assignment);
        CHECK_THROWS_WITH(anthesis::io::load_scene(file.string(), {assignment}),
                          Catch::Contains(message));
    }
}

TEST_CASE("scene_io: every error names the file, the key and what was expected") {
    using Edit = std::function<void(json&)>;
    const fs::path dir = scratch("errors");
    fs::create_directories(dir);
    const std::vector<std::tuple<std::string, Edit, std::string>> cases{
        {"unknown top-level key", [](json& d) { d["colour"] = "red"; },
         "scene.json: 'colour': unknown key (known here: "},
        {"unknown flower key", [](json& d) { d["flowers"][0]["angle"] = 3; },
         "scene.json: 'flowers[0].angle': unknown key"},
        {"unknown garden key", [](json& d) { d["garden"]["rows"] = 3; },
         "scene.json: 'garden.rows': unknown key"},
        {"sphere with a size",
         [](json& d) {
             d["obstacles"][0]["size"] = {1, 1, 1};
         },
         "scene.json: 'obstacles[0].size': unknown key"},
        {"missing flowers and garden",
         [](json& d) {
             d.erase("flowers");
             d.erase("garden");
         },
         "scene.json: 'flowers': required field is missing (give \"flowers\", a \"garden\" or "
         "both)"},
        {"no flowers at all",
         [](json& d) {
             d["flowers"] = json::array();
             d.erase("garden");
         },
         "scene.json: 'flowers': expected an array of at least one flower"},
        {"version", [](json& d) { d["version"] = 2; },
         "scene.json: 'version': this scene is from a newer Anthesis (scene version 2); this "
         "Anthesis reads scene version 1 (update Anthesis to open it)"},
        {"version 0", [](json& d) { d["version"] = 0; },
         "scene.json: 'version': expected 1, got 0"},
        {"frames", [](json& d) { d["animation"]["frames"] = 0; },
         "scene.json: 'animation.frames': expected an integer in 1..100000, got 0"},
        {"interval", [](json& d) { d["animation"]["interval"] = 0; },
         "scene.json: 'animation.interval': expected a number in (0, 3600], got 0"},
        {"threads", [](json& d) { d["threads"] = 257; },
         "scene.json: 'threads': expected an integer in 0..256, got 257"},
        {"collision", [](json& d) { d["collision"]["enabled"] = "yes"; },
         "scene.json: 'collision.enabled': expected true or false"},
        {"ground height", [](json& d) { d["ground"]["height"] = "low"; },
         "scene.json: 'ground.height': expected a number, got \"low\""},
        {"negative radius", [](json& d) { d["obstacles"][0]["radius"] = -1; },
         "scene.json: 'obstacles[0].radius': expected a number in (0, 100000], got -1"},
        {"zero box size", [](json& d) { d["obstacles"][1]["size"][2] = 0; },
         "scene.json: 'obstacles[1].size[2]': expected a number in (0, 100000], got 0"},
        {"box size not three numbers",
         [](json& d) {
             d["obstacles"][1]["size"] = {1, 2};
         },
         "scene.json: 'obstacles[1].size': expected [width, depth, height]"},
        {"unknown shape", [](json& d) { d["obstacles"][0]["shape"] = "cone"; },
         "scene.json: 'obstacles[0].shape': expected \"sphere\" or \"box\", got \"cone\""},
        {"sphere without a radius", [](json& d) { d["obstacles"][0].erase("radius"); },
         "scene.json: 'obstacles[0].radius': required field is missing"},
        {"obstacle without a centre", [](json& d) { d["obstacles"][1].erase("centre"); },
         "scene.json: 'obstacles[1].centre': required field is missing"},
        {"position",
         [](json& d) {
             d["flowers"][1]["position"] = {1, 2};
         },
         "scene.json: 'flowers[1].position': expected [x, y, z]"},
        {"scale 0", [](json& d) { d["flowers"][1]["scale"] = 0; },
         "scene.json: 'flowers[1].scale': expected a number in (0, 100], got 0"},
        {"scale 101", [](json& d) { d["flowers"][1]["scale"] = 101; },
         "scene.json: 'flowers[1].scale': expected a number in (0, 100], got 101"},
        {"yaw past the range", [](json& d) { d["flowers"][1]["yaw"] = 2e6; },
         "scene.json: 'flowers[1].yaw': expected a number in [-1e+06, 1e+06], got 2000000.0"},
        {"ground far below", [](json& d) { d["ground"]["height"] = -2e5; },
         "scene.json: 'ground.height': expected a number in [-100000, 100000], got -200000.0"},
        {"obstacle far away", [](json& d) { d["obstacles"][0]["centre"][1] = 1e6; },
         "scene.json: 'obstacles[0].centre[1]': expected a number in [-100000, 100000], got "
         "1000000.0"},
        {"negative delay", [](json& d) { d["flowers"][1]["delay"] = -1; },
         "scene.json: 'flowers[1].delay': expected a number in [0, 1e+06], got -1"},
        {"negative seed", [](json& d) { d["flowers"][0]["seed"] = -3; },
         "scene.json: 'flowers[0].seed': expected a non-negative integer, got -3"},
        {"missing preset file", [](json& d) { d["flowers"][0]["preset"] = "nope.json"; },
         "scene.json: 'flowers[0].preset': /scenes/nope.json: cannot read: No such file"},
        {"preset not a string or object", [](json& d) { d["flowers"][0]["preset"] = 3; },
         "scene.json: 'flowers[0].preset': expected \"default\", a preset file or a preset "
         "object, got 3"},
        {"bad inline preset", [](json& d) { d["flowers"][1]["preset"]["petals"]["count"] = 0; },
         "scene.json: 'flowers[1].preset': inline preset: 'petals.count': expected an integer in "
         "1..89, got 0"},
        {"source beside a preset name", [](json& d) { d["flowers"][0]["source"] = "x"; },
         "scene.json: 'flowers[0].source': expected no \"source\" beside a preset name or file"},
        {"set not an array", [](json& d) { d["flowers"][0]["set"] = "petals.count=3"; },
         "scene.json: 'flowers[0].set': expected an array of \"KEY=VALUE\" strings"},
        {"set entry without =", [](json& d) { d["flowers"][0]["set"][1] = "petals.count"; },
         "scene.json: 'flowers[0].set[1]': expected \"KEY=VALUE\", e.g. \"petals.count=8\""},
        {"set of an unknown key", [](json& d) { d["flowers"][0]["set"][0] = "petals.cnt=3"; },
         "scene.json: 'flowers[0].set[0]': built-in default preset: --set 'petals.cnt': no such "
         "key"},
        {"set out of range", [](json& d) { d["flowers"][0]["set"][0] = "petals.count=0"; },
         "scene.json: 'flowers[0].set[0]': built-in default preset with petals.count=0: "
         "'petals.count': expected an integer in 1..89, got 0"},
        {"garden count 0", [](json& d) { d["garden"]["count"] = 0; },
         "scene.json: 'garden.count': expected an integer in 1..1000, got 0"},
        {"garden count 1001", [](json& d) { d["garden"]["count"] = 1001; },
         "scene.json: 'garden.count': expected an integer in 1..1000, got 1001"},
        {"garden spacing", [](json& d) { d["garden"]["spacing"] = 0; },
         "scene.json: 'garden.spacing': expected a number in (0, 100000], got 0"},
        {"garden layout", [](json& d) { d["garden"]["layout"] = "rows"; },
         "scene.json: 'garden.layout': expected \"grid\" or \"random\" or \"phyllotaxis\""},
        {"garden scale order",
         [](json& d) {
             d["garden"]["scale"] = {1.5, 0.5};
         },
         "scene.json: 'garden.scale[1]': expected a number at least 1.5 (the smallest), got 0.5"},
        {"garden scale 0",
         [](json& d) {
             d["garden"]["scale"] = {0, 1};
         },
         "scene.json: 'garden.scale[0]': expected a number in (0, 100], got 0"},
        {"garden does not fit",
         [](json& d) {
             d["garden"]["count"] = 50;
             d["garden"]["width"] = 10;
             d["garden"]["depth"] = 10;
         },
         "of 50 flowers fit in 10 x 10 cm at spacing 5 cm"},
        {"garden set", [](json& d) { d["garden"]["set"] = {"petals.count=100"}; },
         "scene.json: 'garden.set[0]': built-in default preset with petals.count=100: "
         "'petals.count': expected an integer in 1..89, got 100"},
    };
    for (const auto& [what, edit, message] : cases) {
        CAPTURE(what);
        json doc = sample_doc();
        edit(doc);
        const std::string error = scene_error_of(doc, "/scenes");
        CHECK_THAT(error, Catch::Contains(message));
        CHECK(error.find('\n') == std::string::npos);
    }
    CHECK(scene_error_of(sample_doc(), "/scenes").empty());
    CHECK(scene_error_of(json::array()) == "scene.json: '(top level)': expected an object, got []");

    // Files: missing, not JSON.
    CHECK_THROWS_WITH(anthesis::io::load_scene((dir / "missing.json").string()),
                      Catch::Contains("missing.json: cannot read"));
    anthesis::io::write_file_atomically((dir / "cut.json").string(), "{\"version\": 1, \"flo");
    CHECK_THROWS_WITH(anthesis::io::load_scene((dir / "cut.json").string()),
                      Catch::Contains("cut.json: not valid JSON"));
}

TEST_CASE("scene_io: a number too large for a double names its key and line") {
    // In the scene's own keys, in an inline preset (its path within the scene), and in a
    // preset file the scene refers to (that file's own key and line).
    CHECK_THROWS_WITH(anthesis::io::parse_scene("{\"version\": 1,\n  \"ground\": {\"enabled\": "
                                                "true, \"height\": -1e999},\n  \"flowers\": [{}]}",
                                                "scene.json", ""),
                      "scene.json: 'ground.height': expected a finite number, got -1e999 (out of "
                      "range; line 2, column 41)");
    CHECK_THROWS_WITH(
        anthesis::io::parse_scene(
            "{\"version\": 1, \"flowers\": [{}, {\"preset\": {\"version\": 1,\n"
            "  \"animation\": {\"interval\": 1e999}}}]}",
            "scene.json", ""),
        "scene.json: 'flowers[1].preset.animation.interval': expected a finite number, got "
        "1e999 (out of range; line 2, column 29)");
    const fs::path preset = scratch("big-preset.json");
    anthesis::io::write_file_atomically(preset.string(),
                                        "{\"version\": 1,\n\"petals\": {\"nesting\": 1e999}}\n");
    CHECK_THROWS_WITH(
        anthesis::io::parse_scene(
            "{\"version\": 1, \"flowers\": [{\"preset\": \"big-preset.json\"}]}", "scene.json",
            scratch_dir().string()),
        "scene.json: 'flowers[0].preset': " + preset.string() +
            ": 'petals.nesting': expected a finite number, got 1e999 (out of range; line 2, "
            "column 23)");
}

TEST_CASE("scene_io: the state file has every flower, its placement and the contacts") {
    json doc = sample_doc();
    doc.erase("garden");
    const SceneParams s = anthesis::io::scene_from_json(doc, "scene.json", "");
    anthesis::SceneSimulation sim(s);
    const json state = json::parse(anthesis::io::scene_state_text(sim, sim.frame(1)));
    CHECK(state["frame"] == 1);
    CHECK(state["time"] == 0.04);
    REQUIRE(state["flowers"].size() == 2);
    CHECK(state["flowers"][1]["placement"]["position"] == json{6, -2, 0.5});
    CHECK(state["flowers"][1]["placement"]["yaw"] == 30);
    CHECK(state["flowers"][1]["placement"]["scale"] == 0.75);
    CHECK(state["flowers"][1]["placement"]["delay"] == 0.4);
    CHECK(state["flowers"][0]["state"]["petals"].size() == 13);
    CHECK(state["flowers"][1]["state"]["petals"].size() == 8);
    CHECK(state["contacts"].is_array());
    // A contact is [flower, petal, other_flower, other].
    anthesis::SceneFrame frame = sim.frame(1);
    frame.contacts = {{0, 2, -1, 1}, {1, 0, 0, 4}};
    const json with = json::parse(anthesis::io::scene_state_text(sim, frame));
    CHECK(with["contacts"] == json{{0, 2, -1, 1}, {1, 0, 0, 4}});
}

TEST_CASE("scene_io: OBJ and POV-Ray carry the scene's petals by flower and its obstacles") {
    const SceneParams s = anthesis::io::scene_from_json(sample_doc(), "scene.json", "");
    anthesis::Flower flower;
    flower.petals.resize(2);
    flower.petals[1].index = 1;
    const anthesis::FlowerMesh mesh = anthesis::tessellate(flower, 4);
    const std::string obj = anthesis::io::obj_text(
        flower, mesh, false, {"flower_0_petal_0", "flower_1_petal_0"}, s.obstacles);
    std::istringstream in(obj);
    std::string line;
    std::size_t vertices = 0, largest = 0;
    std::vector<std::string> objects;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) == 0) {
            ++vertices;
        } else if (line.rfind("o ", 0) == 0) {
            objects.push_back(line.substr(2));
        } else if (line.rfind("f ", 0) == 0) {
            std::istringstream f(line.substr(2));
            std::string corner;
            while (f >> corner) {
                largest = std::max<std::size_t>(largest, std::stoul(corner));
            }
        }
    }
    CHECK(objects == std::vector<std::string>{"flower_0_petal_0", "flower_1_petal_0", "obstacle_0",
                                              "obstacle_1"});
    CHECK(largest == vertices);  // every face's corners exist, the last vertex is used
    CHECK(vertices == 2 * 25 + 17 * 33 + 24);
    // Unnamed, the single flower's names stay.
    CHECK(anthesis::io::obj_text(flower, mesh).find("o petal_1\n") != std::string::npos);

    const std::string pov = anthesis::io::pov_text(flower, anthesis::io::PovCamera{},
                                                   anthesis::io::PovColours{}, s.obstacles);
    CHECK(pov.find("// obstacle 0: sphere\nsphere { <0, 8, 1>, 2 ") != std::string::npos);
    CHECK(pov.find("// obstacle 1: box") != std::string::npos);
    CHECK(pov.find("box { <-0.5, -3, -2>, <0.5, 3, 2>") != std::string::npos);
}

TEST_CASE("scene_io: the shipped scenes load") {
    const std::string dir = ANTHESIS_SCENE_DIR;
    const SceneParams bed = anthesis::io::load_scene(dir + "/bed-3x3.json");
    CHECK(bed.flowers.size() == 9);
    CHECK(bed.collision);
    CHECK(bed.ground.enabled);
    CHECK(bed.ground.height == -1.0);
    CHECK((bed.flowers[1].placement.offset - bed.flowers[0].placement.offset).norm() ==
          Approx(10.0));

    const SceneParams wall = anthesis::io::load_scene(dir + "/wall-13.json");
    REQUIRE(wall.flowers.size() == 1);
    CHECK(wall.flowers[0].params.petal.count == 13);
    CHECK(wall.flowers[0].placement.offset == Vec3::Zero());
    CHECK(wall.collision);
    REQUIRE(wall.obstacles.size() == 1);
    CHECK(wall.obstacles[0].shape == ObstacleShape::Box);
    CHECK(wall.obstacles[0].centre == Vec3(3.5, 0, 2));
    CHECK(wall.obstacles[0].half == Vec3(0.5, 8, 6));

    const SceneParams head = anthesis::io::load_scene(dir + "/inflorescence-21.json");
    CHECK(head.flowers.size() == 21);
    CHECK(head.collision);
    for (const anthesis::SceneFlower& f : head.flowers) {
        CHECK(f.placement.scale == 0.3);
    }
    CHECK(head.flowers[0].placement.offset.z() > head.flowers[20].placement.offset.z());
}
