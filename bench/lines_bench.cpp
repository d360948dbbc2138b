// Ink lines (SPEC §6b) at 1920x1080 on the Collada duck, CPU shading, a warm renderer:
//   BM_DuckFrame/0: builtin:ink with its line sets removed (what a style without lines costs)
//   BM_DuckFrame/1: builtin:ink with its two line sets (depth from the read-back G-buffer)
//   BM_DuckFrame/2: the same with GL shading (the depth is a pass of its own)
// The counter lines_ms is RenderTimings::linesMs (depth pass, edges, visibility, chaining,
// drawing).
//   BM_EdgeMesh/0,1: the view-independent edges of the duck, of 2CylinderEngine
//   BM_FindIntersections/0,1: their intersection segments (SPEC §6b `intersection`),
//   found once per mesh (or pose); the counter segments is how many.
//   BM_FindCurvature/0,1: the shape operators of suggestive contours (`contour`), once
//   per mesh (or pose).
// Results: docs/PERFORMANCE.md ("Ink lines").
#include <benchmark/benchmark.h>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/lines/lines.hpp"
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

constexpr const char* kEngine = "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

const geometry::Mesh& foreignMesh(std::int64_t which) {
    static const geometry::Mesh engine = render::SceneSource(std::vector<std::string>{kEngine}).meshAt(0);
    return which == 0 ? duck().mesh : engine;
}

void BM_EdgeMesh(benchmark::State& state) {
    const geometry::Mesh& mesh = foreignMesh(state.range(0));
    for (auto _ : state) {
        lines::EdgeMesh e = lines::buildEdgeMesh(mesh);
        benchmark::DoNotOptimize(e.edges.data());
    }
    state.counters["triangles"] = static_cast<double>(mesh.triangleCount());
}
BENCHMARK(BM_EdgeMesh)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FindIntersections(benchmark::State& state) {
    const lines::EdgeMesh base = lines::buildEdgeMesh(foreignMesh(state.range(0)));
    std::size_t segments = 0;
    for (auto _ : state) {
        lines::EdgeMesh e = base;
        lines::findIntersections(e);
        segments = e.intersections.size();
        benchmark::DoNotOptimize(e.crossings.data());
    }
    state.counters["segments"] = static_cast<double>(segments);
}
BENCHMARK(BM_FindIntersections)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FindCurvature(benchmark::State& state) {
    const geometry::Mesh& mesh = foreignMesh(state.range(0));
    const lines::EdgeMesh base = lines::buildEdgeMesh(mesh);
    for (auto _ : state) {
        lines::EdgeMesh e = base;
        lines::findCurvature(e, mesh);
        benchmark::DoNotOptimize(e.shape.data());
    }
}
BENCHMARK(BM_FindCurvature)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
