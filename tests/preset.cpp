#include "io/preset.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using anthesis::io::PresetError;
using nlohmann::json;

namespace {

json default_doc() {
    return anthesis::io::parse_json(anthesis::io::default_preset_text(), "default");
}

std::string error_of(const json& doc) {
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
}

TEST_CASE("preset: bad input names the file, the key and what was expected") {
    json doc = default_doc();
    doc["render"]["tessellation"] = 0;
    CHECK(error_of(doc) ==
          "test.json: 'render.tessellation': expected an integer in 1..512, got 0");

    doc = default_doc();
    doc["render"]["tessellation"] = "many";
    CHECK_THAT(error_of(doc),
               Catch::Contains("'render.tessellation'") && Catch::Contains("\"many\""));

    doc = default_doc();
    doc["petals"]["control_points"][5][1] = "x";
    CHECK(error_of(doc) ==
          "test.json: 'petals.control_points[5][1]': expected a number, got \"x\"");

    doc = default_doc();
    doc["petals"]["control_points"].erase(15);
    CHECK_THAT(error_of(doc), Catch::Contains("'petals.control_points': expected 16"));

    doc = default_doc();
    doc["render"]["tesselation"] = 64;  // misspelt
    CHECK_THAT(error_of(doc), Catch::StartsWith("test.json: 'render.tesselation': unknown key"));

    doc = default_doc();
    doc.erase("petals");
    CHECK(error_of(doc) == "test.json: 'petals': required field is missing");

    doc = default_doc();
    doc["version"] = 2;
    CHECK(error_of(doc) == "test.json: 'version': expected 1, got 2");

    doc = default_doc();
    doc["render"]["control_net"] = 1;
    CHECK(error_of(doc) == "test.json: 'render.control_net': expected true or false, got 1");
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
    CHECK(error_of(doc) ==
          "test.json: 'petals.growth.length.initial': expected a number in (0, 10], got 0");
    doc = default_doc();
    doc["petals"]["growth"]["opening"].erase("rate");
    CHECK(error_of(doc) == "test.json: 'petals.growth.opening.rate': required field is missing");
    doc = default_doc();
    doc["centre"]["seeds"] = -1;
    CHECK_THAT(error_of(doc),
               Catch::StartsWith("test.json: 'centre.seeds': expected an integer in 0..5000"));
    doc = default_doc();
    doc["petals"]["shape"] = "user";
    doc["petals"].erase("control_points");
    CHECK_THAT(error_of(doc),
               Catch::Contains("'petals.control_points': required field is missing"));
    doc = default_doc();
    doc["animation"]["interval"] = 0;
    CHECK_THAT(error_of(doc),
               Catch::Contains("'animation.interval': expected a number in (0, 3600]"));
}
