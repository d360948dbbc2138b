// Ink lines (SPEC §6b) at 1920x1080 on the Collada duck, CPU shading, a warm renderer:
//   BM_DuckFrame/0: builtin:ink with its line sets removed (what a style without lines costs)
//   BM_DuckFrame/1: builtin:ink with its two line sets (depth from the read-back G-buffer)
//   BM_DuckFrame/2: the same with GL shading (the depth is a pass of its own)
// The counter lines_ms is RenderTimings::linesMs (depth pass, edges, visibility, chaining,
// drawing).
// Results: docs/PERFORMANCE.md ("Ink lines").
#include <benchmark/benchmark.h>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"

namespace {

using namespace primshade;

constexpr const char* kDuck = "/usr/share/assimp/models/Collada/duck.dae";

struct Duck {
    render::SceneSource source{std::vector<std::string>{kDuck}};
    geometry::Mesh mesh = source.meshAt(0);
    render::SceneRenderer renderer;
    Duck() { renderer.setMesh(mesh, source.framing()); }
};

Duck& duck() {
    static Duck d;
    return d;
}

render::RenderSettings hd(render::ShadingBackend backend) {
    render::RenderSettings s;
    s.width = 1920;
    s.height = 1080;
    s.shading = backend;
    s.up = duck().source.up();
    return s;
}

Style ink(bool lines) {
    Style s = parseStyle(*presetStyleJson("ink"), "ink");
    if (!lines) {
        s.lines.clear();
    }
    return s;
}

void BM_DuckFrame(benchmark::State& state) {
    const Style style = ink(state.range(0) > 0);
    const auto settings = hd(state.range(0) == 2 ? render::ShadingBackend::Gl : render::ShadingBackend::Cpu);
    double linesMs = 0;
    std::size_t strokes = 0;
    for (auto _ : state) {
        const render::RenderResult r = duck().renderer.render(style, settings);
        linesMs += r.timings.linesMs;
        strokes = r.strokes.size();
        benchmark::DoNotOptimize(r.image.color.data.data());
    }
    state.counters["lines_ms"] = benchmark::Counter(linesMs / static_cast<double>(state.iterations()));
    state.counters["strokes"] = static_cast<double>(strokes);
}
BENCHMARK(BM_DuckFrame)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
