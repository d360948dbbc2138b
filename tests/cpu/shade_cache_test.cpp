// cpu::ShadeCache (the editor's edit frames): a frame that changed some layers computes
// only their first pass again, and gives exactly the values of a fresh cpu::shade.
#include <gtest/gtest.h>

#include <cstddef>
#include <variant>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/cpu/shade.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade {
namespace {

FrameSet frameSet(const Style& style) {
    FrameSet set;
    set.styles.push_back(resolveFrame(style, {}));
    return set;
}

// Shades `style` through the cache and fresh; expects the same bits and `computed` layers.
void expectCached(const image::GBuffer& g, const Style& style, cpu::ShadeCache& cache, cpu::ShadedImage& out,
                  std::size_t computed, const char* what, const cpu::ShadeOptions& options = {true, 0, true}) {
    const FrameSet set = frameSet(style);
    cpu::shade(g, set, options, out, cache);
    EXPECT_EQ(cache.layersComputed(), computed) << what;
    const cpu::ShadedImage fresh = cpu::shade(g, set, options);
    EXPECT_EQ(out.color.data, fresh.color.data) << what;
}

TEST(ShadeCache, AnEditComputesTheChangedLayerOnlyAndChangesNoValue) {
    for (const bool driven : {false, true}) {
        SCOPED_TRACE(driven ? "driven style" : "static style");
        const image::GBuffer g = test::randomGBuffer(61, 37, 5);  // odd height: a one-row band
        Style style = driven ? test::drivenStyle(23, 6) : test::randomStyle(23, 6);
        const std::size_t n = style.layers.size();
        cpu::ShadeOptions options;  // smoothing on, no AOVs: the view's
        options.smooth = true;
        cpu::ShadeCache cache;
        cpu::ShadedImage out;
        expectCached(g, style, cache, out, n, "first frame", options);
        expectCached(g, style, cache, out, 0, "the same frame again", options);
        style.layers[2].cutoff = Param(style.layers[2].cutoff.isConstant() ? 33.0 : 47.0);
        expectCached(g, style, cache, out, 1, "layer 2's cut-off", options);
        // A static ramp's stops (a keyed ramp is a curve: a layer of it keyed instead).
        const auto stops = [&](std::size_t l) -> std::vector<RampStop>& {
            if (Ramp* r = std::get_if<Ramp>(&style.layers[l].ramp)) {
                return r->stops;
            }
            style.layers[l].ramp = Ramp{};
            return std::get<Ramp>(style.layers[l].ramp).stops;
        };
        stops(0).front().color = Color{0.2, 0.9, 0.4};
        expectCached(g, style, cache, out, 1, "layer 0's first stop", options);
        // A stop more moves the later layers' stop offsets: they are not computed again.
        stops(4).push_back({stops(4).back().pos, Color{1, 0, 0}, 1.0});
        expectCached(g, style, cache, out, 1, "a stop more in layer 4", options);
        style.layers[1].enabled = false;
        expectCached(g, style, cache, out, n - 1, "a layer fewer", options);
        style.layers[1].enabled = true;
        expectCached(g, style, cache, out, n, "the layer back", options);
        style.base = Color{0.5, 0.1, 0.1};
        expectCached(g, style, cache, out, n, "the frame's base colour", options);
        cache.clear();
        expectCached(g, style, cache, out, n, "after clear()", options);
        const image::GBuffer other = test::randomGBuffer(40, 30, 6);
        expectCached(other, style, cache, out, n, "another G-buffer", options);
        // Unsmoothed and AOV frames shade as shade() and keep nothing.
        options.smooth = false;
        expectCached(other, style, cache, out, n, "unsmoothed", options);
        options.smooth = true;
        expectCached(other, style, cache, out, n, "smoothed again", options);
    }
}

}  // namespace
}  // namespace primshade
