// Anti-aliased silhouettes (issue 9): the default render's coverage A is fractional on the
// silhouette (a 4-sample coverage pass, gl::Renderer::renderGBuffer), the shading
// attributes stay those of the pixel centres, the outer rim takes a covered neighbour's
// attributes (src/shaders/coverage_fill.frag.glsl), and the GLSL and C++ shading agree there.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"

namespace primshade {
namespace {

Style preset(const char* name) { return parseStyle(*presetStyleJson(name), name); }

render::SceneRenderer& renderer() {
    static render::SceneRenderer r;
    return r;
}

const geometry::Mesh& defaultScene() {
    static const geometry::Mesh m = geometry::makeDefaultScene();
    return m;
}

render::RenderSettings small(render::ShadingBackend backend, int coverageSamples) {
    render::RenderSettings s;
    s.width = 320;
    s.height = 180;
    s.shading = backend;
    s.coverageSamples = coverageSamples;
    s.keepGBuffer = true;
    return s;
}

std::size_t at(const image::GBuffer& g, int x, int y) {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x);
}

bool sameAttributes(const image::GBuffer& a, std::size_t i, const image::GBuffer& b, std::size_t j) {
    return a.nx[i] == b.nx[j] && a.ny[i] == b.ny[j] && a.nz[i] == b.nz[j] && a.px[i] == b.px[j] && a.py[i] == b.py[j] &&
           a.pz[i] == b.pz[j] && a.tx[i] == b.tx[j] && a.ty[i] == b.ty[j] && a.tz[i] == b.tz[j] && a.k[i] == b.k[j];
}

// Every pixel of `g` within `r` pixels of (x, y) (clipped to the image) is covered (A = 1).
bool interior(const image::GBuffer& g, int x, int y, int r) {
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            const int xx = std::clamp(x + dx, 0, g.width - 1), yy = std::clamp(y + dy, 0, g.height - 1);
            if (g.a[at(g, xx, yy)] != 1.0f) {
                return false;
            }
        }
    }
    return true;
}

TEST(Coverage, DefaultRenderHasFractionalSilhouetteAndTheSameInterior) {
    renderer().setMesh(defaultScene());
    const Style style = preset("default");
    render::RenderSettings defaults;
    EXPECT_EQ(defaults.coverageSamples, 4);  // anti-aliased by default
    const render::RenderResult aa = renderer().render(style, small(render::ShadingBackend::Cpu, 4));
    const render::RenderResult hard = renderer().render(style, small(render::ShadingBackend::Cpu, 1));
    ASSERT_EQ(aa.frame.curvatureSource, static_cast<std::int32_t>(CurvatureSource::Object));
    const image::GBuffer& g = *aa.gbuffer;
    const image::GBuffer& h = *hard.gbuffer;
    std::size_t fractional = 0, rim = 0, interiorPixels = 0, centres = 0;
    double areaAa = 0, areaHard = 0;
    for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
            const std::size_t i = at(g, x, y);
            const float a = g.a[i];
            ASSERT_TRUE(h.a[i] == 0.0f || h.a[i] == 1.0f) << "coverage 1: hard edges";
            ASSERT_EQ(a * 4, std::floor(a * 4)) << "4 samples: A = k/4";
            areaAa += a;
            areaHard += h.a[i];
            fractional += a > 0 && a < 1 ? 1 : 0;
            if (h.a[i] == 1.0f) {
                // The centre was covered: the same attributes (the pixel centre's) and A > 0.
                ++centres;
                ASSERT_GT(a, 0.0f) << x << "," << y;
                ASSERT_TRUE(sameAttributes(g, i, h, i)) << x << "," << y;
            } else if (a > 0) {
                ++rim;
            }
            // Away from the silhouette, the shading is the hard-edged render's, exactly
            // (2 pixels: the SPEC §4b quads and the screen-curvature neighbours).
            if (interior(h, x, y, 2)) {
                ++interiorPixels;
                ASSERT_EQ(a, 1.0f) << x << "," << y;
                for (int c = 0; c < 4; ++c) {
                    ASSERT_EQ(aa.image.color.row(y)[4 * x + c], hard.image.color.row(y)[4 * x + c]) << x << "," << y;
                }
            }
        }
    }
    std::printf("fractional A %zu, rim %zu, covered centres %zu, interior %zu, area %.1f vs %.1f\n", fractional, rim,
                centres, interiorPixels, areaAa, areaHard);
    EXPECT_GT(fractional, 300u);  // measured 430 on llvmpipe: the silhouettes, holes included
    EXPECT_GT(rim, 150u);         // measured 217
    EXPECT_GT(interiorPixels, centres / 2);
    // The coverage integrates the same area as the pixel centres do (to 1%).
    EXPECT_NEAR(areaAa, areaHard, 0.01 * areaHard);
}

// Close up (the scene runs off the frame, box corners near the eye) and orthographic: the
// coverage still integrates the area the pixel centres see, and the rim is filled
// wherever it is (the rim pass is clipped to the mesh's projected box).
TEST(Coverage, CloseUpAndOrthographicKeepTheArea) {
    renderer().setMesh(defaultScene());
    for (const bool ortho : {false, true}) {
        render::RenderSettings aaSettings = small(render::ShadingBackend::Cpu, 4);
        aaSettings.camera.distanceRadii = ortho ? std::nullopt : std::optional<double>(1.15);
        aaSettings.camera.orthographic = ortho;
        render::RenderSettings hardSettings = aaSettings;
        hardSettings.coverageSamples = 1;
        const render::RenderResult aa = renderer().render(preset("default"), aaSettings);
        const render::RenderResult hard = renderer().render(preset("default"), hardSettings);
        double areaAa = 0, areaHard = 0;
        std::size_t rim = 0;
        for (std::size_t i = 0; i < aa.gbuffer->pixelCount(); ++i) {
            areaAa += aa.gbuffer->a[i];
            areaHard += hard.gbuffer->a[i];
            rim += hard.gbuffer->a[i] == 0.0f && aa.gbuffer->a[i] > 0.0f ? 1 : 0;
        }
        std::printf("ortho %d: area %.1f vs %.1f, rim %zu\n", ortho ? 1 : 0, areaAa, areaHard, rim);
        EXPECT_GT(rim, 100u) << ortho;
        EXPECT_NEAR(areaAa, areaHard, 0.01 * areaHard) << ortho;
    }
}

// A rim pixel (centre missed, some sample hit) holds the attributes of its nearest covered
// neighbour: an edge neighbour when there is one, the nearest to the camera among those;
// else a corner one, alike.
TEST(Coverage, RimPixelsTakeTheNearestCoveredNeighboursAttributes) {
    renderer().setMesh(defaultScene());
    const Style style = preset("default");
    const render::RenderResult aa = renderer().render(style, small(render::ShadingBackend::Cpu, 4));
    const render::RenderResult hard = renderer().render(style, small(render::ShadingBackend::Cpu, 1));
    const image::GBuffer& g = *aa.gbuffer;
    const image::GBuffer& h = *hard.gbuffer;
    std::size_t rim = 0, fromCorner = 0;
    for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
            const std::size_t i = at(g, x, y);
            if (h.a[i] != 0.0f) {
                continue;
            }
            // The covered neighbours of the hard-edged G-buffer, edge ones first.
            const int offsets[8][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
            std::vector<std::size_t> edge, corner;
            for (int k = 0; k < 8; ++k) {
                const int xx = x + offsets[k][0], yy = y + offsets[k][1];
                if (xx >= 0 && yy >= 0 && xx < g.width && yy < g.height && h.a[at(h, xx, yy)] == 1.0f) {
                    (k < 4 ? edge : corner).push_back(at(h, xx, yy));
                }
            }
            const std::vector<std::size_t>& candidates = edge.empty() ? corner : edge;
            if (g.a[i] == 0.0f) {
                continue;  // background, or a sample hit with no covered neighbour
            }
            ASSERT_FALSE(candidates.empty()) << x << "," << y;
            ++rim;
            fromCorner += edge.empty() ? 1 : 0;
            float nearest = 1e30f;
            for (const std::size_t j : candidates) {
                nearest = std::min(nearest, -h.pz[j]);
            }
            bool found = false;
            for (const std::size_t j : candidates) {
                // The nearest (window depth and view depth may round apart by a few ulps).
                found = found || (sameAttributes(g, i, h, j) && -h.pz[j] <= nearest * (1 + 1e-5f));
            }
            EXPECT_TRUE(found) << x << "," << y;
        }
    }
    std::printf("rim pixels %zu, from a corner neighbour %zu\n", rim, fromCorner);
    EXPECT_GT(rim, 150u);  // measured 217
}

// The GLSL pass and the C++ engine on the anti-aliased silhouette: the pixels with
// 0 < A < 1, opaque (composited over the background by A) and transparent (alpha = A,
// straight colour), within the GL-versus-C++ bar of render_test.cpp.
TEST(Coverage, GlAndCpuAgreeOnTheAntiAliasedSilhouette) {
    renderer().setMesh(defaultScene());
    for (const bool transparent : {false, true}) {
        Style style = preset("comic");
        style.lines.clear();  // the silhouette's coverage alone (strokes would cover it)
        if (transparent) {
            style.background.transparent = true;
        }
        const render::RenderResult cpu = renderer().render(style, small(render::ShadingBackend::Cpu, 4));
        const render::RenderResult gl = renderer().render(style, small(render::ShadingBackend::Gl, 4));
        ASSERT_EQ(gl.backend, "gl");
        const image::GBuffer& g = *cpu.gbuffer;
        ASSERT_EQ(g.a, gl.gbuffer->a);  // one G-buffer pass: the same coverage
        std::size_t edge = 0, over = 0;
        double sum = 0, worst = 0;
        for (int y = 0; y < g.height; ++y) {
            for (int x = 0; x < g.width; ++x) {
                const float a = g.a[at(g, x, y)];
                if (!(a > 0.0f && a < 1.0f)) {
                    continue;
                }
                ++edge;
                const float* p = cpu.image.color.row(y) + 4 * x;
                const float* q = gl.image.color.row(y) + 4 * x;
                EXPECT_EQ(p[3], transparent ? a : 1.0f);
                EXPECT_EQ(q[3], transparent ? a : 1.0f);
                double d = 0;
                for (int c = 0; c < 3; ++c) {
                    d = std::max(d, 255.0 * std::abs(static_cast<double>(p[c]) - q[c]));
                }
                sum += d;
                worst = std::max(worst, d);
                over += d > 8 ? 1 : 0;
            }
        }
        std::printf("transparent %d: %zu silhouette pixels, mean %.3f/255, worst %.2f/255, over 8/255 %zu\n",
                    transparent ? 1 : 0, edge, sum / static_cast<double>(edge), worst, over);
        ASSERT_GT(edge, 300u);
        EXPECT_LE(sum / static_cast<double>(edge), 1.0);
        EXPECT_LE(static_cast<double>(over), 0.005 * static_cast<double>(edge));
    }
}

// SPEC §4 on the silhouette: out = background (1 - A) + C A with C the straight colour of
// the pixel's attributes: between the background and C, no dark or bright fringe. C is
// the colour the same G-buffer gives with A = 1 (the C++ engine, smoothing off so that a
// pixel's colour depends on its own attributes only).
TEST(Coverage, SilhouetteIsTheStraightColourOverTheBackgroundByA) {
    renderer().setMesh(defaultScene());
    Style style = preset("comic");
    style.lines.clear();  // the shading alone: cpu::shade of the G-buffer draws no ink lines
    render::RenderSettings s = small(render::ShadingBackend::Cpu, 4);
    s.smooth = false;
    const render::RenderResult r = renderer().render(style, s);
    image::GBuffer opaque = *r.gbuffer;
    for (float& a : opaque.a) {
        a = a > 0.0f ? 1.0f : 0.0f;
    }
    const cpu::ShadedImage full = cpu::shade(opaque, r.frame, {});
    const float* bg = r.frame.background;
    std::size_t edge = 0;
    double worst = 0;
    for (int y = 0; y < opaque.height; ++y) {
        for (int x = 0; x < opaque.width; ++x) {
            const float a = r.gbuffer->a[at(opaque, x, y)];
            if (!(a > 0.0f && a < 1.0f)) {
                continue;
            }
            ++edge;
            for (int c = 0; c < 3; ++c) {
                const double C = full.color.row(y)[4 * x + c];
                const double expected = bg[c] * (1.0 - a) + C * a;
                worst = std::max(worst, std::abs(r.image.color.row(y)[4 * x + c] - expected));
            }
        }
    }
    EXPECT_GT(edge, 300u);
    EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace primshade
