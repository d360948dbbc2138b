// Sequences (`render --frames`) against one still frame, at 1280x720 with the 8-layer
// benchmark style on the built-in scene: the bar is a sequence frame within 1.5x
// of one shading pass plus the PNG encode.
//   BM_ShadePlusPng:   cpu::shade of the frame's G-buffer + encodeDisplay + writePng
//                      (the floor: what any frame must do).
//   BM_SequenceFrame:  one frame of a sequence on the reused SceneRenderer (G-buffer pass,
//                      read-back, shading, PNG), time, turntable camera and light orbit
//                      changing every frame, as `render --frames` runs it: the PNG of a
//                      frame is written while the next one renders.
//   BM_DeformingFrame: the same with a skinned mesh re-posed and re-prepared every frame
//                      (FBX/animation_with_skeleton.fbx), and BM_PosePrepared alone.
// Results: docs/PERFORMANCE.md ("Sequences").
#include <benchmark/benchmark.h>

#include <filesystem>
#include <future>
#include <memory>
#include <string>

#include "primshade/core/memory.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/animation.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/image/image.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/sequence.hpp"

namespace {

using namespace primshade;

const Style& style() {
    static const Style s = loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_layers.json");
    return s;
}

render::RenderSettings settings720() {
    render::RenderSettings s;
    s.width = 1280;
    s.height = 720;
    s.shading = render::ShadingBackend::Auto;
    s.sequence = true;
    s.maxBandPixels = render::kSequenceMaxBandPixels;  // as render --frames
    return s;
}

render::SceneRenderer& renderer() {
    static render::SceneRenderer r;
    return r;
}

const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "primshade_sequence_bench.png";

void BM_ShadePlusPng(benchmark::State& state) {
    render::SceneRenderer& r = renderer();
    r.setMesh(geometry::makeDefaultScene());
    render::RenderSettings s = settings720();
    s.keepGBuffer = true;
    const render::RenderResult once = r.render(style(), s);
    const image::GBuffer& g = *once.gbuffer;
    cpu::ShadeOptions options;
    for (auto _ : state) {
        const cpu::ShadedImage shaded = cpu::shade(g, once.frame, options);
        image::writePng(kOut, cpu::encodeDisplay(shaded, once.frame));
    }
    std::filesystem::remove(kOut);
}
BENCHMARK(BM_ShadePlusPng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SequenceFrame(benchmark::State& state) {
    render::SceneRenderer& r = renderer();
    r.setMesh(geometry::makeDefaultScene());
    render::RenderSettings s = settings720();
    const OrbitParams base = s.camera;
    int frame = 0;
    // As runRenderSequence (apps/cli/sequence_cmd.cpp): frame n's PNG is encoded and written on
    // the writer thread while frame n+1 renders.
    render::SequenceWriter writer;
    std::future<double> writing;
    for (auto _ : state) {
        const double t = render::frameTime(frame++, 24);
        s.time = t;
        s.camera = render::turntableCamera(base, t, 4);
        s.lightTurnDeg = render::lightOrbitDegrees(t, 2);
        auto result = std::make_shared<render::RenderResult>(r.render(style(), s));
        if (writing.valid()) {
            writing.get();
        }
        writing = writer.submit([result] {
            image::writePng(kOut, cpu::encodeDisplay(result->image, result->frame));
            return 0.0;
        });
    }
    if (writing.valid()) {
        writing.get();
    }
    std::filesystem::remove(kOut);
}
BENCHMARK(BM_SequenceFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

const geometry::AnimatedScene& skinned() {
    static const geometry::AnimatedScene s =
        geometry::importScene("/usr/share/assimp/models/FBX/animation_with_skeleton.fbx").scene;
    return s;
}

void BM_PosePrepared(benchmark::State& state) {
    int frame = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(geometry::posePrepared(skinned(), render::frameTime(frame++ % 20, 24)));
    }
    state.counters["vertices"] = static_cast<double>(skinned().bindMesh.vertexCount());
}
BENCHMARK(BM_PosePrepared)->Unit(benchmark::kMillisecond);

void BM_DeformingFrame(benchmark::State& state) {
    render::SceneRenderer& r = renderer();
    r.setMesh(geometry::posePrepared(skinned(), 0), geometry::animationBounds(skinned()));
    render::RenderSettings s = settings720();
    int frame = 0;
    for (auto _ : state) {
        const double t = render::frameTime(frame++ % 20, 24);
        s.time = t;
        r.updateMesh(geometry::posePrepared(skinned(), t));
        const render::RenderResult result = r.render(style(), s);
        image::writePng(kOut, cpu::encodeDisplay(result.image, result.frame));
    }
    std::filesystem::remove(kOut);
}
BENCHMARK(BM_DeformingFrame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    // As `render --frames` runs (apps/cli/main.cpp): freed frame buffers stay in the heap.
    primshade::retainFreedMemory();
    (void)skinned();  // import (a forked child) before any GL thread exists
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
