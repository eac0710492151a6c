#include "io/preset.hpp"
#include "anthesis/simulation.hpp"
#include "io/atomic_file.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using anthesis::io::PresetError;
using nlohmann::json;

namespace {

json default_doc() {
    return anthesis::io::parse_json(anthesis::io::default_preset_text(), "default");
}

// The keys (as a preset writes them, "petals.growth.width.final") where two preset
// documents differ, each with both values. Numbers are compared as written, so 0 and −0
// differ too (the state hash would tell them apart).
void differences(const json& a, const json& b, const std::string& path,
                 std::vector<std::string>& out) {
    auto key = [&](const std::string& k) { return path.empty() ? k : path + "." + k; };
    if (a.is_object() && b.is_object()) {
        for (auto it = a.begin(); it != a.end(); ++it) {
            if (b.contains(it.key())) {
                differences(*it, b[it.key()], key(it.key()), out);
            } else {
                out.push_back(key(it.key()) + ": only in the first");
            }
        }
        for (auto it = b.begin(); it != b.end(); ++it) {
            if (!a.contains(it.key())) {
                out.push_back(key(it.key()) + ": only in the second");
            }
        }
    } else if (a.is_array() && b.is_array() && a.size() == b.size()) {
        for (std::size_t k = 0; k < a.size(); ++k) {
            differences(a[k], b[k], path + "[" + std::to_string(k) + "]", out);
        }
    } else if (a.dump() != b.dump()) {
        out.push_back(path + ": " + a.dump() + " against " + b.dump());
    }
}

std::vector<std::string> differences(const anthesis::Parameters& a, const json& b) {
    std::vector<std::string> out;
    differences(anthesis::io::parameters_to_json(a), b, "", out);
    return out;
}

anthesis::Parameters from_text(const std::string& text) {
    return anthesis::io::parameters_from_json(anthesis::io::parse_json(text, "min.json"),
                                              "min.json");
}

std::string preset_error_of(const json& doc) {
    try {
        anthesis::io::parameters_from_json(doc, "test.json");
    } catch (const PresetError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("preset: the built-in default loads and round-trips") {
    const anthesis::Parameters p = anthesis::io::load_preset("");
    // The default bud petal: merged base row on the receptacle, tip row highest.
    for (int j = 0; j < 4; ++j) {
        CHECK(p.petal.control_points(0, j).norm() == 0.0);
        CHECK(p.petal.control_points(3, j).z() > p.petal.control_points(2, j).z() - 0.5);
    }
    CHECK(p.render.tessellation == 32);
    const json again = anthesis::io::parameters_to_json(p);
    const anthesis::Parameters q = anthesis::io::parameters_from_json(again, "round trip");
    for (std::size_t k = 0; k < 16; ++k) {
        CHECK(q.petal.control_points.p[k] == p.petal.control_points.p[k]);
    }
    CHECK(q.render.tessellation == p.render.tessellation);
    CHECK(q.physics == p.physics);
    CHECK(p.physics.enabled);  // the default flower grows with physics
}

TEST_CASE("preset: Parameters{} is the shipped default preset, field by field") {
    // The struct's defaults are what a preset's left-out field means, and default.json is
    // the flower users see and the golden hashes hash: they must be the same, every field
    // (but the description, a label for people: Parameters{} has none).
    const std::string path = std::string(ANTHESIS_PRESET_DIR) + "/default.json";
    const anthesis::Parameters shipped = anthesis::io::load_preset(path);
    const anthesis::Parameters defaults;
    CHECK_FALSE(shipped.description.empty());
    CHECK(defaults.description.empty());
    json expected = anthesis::io::parameters_to_json(shipped);
    expected["description"] = "";
    for (const std::string& d : differences(defaults, expected)) {
        FAIL_CHECK("Parameters{} and default.json differ at " << d);
    }
    // And the parts the preset does not write (the GA's group and target) by their ==.
    CHECK(defaults.physics == shipped.physics);
    CHECK(defaults.collision == shipped.collision);
    CHECK(defaults.collision.ga == anthesis::GaParams{});
    // The built-in default is that file.
    CHECK(anthesis::io::default_preset_text() == anthesis::io::read_file(path));
}

TEST_CASE("preset: the collision settings compare every field, the GA's group and target too") {
    // CollisionParams::operator== is defaulted: a field nobody listed cannot be missed (the
    // hand-written one skipped ga.group and ga.target).
    const anthesis::CollisionParams a;
    anthesis::CollisionParams b = a;
    CHECK(a == b);
    b.ga.group = 2;
    CHECK_FALSE(a == b);
    b = a;
    b.ga.target = 0.0;
    CHECK_FALSE(a == b);
    b = a;
    b.keep_genome = !a.keep_genome;
    CHECK_FALSE(a == b);
}

TEST_CASE("preset: sections and fields left out keep their defaults") {
    const json defaults = anthesis::io::parameters_to_json(anthesis::Parameters{});
    using Strings = std::vector<std::string>;
    // The version alone is the default flower.
    CHECK(differences(from_text(R"({"version": 1})"), defaults) == Strings{});
    // Only the animation: everything else is the default.
    json expected = defaults;
    expected["animation"]["frames"] = 12;
    expected["animation"]["interval"] = 0.1;
    CHECK(differences(from_text(R"({"version": 1, "animation": {"frames": 12, "interval": 0.1}})"),
                      expected) == Strings{});
    // Any one section alone.
    for (auto it = defaults.begin(); it != defaults.end(); ++it) {
        INFO("only " << it.key());
        const json doc{{"version", 1}, {it.key(), *it}};
        CHECK(differences(anthesis::io::parameters_from_json(doc, "one.json"), defaults) ==
              Strings{});
    }
    // One field inside a section (a channel's, a spring's, the GA's): its neighbours keep
    // their defaults.
    expected = defaults;
    expected["petals"]["growth"]["width"]["final"] = 2.0;
    expected["centre"]["growth"]["spacing"]["rate"] = 0.5;
    expected["physics"]["springs"]["flexion"]["stiffness"] = 100.0;
    expected["physics"]["fall"]["drag"] = 3.0;
    expected["collision"]["ga"]["stall"] = 9;
    CHECK(differences(from_text(R"({"version": 1,
        "petals": {"growth": {"width": {"final": 2.0}}},
        "centre": {"growth": {"spacing": {"rate": 0.5}}},
        "physics": {"springs": {"flexion": {"stiffness": 100.0}}, "fall": {"drag": 3.0}},
        "collision": {"ga": {"stall": 9}}})"),
                      expected) == Strings{});
    // A named shape without points brings its own; the default's points are left.
    const anthesis::Parameters lanceolate =
        from_text(R"({"version": 1, "petals": {"shape": "lanceolate"}})");
    CHECK(lanceolate.petal.shape == anthesis::PetalShape::Lanceolate);
    CHECK(lanceolate.petal.control_points.p ==
          anthesis::petal_shape(anthesis::PetalShape::Lanceolate).p);
    CHECK(from_text(R"({"version": 1, "petals": {"count": 8}})").petal.control_points.p ==
          anthesis::Parameters{}.petal.control_points.p);
}

TEST_CASE("preset: a number too large for a double names its key and line") {
    // README's example.
    const std::string text =
        "{\n  \"version\": 1,\n  \"description\": \"too long a step\",\n"
        "  \"animation\": { \"frames\": 240, \"interval\": 1e999 }\n}\n";
    const std::string message =
        ": 'animation.interval': expected a finite number, got 1e999 (out of range; line 4, "
        "column 45)";
    CHECK_THROWS_WITH(anthesis::io::parse_json(text, "my.json"), "my.json" + message);
    // A file of it, through load_preset.
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("anthesis-big-" + std::to_string(::getpid()) + ".json"))
                                 .string();
    anthesis::io::write_file_atomically(path, text);
    CHECK_THROWS_WITH(anthesis::io::load_preset(path), path + message);
    std::remove(path.c_str());
    // In an array, below zero, and a number of 400 digits.
    CHECK_THROWS_WITH(anthesis::io::parse_json("{\"version\": 1, \"petals\": {\"control_points\": "
                                               "[[0, 0, 0],\n  [1, -1e400, 2]]}}",
                                               "cp.json"),
                      "cp.json: 'petals.control_points[1][1]': expected a finite number, got "
                      "-1e400 (out of range; line 2, column 7)");
    CHECK_THROWS_WITH(
        anthesis::io::parse_json("{\"seed\": 1" + std::string(400, '0') + "}", "s.json"),
        "s.json: 'seed': expected a finite number, got " + std::string("1") + std::string(56, '0') +
            "... (out of range; line 1, column 10)");
    CHECK_THROWS_WITH(anthesis::io::parse_json("1e999", "n.json"),
                      "n.json: '(top level)': expected a finite number, got 1e999 (out of range; "
                      "line 1, column 1)");
}

TEST_CASE("preset: every physics parameter round-trips and is reachable by --set") {
    anthesis::Parameters p = anthesis::io::load_preset(
        "", {"physics.integrator=symplectic", "physics.substeps=9", "physics.gravity=[1,2,-3]",
             "physics.springs.flexion.enabled=false", "physics.springs.shear.damping=7",
             "physics.growth_forces.opening=false", "physics.wilt.enabled=true",
             "physics.wilt.age=3.5", "physics.fall.ground=-2", "physics.hinge=12",
             "physics.mass_bias=0", "physics.stretch_limit=0.25", "physics.damping=0.1"});
    CHECK(p.physics.integrator == anthesis::Integrator::Symplectic);
    CHECK(p.physics.substeps == 9);
    CHECK(p.physics.gravity == anthesis::Vec3(1, 2, -3));
    CHECK_FALSE(p.physics.flexion.enabled);
    CHECK(p.physics.shear.damping == 7);
    CHECK_FALSE(p.physics.growth_forces[3]);
    CHECK(p.physics.wilt.enabled);
    CHECK(p.physics.wilt.age == 3.5);
    CHECK(p.physics.fall.ground == -2);
    CHECK(p.physics.hinge == 12);
    CHECK(p.physics.mass_bias == 0);
    CHECK(p.physics.stretch_limit == 0.25);
    CHECK(p.physics.damping == 0.1);
    const anthesis::Parameters q =
        anthesis::io::parameters_from_json(anthesis::io::parameters_to_json(p), "round trip");
    CHECK(q.physics == p.physics);
    const anthesis::Parameters c = anthesis::io::load_preset(
        "", {"collision.enabled=true", "collision.response=penalty", "collision.k1=7",
             "collision.ga.population=40", "collision.ga.selection=roulette", "collision.depth=4",
             "petals.nesting=0.05"});
    CHECK(c.collision.enabled);
    CHECK(c.collision.response == anthesis::CollisionResponse::Penalty);
    CHECK(c.collision.k1 == 7);
    CHECK(c.collision.ga.population == 40);
    CHECK(c.collision.ga.selection == anthesis::Selection::Roulette);
    CHECK(c.collision.depth == 4);
    CHECK(c.petal.nesting == 0.05);
    const anthesis::Parameters c2 =
        anthesis::io::parameters_from_json(anthesis::io::parameters_to_json(c), "round trip");
    CHECK(c2.collision == c.collision);
    CHECK(c2.petal.nesting == c.petal.nesting);
}

TEST_CASE("preset: bad input names the file, the key and what was expected") {
    json doc = default_doc();
    doc["render"]["tessellation"] = 0;
    CHECK(preset_error_of(doc) ==
          "test.json: 'render.tessellation': expected an integer in 1..512, got 0");

    doc = default_doc();
    doc["render"]["tessellation"] = "many";
    CHECK_THAT(preset_error_of(doc),
               Catch::Contains("'render.tessellation'") && Catch::Contains("\"many\""));

    doc = default_doc();
    doc["petals"]["control_points"][5][1] = "x";
    CHECK(preset_error_of(doc) ==
          "test.json: 'petals.control_points[5][1]': expected a number, got \"x\"");

    doc = default_doc();
    doc["petals"]["control_points"].erase(15);
    CHECK_THAT(preset_error_of(doc), Catch::Contains("'petals.control_points': expected 16"));

    doc = default_doc();
    doc["render"]["tesselation"] = 64;  // misspelt
    CHECK_THAT(preset_error_of(doc),
               Catch::StartsWith("test.json: 'render.tesselation': unknown key"));

    doc = default_doc();
    doc.erase("version");  // the one field every preset needs
    CHECK(preset_error_of(doc) == "test.json: 'version': required field is missing");

    doc = default_doc();
    doc["version"] = 2;  // from a newer Anthesis: it says so, and what this one reads
    CHECK(preset_error_of(doc) ==
          "test.json: 'version': this preset is from a newer Anthesis (preset version 2); this "
          "Anthesis reads preset version 1 (update Anthesis to open it)");
    doc["version"] = 0;
    CHECK(preset_error_of(doc) == "test.json: 'version': expected 1, got 0");
    doc["version"] = "1";
    CHECK(preset_error_of(doc) == "test.json: 'version': expected 1, got \"1\"");

    doc = default_doc();
    doc["render"]["control_net"] = 1;
    CHECK(preset_error_of(doc) == "test.json: 'render.control_net': expected true or false, got 1");
}

TEST_CASE("preset: truncated, binary and missing files are refused clearly") {
    const std::string text = anthesis::io::default_preset_text();
    CHECK_THROWS_WITH(anthesis::io::parse_json(text.substr(0, text.size() / 2), "cut.json"),
                      Catch::StartsWith("cut.json: not valid JSON"));
    CHECK_THROWS_WITH(anthesis::io::parse_json(std::string("\x89PNG\r\n\x1a\n\0\0", 10), "b.json"),
                      Catch::StartsWith("b.json: not valid JSON"));
    CHECK_THROWS_WITH(anthesis::io::load_preset("/nonexistent/preset.json"),
                      Catch::StartsWith("/nonexistent/preset.json: cannot read"));
}

TEST_CASE("preset: --set reaches fields the file leaves to their defaults") {
    json doc = default_doc();
    doc.erase("render");
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("anthesis-no-render-" + std::to_string(::getpid()) + ".json"))
                                 .string();
    {
        std::ofstream out(path);
        out << doc.dump();
    }
    const auto plain = anthesis::io::load_preset(path);
    CHECK(plain.render.tessellation == anthesis::RenderParams{}.tessellation);
    const auto p = anthesis::io::load_preset(path, {"render.tessellation=7"});
    CHECK(p.render.tessellation == 7);
    std::remove(path.c_str());
}

TEST_CASE("preset: --set overrides one field by its path") {
    const auto p =
        anthesis::io::load_preset("", {"render.tessellation=64", "render.control_net=true"});
    CHECK(p.render.tessellation == 64);
    CHECK(p.render.control_net);
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"render.tesselation=64"}),
                      Catch::Contains("no such key"));
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"render.tessellation=1000"}),
                      Catch::Contains("expected an integer in 1..512, got 1000"));
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"render.tessellation"}),
                      Catch::Contains("expected KEY=VALUE"));
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"render.tessellation=nan"}),
                      Catch::Contains("\"nan\""));
}

TEST_CASE("preset: every shipped preset loads") {
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(ANTHESIS_PRESET_DIR)) {
        if (entry.path().extension() != ".json") {
            continue;
        }
        INFO(entry.path());
        const anthesis::Parameters p = anthesis::io::load_preset(entry.path().string());
        CHECK(p.petal.count >= 1);
        ++n;
    }
    CHECK(n >= 6);
    // The figure presets carry the thesis's rates.
    const auto fig411 =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/fig-4-11.json");
    CHECK(fig411.petal.growth[anthesis::PetalChannel::Length].rate == 0.8);
    CHECK(fig411.petal.growth[anthesis::PetalChannel::Width].rate == 0.6);
    CHECK(fig411.petal.growth[anthesis::PetalChannel::Curvature].rate == 0.2);
    const auto fig412 =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/fig-4-12.json");
    CHECK(fig412.petal.growth[anthesis::PetalChannel::Length].rate == 0.0);
    CHECK(fig412.petal.growth[anthesis::PetalChannel::Width].rate == 1.0);
    CHECK(fig412.petal.growth[anthesis::PetalChannel::Curvature].rate == 0.1);
    const auto daisy =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/daisy-13.json");
    CHECK(daisy.petal.count == 13);
    CHECK(daisy.petal.shape == anthesis::PetalShape::Lanceolate);
}

TEST_CASE("preset: growth channels are checked against their ranges") {
    json doc = default_doc();
    doc["petals"]["growth"]["length"]["initial"] = 0;
    CHECK(preset_error_of(doc) ==
          "test.json: 'petals.growth.length.initial': expected a number in (0, 10], got 0");
    doc = default_doc();
    doc["petals"]["growth"]["opening"]["rate"] = json::object();
    CHECK(preset_error_of(doc) ==
          "test.json: 'petals.growth.opening.rate': expected a number, got {}");
    doc = default_doc();
    doc["centre"]["seeds"] = -1;
    CHECK_THAT(preset_error_of(doc),
               Catch::StartsWith("test.json: 'centre.seeds': expected an integer in 0..5000"));
    doc = default_doc();
    doc["petals"]["shape"] = "user";
    doc["petals"].erase("control_points");
    CHECK_THAT(preset_error_of(doc),
               Catch::Contains("'petals.control_points': required field is missing"));
    doc = default_doc();
    doc["animation"]["interval"] = 0;
    CHECK_THAT(preset_error_of(doc),
               Catch::Contains("'animation.interval': expected a number in (0, 3600]"));
}

namespace {

std::string scratch_path(const std::string& name) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("anthesis-preset-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

}  // namespace

TEST_CASE("preset: save, load, and every frame is identical") {
    anthesis::Parameters p =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/rudbeckia.json");
    p.petal.control_points(2, 1).y() = -0.123456789012345;  // a value JSON must keep exactly
    p.seed = 987654321;
    const std::string path = scratch_path("round-trip.json");
    anthesis::io::save_preset(path, p);
    const anthesis::Parameters q = anthesis::io::load_preset(path);
    anthesis::Simulation a(p), b(q);
    REQUIRE(a.frame_count() == b.frame_count());
    for (int k = 0; k < a.frame_count(); ++k) {
        const auto& fa = a.frame(k);
        const auto& fb = b.frame(k);
        REQUIRE(fa.petals.size() == fb.petals.size());
        for (std::size_t i = 0; i < fa.petals.size(); ++i) {
            REQUIRE(fa.petals[i].patch.p == fb.petals[i].patch.p);
        }
        REQUIRE(fa.seeds.size() == fb.seeds.size());
        for (std::size_t i = 0; i < fa.seeds.size(); ++i) {
            REQUIRE(fa.seeds[i].position == fb.seeds[i].position);
        }
    }
    CHECK(q.seed == 987654321u);
    CHECK(q.description == p.description);
}

TEST_CASE("preset: a failed save leaves the old file byte-identical") {
    const std::string path = scratch_path("keep.json");
    anthesis::io::save_preset(path, anthesis::io::load_preset(""));
    const std::string before = anthesis::io::read_file(path);
    const auto dir = std::filesystem::path(path).parent_path();
    // An unwritable folder (root ignores permissions, so make the target a folder's child
    // that cannot be created instead when running as root).
    std::filesystem::permissions(
        dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    anthesis::Parameters changed = anthesis::io::load_preset("");
    changed.petal.count = 13;
    bool failed = false;
    try {
        anthesis::io::save_preset(path, changed);
    } catch (const anthesis::io::IoError& e) {
        failed = true;
        CHECK(std::string(e.what()) == path + ": cannot write: Permission denied");
    }
    std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
    if (!failed) {  // running as root: permissions do not stop us; use a missing folder
        CHECK_THROWS_WITH(anthesis::io::save_preset(path + ".d/x.json", changed),
                          path + ".d/x.json: cannot write: No such file or directory");
        anthesis::io::write_file_atomically(path, before);
    }
    CHECK(anthesis::io::read_file(path) == before);

    // A full disk (the injected ENOSPC of atomic_file.hpp): from the first byte, and half
    // way through the file.
    const std::size_t size = before.size();
    for (const std::size_t room : {std::size_t{0}, size / 2}) {
        INFO("room for " << room << " of " << size << " bytes");
        anthesis::io::set_injected_write_failure(anthesis::io::InjectedWriteFailure{ENOSPC, room});
        CHECK_THROWS_WITH(anthesis::io::save_preset(path, changed),
                          path + ": cannot write: No space left on device");
        anthesis::io::set_injected_write_failure(std::nullopt);
        CHECK(anthesis::io::read_file(path) == before);
    }
    // No temporary file is left beside it.
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        CHECK(entry.path().filename().string().find(".tmp-") == std::string::npos);
    }
    // And with room again, the save goes through.
    anthesis::io::save_preset(path, changed);
    CHECK(anthesis::io::load_preset(path).petal.count == 13);
}

TEST_CASE("preset: twenty ways of being wrong, each refused with its message") {
    struct Case {
        const char* what;
        std::function<void(json&)> spoil;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"top level not an object", [](json& d) { d = json::array(); },
         "'(top level)': expected an object"},
        {"version missing", [](json& d) { d.erase("version"); },
         "'version': required field is missing"},
        {"version 2", [](json& d) { d["version"] = 2; },
         "'version': this preset is from a newer Anthesis (preset version 2); this Anthesis "
         "reads preset version 1"},
        {"unknown top-level key", [](json& d) { d["colour"] = "red"; }, "'colour': unknown key"},
        {"negative seed", [](json& d) { d["seed"] = -4; },
         "'seed': expected a non-negative integer"},
        {"seed a string", [](json& d) { d["seed"] = "x"; },
         "'seed': expected a non-negative integer"},
        {"zero frames", [](json& d) { d["animation"]["frames"] = 0; },
         "'animation.frames': expected an integer in 1..100000, got 0"},
        {"fractional frames", [](json& d) { d["animation"]["frames"] = 2.5; },
         "'animation.frames': expected an integer"},
        {"negative interval", [](json& d) { d["animation"]["interval"] = -1; },
         "'animation.interval': expected a number in (0, 3600]"},
        {"petals not an object", [](json& d) { d["petals"] = 5; }, "'petals': expected an object"},
        {"too many petals", [](json& d) { d["petals"]["count"] = 90; },
         "'petals.count': expected an integer in 1..89, got 90"},
        {"unknown shape", [](json& d) { d["petals"]["shape"] = "round"; },
         "'petals.shape': expected one of"},
        {"15 control points", [](json& d) { d["petals"]["control_points"].erase(0); },
         "'petals.control_points': expected 16"},
        {"a 2D control point",
         [](json& d) {
             d["petals"]["control_points"][3] = {1, 2};
         },
         "'petals.control_points[3]': expected [x, y, z]"},
        {"a string coordinate", [](json& d) { d["petals"]["control_points"][3][2] = "1"; },
         "'petals.control_points[3][2]': expected a number"},
        {"huge coordinate", [](json& d) { d["petals"]["control_points"][3][2] = 1e308 * 10; },
         "'petals.control_points[3][2]'"},
        {"unknown channel",
         [](json& d) { d["petals"]["growth"]["height"] = d["petals"]["growth"]["length"]; },
         "'petals.growth.height': unknown key"},
        {"rate negative", [](json& d) { d["petals"]["growth"]["width"]["rate"] = -0.5; },
         "'petals.growth.width.rate': expected a number in [0, 100]"},
        {"opening out of range", [](json& d) { d["petals"]["growth"]["opening"]["final"] = 400; },
         "'petals.growth.opening.final': expected a number in [-90, 180]"},
        {"channel not an object", [](json& d) { d["petals"]["growth"]["mass"] = 1; },
         "'petals.growth.mass': expected an object, got 1"},
        {"seed radius zero", [](json& d) { d["centre"]["growth"]["seed_radius"]["initial"] = 0; },
         "'centre.growth.seed_radius.initial': expected a number in (0, 5]"},
        {"too many seeds", [](json& d) { d["centre"]["seeds"] = 6000; },
         "'centre.seeds': expected an integer in 0..5000"},
        {"tessellation 0", [](json& d) { d["render"]["tessellation"] = 0; },
         "'render.tessellation': expected an integer in 1..512"},
        {"control_net a string", [](json& d) { d["render"]["control_net"] = "yes"; },
         "'render.control_net': expected true or false"},
        {"description a number", [](json& d) { d["description"] = 5; },
         "'description': expected a string"},
        {"physics not an object", [](json& d) { d["physics"] = true; },
         "'physics': expected an object"},
        {"unknown integrator", [](json& d) { d["physics"]["integrator"] = "rk4"; },
         "'physics.integrator': expected \"implicit\" or \"symplectic\", got \"rk4\""},
        {"zero substeps", [](json& d) { d["physics"]["substeps"] = 0; },
         "'physics.substeps': expected an integer in 1..1000, got 0"},
        {"2D gravity",
         [](json& d) {
             d["physics"]["gravity"] = {0, -9.8};
         },
         "'physics.gravity': expected [x, y, z]"},
        {"absurd gravity",
         [](json& d) {
             d["physics"]["gravity"] = {0, 0, -1e9};
         },
         "'physics.gravity': expected a vector of length at most 1e5"},
        {"negative stiffness", [](json& d) { d["physics"]["springs"]["shear"]["stiffness"] = -1; },
         "'physics.springs.shear.stiffness': expected a number in [0, 1e+07]"},
        {"unknown spring type", [](json& d) { d["physics"]["springs"]["bend"] = json::object(); },
         "'physics.springs.bend': unknown key"},
        {"growth force not a bool", [](json& d) { d["physics"]["growth_forces"]["length"] = 1; },
         "'physics.growth_forces.length': expected true or false"},
        {"stretch limit too large", [](json& d) { d["physics"]["stretch_limit"] = 11; },
         "'physics.stretch_limit': expected a number in [0, 10]"},
        {"wilt stiffness above 1", [](json& d) { d["physics"]["wilt"]["stiffness"] = 1.5; },
         "'physics.wilt.stiffness': expected a number in [0, 1]"},
        {"unknown collision response", [](json& d) { d["collision"]["response"] = "bounce"; },
         "'collision.response': expected \"ga\" or \"penalty\" or \"detect\", got \"bounce\""},
        {"GA population of one", [](json& d) { d["collision"]["ga"]["population"] = 1; },
         "'collision.ga.population': expected an integer in 2..4096, got 1"},
        {"unknown selection", [](json& d) { d["collision"]["ga"]["selection"] = "random"; },
         "'collision.ga.selection': expected \"tournament\" or \"roulette\""},
        {"mutation above 1", [](json& d) { d["collision"]["ga"]["mutation"] = 2; },
         "'collision.ga.mutation': expected a number in [0, 1]"},
        {"nesting too large", [](json& d) { d["petals"]["nesting"] = 0.8; },
         "'petals.nesting': expected a number in [0, 0.5]"},
        {"fall friction negative", [](json& d) { d["physics"]["fall"]["friction"] = -0.1; },
         "'physics.fall.friction': expected a number in [0, 1]"},
    };
    for (const Case& c : cases) {
        json doc = default_doc();
        c.spoil(doc);
        INFO(c.what);
        const std::string message = preset_error_of(doc);
        CHECK_THAT(message, Catch::StartsWith("test.json: ") && Catch::Contains(c.message));
    }
    CHECK(cases.size() >= 20);
}

TEST_CASE("preset: the florets, the stem and the look default, round-trip and take --set",
          "[preset]") {
    using anthesis::Colour;
    // Left out, they are the built-in defaults; the colours are the nearest k/255.
    const anthesis::Parameters plain = from_text(R"({"version": 1})");
    const anthesis::Parameters defaults;
    CHECK(plain.centre.florets == defaults.centre.florets);
    CHECK(plain.stem == defaults.stem);
    CHECK(plain.look == defaults.look);
    CHECK(defaults.centre.florets.enabled);
    CHECK(defaults.centre.florets.start == 4.0);
    CHECK(defaults.centre.florets.duration == 6.0);
    CHECK(defaults.centre.florets.open_time == 3.0);
    CHECK(defaults.stem.enabled);
    CHECK(defaults.stem.length.initial == 2.0);
    CHECK(defaults.stem.length.final_value == 8.0);
    CHECK(defaults.stem.length.rate == 0.8);
    CHECK(defaults.stem.radius == 0.15);
    CHECK(defaults.stem.bend_deg == 12.0);
    CHECK(defaults.look.petal.base == Colour{0xf3 / 255.0, 0xe7 / 255.0, 0xa2 / 255.0});
    CHECK(defaults.look.petal.eye_size == 0.0);
    CHECK(defaults.look.petal.margin_width == 0.06);
    CHECK(defaults.look.petal.veins == 0.45);
    CHECK(defaults.look.petal.translucency == 0.55);
    CHECK(defaults.look.petal.back == 0.18);
    CHECK(defaults.look.petal.hue_variation == 0.02);
    const json written = anthesis::io::parameters_to_json(defaults);
    CHECK(written["look"]["petal"]["base"] == "#f3e7a2");
    CHECK(written["look"]["florets"]["pollen"] == "#f8dc50");
    CHECK(written["look"]["stem"] == "#558a35");
    CHECK(written["stem"]["bend"] == 12.0);
    CHECK(written["stem"]["length"]["final"] == 8.0);
    CHECK(written["centre"]["florets"]["open_time"] == 3.0);
    // Each colour a default is within half a step of the value asked for.
    for (const double x : {defaults.look.petal.base[0], defaults.look.petal.eye[2],
                           defaults.look.florets.spent[1], defaults.look.receptacle[0]}) {
        CHECK(std::fabs(x * 255.0 - std::round(x * 255.0)) < 1e-9);
    }
    CHECK(std::fabs(defaults.look.petal.base[0] - 0xf3 / 255.0) <= 0.5 / 255.0);

    // Every field set, by --set (colours in either case), saved and loaded: the same.
    const anthesis::Parameters p =
        anthesis::io::load_preset("", {"centre.florets.enabled=false",
                                       "centre.florets.start=1.5",
                                       "centre.florets.duration=0",
                                       "centre.florets.open_time=0.25",
                                       "stem.enabled=false",
                                       "stem.length.initial=0",
                                       "stem.length.final=30",
                                       "stem.length.rate=2",
                                       "stem.radius=0.4",
                                       "stem.bend=90",
                                       "look.petal.base=#ff0000",
                                       "look.petal.middle=#ABCDEF",
                                       "look.petal.tip=#000000",
                                       "look.petal.margin=#FfFfFf",
                                       "look.petal.eye=#123456",
                                       "look.petal.eye_size=0.3",
                                       "look.petal.margin_width=0.5",
                                       "look.petal.veins=1",
                                       "look.petal.translucency=0",
                                       "look.petal.back=0.7",
                                       "look.petal.hue_variation=0.5",
                                       "look.florets.bud=#010203",
                                       "look.florets.open=#a0b0c0",
                                       "look.florets.pollen=#fefdfc",
                                       "look.florets.spent=#0a0b0c",
                                       "look.bract=#102030",
                                       "look.stem=#405060",
                                       "look.receptacle=#708090",
                                       "petals.outline.kind=fringed",
                                       "petals.outline.teeth=12",
                                       "petals.outline.depth=0.2",
                                       "petals.variation.length=0.1",
                                       "petals.variation.twist=8",
                                       "petals.variation.droop=30",
                                       "stamens.enabled=true",
                                       "stamens.count=33",
                                       "stamens.pistil=0",
                                       "stamens.versatile=true",
                                       "look.anther=#aa5500",
                                       "look.petal.spots.count=77",
                                       "look.petal.spots.colour=#200010",
                                       "look.petal.spots.size=0.05",
                                       "look.petal.spots.from=0.2",
                                       "look.petal.spots.to=0.9",
                                       "look.petal.spots.spread=0.4",
                                       "look.petal.midrib.colour=#00ff00",
                                       "look.petal.midrib.width=0.25",
                                       "look.petal.midrib.length=0.75",
                                       "look.petal.bud.colour=#336600",
                                       "look.petal.bud.amount=0.6",
                                       "look.petaloid_sepals=true"});
    CHECK_FALSE(p.centre.florets.enabled);
    CHECK(p.centre.florets.start == 1.5);
    CHECK(p.centre.florets.duration == 0.0);
    CHECK(p.centre.florets.open_time == 0.25);
    CHECK_FALSE(p.stem.enabled);
    CHECK(p.stem.length.initial == 0.0);
    CHECK(p.stem.length.final_value == 30.0);
    CHECK(p.stem.length.rate == 2.0);
    CHECK(p.stem.radius == 0.4);
    CHECK(p.stem.bend_deg == 90.0);
    CHECK(p.look.petal.base == Colour{1.0, 0.0, 0.0});
    CHECK(p.look.petal.middle == Colour{0xab / 255.0, 0xcd / 255.0, 0xef / 255.0});
    CHECK(p.look.petal.margin == Colour{1.0, 1.0, 1.0});
    CHECK(p.look.petal.eye == Colour{0x12 / 255.0, 0x34 / 255.0, 0x56 / 255.0});
    CHECK(p.look.petal.eye_size == 0.3);
    CHECK(p.look.petal.hue_variation == 0.5);
    CHECK(p.look.florets.bud == Colour{1 / 255.0, 2 / 255.0, 3 / 255.0});
    CHECK(p.look.receptacle == Colour{0x70 / 255.0, 0x80 / 255.0, 0x90 / 255.0});
    const json saved = anthesis::io::parameters_to_json(p);
    CHECK(saved["look"]["petal"]["middle"] == "#abcdef");  // written in lower case
    const std::string path = scratch_path("organs.json");
    anthesis::io::save_preset(path, p);
    const anthesis::Parameters q = anthesis::io::load_preset(path);
    CHECK(q.centre.florets == p.centre.florets);
    CHECK(q.stem == p.stem);
    CHECK(q.look == p.look);
    CHECK(p.petal.outline == anthesis::PetalOutline{anthesis::OutlineKind::Fringed, 12, 0.2});
    CHECK(p.petal.variation == anthesis::PetalVariation{0.1, 8.0, 30.0});
    CHECK(q.petal.outline == p.petal.outline);
    CHECK(q.petal.variation == p.petal.variation);
    CHECK(p.stamens.enabled);
    CHECK(p.stamens.count == 33);
    CHECK(p.stamens.pistil == 0.0);
    CHECK(p.stamens.versatile);
    CHECK(q.stamens == p.stamens);
    CHECK(p.look.anther == Colour{0xaa / 255.0, 0x55 / 255.0, 0.0});
    CHECK(p.look.petal.spots.count == 77);
    CHECK(p.look.petal.spots.colour == Colour{0x20 / 255.0, 0.0, 0x10 / 255.0});
    CHECK(p.look.petal.spots.size == 0.05);
    CHECK(p.look.petal.spots.from == 0.2);
    CHECK(p.look.petal.spots.to == 0.9);
    CHECK(p.look.petal.spots.spread == 0.4);
    CHECK(p.look.petal.midrib == anthesis::PetalMidrib{Colour{0.0, 1.0, 0.0}, 0.25, 0.75});
    CHECK(p.look.petal.bud == anthesis::PetalBud{Colour{0x33 / 255.0, 0x66 / 255.0, 0.0}, 0.6});
    CHECK(p.look.petaloid_sepals);
    CHECK(anthesis::io::parameters_to_json(q) == saved);
    // A colour that is not a k/255 is saved as the nearest, which then loads and saves as
    // itself.
    anthesis::Parameters odd;
    odd.look.stem = {0.5, 0.1, 0.999};
    const json once = anthesis::io::parameters_to_json(odd);
    CHECK(once["look"]["stem"] == "#801aff");
    const anthesis::Parameters back = anthesis::io::parameters_from_json(once, "odd");
    CHECK(back.look.stem == Colour{128 / 255.0, 26 / 255.0, 1.0});
    CHECK(anthesis::io::parameters_to_json(back) == once);

    // None of the organs' and look's fields changes the flower from its start: the frames
    // stay. The outline and the variation do (what collides and how the petals grow).
    anthesis::Parameters organs_only = p;
    organs_only.petal.outline = defaults.petal.outline;
    organs_only.petal.variation = defaults.petal.variation;
    CHECK(organs_only.stamens != defaults.stamens);  // drawing only, like the stem
    CHECK_FALSE(anthesis::structure_differs(defaults, organs_only));
    CHECK(anthesis::structure_differs(defaults, p));
}

TEST_CASE("preset: bad florets, stem and look fields are refused, naming the key", "[preset]") {
    struct Case {
        const char* what;
        std::function<void(json&)> spoil;
        const char* message;
    };
    const std::vector<Case> cases = {
        {"short colour", [](json& d) { d["look"]["petal"]["base"] = "#12"; },
         "test.json: 'look.petal.base': expected a colour '#rrggbb', got \"#12\""},
        {"colour without #", [](json& d) { d["look"]["stem"] = "123456"; },
         "test.json: 'look.stem': expected a colour '#rrggbb', got \"123456\""},
        {"colour not hex", [](json& d) { d["look"]["florets"]["pollen"] = "#12345g"; },
         "test.json: 'look.florets.pollen': expected a colour '#rrggbb', got \"#12345g\""},
        {"colour too long", [](json& d) { d["look"]["bract"] = "#1234567"; },
         "test.json: 'look.bract': expected a colour '#rrggbb', got \"#1234567\""},
        {"colour a number", [](json& d) { d["look"]["receptacle"] = 5; },
         "test.json: 'look.receptacle': expected a colour '#rrggbb', got 5"},
        {"colour an array",
         [](json& d) {
             d["look"]["petal"]["eye"] = {1, 0, 0};
         },
         "test.json: 'look.petal.eye': expected a colour '#rrggbb', got [1,0,0]"},
        {"eye too large", [](json& d) { d["look"]["petal"]["eye_size"] = 1.5; },
         "test.json: 'look.petal.eye_size': expected a number in [0, 1], got 1.5"},
        {"margin too wide", [](json& d) { d["look"]["petal"]["margin_width"] = 0.6; },
         "test.json: 'look.petal.margin_width': expected a number in [0, 0.5], got 0.6"},
        {"veins negative", [](json& d) { d["look"]["petal"]["veins"] = -0.1; },
         "test.json: 'look.petal.veins': expected a number in [0, 1], got -0.1"},
        {"translucency a string", [](json& d) { d["look"]["petal"]["translucency"] = "half"; },
         "test.json: 'look.petal.translucency': expected a number, got \"half\""},
        {"back above 1", [](json& d) { d["look"]["petal"]["back"] = 2; },
         "test.json: 'look.petal.back': expected a number in [0, 1], got 2"},
        {"hue spread too wide", [](json& d) { d["look"]["petal"]["hue_variation"] = 0.51; },
         "test.json: 'look.petal.hue_variation': expected a number in [0, 0.5], got 0.51"},
        {"too many spots", [](json& d) { d["look"]["petal"]["spots"]["count"] = 2001; },
         "test.json: 'look.petal.spots.count': expected an integer in 0..2000, got 2001"},
        {"spots too large", [](json& d) { d["look"]["petal"]["spots"]["size"] = 0.2; },
         "test.json: 'look.petal.spots.size': expected a number in [0.001, 0.1], got 0.2"},
        {"spots' band backwards",
         [](json& d) {
             d["look"]["petal"]["spots"]["from"] = 0.7;
             d["look"]["petal"]["spots"]["to"] = 0.3;
         },
         "test.json: 'look.petal.spots.from': the spots' band (0.700000 to 0.300000) must "
         "start before it ends"},
        {"unknown spot key", [](json& d) { d["look"]["petal"]["spots"]["shape"] = "round"; },
         "test.json: 'look.petal.spots.shape': unknown key"},
        {"midrib too wide", [](json& d) { d["look"]["petal"]["midrib"]["width"] = 1.5; },
         "test.json: 'look.petal.midrib.width': expected a number in [0, 1], got 1.5"},
        {"midrib length 0", [](json& d) { d["look"]["petal"]["midrib"]["length"] = 0; },
         "test.json: 'look.petal.midrib.length': expected a number in [0.01, 1], got 0"},
        {"bud too green", [](json& d) { d["look"]["petal"]["bud"]["amount"] = 1.5; },
         "test.json: 'look.petal.bud.amount': expected a number in [0, 1], got 1.5"},
        {"bud colour a name", [](json& d) { d["look"]["petal"]["bud"]["colour"] = "green"; },
         "test.json: 'look.petal.bud.colour': expected a colour '#rrggbb', got \"green\""},
        {"unknown bud key", [](json& d) { d["look"]["petal"]["bud"]["fade"] = 0.5; },
         "test.json: 'look.petal.bud.fade': unknown key"},
        {"versatile a number", [](json& d) { d["stamens"]["versatile"] = 1; },
         "test.json: 'stamens.versatile': expected true or false, got 1"},
        {"petaloid a string", [](json& d) { d["look"]["petaloid_sepals"] = "yes"; },
         "test.json: 'look.petaloid_sepals': expected true or false, got \"yes\""},
        {"unknown petal look", [](json& d) { d["look"]["petal"]["colour"] = "#000000"; },
         "test.json: 'look.petal.colour': unknown key"},
        {"unknown floret colour", [](json& d) { d["look"]["florets"]["ripe"] = "#000000"; },
         "test.json: 'look.florets.ripe': unknown key"},
        {"unknown look", [](json& d) { d["look"]["leaf"] = "#000000"; },
         "test.json: 'look.leaf': unknown key"},
        {"look not an object", [](json& d) { d["look"] = "yellow"; },
         "test.json: 'look': expected an object, got \"yellow\""},
        {"florets enabled a number", [](json& d) { d["centre"]["florets"]["enabled"] = 1; },
         "test.json: 'centre.florets.enabled': expected true or false, got 1"},
        {"florets start negative", [](json& d) { d["centre"]["florets"]["start"] = -1; },
         "test.json: 'centre.florets.start': expected a number in [0, 1000], got -1"},
        {"florets duration huge", [](json& d) { d["centre"]["florets"]["duration"] = 2000; },
         "test.json: 'centre.florets.duration': expected a number in [0, 1000], got 2000"},
        {"florets open no time", [](json& d) { d["centre"]["florets"]["open_time"] = 0; },
         "test.json: 'centre.florets.open_time': expected a number in [0.01, 1000], got 0"},
        {"unknown florets key", [](json& d) { d["centre"]["florets"]["speed"] = 1; },
         "test.json: 'centre.florets.speed': unknown key"},
        {"stem radius too thick", [](json& d) { d["stem"]["radius"] = 10; },
         "test.json: 'stem.radius': expected a number in [0.01, 5], got 10"},
        {"stem radius zero", [](json& d) { d["stem"]["radius"] = 0; },
         "test.json: 'stem.radius': expected a number in [0.01, 5], got 0"},
        {"stem bent over", [](json& d) { d["stem"]["bend"] = 100; },
         "test.json: 'stem.bend': expected a number in [0, 90], got 100"},
        {"stem length negative", [](json& d) { d["stem"]["length"]["initial"] = -1; },
         "test.json: 'stem.length.initial': expected a number in [0, 100], got -1"},
        {"stem length rate", [](json& d) { d["stem"]["length"]["rate"] = -1; },
         "test.json: 'stem.length.rate': expected a number in [0, 100], got -1"},
        {"stem length a number", [](json& d) { d["stem"]["length"] = 8; },
         "test.json: 'stem.length': expected an object, got 8"},
        {"unknown stem key", [](json& d) { d["stem"]["height"] = 3; },
         "test.json: 'stem.height': unknown key"},
        {"outline kind unknown", [](json& d) { d["petals"]["outline"]["kind"] = "wavy"; },
         "test.json: 'petals.outline.kind': expected \"entire\" or \"notched\" or \"toothed\" "
         "or \"fringed\", got \"wavy\""},
        {"outline too deep", [](json& d) { d["petals"]["outline"]["depth"] = 0.3; },
         "test.json: 'petals.outline.depth': expected a number in [0, 0.25], got 0.3"},
        {"outline no teeth", [](json& d) { d["petals"]["outline"]["teeth"] = 0; },
         "test.json: 'petals.outline.teeth': expected an integer in 1..40, got 0"},
        {"unknown outline key", [](json& d) { d["petals"]["outline"]["lobes"] = 2; },
         "test.json: 'petals.outline.lobes': unknown key"},
        {"stamens count zero", [](json& d) { d["stamens"]["count"] = 0; },
         "test.json: 'stamens.count': expected an integer in 1..2000, got 0"},
        {"stamens ring inside out",
         [](json& d) {
             d["stamens"]["inner"] = 0.9;
             d["stamens"]["outer"] = 0.5;
         },
         "test.json: 'stamens.inner': the ring's inner edge (0.900000) lies beyond its outer "
         "edge (0.500000)"},
        {"stamens spread too far", [](json& d) { d["stamens"]["spread"] = 120; },
         "test.json: 'stamens.spread': expected a number in [0, 90], got 120"},
        {"unknown stamens key", [](json& d) { d["stamens"]["style"] = 1; },
         "test.json: 'stamens.style': unknown key"},
        {"anther colour", [](json& d) { d["look"]["anther"] = "gold"; },
         "test.json: 'look.anther': expected a colour '#rrggbb', got \"gold\""},
        {"variation twist too far", [](json& d) { d["petals"]["variation"]["twist"] = 50; },
         "test.json: 'petals.variation.twist': expected a number in [0, 45], got 50"},
        {"variation length negative", [](json& d) { d["petals"]["variation"]["length"] = -0.1; },
         "test.json: 'petals.variation.length': expected a number in [0, 0.5], got -0.1"},
        {"variation droop a word", [](json& d) { d["petals"]["variation"]["droop"] = "far"; },
         "test.json: 'petals.variation.droop': expected a number, got \"far\""},
    };
    for (const Case& c : cases) {
        json doc = anthesis::io::parameters_to_json(anthesis::Parameters{});
        c.spoil(doc);
        INFO(c.what);
        CHECK_THAT(preset_error_of(doc), Catch::StartsWith(c.message));
    }
    // Through --set, the same words, naming the override's document.
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"look.petal.base=#12"}),
                      "built-in default preset with --set: 'look.petal.base': expected a colour "
                      "'#rrggbb', got \"#12\"");
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"look.petal.base=red"}),
                      Catch::Contains("expected a colour '#rrggbb', got \"red\""));
    CHECK_THROWS_WITH(anthesis::io::load_preset("", {"look.petal.shade=#ffffff"}),
                      Catch::Contains("no such key"));
}
