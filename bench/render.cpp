// A headless picture (MODEL.md §18): the flower drawn by OSMesa (llvmpipe) at 960 × 720
// with 4× multisampling and read back, as anthesis-render writes each PNG frame, in the
// natural look and the plain look (the baseline, timed in the same run), for the default
// flower and the sunflower open, and the natural look at the other antialiasing levels
// (`aa:1`, `aa:16`; anthesis-render --aa). Wall-clock time: llvmpipe draws on threads of its
// own.
#include "anthesis/simulation.hpp"
#include "cli/offscreen.hpp"
#include "io/preset.hpp"
#include "render/view_setup.hpp"

#include <benchmark/benchmark.h>

#include <string>

namespace {

void picture(benchmark::State& state, const std::string& preset, anthesis::render::Look look,
             int samples = anthesis::render::kDefaultAntialiasing) {
    const anthesis::Parameters params = anthesis::io::load_preset(
        preset.empty() ? "" : std::string(ANTHESIS_PRESET_DIR) + "/" + preset);
    anthesis::Simulation sim(params);
    const anthesis::Flower& open = sim.frame(params.animation.frames - 1);
    const anthesis::render::Camera camera = anthesis::render::default_camera(sim);
    anthesis::render::OffscreenContext context;
    anthesis::render::VeinUpload().update(context.renderer(), params);
    anthesis::render::RenderOptions options = anthesis::render::options_from(params);
    options.look = look;
    // Each picture as a new frame of an animation: the flower uploaded again (so the
    // natural look's shadow maps are drawn again too).
    const anthesis::FlowerMesh mesh = anthesis::tessellate(open, params.render.tessellation);
    context.renderer().set_flower(open, mesh);
    context.renderer().set_organs(anthesis::render::organs_of(open, params));
    context.render(camera, options, 960, 720, samples);  // the shaders compiled, untimed
    for (auto _ : state) {
        context.renderer().set_flower(open, mesh);
        context.renderer().set_organs(anthesis::render::organs_of(open, params));
        benchmark::DoNotOptimize(context.render(camera, options, 960, 720, samples).rgba.data());
    }
}

}  // namespace

BENCHMARK_CAPTURE(picture, default_plain, "", anthesis::render::Look::Plain)
    ->Name("render/default/plain")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, default_natural, "", anthesis::render::Look::Natural)
    ->Name("render/default/natural")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, sunflower_plain, "sunflower.json", anthesis::render::Look::Plain)
    ->Name("render/sunflower/plain")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, sunflower_natural, "sunflower.json", anthesis::render::Look::Natural)
    ->Name("render/sunflower/natural")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, default_natural_aa1, "", anthesis::render::Look::Natural, 1)
    ->Name("render/default/natural/aa:1")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, default_natural_aa16, "", anthesis::render::Look::Natural, 16)
    ->Name("render/default/natural/aa:16")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, sunflower_natural_aa1, "sunflower.json", anthesis::render::Look::Natural,
                  1)
    ->Name("render/sunflower/natural/aa:1")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(picture, sunflower_natural_aa16, "sunflower.json",
                  anthesis::render::Look::Natural, 16)
    ->Name("render/sunflower/natural/aa:16")
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
