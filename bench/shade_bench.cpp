// Pixel-primitives per second of the CPU shading at 1920x1080 (issue 2's figure):
// the SIMD engine on every core and on one, and the scalar reference on one, for 1, 4,
// 8 and 16 layers of bench/styles/*_layers.json. Results: docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bench/bench_common.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "tests/support/random_scenes.hpp"

namespace {

using namespace primshade;

void run(benchmark::State& state, int threads, bool reference, bool smooth = false, bool worst = false) {
    const int layers = static_cast<int>(state.range(0));
    const FrameUniforms frame =
        resolveFrame(loadStyle(worst ? bench::worstStyleFile() : bench::styleFile(layers)), FrameContext{});
    const image::GBuffer& g = bench::fullHdGBuffer();
    cpu::ShadeOptions options;
    options.threads = threads;
    options.smooth = smooth;
    for (auto _ : state) {
        auto out = reference ? cpu::shadeReference(g, frame, options) : cpu::shade(g, frame, options);
        benchmark::DoNotOptimize(out.color.data.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g.pixelCount()) * layers);
    state.counters["Mpix_prim/s"] = benchmark::Counter(static_cast<double>(g.pixelCount()) * layers / 1e6,
                                                       benchmark::Counter::kIsIterationInvariantRate);
}

// The same styles with SPEC §6 per-pixel drivers on every layer: the cut-off over facing
// (3 keys, so γ, sin(c/2) and 1/c per pixel) and the opacity over depth (2 keys, smooth).
void runDriven(benchmark::State& state, int threads, bool smooth = false) {
    const int layers = static_cast<int>(state.range(0));
    Style style = loadStyle(bench::styleFile(layers));
    style.depthRange = DepthRange{1, 11};
    for (Layer& L : style.layers) {
        const double c = L.cutoff.isConstant() ? L.cutoff.constant() : 90;
        L.cutoff = Param(Curve{Driver::Facing, {{0, 0.5 * c}, {0.5, c}, {1, std::min(180.0, 1.3 * c)}}});
        const double o = L.opacity.isConstant() ? L.opacity.constant() : 1;
        L.opacity = Param(Curve{Driver::Depth, {{0, o}, {1, 0.3 * o}}, Interpolation::Smooth});
    }
    const FrameUniforms frame = resolveFrame(style, FrameContext{});
    const image::GBuffer& g = bench::fullHdGBuffer();
    cpu::ShadeOptions options;
    options.threads = threads;
    options.smooth = smooth;
    for (auto _ : state) {
        auto out = cpu::shade(g, frame, options);
        benchmark::DoNotOptimize(out.color.data.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(g.pixelCount()) * layers);
    state.counters["Mpix_prim/s"] = benchmark::Counter(static_cast<double>(g.pixelCount()) * layers / 1e6,
                                                       benchmark::Counter::kIsIterationInvariantRate);
}

// SPEC §4c: the same styles with "base": "material" and a tint of 0.5 on every layer, on
// the G-buffer with an albedo; with `materials`, half of the pixels (alternate 64-pixel
// columns) are a second material whose style is the same style again (so the pixels are
// those of one style, at the cost of two).
void runAlbedo(benchmark::State& state, int threads, bool smooth, bool materials) {
    const int layers = static_cast<int>(state.range(0));
    Style style = loadStyle(bench::styleFile(layers));
    style.baseFromMaterial = true;
    for (Layer& L : style.layers) {
        L.tint = 0.5;
    }
    image::GBuffer g = bench::fullHdGBuffer();
    const std::size_t n = g.pixelCount();
    g.cr.resize(n), g.cg.resize(n), g.cb.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        g.cr[i] = static_cast<float>(i % 251) / 250.0f;
        g.cg[i] = static_cast<float>(i % 241) / 240.0f;
        g.cb[i] = 0.5f;
    }
    std::vector<std::string> names;
    if (materials) {
        g.m.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            g.m[i] = static_cast<float>((i % 1920) / 64 % 2);
        }
        names = {"a", "b"};
        MaterialStyle b;
        b.pattern = "b";
        b.style = style;
        style.materials.push_back(b);
    }
    const FrameSet frames = resolveFrames(style, names, FrameContext{});
    cpu::ShadeOptions options;
    options.threads = threads;
    options.smooth = smooth;
    cpu::ShadedImage out;
    for (auto _ : state) {
        cpu::shade(g, frames, options, out);
        benchmark::DoNotOptimize(out.color.data.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n) * layers);
    state.counters["Mpix_prim/s"] =
        benchmark::Counter(static_cast<double>(n) * layers / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ShadeSimd(benchmark::State& state) { run(state, 0, false); }
void BM_ShadeSimdAlbedo(benchmark::State& state) { runAlbedo(state, 0, false, false); }
void BM_ShadeSimdAlbedoSmoothOneThread(benchmark::State& state) { runAlbedo(state, 1, true, false); }
void BM_ShadeSimdAlbedoOneThread(benchmark::State& state) { runAlbedo(state, 1, false, false); }
void BM_ShadeSimdTwoMaterials(benchmark::State& state) { runAlbedo(state, 0, false, true); }
void BM_ShadeSimdTwoMaterialsOneThread(benchmark::State& state) { runAlbedo(state, 1, false, true); }
void BM_ShadeSimdDriven(benchmark::State& state) { runDriven(state, 0); }
void BM_ShadeSimdDrivenOneThread(benchmark::State& state) { runDriven(state, 1); }
void BM_ShadeSimdOneThread(benchmark::State& state) { run(state, 1, false); }
void BM_ShadeReferenceOneThread(benchmark::State& state) { run(state, 1, true); }
// The worst case (bench/styles/sixteen_anisotropic.json, 16 layers), exact and smoothed
// (the `shade` command's default), and the scalar reference on it.
void BM_ShadeSimdWorst(benchmark::State& state) { run(state, 0, false, false, true); }
void BM_ShadeSimdWorstSmooth(benchmark::State& state) { run(state, 0, false, true, true); }
void BM_ShadeReferenceWorstOneThread(benchmark::State& state) { run(state, 1, true, false, true); }
// With SPEC §4b edge smoothing (shadeBands: the u/p pass, footprints, the composite pass).
void BM_ShadeSimdSmoothOneThread(benchmark::State& state) { run(state, 1, false, true); }
void BM_ShadeSimdDrivenSmoothOneThread(benchmark::State& state) { runDriven(state, 1, true); }

BENCHMARK(BM_ShadeSimd)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdAlbedo)->Arg(1)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdAlbedoSmoothOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdAlbedoOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdTwoMaterials)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdTwoMaterialsOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdOneThread)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdDriven)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdDrivenOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
// The scalar reference (core's shading.hpp, std::acos, std::sin, std::log1p, std::exp per
// pixel and layer: the paper's listing transcribed) on one thread: the engine's ratios
// (docs/PERFORMANCE.md) divide these by BM_ShadeSimd of the same run.
BENCHMARK(BM_ShadeReferenceOneThread)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdWorst)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdWorstSmooth)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeReferenceWorstOneThread)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdSmoothOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ShadeSimdDrivenSmoothOneThread)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
