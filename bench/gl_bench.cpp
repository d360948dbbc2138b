// The GL module on this machine's context (llvmpipe here): the GLSL shading pass at
// 1920x1080 for 1, 4, 8 and 16 layers (bench/styles/*_layers.json) on an uploaded
// full-coverage random G-buffer, smoothed and not; the G-buffer pass of a ~250k-triangle
// sphere; the read-backs; program compilation. glFinish is inside every timed region.
// Results: docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "bench/bench_common.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/renderer.hpp"
#include "tests/support/random_scenes.hpp"

namespace {

using namespace primshade;

gl::Context& context() {
    static std::unique_ptr<gl::Context> ctx = gl::Context::createHeadless();
    ctx->makeCurrent();
    return *ctx;
}

gl::Renderer& renderer() {
    static gl::Renderer r(context());
    return r;
}

// A UV sphere with `segments` x `rings` quads (2 triangles each).
Mesh sphere(int segments, int rings) {
    Mesh m;
    const double pi = std::numbers::pi;
    for (int r = 0; r <= rings; ++r) {
        const double theta = pi * r / rings;
        for (int s = 0; s <= segments; ++s) {
            const double phi = 2 * pi * s / segments;
            const float nx = static_cast<float>(std::sin(theta) * std::sin(phi));
            const float ny = static_cast<float>(std::cos(theta));
            const float nz = static_cast<float>(std::sin(theta) * std::cos(phi));
            m.positions.insert(m.positions.end(), {nx, ny, nz});
            m.normals.insert(m.normals.end(), {nx, ny, nz});
            m.tangents.insert(m.tangents.end(),
                              {static_cast<float>(std::cos(phi)), 0.0f, static_cast<float>(-std::sin(phi))});
            m.curvature.push_back(1.0f);
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const auto a = static_cast<std::uint32_t>(r * (segments + 1) + s),
                       b = a + static_cast<std::uint32_t>(segments + 1);
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    return m;
}

void shadePass(benchmark::State& state, bool smooth, bool storage = false) {
    const int layers = static_cast<int>(state.range(0));
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(layers)), FrameContext{});
    gl::Renderer& r = renderer();
    static const GBuffer& g = bench::fullHdGBuffer();
    r.setGBuffer(g);
    r.setForceStorageBuffers(storage);
    r.renderShading(frame, smooth, true);  // warm-up: llvmpipe compiles the shader variant here
    for (auto _ : state) {
        r.renderShading(frame, smooth, true);  // glFinish inside
    }
    state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["Mpix_prim/s"] = benchmark::Counter(static_cast<double>(g.pixelCount()) * layers / 1e6,
                                                       benchmark::Counter::kIsIterationInvariantRate);
    r.setForceStorageBuffers(false);
}

void BM_GlShade(benchmark::State& state) { shadePass(state, false); }
void BM_GlShadeSmooth(benchmark::State& state) { shadePass(state, true); }
void BM_GlShadeStorageBuffers(benchmark::State& state) { shadePass(state, false, true); }

void BM_GlShadeReadback(benchmark::State& state) {
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(8)), FrameContext{});
    gl::Renderer& r = renderer();
    static const GBuffer& g = bench::fullHdGBuffer();
    r.setGBuffer(g);
    r.renderShading(frame, false, true);
    for (auto _ : state) {
        ImageF img = r.readShading();
        benchmark::DoNotOptimize(img.data.data());
    }
}

void BM_GlGBufferPass(benchmark::State& state) {
    gl::Renderer& r = renderer();
    static const Mesh mesh = sphere(500, 250);  // 250,000 triangles
    r.setMesh(mesh);
    OrbitParams p;
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, p, 1920.0 / 1080.0);
    const auto source = static_cast<CurvatureSource>(state.range(0));
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, source);
    for (auto _ : state) {
        r.renderGBuffer(cam, identityMatrix(), 1920, 1080, source);  // glFinish inside
    }
    state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
}

void BM_GlGBufferReadback(benchmark::State& state) {
    gl::Renderer& r = renderer();
    static const Mesh mesh = sphere(500, 250);
    r.setMesh(mesh);
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, OrbitParams{}, 1920.0 / 1080.0);
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object);
    for (auto _ : state) {
        GBuffer g = r.readGBuffer();
        benchmark::DoNotOptimize(g.nx.data());
    }
}

// Program compilation on a fresh context (the cache is per context), plus the first
// shading pass, where llvmpipe JIT-compiles the fragment shader variant.
void BM_GlCompile(benchmark::State& state) {
    double compileMs = 0, firstPassMs = 0;
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(8)), FrameContext{});
    GBuffer g = test::randomGBuffer(64, 64, 1);
    for (auto _ : state) {
        auto ctx = gl::Context::createHeadless();
        gl::Renderer r(*ctx);
        compileMs = r.lastTimings().compileMs;
        r.setGBuffer(g);
        const auto t0 = std::chrono::steady_clock::now();
        r.renderShading(frame, false, true);
        firstPassMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    state.counters["compile_ms"] = compileMs;
    state.counters["first_pass_ms"] = firstPassMs;
    context().makeCurrent();
}

BENCHMARK(BM_GlShade)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeStorageBuffers)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeSmooth)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeReadback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlGBufferPass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();  // 0 object, 1 screen κ
BENCHMARK(BM_GlGBufferReadback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlCompile)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
