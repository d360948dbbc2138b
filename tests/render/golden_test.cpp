// Golden images beside tests/data/golden/default_scene.png (render_test.cpp): a linear
// blend space, a transparent background (RGBA PNG, straight alpha) and the GLSL shading
// pass. Each render is compared with its PNG under tests/data/golden/, and each PNG is
// compared with the SPEC oracle (tests/support/oracle.hpp: double precision, written from
// the SPEC and the W3C blend formulas, not from primshade's shading code) evaluated on the
// render's own G-buffer, so a baseline cannot quietly record a wrong implementation.
//
// How the baselines were checked when they were made (PRIMSHADE_UPDATE_GOLDEN=1):
// - linear_blend.png: looked at: the default scene (a sphere, a torus and a knot) in a warm
//   key light with a smooth linear-space gradient to a darker rim (the multiply shade
//   away from the key), a small mirror highlight on the sphere (lighten), no banding;
//   against the oracle as below.
// - transparent.png: looked at over a checkerboard: background alpha 0 everywhere, shapes
//   opaque, straight colours (no dark fringe); the test also checks alpha = coverage and
//   (0, 0, 0, 0) where uncovered; against the oracle as below.
// - gl_shading.png (GLSL pass): looked at: hard two-tone steps, a multiplied core shadow
//   on the side away from the key, small hard highlights, jagged step edges (smoothing is
//   off); against the oracle as below.
// Re-made for anti-aliased silhouettes (the default 4 coverage samples, issue 9): 0.98% of
// the pixels of each moved by more than 5/255 against the hard-edged baselines, all on the
// silhouettes; looked at in 8x crops: smooth edges between the shape's colour and the
// background (transparent.png over a checkerboard: straight colour, no fringe). Against the
// oracle on the render's own G-buffer (fractional A included): no byte over 2/255 in
// linear_blend and transparent; 2 pixels of gl_shading (0.005%, mean 0.007/255), within the bound.
// The oracle bound: at most 0.2% of pixels with a channel more than 2/255 from the oracle
// (pixels on a hard step or a ramp stop, where float and double may round to different
// sides), mean difference at most 0.05/255. Measured when the baselines were made: no byte
// differs (mean 0, worst 0) for all three; a key light's cut-off 1 degree off gives 0.64%
// over and mean 0.054/255 (linear_blend) and 13% over (gl_shading), which fail.
#include <gtest/gtest.h>

#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"
#include "tests/support/oracle.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

render::SceneRenderer& renderer() {
    static render::SceneRenderer r;
    return r;
}

const geometry::Mesh& defaultScene() {
    static const geometry::Mesh m = geometry::makeDefaultScene();
    return m;
}

// Views lights and constant parameters only: what the oracle evaluates.
constexpr const char* kLinearStyle = R"({
  "primshade_style": 1, "name": "golden linear", "base": "#1d2b53", "background": "#f2efe6",
  "blend_space": "linear",
  "layers": [
    {"name": "key", "light": {"direction": [0.5, 0.6, 0.6], "space": "view"}, "cutoff": 95, "falloff": 70,
     "enhancement": 15, "transition": 2,
     "ramp": {"stops": [{"pos": 0, "color": "#ffd9a0"}, {"pos": 0.6, "color": "#e07a5f"}], "interpolation": "linear"}},
    {"name": "fill", "blend": "screen", "opacity": 0.6, "light": {"direction": [-0.7, 0.1, 0.5], "space": "view"},
     "cutoff": 80, "falloff": 60, "ramp": {"stops": [{"pos": 0, "color": "#3d5a80"}]}},
    {"name": "rim", "blend": "add", "opacity": 0.8, "light": {"direction": [0, 0.3, -1], "space": "view"},
     "cutoff": 60, "falloff": 50, "ramp": {"stops": [{"pos": 0, "color": "#98c1d9"}]}},
    {"name": "shade", "blend": "multiply", "light": {"direction": [0.5, 0.6, 0.6], "space": "view"},
     "cutoff": 150, "falloff": 100,
     "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.7, "color": "#8d99ae"}], "interpolation": "smooth"}},
    {"name": "highlight", "blend": "lighten", "specularity": 1, "light": {"direction": [0.4, 0.7, 0.6], "space": "view"},
     "cutoff": 14, "falloff": 6, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}
  ]})";

constexpr const char* kTransparentStyle = R"({
  "primshade_style": 1, "name": "golden transparent", "base": "#2e294e", "background": "transparent",
  "layers": [
    {"name": "key", "light": {"direction": [0.3, 0.7, 0.65], "space": "view"}, "cutoff": 100, "falloff": 40,
     "ramp": {"stops": [{"pos": 0, "color": "#f1e9da"}, {"pos": 0.5, "color": "#d90368"}], "interpolation": "linear"}},
    {"name": "core", "blend": "darken", "opacity": 0.7, "light": {"direction": [-0.3, -0.7, 0.65], "space": "view"},
     "cutoff": 70, "falloff": 30, "ramp": {"stops": [{"pos": 0, "color": "#541388"}]}}
  ]})";

constexpr const char* kGlStyle = R"({
  "primshade_style": 1, "name": "golden gl", "base": "#22223b", "background": "#ffffff",
  "layers": [
    {"name": "key", "light": {"direction": [0.45, 0.55, 0.7], "space": "view"}, "cutoff": 85, "falloff": 85,
     "ramp": {"stops": [{"pos": 0, "color": "#f2e9e4"}, {"pos": 0.65, "color": "#c9ada7"}],
              "interpolation": "constant"}},
    {"name": "core shadow", "blend": "multiply", "light": {"direction": [-0.45, -0.55, 0.7], "space": "view"},
     "cutoff": 50, "falloff": 50, "ramp": {"stops": [{"pos": 0, "color": "#9a8c98"}]}},
    {"name": "highlight", "blend": "over", "specularity": 1, "light": {"direction": [0.45, 0.55, 0.7], "space": "view"},
     "cutoff": 10, "falloff": 10, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}
  ]})";

struct Rendered {
    std::vector<unsigned char> bytes;  // PNG bytes: RGB, or RGBA with straight alpha
    int width = 0, height = 0, channels = 0;
    image::GBuffer gbuffer;
    Style style;
};

unsigned char toByte(double x) { return static_cast<unsigned char>(std::floor(255 * std::clamp(x, 0.0, 1.0) + 0.5)); }

Rendered render(const char* json, render::ShadingBackend backend) {
    Rendered out;
    out.style = parseStyle(json, "golden");
    renderer().setMesh(defaultScene());
    render::RenderSettings s;
    s.width = 240;
    s.height = 160;
    s.shading = backend;
    s.smooth = false;  // the oracle has no §4b smoothing (SmoothingKnownAnswer pins that)
    s.keepGBuffer = true;
    const render::RenderResult r = renderer().render(out.style, s);
    EXPECT_EQ(r.backend, backend == render::ShadingBackend::Gl ? "gl" : "cpu");
    const image::ImageF display = cpu::encodeDisplay(r.image, r.frame);
    out.width = display.width;
    out.height = display.height;
    out.channels = display.channels;
    out.bytes.resize(display.data.size());
    for (std::size_t i = 0; i < out.bytes.size(); ++i) {
        out.bytes[i] = toByte(display.data[i]);
    }
    out.gbuffer = *r.gbuffer;
    return out;
}

// The oracle's PNG bytes for every pixel of the render's G-buffer.
std::vector<unsigned char> oracleBytes(const Rendered& r) {
    const image::GBuffer& g = r.gbuffer;
    const auto ch = static_cast<std::size_t>(r.channels);
    std::vector<unsigned char> out(g.pixelCount() * ch);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const oracle::D3 N{g.nx[i], g.ny[i], g.nz[i]};
        const oracle::D3 v =
            g.hasPosition() ? oracle::norm(oracle::D3{-g.px[i], -g.py[i], -g.pz[i]}) : oracle::D3{0, 0, 1};
        const oracle::D3 T = g.hasTangent() ? oracle::D3{g.tx[i], g.ty[i], g.tz[i]} : oracle::D3{0, 0, 0};
        const double k = g.hasCurvature() ? g.k[i] : 0.0;
        const oracle::Pixel px = oracle::shadePixel(r.style, N, v, T, k, image::coverageAt(g, i));
        const double alpha = px.linearRgba[3];
        for (std::size_t c = 0; c < 3; ++c) {
            // PNG: display values; straight colour over a transparent background.
            const double linear = ch == 4 ? (alpha > 0 ? px.linearRgba[c] / alpha : 0.0) : px.linearRgba[c];
            out[ch * i + c] = toByte(oracle::encode(linear));
        }
        if (ch == 4) {
            out[ch * i + 3] = toByte(alpha);
        }
    }
    return out;
}

struct ByteDiff {
    double mean = 0;  // in 1/255
    double fractionOver = 0;
    int worst = 0;
};

ByteDiff compareBytes(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b, int channels, int tol) {
    ByteDiff d;
    const std::size_t pixels = a.size() / static_cast<std::size_t>(channels);
    std::size_t over = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        int worst = 0;
        for (std::size_t c = 0; c < static_cast<std::size_t>(channels); ++c) {
            const int x = std::abs(static_cast<int>(a[i * static_cast<std::size_t>(channels) + c]) -
                                   static_cast<int>(b[i * static_cast<std::size_t>(channels) + c]));
            d.mean += x;
            worst = std::max(worst, x);
        }
        d.worst = std::max(d.worst, worst);
        over += worst > tol ? 1 : 0;
    }
    d.mean /= static_cast<double>(a.size());
    d.fractionOver = static_cast<double>(over) / static_cast<double>(pixels);
    return d;
}

// The render against tests/data/golden/<name>.png (5/255 on at most 0.5% of pixels, as the
// default scene's golden), and that PNG against the oracle.
void expectGolden(const std::string& name, const Rendered& r) {
    const fs::path golden = fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/golden" / (name + ".png");
    if (std::getenv("PRIMSHADE_UPDATE_GOLDEN") != nullptr) {
        stbi_write_png(golden.c_str(), r.width, r.height, r.channels, r.bytes.data(), r.width * r.channels);
        GTEST_SKIP() << "golden updated: look at " << golden;
    }
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(golden.c_str(), &w, &h, &n, 0);
    ASSERT_NE(data, nullptr) << golden << " (PRIMSHADE_UPDATE_GOLDEN=1 makes it; then look at it)";
    const std::vector<unsigned char> ref(
        data, data + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(n));
    stbi_image_free(data);
    ASSERT_EQ(w, r.width);
    ASSERT_EQ(h, r.height);
    ASSERT_EQ(n, r.channels);

    const ByteDiff toGolden = compareBytes(r.bytes, ref, n, 5);
    std::printf("%s: against the golden mean %.3f/255, over 5/255 %.3f%%, worst %d\n", name.c_str(), toGolden.mean,
                100 * toGolden.fractionOver, toGolden.worst);
    EXPECT_LE(toGolden.fractionOver, 0.005) << name;
    if (toGolden.fractionOver > 0.005) {
        stbi_write_png((name + ".actual.png").c_str(), r.width, r.height, n, r.bytes.data(), r.width * n);
    }

    const ByteDiff toOracle = compareBytes(ref, oracleBytes(r), n, 2);
    std::printf("%s: golden against the oracle mean %.3f/255, over 2/255 %.3f%%, worst %d\n", name.c_str(),
                toOracle.mean, 100 * toOracle.fractionOver, toOracle.worst);
    EXPECT_LE(toOracle.fractionOver, 0.002) << name;
    EXPECT_LE(toOracle.mean, 0.05) << name;
}

TEST(Golden, LinearBlendSpace) {
    const Rendered r = render(kLinearStyle, render::ShadingBackend::Cpu);
    EXPECT_EQ(r.channels, 3);
    expectGolden("linear_blend", r);
}

TEST(Golden, TransparentBackground) {
    const Rendered r = render(kTransparentStyle, render::ShadingBackend::Cpu);
    ASSERT_EQ(r.channels, 4);
    // Straight alpha: uncovered pixels are (0, 0, 0, 0), covered ones have alpha = coverage.
    for (std::size_t i = 0; i < r.gbuffer.pixelCount(); ++i) {
        const float a = image::coverageAt(r.gbuffer, i);
        ASSERT_EQ(r.bytes[4 * i + 3], toByte(a)) << i;
        if (a == 0.0f) {
            ASSERT_EQ(r.bytes[4 * i] + r.bytes[4 * i + 1] + r.bytes[4 * i + 2], 0) << i;
        }
    }
    expectGolden("transparent", r);
}

TEST(Golden, GlShading) {
    const Rendered r = render(kGlStyle, render::ShadingBackend::Gl);
    expectGolden("gl_shading", r);
}

}  // namespace
}  // namespace primshade
