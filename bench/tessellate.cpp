// tessellate/<method>/<steps>: one patch to interleaved float positions + unit normals
// (the VBO layout), at 16, 64 and 256 steps per side. The counter time_per_vertex is the
// figure reported in docs/BENCHMARKS.md.
#include "anthesis/forward_difference.hpp"
#include "support/opensubdiv_patch.hpp"
#include "support/patches.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using anthesis::BezierPatch;
using anthesis::Vec3;

const BezierPatch& bench_patch() {
    static const BezierPatch patch = anthesis::testing::lanceolate_base_patch();
    return patch;
}

// The same vertex the forward-differencing path writes, from a position and derivatives.
inline void write_vertex(float* v, const Vec3& p, const Vec3& ds, const Vec3& dt, double s,
                         double t, const BezierPatch& patch, double tiny2) {
    Vec3 n = ds.cross(dt);
    const double len2 = n.squaredNorm();
    n = len2 > tiny2 ? Vec3(n / std::sqrt(len2)) : patch.normal(s, t);  // as the library does
    anthesis::store_vertex(v, p, n, s, t);
}

template <class Evaluate>
void grid(int steps, float* out, const BezierPatch& patch, Evaluate&& evaluate) {
    const double tiny = patch.degenerate_threshold();
    const double h = 1.0 / steps;
    for (int i = 0; i <= steps; ++i) {
        for (int j = 0; j <= steps; ++j) {
            const double s = i * h, t = j * h;
            Vec3 p, ds, dt;
            evaluate(s, t, p, ds, dt);
            write_vertex(out, p, ds, dt, s, t, patch, tiny * tiny);
            out += anthesis::kFloatsPerVertex;
        }
    }
}

void set_counters(benchmark::State& state, int steps) {
    const double vertices = static_cast<double>(anthesis::vertex_count(steps, steps));
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * vertices));
    // Seconds per vertex, printed with an SI prefix: "8.5n" is 8.5 ns.
    state.counters["time_per_vertex"] = benchmark::Counter(
        vertices, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

std::vector<float> buffer_for(int steps) {
    return std::vector<float>(anthesis::vertex_count(steps, steps) * anthesis::kFloatsPerVertex);
}

void forward_difference(benchmark::State& state, int steps) {
    auto out = buffer_for(steps);
    for (auto _ : state) {
        anthesis::tessellate(bench_patch(), steps, steps, out.data());
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, steps);
}

// The thesis's matrix form S·C·Tᵀ per point, with C = B·P·Bᵀ computed once per patch.
void direct(benchmark::State& state, int steps) {
    auto out = buffer_for(steps);
    const BezierPatch& patch = bench_patch();
    for (auto _ : state) {
        const auto c = patch.power_coefficients();
        grid(steps, out.data(), patch, [&c](double s, double t, Vec3& p, Vec3& ds, Vec3& dt) {
            const Eigen::RowVector4d sv(s * s * s, s * s, s, 1.0), sd(3 * s * s, 2 * s, 1, 0);
            const Eigen::Vector4d tv(t * t * t, t * t, t, 1.0), td(3 * t * t, 2 * t, 1, 0);
            for (int k = 0; k < 3; ++k) {
                const Eigen::Vector4d ct = c[static_cast<std::size_t>(k)] * tv;
                p[k] = sv * ct;
                ds[k] = sd * ct;
                dt[k] = sv * (c[static_cast<std::size_t>(k)] * td);
            }
        });
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, steps);
}

void de_casteljau(benchmark::State& state, int steps) {
    auto out = buffer_for(steps);
    const BezierPatch& patch = bench_patch();
    for (auto _ : state) {
        grid(steps, out.data(), patch, [&patch](double s, double t, Vec3& p, Vec3& ds, Vec3& dt) {
            const anthesis::SurfacePoint q = patch.evaluate_de_casteljau(s, t);
            p = q.position;
            ds = q.ds;
            dt = q.dt;
        });
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, steps);
}

// OpenSubdiv's Bfr on the same surface; the surface and its patch points are prepared
// once, outside the timed loop, so this measures evaluation only.
void opensubdiv(benchmark::State& state, int steps) {
    auto out = buffer_for(steps);
    const BezierPatch& patch = bench_patch();
    const anthesis::testing::OpenSubdivPatch osd(patch);
    for (auto _ : state) {
        grid(steps, out.data(), patch, [&osd](double s, double t, Vec3& p, Vec3& ds, Vec3& dt) {
            osd.evaluate(s, t, p, ds, dt);
        });
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, steps);
}

// The floor: writing the same number of bytes with no arithmetic to speak of.
void memory_write(benchmark::State& state, int steps) {
    auto out = buffer_for(steps);
    const std::size_t vertices = anthesis::vertex_count(steps, steps);
    for (auto _ : state) {
        float* v = out.data();
        for (std::size_t k = 0; k < vertices; ++k, v += anthesis::kFloatsPerVertex) {
            const float x = static_cast<float>(k);
            v[0] = x;
            v[1] = x;
            v[2] = x;
            v[3] = 0.0f;
            v[4] = 0.0f;
            v[5] = 1.0f;
            v[6] = x;
            v[7] = x;
        }
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    set_counters(state, steps);
}

const bool registered = [] {
    const std::pair<const char*, void (*)(benchmark::State&, int)> methods[] = {
        {"forward_difference", forward_difference},
        {"direct", direct},
        {"de_casteljau", de_casteljau},
        {"opensubdiv", opensubdiv},
        {"memory_write", memory_write}};
    for (int steps : {16, 64, 256}) {
        for (const auto& [name, fn] : methods) {
            const std::string label =
                std::string("tessellate/") + name + "/" + std::to_string(steps);
            benchmark::RegisterBenchmark(label.c_str(), fn, steps);
        }
    }
    return true;
}();

}  // namespace
