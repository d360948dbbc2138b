// The GL module on this machine's context (llvmpipe here): the GLSL shading pass at
// 1920x1080 for 1, 4, 8 and 16 layers (bench/styles/*_layers.json) on an uploaded
// full-coverage random G-buffer, smoothed and not, with each ShadingProgram; the G-buffer pass of a ~250k-triangle
// sphere, with and without the anti-aliased coverage pass, with and without an appearance (SPEC §4c); the read-backs;
// program compilation. glFinish is inside
// every timed region. Results: docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>

#include "bench/bench_common.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/stopwatch.hpp"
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
geometry::Mesh sphere(int segments, int rings) {
    geometry::Mesh m;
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

void shadePass(benchmark::State& state, bool smooth, gl::ShadingProgram kind = gl::ShadingProgram::Specialized) {
    const int layers = static_cast<int>(state.range(0));
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(layers)), FrameContext{});
    gl::Renderer& r = renderer();
    static const image::GBuffer& g = bench::fullHdGBuffer();
    r.setGBuffer(g);
    r.setShadingProgram(kind);
    r.renderShading(frame, smooth, true);  // warm-up: compiles the program, llvmpipe its variant
    for (auto _ : state) {
        r.renderShading(frame, smooth, true);  // glFinish inside
    }
    state.counters["fps"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["Mpix_prim/s"] = benchmark::Counter(static_cast<double>(g.pixelCount()) * layers / 1e6,
                                                       benchmark::Counter::kIsIterationInvariantRate);
    r.setShadingProgram(gl::ShadingProgram::Specialized);
}

void BM_GlShade(benchmark::State& state) { shadePass(state, false); }
void BM_GlShadeSmooth(benchmark::State& state) { shadePass(state, true); }
void BM_GlShadeUniform(benchmark::State& state) { shadePass(state, false, gl::ShadingProgram::Uniform); }
void BM_GlShadeUniformSmooth(benchmark::State& state) { shadePass(state, true, gl::ShadingProgram::Uniform); }
void BM_GlShadeStorage(benchmark::State& state) { shadePass(state, false, gl::ShadingProgram::Storage); }

void BM_GlShadeReadback(benchmark::State& state) {
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(8)), FrameContext{});
    gl::Renderer& r = renderer();
    static const image::GBuffer& g = bench::fullHdGBuffer();
    r.setGBuffer(g);
    r.renderShading(frame, false, true);
    for (auto _ : state) {
        image::ImageF img = r.readShading();
        benchmark::DoNotOptimize(img.data.data());
    }
}

void BM_GlGBufferPass(benchmark::State& state) {
    gl::Renderer& r = renderer();
    static const geometry::Mesh mesh = sphere(500, 250);  // 250,000 triangles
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

// The G-buffer pass with anti-aliased coverage (issue 9): range(0) coverage samples (1:
// hard edges, no coverage pass), range(1) the sphere's segments (its rings are half as
// many: 192 gives about the default scene's 35k triangles, 500 gives 250k), object κ.
void BM_GlGBufferCoverage(benchmark::State& state) {
    gl::Renderer& r = renderer();
    const auto segments = static_cast<int>(state.range(1));
    const geometry::Mesh mesh = sphere(segments, segments / 2);
    r.setMesh(mesh);
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, OrbitParams{}, 1920.0 / 1080.0);
    const auto samples = static_cast<int>(state.range(0));
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, samples);
    // The process's CPU time (llvmpipe's threads included): steadier than wall time on a
    // machine others load.
    const auto processMs = [] {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
    };
    const double cpuStart = processMs();
    for (auto _ : state) {
        r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, samples);  // glFinish inside
    }
    state.counters["process_cpu_ms"] =
        (processMs() - cpuStart) / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
}

// SPEC §3b cast shadows at 1920x1080 on the 35k-triangle sphere, after a G-buffer pass each
// iteration (timed with it): range(0) 0: a style without casting layers (renderShadows does
// nothing: the G-buffer pass alone); 1: one casting hard layer whose light moves every
// iteration (its depth map drawn again; the shading pass, not timed here, looks s up); 2: the
// same light every iteration (the map kept: nothing to do); 3: as 1 with softness 10° (a
// smaller map). The whole frame's cost: primshade_shadow_bench.
void BM_GlShadows(benchmark::State& state) {
    gl::Renderer& r = renderer();
    static const geometry::Mesh mesh = sphere(192, 96);
    r.setMesh(mesh);
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, OrbitParams{}, 1920.0 / 1080.0);
    const auto mode = state.range(0);
    const auto frameFor = [&](int i) {
        const std::string shadows = mode == 0   ? ""
                                    : mode == 3 ? R"(, "shadows": {"softness": 10})"
                                                : R"(, "shadows": {"softness": 0})";
        const double x = mode == 2 ? 0.4 : 0.4 + 0.01 * (i % 2);
        return resolveFrame(parseStyle(R"({"primshade_style": 1, "layers": [{"light": {"direction": [)" +
                                       std::to_string(x) + R"(, 0.6, 0.7], "space": "view")" + shadows + "}}]}"),
                            FrameContext{});
    };
    const FrameUniforms frames[2] = {frameFor(0), frameFor(1)};
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, 4);
    r.renderShadows(frames[0]);  // warm-up: compiles the shadow programs
    int i = 0;
    for (auto _ : state) {
        r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, 4);  // glFinish inside
        r.renderShadows(frames[++i % 2]);                                                // glFinish inside
    }
    state.counters["shadow_ms"] = r.lastTimings().shadowMs;
}

// The G-buffer pass at 1920x1080 of a ~37k-triangle sphere without (0) and with (1) an
// appearance (SPEC §4c): UVs, vertex colours and one material with a 1024x1024 base-colour
// texture (mipmapped, trilinear), so the albedo variant with its fourth target runs.
void BM_GlGBufferAlbedo(benchmark::State& state) {
    gl::Renderer& r = renderer();
    geometry::Mesh mesh = sphere(192, 96);
    if (state.range(0) != 0) {
        const std::size_t n = mesh.vertexCount();
        for (std::size_t v = 0; v < n; ++v) {
            const float y = mesh.positions[3 * v + 1], x = mesh.positions[3 * v], z = mesh.positions[3 * v + 2];
            mesh.uvs.insert(mesh.uvs.end(), {0.5f + std::atan2(x, z) / (2 * std::numbers::pi_v<float>),
                                             0.5f + std::asin(std::clamp(y, -1.0f, 1.0f)) / std::numbers::pi_v<float>});
            mesh.colors.insert(mesh.colors.end(), {0.9f, 0.8f, 0.7f, 1.0f});
        }
        geometry::MeshTexture t;
        t.width = t.height = 1024;
        t.rgba.resize(std::size_t{4} * 1024 * 1024);
        for (std::size_t i = 0; i < t.rgba.size(); ++i) {
            t.rgba[i] = static_cast<std::uint8_t>((i * 2654435761u) >> 24);
        }
        mesh.textures.push_back(std::move(t));
        geometry::MeshMaterial m;
        m.name = "textured";
        m.baseColorTexture = 0;
        mesh.materials.push_back(m);
    }
    r.setMesh(mesh);
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, OrbitParams{}, 1920.0 / 1080.0);
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, 1);
    for (auto _ : state) {
        r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object, 1);  // glFinish inside
    }
    state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
}

void BM_GlGBufferReadback(benchmark::State& state) {
    gl::Renderer& r = renderer();
    static const geometry::Mesh mesh = sphere(500, 250);
    r.setMesh(mesh);
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, OrbitParams{}, 1920.0 / 1080.0);
    r.renderGBuffer(cam, identityMatrix(), 1920, 1080, CurvatureSource::Object);
    for (auto _ : state) {
        image::GBuffer g = r.readBackGBuffer();
        benchmark::DoNotOptimize(g.nx.data());
    }
}

// Program compilation on a fresh context (the cache is per context): the G-buffer and
// curvature programs at construction, then the first shading pass of `kind`, whose time
// includes compiling its program and llvmpipe's JIT of the fragment shader variant.
void glCompile(benchmark::State& state, gl::ShadingProgram kind) {
    double compileMs = 0, shadeCompileMs = 0, firstPassMs = 0;
    const FrameUniforms frame = resolveFrame(loadStyle(bench::styleFile(8)), FrameContext{});
    image::GBuffer g = test::randomGBuffer(64, 64, 1);
    for (auto _ : state) {
        auto ctx = gl::Context::createHeadless();
        gl::Renderer r(*ctx);
        compileMs = r.lastTimings().compileMs;
        r.setGBuffer(g);
        r.setShadingProgram(kind);
        const auto t0 = SteadyClock::now();
        r.renderShading(frame, true, true);
        firstPassMs = msSince(t0);
        shadeCompileMs = r.lastTimings().shadeCompileMs;
    }
    state.counters["compile_ms"] = compileMs;
    state.counters["shade_compile_ms"] = shadeCompileMs;
    state.counters["first_pass_ms"] = firstPassMs;
    context().makeCurrent();
}

void BM_GlCompile(benchmark::State& state) { glCompile(state, gl::ShadingProgram::Specialized); }
void BM_GlCompileUniform(benchmark::State& state) { glCompile(state, gl::ShadingProgram::Uniform); }

BENCHMARK(BM_GlShade)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeUniform)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeUniformSmooth)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeStorage)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeSmooth)->Arg(8)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadeReadback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlGBufferPass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();  // 0 object, 1 screen κ
BENCHMARK(BM_GlGBufferCoverage)->ArgsProduct({{1, 4}, {192, 500}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlGBufferAlbedo)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();  // 1: appearance
BENCHMARK(BM_GlGBufferReadback)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlShadows)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlCompile)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GlCompileUniform)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
