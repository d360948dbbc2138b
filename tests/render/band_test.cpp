// Renders in horizontal bands (RenderSettings::maxBandPixels) against the whole frame in
// one pass: the same pixels, AOVs and G-buffer, for every option that reads neighbours
// (SPEC §4b smoothing quads, §5 screen curvature, supersampling), odd sizes, both engines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"

namespace primshade {
namespace {

Style bandPreset(const char* name) { return parseStyle(*presetStyleJson(name), name); }

render::SceneRenderer& bandRenderer() {
    static render::SceneRenderer r;
    static const bool meshSet = [] {
        r.setMesh(geometry::makeDefaultScene());
        return true;
    }();
    (void)meshSet;
    return r;
}

// 8-bit display value of x (SPEC §4 "Files").
int displayByte(float x) { return !(x > 0.0f) ? 0 : x >= 1.0f ? 255 : static_cast<int>(std::floor(255.0 * x + 0.5)); }

// The largest |a - b| / max(1, |a|) over two planes of one size, where `same` is set.
double worstRelative(const std::vector<float>& a, const std::vector<float>& b, const std::vector<bool>& same) {
    EXPECT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        if (!same[i]) {
            continue;
        }
        const double d =
            std::abs(static_cast<double>(a[i]) - b[i]) / std::max(1.0, std::abs(static_cast<double>(a[i])));
        worst = std::max(worst, std::isnan(d) ? 1e30 : d);
    }
    return worst;
}

// A band is rasterised with the frame's viewport moved down by the band's bottom row, so
// llvmpipe snaps vertices and interpolates attributes from other window coordinates: the
// attributes are equal up to float rounding (measured here: N and T 6e-5, P 3e-6, κ_s 1e-3
// relative) and, rarely, a pixel centre within 1/256 pixel of an edge falls on the other
// side (none at these sizes; 2 of 8.3 million pixels at 3840x2160, docs/PERFORMANCE.md).
// The bars: coverage differs in at most 1e-3 of the pixels; where it agrees, N, P, T and
// object κ within 1e-4, κ_s within 1e-2 (relative, or absolute below 1); u and I within
// 1e-3 for all but 1e-3 of the AOV values; the display bytes (a PNG) identical for all but
// 1e-3 of them, with a mean difference under 0.02 levels. A band edge without its margin,
// a misaligned quad or κ_s at the band's height instead of the frame's break these by
// orders of magnitude (each was tried).
void expectSameRender(const render::RenderResult& whole, const render::RenderResult& banded, bool screenCurvature,
                      const std::string& what) {
    SCOPED_TRACE(what);
    ASSERT_EQ(whole.image.color.width, banded.image.color.width);
    ASSERT_EQ(whole.image.color.height, banded.image.color.height);
    const image::ImageF a = cpu::encodeDisplay(whole.image, whole.frame);
    const image::ImageF b = cpu::encodeDisplay(banded.image, banded.frame);
    ASSERT_EQ(a.data.size(), b.data.size());
    std::size_t differ = 0;
    double sum = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) {
        const int d = std::abs(displayByte(a.data[i]) - displayByte(b.data[i]));
        differ += d != 0 ? 1 : 0;
        sum += d;
    }
    EXPECT_LE(static_cast<double>(differ), 1e-3 * static_cast<double>(a.data.size()));
    EXPECT_LT(sum / static_cast<double>(a.data.size()), 0.02);

    ASSERT_EQ(whole.image.u.size(), banded.image.u.size());
    std::size_t aovValues = 0, aovOff = 0;
    for (std::size_t l = 0; l < whole.image.u.size(); ++l) {
        for (const auto* planes : {&whole.image.u, &whole.image.intensity}) {
            const std::vector<float>& x = (*planes)[l].data;
            const std::vector<float>& y = (planes == &whole.image.u ? banded.image.u : banded.image.intensity)[l].data;
            ASSERT_EQ(x.size(), y.size());
            for (std::size_t i = 0; i < x.size(); ++i) {
                aovOff += std::abs(x[i] - y[i]) > 1e-3f ? 1 : 0;
            }
            aovValues += x.size();
        }
    }
    EXPECT_LE(static_cast<double>(aovOff), 1e-3 * static_cast<double>(aovValues));

    ASSERT_EQ(whole.gbuffer.has_value(), banded.gbuffer.has_value());
    if (whole.gbuffer) {
        const image::GBuffer& g = *whole.gbuffer;
        const image::GBuffer& h = *banded.gbuffer;
        EXPECT_EQ(g.width, h.width);
        EXPECT_EQ(g.height, h.height);
        ASSERT_EQ(g.a.size(), h.a.size());
        std::vector<bool> same(g.a.size());
        std::size_t flipped = 0;
        for (std::size_t i = 0; i < g.a.size(); ++i) {
            same[i] = g.a[i] == h.a[i];
            flipped += same[i] ? 0 : 1;
        }
        EXPECT_LE(static_cast<double>(flipped), 1e-3 * static_cast<double>(g.a.size())) << "coverage";
        for (auto plane :
             {&image::GBuffer::nx, &image::GBuffer::ny, &image::GBuffer::nz, &image::GBuffer::px, &image::GBuffer::py,
              &image::GBuffer::pz, &image::GBuffer::tx, &image::GBuffer::ty, &image::GBuffer::tz}) {
            EXPECT_LE(worstRelative(g.*plane, h.*plane, same), 1e-4);
        }
        EXPECT_LE(worstRelative(g.k, h.k, same), screenCurvature ? 1e-2 : 1e-4) << "curvature";
        EXPECT_EQ(g.depthRange, h.depthRange);
        EXPECT_EQ(g.worldToCamera, h.worldToCamera);
    }
}

struct Case {
    const char* preset;
    int width, height, samples;
    int bandRows;  // output rows a band holds (maxBandPixels = width x bandRows x samples)
    render::ShadingBackend shading;
    bool screenCurvature;
    double panY = 0;          // world units: the scene off the frame's centre
    int coverageSamples = 4;  // RenderSettings::coverageSamples
};

TEST(Render, BandsGiveTheWholeFramesPixels) {
    const Case cases[] = {
        {"default", 96, 64, 1, 6, render::ShadingBackend::Cpu, false},      // even height
        {"default", 97, 61, 1, 6, render::ShadingBackend::Cpu, true},       // odd sizes, κ_s across band edges
        {"default", 97, 61, 1, 2, render::ShadingBackend::Cpu, true},       // the thinnest bands
        {"xtoon-depth", 80, 55, 1, 8, render::ShadingBackend::Cpu, false},  // SPEC §6 depth: one range for all bands
        {"wrapped", 80, 55, 4, 6, render::ShadingBackend::Cpu, true},       // transparent, supersampled
        {"comic", 61, 47, 9, 4, render::ShadingBackend::Cpu, false},        // odd k: quads at 3x
        {"default", 97, 61, 1, 6, render::ShadingBackend::Gl, true},        // the GLSL shading pass
        {"wrapped", 80, 55, 4, 10, render::ShadingBackend::Gl, false},
        // The scene in the lower part of the frame, bands taller than their margins: the
        // coverage rim pass's rectangle is the frame's, moved with the band.
        {"default", 120, 90, 1, 30, render::ShadingBackend::Cpu, false, 1.2},
        {"default", 120, 90, 1, 24, render::ShadingBackend::Gl, true, -1.0},
        {"comic", 97, 61, 1, 6, render::ShadingBackend::Cpu, true, 0.0, 1},  // hard edges (no coverage pass)
    };
    for (const Case& c : cases) {
        Style style = bandPreset(c.preset);
        if (c.screenCurvature) {
            style.curvature.source = CurvatureSource::Screen;
        }
        render::RenderSettings s;
        s.width = c.width;
        s.height = c.height;
        s.samples = c.samples;
        s.shading = c.shading;
        s.pan = Vec3d{0, c.panY, 0};
        s.coverageSamples = c.coverageSamples;
        s.aovs = true;
        s.keepGBuffer = true;
        s.maxBandPixels = 0;
        const render::RenderResult whole = bandRenderer().render(style, s);
        s.maxBandPixels = static_cast<std::int64_t>(c.width) * c.bandRows * c.samples;
        const render::RenderResult banded = bandRenderer().render(style, s);
        expectSameRender(whole, banded, c.screenCurvature,
                         std::string(c.preset) + " " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                             " samples " + std::to_string(c.samples) + " bands of " + std::to_string(c.bandRows) +
                             (c.shading == render::ShadingBackend::Gl ? " gl" : " cpu"));
    }
}

// What does not depend on the rasteriser holds exactly: a banded render is the C++ shading
// of its own G-buffer shaded whole (`shade` of its --gbuffer-out), so the SPEC §4b quads
// of every band are the frame's, at even and odd heights and at the thinnest bands.
TEST(Render, ABandedRenderIsItsGBufferShadedWhole) {
    for (const int height : {64, 61}) {
        for (const int bandRows : {2, 6}) {
            for (const char* name : {"default", "comic", "xtoon-depth", "wrapped"}) {
                SCOPED_TRACE(std::string(name) + " height " + std::to_string(height) + " bands of " +
                             std::to_string(bandRows));
                render::RenderSettings s;
                s.width = 67;
                s.height = height;
                s.shading = render::ShadingBackend::Cpu;
                s.aovs = true;
                s.keepGBuffer = true;
                s.maxBandPixels = 67 * bandRows;
                Style style = bandPreset(name);
                style.lines.clear();  // the G-buffer's shading alone: cpu::shade draws no ink lines
                const render::RenderResult r = bandRenderer().render(style, s);
                ASSERT_TRUE(r.gbuffer.has_value());
                FrameUniforms frame = r.frame;
                frame.curvatureSource = static_cast<std::int32_t>(CurvatureSource::Object);  // κ is in K
                cpu::ShadeOptions options;
                options.smooth = true;
                options.aovs = true;
                const cpu::ShadedImage whole = cpu::shade(*r.gbuffer, frame, options);
                EXPECT_EQ(whole.color.data, r.image.color.data);
                ASSERT_EQ(whole.u.size(), r.image.u.size());
                for (std::size_t l = 0; l < whole.u.size(); ++l) {
                    EXPECT_EQ(whole.u[l].data, r.image.u[l].data);
                    EXPECT_EQ(whole.intensity[l].data, r.image.intensity[l].data);
                }
            }
        }
    }
}

// renderBands hands every output row over once, top to bottom, in bands of the size asked
// (even GL bottoms: the top band of an odd height is one row short), and holds no more.
TEST(Render, BandsComeTopToBottomOnceEach) {
    render::RenderSettings s;
    s.width = 64;
    s.height = 45;
    s.samples = 4;
    s.shading = render::ShadingBackend::Cpu;
    s.aovs = true;
    s.maxBandPixels = 64 * 10 * 4;
    std::vector<int> colorRows, aovRows;
    std::vector<int> heights;
    int maxBuffer = 0;
    bandRenderer().renderBands(bandPreset("default"), s, [&](const render::RenderBand& b) {
        ASSERT_NE(b.frame, nullptr);
        if (b.color != nullptr) {
            EXPECT_EQ(b.color->width, 64);
            EXPECT_GE(b.color->height, b.first + b.rows);
            maxBuffer = std::max(maxBuffer, b.color->height);
            for (int y = 0; y < b.rows; ++y) {
                colorRows.push_back(b.top + y);
            }
            heights.push_back(b.rows);
        }
        if (b.u != nullptr) {
            EXPECT_EQ(b.u->size(), b.frame->layers.size());
            for (int y = 0; y < b.rows; ++y) {
                aovRows.push_back(b.top + y);
            }
        }
    });
    std::vector<int> all(45);
    for (int y = 0; y < 45; ++y) {
        all[static_cast<std::size_t>(y)] = y;
    }
    EXPECT_EQ(colorRows, all);
    EXPECT_EQ(aovRows, all);
    // 45 rows in bands of 10: 9 at the top (an odd height), then 10, 10, 10 and 6.
    EXPECT_EQ(heights, (std::vector<int>{9, 10, 10, 10, 6}));
    EXPECT_LE(maxBuffer, 10 + 4);  // a band and its margins of two rows
}

}  // namespace
}  // namespace primshade
