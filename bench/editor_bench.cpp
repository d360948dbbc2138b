// The editor's view tools off the frame path: the BADF grids ("show badf"), computed when
// the style or the selection changed, and the inspection image (sci mode), made when the
// view was drawn again. Figures: docs/PERFORMANCE.md.
#include <benchmark/benchmark.h>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/editor/badf.hpp"
#include "primshade/editor/inspect.hpp"

namespace {

using namespace primshade;

Style defaultStyle() { return parseStyle(*presetStyleJson("default"), "builtin:default"); }

// Both grids of the BADF window (the whole style and one layer), 7 x 5 cells of `cell` px.
void BM_BadfBothGrids(benchmark::State& state) {
    const Style style = defaultStyle();
    editor::BadfSettings settings;
    settings.cell = static_cast<int>(state.range(0));
    for (auto _ : state) {
        benchmark::DoNotOptimize(editor::computeBadf(style, settings));
        benchmark::DoNotOptimize(editor::computeBadf(style, settings, 0));
    }
    state.SetLabel("7x5 cells, default style (4 layers) + its first layer");
}
BENCHMARK(BM_BadfBothGrids)->Arg(44)->Arg(110)->Unit(benchmark::kMillisecond);

// The κ inspection of a 1280x720 view (false colour, the 98th-percentile bar).
void BM_InspectCurvature(benchmark::State& state) {
    const image::GBuffer g = cpu::analyticGBuffer(1280, 720);
    FrameUniforms frame{};
    frame.curvatureScale = 1.0f;
    for (auto _ : state) {
        benchmark::DoNotOptimize(editor::inspect(editor::InspectChannel::Curvature, g, {}, frame, 0));
    }
}
BENCHMARK(BM_InspectCurvature)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
