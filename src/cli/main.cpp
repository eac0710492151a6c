// anthesis-render: the headless front end. Same model options as the app, plus outputs.
#include "anthesis/anthesis.hpp"
#include "cli/offscreen.hpp"
#include "io/atomic_file.hpp"
#include "io/command_line.hpp"
#include "io/exporters.hpp"
#include "render/view_setup.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

namespace {

struct Size {
    int width = 960;
    int height = 720;
};

// "WxH" with both sides in 1..kMaxImageSide; returns an error message or "".
std::string parse_size(const std::string& text, Size& size) {
    static const std::regex pattern(R"(^([0-9]{1,5})[xX]([0-9]{1,5})$)");
    std::smatch m;
    const std::string expected = "expected WxH with each side in 1.." +
                                 std::to_string(anthesis::render::kMaxImageSide) +
                                 ", e.g. 1280x800";
    if (!std::regex_match(text, m, pattern)) {
        return "--size '" + text + "': " + expected;
    }
    const int w = std::stoi(m[1].str()), h = std::stoi(m[2].str());
    if (w < 1 || h < 1 || w > anthesis::render::kMaxImageSide ||
        h > anthesis::render::kMaxImageSide) {
        return "--size '" + text + "': " + expected;
    }
    size.width = w;
    size.height = h;
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"anthesis-render: renders and exports an Anthesis flower without a display"};
    anthesis::io::ModelOptions model;
    model.add_to(app);
    std::string png_path, obj_path, state_path, size_text;
    app.add_option("--png", png_path, "write the rendered image as PNG");
    app.add_option("--size", size_text, "image size WxH (default 960x720)");
    app.add_option("--obj", obj_path, "write the tessellated petals as Wavefront OBJ");
    app.add_option("--state", state_path, "write the frame's state file (JSON)");
    if (auto status = anthesis::io::parse_command_line(app, argc, argv, "anthesis-render")) {
        return *status;
    }

    Size size;
    if (!size_text.empty()) {
        const std::string error = parse_size(size_text, size);
        if (!error.empty()) {
            std::fprintf(stderr, "anthesis-render: %s\n", error.c_str());
            return 2;
        }
    }
    if (png_path.empty() && obj_path.empty() && state_path.empty()) {
        std::fprintf(stderr,
                     "anthesis-render: nothing to write: give --png FILE, --obj FILE or "
                     "--state FILE (see --help)\n");
        return 2;
    }

    const std::optional<anthesis::Parameters> loaded = model.load("anthesis-render");
    if (!loaded) {
        return 2;
    }
    const anthesis::Parameters& params = *loaded;

    const anthesis::Flower flower = anthesis::make_flower(params);
    const anthesis::FlowerMesh mesh = anthesis::tessellate(flower, params.render.tessellation);
    try {
        if (!png_path.empty()) {
            anthesis::render::OffscreenContext context;
            context.renderer().set_flower(flower, mesh);
            const anthesis::render::Camera camera = anthesis::render::default_camera(flower);
            const anthesis::io::Image image = context.render(
                camera, anthesis::render::options_from(params.render), size.width, size.height);
            anthesis::io::write_png(png_path, image);
        }
        if (!obj_path.empty()) {
            anthesis::io::write_obj(obj_path, flower, mesh);
        }
        if (!state_path.empty()) {
            anthesis::io::write_state(state_path, flower);
        }
    } catch (const anthesis::io::IoError& e) {
        std::fprintf(stderr, "anthesis-render: %s\n", e.what());
        return 2;
    } catch (const anthesis::render::RenderError& e) {
        std::fprintf(stderr, "anthesis-render: rendering failed: %s\n", e.what());
        return 1;
    }
    return 0;
}
