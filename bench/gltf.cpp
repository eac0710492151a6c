// The growth as one glTF file (MODEL.md §21): the default flower's 240 frames recorded and
// encoded (gltf/default/step:1, and every 4th frame, step:4), against the baseline of the
// same frames written as OBJ text, one file a frame (obj/default), in the same run. The
// counters are the bytes written: the target is the default flower's 240 frames in at most
// 20 MB (BENCHMARKS.md). The frames are computed once, before the timing.
#include "anthesis/simulation.hpp"
#include "io/exporters.hpp"
#include "io/gltf_writer.hpp"
#include "io/preset.hpp"
#include "render/gltf_export.hpp"
#include "render/view_setup.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

struct Growth {
    anthesis::Parameters params = anthesis::io::load_preset("");
    std::vector<anthesis::Flower> frames;
    std::vector<anthesis::FlowerMesh> meshes;
    std::vector<anthesis::render::Organs> organs;
    Growth() {
        anthesis::Simulation sim(params);
        for (int f = 0; f < sim.frame_count(); ++f) {
            frames.push_back(sim.frame(f));
            meshes.push_back(anthesis::tessellate(frames.back(), params.render.tessellation));
            organs.push_back(anthesis::render::organs_of(frames.back(), params));
        }
    }
};

const Growth& growth() {
    static const Growth g;
    return g;
}

void gltf(benchmark::State& state) {
    const Growth& g = growth();
    const int step = static_cast<int>(state.range(0));
    const anthesis::render::RenderOptions options = anthesis::render::options_from(g.params);
    const anthesis::render::PetalMarks marks = anthesis::render::petal_marks(g.params);
    std::size_t bytes = 0;
    for (auto _ : state) {
        anthesis::render::GltfRecorder recorder(options, marks);
        const int last = static_cast<int>(g.frames.size()) - 1;
        for (int f = 0; f <= last; ++f) {
            if (f % step == 0 || f == last) {
                recorder.add(
                    g.frames[static_cast<std::size_t>(f)], g.meshes[static_cast<std::size_t>(f)],
                    g.organs[static_cast<std::size_t>(f)], f * g.params.animation.interval);
            }
        }
        bytes = anthesis::io::gltf_bytes(recorder.finish(std::nullopt)).size();
    }
    state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

void obj(benchmark::State& state) {
    const Growth& g = growth();
    std::size_t bytes = 0;
    for (auto _ : state) {
        bytes = 0;
        for (std::size_t f = 0; f < g.frames.size(); ++f) {
            bytes += anthesis::io::obj_text(g.frames[f], g.meshes[f]).size();
        }
    }
    state.counters["MB"] = static_cast<double>(bytes) / 1e6;
}

}  // namespace

BENCHMARK(gltf)
    ->Name("gltf/default/step")
    ->Arg(1)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(obj)->Name("obj/default")->Unit(benchmark::kMillisecond)->Iterations(1);
