// The POV-Ray export, rendered by POV-Ray itself, against the OSMesa render of the frame.
#include "anthesis/simulation.hpp"
#include "cli/offscreen.hpp"
#include "io/pov_writer.hpp"
#include "io/preset.hpp"
#include "render/view_setup.hpp"

#include <stb/stb_image.h>
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace {

// Pixels that are not the background colour.
std::vector<bool> silhouette(const std::uint8_t* rgba, int n, int channels) {
    std::vector<bool> mask(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const std::uint8_t* px = rgba + static_cast<std::size_t>(k) * channels;
        mask[static_cast<std::size_t>(k)] =
            std::abs(px[0] - 33) + std::abs(px[1] - 36) + std::abs(px[2] - 43) > 24;
    }
    return mask;
}

}  // namespace

TEST_CASE("pov: the scene uses bicubic_patch for every petal and spheres for seeds") {
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const anthesis::Flower& f = sim.frame(120);
    const auto camera = anthesis::render::default_camera(sim);
    const std::string pov =
        anthesis::io::pov_text(f, anthesis::render::pov_camera(camera, 320, 240),
                               anthesis::render::pov_colours(anthesis::render::RenderOptions{}));
    std::size_t patches = 0, spheres = 0;
    for (std::size_t at = pov.find("bicubic_patch"); at != std::string::npos;
         at = pov.find("bicubic_patch", at + 1)) {
        ++patches;
    }
    for (std::size_t at = pov.find("sphere {"); at != std::string::npos;
         at = pov.find("sphere {", at + 1)) {
        ++spheres;
    }
    CHECK(patches == f.petals.size());
    CHECK(spheres == f.seeds.size());
    CHECK(pov.find("#version 3.7;") != std::string::npos);
    CHECK(pov.find("+W320 +H240") != std::string::npos);
}

TEST_CASE("pov: POV-Ray renders the scene and its silhouette matches the OSMesa render") {
    if (std::system("povray --version > /dev/null 2>&1") != 0) {
        FAIL("povray is not installed (scripts/install-deps.sh installs it)");
    }
    const auto dir =
        std::filesystem::temp_directory_path() / ("anthesis-pov-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    anthesis::Simulation sim(anthesis::io::load_preset(""));
    const auto camera = anthesis::render::default_camera(sim);
    anthesis::render::RenderOptions options;
    options.look = anthesis::render::Look::Plain;  // POV-Ray's scene has the flat background
    const int w = 160, h = 120;
    for (int frame : {60, 200}) {
        const anthesis::Flower& f = sim.frame(frame);
        char name[32];
        std::snprintf(name, sizeof name, "f%d", frame);  // (GCC 12 misreads "f" + to_string)
        const std::string scene = (dir / name).string() + ".pov";
        const std::string image = (dir / name).string() + ".png";
        anthesis::io::write_pov(scene, f, anthesis::render::pov_camera(camera, w, h),
                                anthesis::render::pov_colours(options));
        const std::string command = "povray +W" + std::to_string(w) + " +H" + std::to_string(h) +
                                    " -D +A +O" + image + " " + scene + " > " + scene + ".log 2>&1";
        INFO(command);
        REQUIRE(std::system(command.c_str()) == 0);
        int pw = 0, ph = 0, channels = 0;
        std::uint8_t* pixels = stbi_load(image.c_str(), &pw, &ph, &channels, 3);
        REQUIRE(pixels != nullptr);
        REQUIRE(pw == w);
        REQUIRE(ph == h);
        const auto pov_mask = silhouette(pixels, w * h, 3);
        stbi_image_free(pixels);

        anthesis::render::OffscreenContext context;
        context.renderer().set_flower(f, anthesis::tessellate(f, 32));
        const anthesis::io::Image gl = context.render(camera, options, w, h);
        const auto gl_mask = silhouette(gl.rgba.data(), w * h, 4);
        int both = 0, either = 0;
        for (std::size_t k = 0; k < gl_mask.size(); ++k) {
            both += gl_mask[k] && pov_mask[k];
            either += gl_mask[k] || pov_mask[k];
        }
        INFO("frame " << frame << ": overlap " << both << " of " << either << " pixels");
        REQUIRE(either > 200);
        CHECK(static_cast<double>(both) / either > 0.9);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE(
    "pov: the natural look: sky, ground, an area sun, veined translucent petals, florets, "
    "stem, and POV-Ray renders it") {
    if (std::system("command -v povray > /dev/null 2>&1") != 0) {
        FAIL("povray is not installed (scripts/install-deps.sh installs it)");
    }
    const anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/sunflower.json");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    const auto camera = anthesis::render::default_camera(sim);
    const anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    const anthesis::render::PetalMarks marks = anthesis::render::petal_marks(params);
    REQUIRE(marks.spots.value.empty());  // the sunflower's rays have no spots
    const anthesis::render::Organs organs = anthesis::render::organs_of(open, params);
    const anthesis::io::PovNatural natural =
        anthesis::render::pov_natural(options, organs, &marks, anthesis::Ground{});
    REQUIRE(natural.enabled);
    const auto dir =
        std::filesystem::temp_directory_path() / ("anthesis-pov-n-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string scene = (dir / "open.pov").string();
    const int w = 160, h = 120;
    anthesis::io::write_pov(scene, open, anthesis::render::pov_camera(camera, w, h),
                            anthesis::render::pov_colours(options), {}, natural);
    const std::string text = anthesis::io::read_file(scene);
    CHECK(text.find("sky_sphere") != std::string::npos);
    CHECK(text.find("background") == std::string::npos);
    CHECK(text.find("plane { z, ") != std::string::npos);
    CHECK(text.find("area_light") != std::string::npos);
    CHECK(text.find("pigment { uv_mapping gradient y") != std::string::npos);
    CHECK(text.find("png \"open.veins.png\"") != std::string::npos);
    CHECK(std::filesystem::exists(dir / "open.veins.png"));
    CHECK_FALSE(std::filesystem::exists(dir / "open.spots.png"));
    CHECK(text.find("spots.png") == std::string::npos);
    CHECK(text.find("function {") == std::string::npos);      // no midrib band
    CHECK(text.find("diffuse 0.65, ") != std::string::npos);  // light through from behind
    // One instance per floret, and the stem and receptacle as meshes.
    std::size_t instances = 0;
    for (std::size_t at = text.find("object { Floret"); at != std::string::npos;
         at = text.find("object { Floret", at + 1)) {
        ++instances;
    }
    CHECK(instances == organs.florets.size());
    CHECK(text.find("mesh2") != std::string::npos);
    const std::string image = (dir / "open.png").string();
    const std::string command = "cd " + dir.string() + " && povray +W" + std::to_string(w) + " +H" +
                                std::to_string(h) + " -D +Oopen.png open.pov > " + scene +
                                ".log 2>&1";
    INFO(command);
    REQUIRE(std::system(command.c_str()) == 0);
    int pw = 0, ph = 0, channels = 0;
    std::uint8_t* pixels = stbi_load(image.c_str(), &pw, &ph, &channels, 3);
    REQUIRE(pixels != nullptr);
    // The petals golden (red and green well over blue) and the ground greener than blue.
    int golden = 0, ground = 0;
    for (int k = 0; k < pw * ph; ++k) {
        const std::uint8_t* px = pixels + 3 * k;
        golden += px[0] > px[2] + 60 && px[1] > px[2] + 30;
        ground += px[1] > px[2] + 8 && px[1] >= px[0];
    }
    stbi_image_free(pixels);
    INFO(golden << " golden and " << ground << " ground pixels of " << pw * ph);
    CHECK(golden > 300);
    CHECK(ground > pw * ph / 4);
    std::filesystem::remove_all(dir);
}

TEST_CASE(
    "pov: the lily's tepals: spots from a map beside the scene, the midrib band, sepals "
    "as petals, and POV-Ray renders the spots") {
    if (std::system("command -v povray > /dev/null 2>&1") != 0) {
        FAIL("povray is not installed (scripts/install-deps.sh installs it)");
    }
    const anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/lily.json");
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    anthesis::render::Camera camera = anthesis::render::default_camera(open);
    camera.pitch_deg = 85.0f;
    const auto dir =
        std::filesystem::temp_directory_path() / ("anthesis-pov-l-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const int w = 240, h = 180;
    // Dark crimson pixels in POV-Ray's picture of the scene written from `p`.
    auto spot_pixels = [&](const anthesis::Parameters& p, const std::string& name,
                           std::string& text) {
        const anthesis::render::RenderOptions options = anthesis::render::options_from(p);
        const anthesis::render::PetalMarks marks = anthesis::render::petal_marks(p);
        const anthesis::io::PovNatural natural = anthesis::render::pov_natural(
            options, anthesis::render::organs_of(open, p), &marks, anthesis::Ground{});
        const std::string scene = (dir / (name + ".pov")).string();
        anthesis::io::write_pov(scene, open, anthesis::render::pov_camera(camera, w, h),
                                anthesis::render::pov_colours(options), {}, natural);
        text = anthesis::io::read_file(scene);
        const std::string command = "cd " + dir.string() + " && povray +W" + std::to_string(w) +
                                    " +H" + std::to_string(h) + " -D +O" + name + ".png " + name +
                                    ".pov > " + scene + ".log 2>&1";
        INFO(command);
        REQUIRE(std::system(command.c_str()) == 0);
        int pw = 0, ph = 0, channels = 0;
        std::uint8_t* pixels =
            stbi_load((dir / (name + ".png")).string().c_str(), &pw, &ph, &channels, 3);
        REQUIRE(pixels != nullptr);
        int n = 0;
        for (int k = 0; k < pw * ph; ++k) {
            const std::uint8_t* px = pixels + 3 * k;
            n += px[0] > 2 * px[1] + 25 && px[0] < 150 && px[2] < px[0];
        }
        stbi_image_free(pixels);
        return n;
    };
    std::string spotted_text, plain_text;
    const int spotted = spot_pixels(params, "lily", spotted_text);
    CHECK(std::filesystem::exists(dir / "lily.spots.png"));
    CHECK(spotted_text.find("png \"lily.spots.png\"") != std::string::npos);
    CHECK(spotted_text.find("uv_mapping function {") != std::string::npos);  // the midrib band
    // The outer three tepals are sepals drawn with the petals' texture.
    CHECK(spotted_text.find("// sepal") != std::string::npos);
    CHECK(spotted_text.find("texture { SepalTexture }") == std::string::npos);
    anthesis::Parameters unspotted = params;
    unspotted.look.petal.spots.count = 0;
    const int plain = spot_pixels(unspotted, "plain", plain_text);
    CHECK_FALSE(std::filesystem::exists(dir / "plain.spots.png"));
    INFO(spotted << " dark crimson pixels with spots, " << plain << " without");
    CHECK(spotted > 60);
    CHECK(spotted > 3 * plain);
    std::filesystem::remove_all(dir);
}

// The lily's green bud (look.petal.bud) in POV-Ray: a layer of the bud's green over each
// tepal by how closed it is, none once open; POV-Ray renders it, its tepals less pink.
TEST_CASE("pov: the lily's bud carries its green as a layer, and the open flower none") {
    if (std::system("command -v povray > /dev/null 2>&1") != 0) {
        FAIL("povray is not installed (scripts/install-deps.sh installs it)");
    }
    const anthesis::Parameters params =
        anthesis::io::load_preset(std::string(ANTHESIS_PRESET_DIR) + "/lily.json");
    anthesis::Simulation sim(params);
    const auto dir =
        std::filesystem::temp_directory_path() / ("anthesis-pov-b-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const int w = 160, h = 160;
    auto layers = [](const std::string& text) {
        std::size_t n = 0;
        for (std::size_t at = text.find("PetalTexture }\n  texture { pigment { srgbt");
             at != std::string::npos;
             at = text.find("PetalTexture }\n  texture { pigment { srgbt", at + 1)) {
            ++n;
        }
        return n;
    };
    // Pink pixels (the tepals' crimson) in POV-Ray's picture of frame `frame` from `p`.
    auto pink = [&](const anthesis::Parameters& p, int frame, const std::string& name,
                    std::string& text) {
        const anthesis::Flower& f = sim.frame(frame);
        anthesis::render::Camera camera;
        camera.frame(f.bounds());
        const anthesis::render::RenderOptions options = anthesis::render::options_from(p);
        const anthesis::io::PovNatural natural = anthesis::render::pov_natural(
            options, anthesis::render::organs_of(f, p), nullptr, anthesis::Ground{});
        const std::string scene = (dir / (name + ".pov")).string();
        anthesis::io::write_pov(scene, f, anthesis::render::pov_camera(camera, w, h),
                                anthesis::render::pov_colours(options), {}, natural);
        text = anthesis::io::read_file(scene);
        const std::string command = "cd " + dir.string() + " && povray +W" + std::to_string(w) +
                                    " +H" + std::to_string(h) + " -D +O" + name + ".png " + name +
                                    ".pov > " + scene + ".log 2>&1";
        INFO(command);
        REQUIRE(std::system(command.c_str()) == 0);
        int pw = 0, ph = 0, channels = 0;
        std::uint8_t* pixels =
            stbi_load((dir / (name + ".png")).string().c_str(), &pw, &ph, &channels, 3);
        REQUIRE(pixels != nullptr);
        int n = 0;
        for (int k = 0; k < pw * ph; ++k) {
            const std::uint8_t* px = pixels + 3 * k;
            n += px[0] > px[1] + 60 && px[0] > px[2] + 10;
        }
        stbi_image_free(pixels);
        return n;
    };
    anthesis::Parameters no_green = params;
    no_green.look.petal.bud.amount = 0.0;
    std::string green_text, plain_text, open_text;
    const int green = pink(params, 0, "bud", green_text);
    const int plain = pink(no_green, 0, "plain", plain_text);
    CHECK(layers(green_text) == sim.frame(0).petals.size());  // all six tepals
    CHECK(layers(plain_text) == 0);
    INFO(green << " pink pixels in the green bud, " << plain << " without its green");
    CHECK(plain > 200);
    CHECK(green * 3 < plain);
    pink(params, params.animation.frames - 1, "open", open_text);
    CHECK(layers(open_text) == 0);
    std::filesystem::remove_all(dir);
}
