// Failures, injected: a full disk (the atomic_file seam) and an unwritable folder for every
// writer, POV-Ray missing, OSMesa refusing a context, a shader that does not compile. Each
// must say what failed and why, and lose nothing. (tests/failures.sh does the same from
// the command line; presets and scenes from a newer Anthesis are in preset.cpp and
// scene_io.cpp.)
#include "anthesis/simulation.hpp"
#include "app/povray_render.hpp"
#include "app/settings.hpp"
#include "cli/offscreen.hpp"
#include "io/atomic_file.hpp"
#include "io/exporters.hpp"
#include "io/gif_writer.hpp"
#include "io/pov_writer.hpp"
#include "io/preset.hpp"
#include "io/scene.hpp"
#include "render/renderer.hpp"
#include "render/view_setup.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using anthesis::io::InjectedWriteFailure;
using anthesis::io::IoError;

namespace {

fs::path scratch_dir(const std::string& name) {
    const fs::path dir =
        fs::temp_directory_path() / ("anthesis-failures-" + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Files in `dir` whose name holds ".tmp-" or ".partial": what a failed write must not leave.
std::vector<std::string> leftovers(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.find(".tmp-") != std::string::npos || name.find(".partial") != std::string::npos) {
            out.push_back(name);
        }
    }
    return out;
}

// Injects a write failure for the scope's life.
struct Injected {
    explicit Injected(int error, std::size_t after = 0) {
        anthesis::io::set_injected_write_failure(InjectedWriteFailure{error, after});
    }
    ~Injected() { anthesis::io::set_injected_write_failure(std::nullopt); }
    Injected(const Injected&) = delete;
    Injected& operator=(const Injected&) = delete;
};

// The message of the IoError `write` throws, or "" when it throws none.
std::string io_error_of(const std::function<void()>& write) {
    try {
        write();
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

// Every file Anthesis writes, each as a function writing it to a path.
struct Writer {
    const char* what;
    const char* file;
    std::function<void(const std::string&)> write;
};

std::vector<Writer> every_writer() {
    static const anthesis::Parameters params = anthesis::io::load_preset("");
    static anthesis::Simulation sim(params);
    static const anthesis::Flower flower = sim.frame(120);
    static const anthesis::FlowerMesh mesh = anthesis::tessellate(flower, 8);
    static const anthesis::SceneParams scene =
        anthesis::io::load_scene(ANTHESIS_SCENE_DIR "/wall-13.json");
    anthesis::io::Image image;
    image.width = 64;
    image.height = 48;
    image.rgba.assign(64 * 48 * 4, 200);
    const auto camera = anthesis::render::default_camera(sim);
    return {
        {"PNG", "out.png", [image](const std::string& p) { anthesis::io::write_png(p, image); }},
        {"OBJ", "out.obj",
         [](const std::string& p) { anthesis::io::write_obj(p, flower, mesh, true); }},
        {"state JSON", "out.json",
         [](const std::string& p) { anthesis::io::write_state(p, flower, params, sim.growth()); }},
        {"POV-Ray scene", "out.pov",
         [camera](const std::string& p) {
             anthesis::io::write_pov(
                 p, flower, anthesis::render::pov_camera(camera, 64, 48),
                 anthesis::render::pov_colours(anthesis::render::RenderOptions{}));
         }},
        {"GIF", "out.gif",
         [image](const std::string& p) {
             anthesis::io::GifWriter gif(p, image.width, image.height, 0.05);
             gif.add(image);
             gif.add(image);
             gif.finish();
         }},
        {"preset save", "out-preset.json",
         [](const std::string& p) { anthesis::io::save_preset(p, params); }},
        {"scene save", "out-scene.json",
         [](const std::string& p) { anthesis::io::save_scene(p, scene); }},
        {"the app's recent-files list", "recent.txt",
         [](const std::string& p) {
             anthesis::app::RecentFiles recent(p);
             const std::string error = recent.add("/some/preset.json");
             if (!error.empty()) {
                 throw IoError(error);
             }
         }},
    };
}

// A write of `w` at `path` on a disk that fails with `error` once `fraction` of the file
// is written: the message names the file and the reason, the file there before is
// byte-identical and no temporary file is left.
void check_failure(const Writer& w, const fs::path& dir, int error, double fraction,
                   const std::string& reason) {
    const std::string path = (dir / w.file).string();
    w.write(path);  // with room, to learn its size
    const auto size = static_cast<std::size_t>(fs::file_size(path));
    REQUIRE(size > 1);
    const std::string before = std::string("the previous ") + w.what + "\n";
    anthesis::io::write_file_atomically(path, before);
    std::string message;
    {
        Injected full(error, static_cast<std::size_t>(fraction * static_cast<double>(size)));
        message = io_error_of([&] { w.write(path); });
    }
    INFO(w.what << " (" << size << " bytes, failing after " << fraction * 100
                << " %): " << message);
    CHECK(message == path + ": cannot write: " + reason);
    CHECK(anthesis::io::read_file(path) == before);
    CHECK(leftovers(dir).empty());
}

}  // namespace

TEST_CASE("failures: an injected ENOSPC fails a write as write(2) on a full disk does") {
    const fs::path dir = scratch_dir("inject");
    const std::string path = (dir / "f.txt").string();
    anthesis::io::write_file_atomically(path, "old");
    {
        Injected full(ENOSPC);
        CHECK(io_error_of([&] { anthesis::io::write_file_atomically(path, "new"); }) ==
              path + ": cannot write: No space left on device");
    }
    CHECK(anthesis::io::read_file(path) == "old");
    CHECK(leftovers(dir).empty());
    {
        // 10 bytes still fit: a write of 4 goes through, one of 100 stops part way.
        Injected filling(ENOSPC, 10);
        anthesis::io::write_file_atomically(path, "four");
        CHECK(anthesis::io::read_file(path) == "four");
        CHECK(io_error_of([&] {
                  anthesis::io::write_file_atomically(path, std::string(100, 'x'));
              }) == path + ": cannot write: No space left on device");
        CHECK(anthesis::io::read_file(path) == "four");
        CHECK(leftovers(dir).empty());
    }
    {
        Injected io_error(EIO);
        CHECK(io_error_of([&] { anthesis::io::write_file_atomically(path, "x"); }) ==
              path + ": cannot write: Input/output error");
    }
    anthesis::io::write_file_atomically(path, "works again");  // nothing injected any more
    CHECK(anthesis::io::read_file(path) == "works again");
}

TEST_CASE("failures: a full disk fails every writer, naming the file, keeping the old one") {
    const fs::path dir = scratch_dir("full");
    for (const Writer& w : every_writer()) {
        check_failure(w, dir, ENOSPC, 0.0, "No space left on device");  // full from the start
        check_failure(w, dir, ENOSPC, 0.5, "No space left on device");  // full half way
        check_failure(w, dir, EDQUOT, 0.5, "Disk quota exceeded");
    }
}

TEST_CASE("failures: an unwritable folder fails every writer, naming the file, keeping the old") {
    const fs::path dir = scratch_dir("readonly");
    if (::geteuid() == 0) {
        // Root writes into a folder without write permission; tests/failures.sh runs the
        // command-line exports as an unprivileged user instead (setpriv).
        WARN("running as root: folder permissions do not stop writes, checked in failures.sh");
        return;
    }
    for (const Writer& w : every_writer()) {
        anthesis::io::write_file_atomically((dir / w.file).string(),
                                            std::string("the previous ") + w.what + "\n");
    }
    fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
    for (const Writer& w : every_writer()) {
        const std::string path = (dir / w.file).string();
        const std::string message = io_error_of([&] { w.write(path); });
        INFO(w.what);
        CHECK(message == path + ": cannot write: Permission denied");
        CHECK(anthesis::io::read_file(path) == std::string("the previous ") + w.what + "\n");
        CHECK(leftovers(dir).empty());
    }
    fs::permissions(dir, fs::perms::owner_all);
}

TEST_CASE("failures: a GIF cut short by a full disk leaves the old GIF and no temporary file") {
    const fs::path dir = scratch_dir("gif");
    const std::string path = (dir / "grow.gif").string();
    anthesis::io::write_file_atomically(path, "GIF89a the previous one");
    anthesis::io::Image image;
    image.width = 120;
    image.height = 90;
    image.rgba.resize(120 * 90 * 4);
    for (std::size_t k = 0; k < image.rgba.size(); ++k) {
        image.rgba[k] = static_cast<std::uint8_t>(k * 7 % 251);  // noise: compresses badly
    }
    Injected filling(ENOSPC, 20000);  // room for a frame or two
    std::string message;
    int added = 0;
    {
        anthesis::io::GifWriter gif(path, image.width, image.height, 0.05);
        try {
            for (; added < 50; ++added) {
                gif.add(image);
            }
            gif.finish();
        } catch (const IoError& e) {
            message = e.what();
        }
        CHECK(added >= 1);  // the failure came part way, while frames were streamed
        CHECK(added < 50);
    }
    CHECK(message == path + ": cannot write: No space left on device");
    CHECK(anthesis::io::read_file(path) == "GIF89a the previous one");
    CHECK(leftovers(dir).empty());
}

TEST_CASE("failures: the Render button without povray says so and writes no image") {
    const fs::path dir = scratch_dir("povray");
    const fs::path empty = dir / "bin";  // a PATH without povray
    fs::create_directories(empty);
    const char* old = std::getenv("PATH");
    const std::string saved = old != nullptr ? old : "";
    ::setenv("PATH", empty.c_str(), 1);
    const std::string scene = (dir / "frame.pov").string();
    anthesis::io::write_file_atomically(scene, "// the scene\n");
    std::string error;
    {
        anthesis::app::PovrayRender render;
        error = render.start(scene, (dir / "frame.png").string(), 64, 48);
        CHECK_FALSE(render.running());
    }
    ::setenv("PATH", saved.c_str(), 1);
    CHECK(error ==
          "povray is not installed (no povray on PATH; apt-get install povray): nothing "
          "was rendered; the scene was written to " +
              scene);
    CHECK(!fs::exists(dir / "frame.png"));
    CHECK(leftovers(dir).empty());
    CHECK(anthesis::io::read_file(scene) == "// the scene\n");
}

TEST_CASE("failures: OSMesa refusing the context is a RenderError naming the version") {
    using anthesis::render::GlVersion;
    using anthesis::render::OffscreenContext;
    using anthesis::render::RenderError;
    const GlVersion none{9, 9};  // no OSMesa gives 9.9
    CHECK_THROWS_AS(OffscreenContext(none), RenderError);
    CHECK_THROWS_WITH(OffscreenContext(none),
                      "OSMesa cannot create an OpenGL 9.9 core context (needs Mesa's OSMesa "
                      "with llvmpipe, libosmesa6, giving OpenGL 3.3 core or later)");
    // The testing seam the command line is tested through: ANTHESIS_GL_VERSION.
    ::setenv("ANTHESIS_GL_VERSION", "9.9", 1);
    CHECK_THROWS_WITH(OffscreenContext(), Catch::StartsWith("OSMesa cannot create an OpenGL 9.9"));
    ::setenv("ANTHESIS_GL_VERSION", "three", 1);
    CHECK_THROWS_WITH(OffscreenContext(),
                      "ANTHESIS_GL_VERSION='three': expected MAJOR.MINOR, e.g. 3.3");
    ::unsetenv("ANTHESIS_GL_VERSION");
    OffscreenContext works;  // and 3.3 is given
    CHECK_NOTHROW(works.renderer());
}

TEST_CASE("failures: a shader that does not compile throws with the compiler's log") {
    using anthesis::render::compile_program;
    using anthesis::render::RenderError;
    anthesis::render::OffscreenContext context;  // current from here on
    const char* vertex =
        "#version 330 core\nlayout(location = 0) in vec3 p;\n"
        "void main() { gl_Position = vec4(p, 1.0); }\n";
    const char* fragment =
        "#version 330 core\nout vec4 colour;\n"
        "void main() { colour = vec4(1.0); }\n";
    CHECK(compile_program(vertex, fragment, "good") != 0u);

    // Line 3 uses a name never declared: Mesa's log says "0:3(...): error: ... `nowhere'".
    const char* bad_vertex =
        "#version 330 core\nlayout(location = 0) in vec3 p;\n"
        "void main() { gl_Position = vec4(nowhere, 1.0); }\n";
    std::string message;
    try {
        compile_program(bad_vertex, fragment, "broken");
    } catch (const RenderError& e) {
        message = e.what();
    }
    CHECK_THAT(message, Catch::StartsWith("shader broken (vertex) does not compile: "));
    CHECK_THAT(message,
               Catch::Contains("0:3(") && Catch::Contains("error") && Catch::Contains("nowhere"));

    const char* bad_fragment =
        "#version 330 core\nout vec4 colour;\n"
        "void main() { colour = vec4(1.0) }\n";  // no semicolon
    CHECK_THROWS_WITH(compile_program(vertex, bad_fragment, "petal"),
                      Catch::StartsWith("shader petal (fragment) does not compile: ") &&
                          Catch::Contains("0:3(") && Catch::Contains("error"));

    // Compiles, but does not link: the fragment shader has no main().
    const char* no_main =
        "#version 330 core\nout vec4 colour;\n"
        "void paint() { colour = vec4(1.0); }\n";
    CHECK_THROWS_WITH(
        compile_program(vertex, no_main, "overlay"),
        Catch::StartsWith("shader program overlay does not link: ") && Catch::Contains("main"));
}
