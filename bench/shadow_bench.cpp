// SPEC §3b cast shadows: what they cost a whole frame at 1920x1080 (`render` with GL shading,
// the default 4 coverage samples, a warm renderer per style on one context), on the built-in
// scene, the Collada duck and the glTF 2CylinderEngine of assimp-testmodels. Every iteration
// renders the frame once with each of these styles in turn, so that the ratios hold on a
// loaded machine; every light turns by 0.3° from one iteration to the next, so that the shadow
// maps are drawn again every frame (a still light and model keep them: then a frame pays only
// the lookups):
//   none:  comic-shadows without any "shadows" (a style without shadows; ink lines removed)
//   hard:  only the key light casts (softness 0)
//   soft:  only the fill casts (softness 16°)
//   two:   the key and the fill
//   three: comic-shadows as it is (fill, key and highlight cast; key and highlight share a light)
// Counters, ms per frame (means): <style>_ms the whole frame, <style>_gbuf its G-buffer stage
// (the G-buffer pass, then the shadow maps), <style>_shade the shading pass (which looks s up
// in the maps) with its read-back.
// Results: docs/PERFORMANCE.md ("Cast shadows").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "primshade/core/presets.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"

namespace {

using namespace primshade;

struct Scene {
    render::SceneSource source;
    std::unique_ptr<gl::Context> context = gl::Context::createHeadless();
    std::vector<std::unique_ptr<render::SceneRenderer>> renderers;  // one per style
    explicit Scene(render::SceneSource s) : source(std::move(s)) {}
    render::SceneRenderer& renderer(std::size_t k) {
        while (renderers.size() <= k) {
            renderers.push_back(std::make_unique<render::SceneRenderer>(*context));
            renderers.back()->setMesh(source.meshAt(0), source.framing());
        }
        return *renderers[k];
    }
};

Scene& scene(int which) {
    static Scene builtin{render::SceneSource{}};
    static Scene duck{render::SceneSource{std::vector<std::string>{"/usr/share/assimp/models/Collada/duck.dae"}}};
    static Scene engine{render::SceneSource{
        std::vector<std::string>{"/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"}}};
    return which == 0 ? builtin : which == 1 ? duck : engine;
}

// comic-shadows with only the layers of `casting` (fill 0, key 1, highlight 2) casting;
// turned: every light's direction turned by 0.3° about the world's Y axis.
Style comicShadows(std::initializer_list<std::size_t> casting, bool turned) {
    Style s = parseStyle(*presetStyleJson("comic-shadows"), "comic-shadows");
    s.lines.clear();
    const double a = turned ? 0.3 * std::numbers::pi / 180 : 0.0;
    for (std::size_t i = 0; i < s.layers.size(); ++i) {
        Light& light = s.layers[i].light;
        if (std::find(casting.begin(), casting.end(), i) == casting.end()) {
            light.shadows.reset();
        }
        const Vec3d d = std::get<Vec3d>(light.direction);
        light.direction =
            Vec3d{std::cos(a) * d[0] + std::sin(a) * d[2], d[1], -std::sin(a) * d[0] + std::cos(a) * d[2]};
    }
    return s;
}

void BM_ShadowFrame(benchmark::State& state) {
    Scene& sc = scene(static_cast<int>(state.range(0)));
    const std::array<const char*, 5> names = {"none", "hard", "soft", "two", "three"};
    const std::array<std::initializer_list<std::size_t>, 5> casting = {{{}, {1}, {0}, {0, 1}, {0, 1, 2}}};
    std::array<std::array<Style, 2>, 5> styles;
    for (std::size_t k = 0; k < styles.size(); ++k) {
        styles[k] = {comicShadows(casting[k], false), comicShadows(casting[k], true)};
    }
    render::RenderSettings settings;
    settings.width = 1920;
    settings.height = 1080;
    settings.shading = render::ShadingBackend::Gl;
    settings.up = sc.source.up();
    for (std::size_t k = 0; k < styles.size(); ++k) {
        (void)sc.renderer(k).render(styles[k][1], settings);  // warm-up: compiles each frame's programs
    }
    std::array<double, 5> total{}, gbuffer{}, shade{};
    std::size_t i = 0;
    for (auto _ : state) {
        for (std::size_t k = 0; k < styles.size(); ++k) {
            const auto start = SteadyClock::now();
            const render::RenderResult r = sc.renderer(k).render(styles[k][i % 2], settings);
            total[k] += msSince(start);
            gbuffer[k] += r.timings.gbufferMs;
            shade[k] += r.timings.shadeMs;
            benchmark::DoNotOptimize(r.image.color.data.data());
        }
        ++i;
    }
    const auto n = static_cast<double>(state.iterations());
    for (std::size_t k = 0; k < styles.size(); ++k) {
        state.counters[std::string(names[k]) + "_ms"] = total[k] / n;
        state.counters[std::string(names[k]) + "_gbuf"] = gbuffer[k] / n;
        state.counters[std::string(names[k]) + "_shade"] = shade[k] / n;
    }
}
// 0 the built-in scene, 1 the duck, 2 the 2CylinderEngine.
BENCHMARK(BM_ShadowFrame)->Arg(0)->Arg(1)->Arg(2)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
