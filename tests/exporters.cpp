#include "io/exporters.hpp"
#include "anthesis/bud_nesting.hpp"
#include "anthesis/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/gif_writer.hpp"
#include "io/preset.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <gif_lib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace {

fs::path export_scratch(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / ("anthesis-tests-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir / name;
}

}  // namespace

TEST_CASE("exporters: OBJ has every vertex, normal and triangle, grouped per petal") {
    const anthesis::Flower flower = anthesis::make_flower(anthesis::io::load_preset(""));
    REQUIRE(flower.petals.size() == 5);
    const anthesis::FlowerMesh mesh = anthesis::tessellate(flower, 8);
    const std::string obj = anthesis::io::obj_text(flower, mesh);
    std::istringstream in(obj);
    std::string line;
    int v = 0, vn = 0, f = 0, g = 0, o = 0;
    while (std::getline(in, line)) {
        v += line.rfind("v ", 0) == 0;
        vn += line.rfind("vn ", 0) == 0;
        f += line.rfind("f ", 0) == 0;
        g += line.rfind("g petal_", 0) == 0;
        o += line.rfind("o petal_", 0) == 0;
    }
    CHECK(v == 5 * 81);
    CHECK(vn == 5 * 81);
    CHECK(f == 5 * 128);
    CHECK(g == 5);
    CHECK(o == 5);  // Blender splits objects, not groups

    // With seeds: one more group, 48 triangles and 26 vertices a seed, every index valid.
    const std::string with_seeds = anthesis::io::obj_text(flower, mesh, true);
    std::istringstream in2(with_seeds);
    int v2 = 0, f2 = 0, seeds_group = 0;
    std::size_t max_index = 0;
    while (std::getline(in2, line)) {
        v2 += line.rfind("v ", 0) == 0;
        seeds_group += line == "g seeds";
        if (line.rfind("f ", 0) == 0) {
            ++f2;
            std::istringstream fs(line.substr(2));
            std::string corner;
            while (fs >> corner) {
                max_index = std::max(max_index, std::stoul(corner.substr(0, corner.find('/'))));
            }
        }
    }
    const int n_seeds = static_cast<int>(flower.seeds.size());
    CHECK(seeds_group == 1);
    CHECK(v2 == 5 * 81 + 26 * n_seeds);
    CHECK(f2 == 5 * 128 + 48 * n_seeds);
    CHECK(max_index == static_cast<std::size_t>(v2));
}

TEST_CASE("exporters: state file carries seeds, petals in world coordinates and progress") {
    const anthesis::Parameters params = anthesis::io::load_preset("");
    anthesis::Simulation sim(params);
    const anthesis::Flower& flower = sim.frame(100);
    const auto doc = nlohmann::json::parse(anthesis::io::state_text(flower, params, sim.growth()));
    CHECK(doc["frame"] == 100);
    CHECK(doc["time"].get<double>() == Approx(100 * params.animation.interval));
    REQUIRE(doc["seeds"].size() == static_cast<std::size_t>(params.centre.seeds));
    CHECK(doc["seeds"][7]["radius"].get<double>() == flower.seeds[7].radius);
    REQUIRE(doc["petals"].size() == 5);
    const auto& cps = doc["petals"][3]["control_points"];
    REQUIRE(cps.size() == 16);
    CHECK(cps[13][2].get<double>() == flower.petals[3].patch(3, 1).z());
    CHECK(doc["petals"][3]["progress"]["length"].get<double>() == flower.petals[3].progress[0]);
    CHECK(doc["petals"][3]["progress"]["opening"].get<double>() > 0.0);
    CHECK(doc["petals"][0]["base_angle_deg"].get<double>() == flower.petals[0].base_angle_deg);
}

TEST_CASE("exporters: a failed write leaves the previous file intact") {
    const fs::path target = export_scratch("keep.txt");
    anthesis::io::write_file_atomically(target.string(), "first");
    CHECK(anthesis::io::read_file(target.string()) == "first");
    anthesis::io::write_file_atomically(target.string(), "second");
    CHECK(anthesis::io::read_file(target.string()) == "second");

    // A folder that does not exist: an error naming the file, nothing left behind.
    const fs::path missing = export_scratch("no-such-dir") / "out.png";
    CHECK_THROWS_WITH(anthesis::io::write_file_atomically(missing.string(), "x"),
                      Catch::StartsWith(missing.string() + ": cannot write"));
    CHECK(!fs::exists(missing.parent_path()));

    // A target that cannot be replaced (a non-empty folder): the old content stays.
    const fs::path dir = export_scratch("busy");
    fs::create_directories(dir / "inside");
    CHECK_THROWS(anthesis::io::write_file_atomically(dir.string(), "x"));
    CHECK(fs::is_directory(dir / "inside"));
    for (const auto& entry : fs::directory_iterator(dir.parent_path())) {
        CHECK(entry.path().string().find(".tmp-") == std::string::npos);
    }
    fs::remove_all(target.parent_path());
}

TEST_CASE("exporters: the GIF reads back with its frame count, size and delays") {
    const fs::path path = export_scratch("grow.gif");
    {
        anthesis::io::GifWriter gif(path.string(), 40, 30, 0.05);
        for (int k = 0; k < 6; ++k) {
            anthesis::io::Image image{40, 30, std::vector<std::uint8_t>(40 * 30 * 4)};
            for (int y = 0; y < 30; ++y) {
                for (int x = 0; x < 40; ++x) {  // a gradient that moves with the frame
                    std::uint8_t* px = image.rgba.data() + (y * 40 + x) * 4;
                    px[0] = static_cast<std::uint8_t>(x * 6);
                    px[1] = static_cast<std::uint8_t>(y * 8);
                    px[2] = static_cast<std::uint8_t>(k * 40);
                    px[3] = 255;
                }
            }
            gif.add(image);
        }
        CHECK(!fs::exists(path));  // nothing in place until finished
        gif.finish();
    }
    int error = 0;
    GifFileType* in = DGifOpenFileName(path.string().c_str(), &error);
    REQUIRE(in != nullptr);
    REQUIRE(DGifSlurp(in) == GIF_OK);
    CHECK(in->ImageCount == 6);
    CHECK(in->SWidth == 40);
    CHECK(in->SHeight == 30);
    for (int k = 0; k < in->ImageCount; ++k) {
        GraphicsControlBlock gcb;
        REQUIRE(DGifSavedExtensionToGCB(in, k, &gcb) == GIF_OK);
        CHECK(gcb.DelayTime == 5);  // 0.05 s
    }
    // The palette keeps the gradient: the decoded top-right pixel is close to (234, 0, 200).
    const SavedImage& last = in->SavedImages[5];
    const ColorMapObject* map = last.ImageDesc.ColorMap ? last.ImageDesc.ColorMap : in->SColorMap;
    const GifColorType c = map->Colors[last.RasterBits[39]];
    CHECK(std::abs(c.Red - 234) <= 20);  // median cut on 5-bit channels
    CHECK(std::abs(c.Blue - 200) <= 20);
    DGifCloseFile(in, &error);

    // Abandoned before finish: no file, no temporary left.
    const fs::path dropped = export_scratch("dropped.gif");
    { anthesis::io::GifWriter gif(dropped.string(), 8, 8, 0.1); }
    CHECK(!fs::exists(dropped));
    for (const auto& entry : fs::directory_iterator(dropped.parent_path())) {
        CHECK(entry.path().string().find(".tmp-") == std::string::npos);
    }
}

TEST_CASE("exporters: GIF gradients dither instead of banding") {
    // 65536 colours (red across, green down) into 256: without dithering the palette's
    // steps show as bands; with it, every 8×8 block keeps the original average colour —
    // inside the palette's range (median cut's outermost colours are box averages, so the
    // extreme rim of the gradient cannot be matched exactly).
    const int n = 256;
    anthesis::io::Image image{n, n, std::vector<std::uint8_t>(n * n * 4)};
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            std::uint8_t* px = image.rgba.data() + (y * n + x) * 4;
            px[0] = static_cast<std::uint8_t>(x);
            px[1] = static_cast<std::uint8_t>(y);
            px[2] = 90;
            px[3] = 255;
        }
    }
    const fs::path path = export_scratch("gradient.gif");
    {
        anthesis::io::GifWriter gif(path.string(), n, n, 0.1);
        gif.add(image);
        gif.finish();
    }
    int error = 0;
    GifFileType* in = DGifOpenFileName(path.string().c_str(), &error);
    REQUIRE(in != nullptr);
    REQUIRE(DGifSlurp(in) == GIF_OK);
    const SavedImage& frame = in->SavedImages[0];
    const ColorMapObject* map = frame.ImageDesc.ColorMap ? frame.ImageDesc.ColorMap : in->SColorMap;
    double worst = 0;
    for (int by = 16; by < n - 16; by += 8) {
        for (int bx = 16; bx < n - 16; bx += 8) {
            double r = 0, g = 0, r0 = 0, g0 = 0;
            for (int y = by; y < by + 8; ++y) {
                for (int x = bx; x < bx + 8; ++x) {
                    const GifColorType c = map->Colors[frame.RasterBits[y * n + x]];
                    r += c.Red;
                    g += c.Green;
                    r0 += x;
                    g0 += y;
                }
            }
            worst = std::max({worst, std::abs(r - r0) / 64, std::abs(g - g0) / 64});
        }
    }
    DGifCloseFile(in, &error);
    INFO("worst 8x8 block error " << worst);
    CHECK(worst < 4.0);
}
