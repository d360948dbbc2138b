// SPEC §4c on the CPU: the albedo ("base": "material", a layer's tint) and per-material
// styles, in the engine and the scalar reference, against known answers: a checker albedo
// times the band colours pixel for pixel, a tint's mix, two materials with two styles, and
// today's pixels bit for bit where a style has none of the new keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"

namespace primshade {
namespace {

constexpr int kW = 48;
constexpr int kH = 36;

// The analytic shapes with a linear albedo checker of 6-pixel cells: (0.8, 0.4, 0.1) and
// (0.1, 0.5, 0.9).
image::GBuffer checkerGBuffer() {
    image::GBuffer g = cpu::analyticGBuffer(kW, kH);
    const std::size_t n = g.pixelCount();
    g.cr.resize(n), g.cg.resize(n), g.cb.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t x = i % kW, y = i / kW;
        const bool odd = ((x / 6) + (y / 6)) % 2 == 1;
        g.cr[i] = odd ? 0.8f : 0.1f;
        g.cg[i] = odd ? 0.4f : 0.5f;
        g.cb[i] = odd ? 0.1f : 0.9f;
    }
    return g;
}

// "base": "material" and one multiply layer of three hard bands (a constant ramp over the
// whole primitive, c = f = 180°: I = 1 wherever u < π).
Style bandsStyle(const std::string& blendSpace) {
    return parseStyle(R"({"primshade_style": 1, "base": "material", "blend_space": ")" + blendSpace +
                      R"(", "background": "#000000", "layers": [{"blend": "multiply",
        "light": {"direction": [0.4, 0.6, 0.7], "space": "view"}, "cutoff": 180, "falloff": 180,
        "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.3, "color": "#ff8040"},
                           {"pos": 0.6, "color": [0.2, 0.3, 0.6]}], "interpolation": "constant"}}]})");
}

cpu::ShadeOptions aovs(bool smooth = false) {
    cpu::ShadeOptions o;
    o.aovs = true;
    o.smooth = smooth;
    return o;
}

// The checker times the band colour at each covered pixel (the band from the
// implementation's own u, so a pixel on a band edge is judged by its own u), over the
// black background by coverage: exactly what a multiply over "base": "material" gives.
void expectCheckerTimesBands(const image::GBuffer& g, const FrameUniforms& frame, const cpu::ShadedImage& shaded,
                             float tolerance, const char* what) {
    using namespace shading;
    const LayerUniforms& L = frame.layers.at(0);
    int covered = 0, bands[3] = {0, 0, 0};
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const float A = image::coverageAt(g, i);
        const float* px = shaded.color.data.data() + 4 * i;
        if (!image::isCovered(g, i)) {
            EXPECT_EQ(px[0], 0.0f) << what << " pixel " << i;
            continue;
        }
        ++covered;
        const float p = rampPosition(L, shaded.u.at(0).data[i]);
        const Rgba K = rampColor(frame, L, p);
        bands[p < 0.3f ? 0 : p < 0.6f ? 1 : 2]++;
        const Vec3f a = albedoInBlendSpace(frame, {g.cr[i], g.cg[i], g.cb[i]});
        const float expected[3] = {a.x * K.r * A, a.y * K.g * A, a.z * K.b * A};
        for (int c = 0; c < 3; ++c) {
            ASSERT_NEAR(px[c], expected[c], tolerance) << what << " pixel " << i << " channel " << c;
        }
    }
    EXPECT_GT(covered, 300);
    for (const int b : bands) {
        EXPECT_GT(b, 8) << what << ": every band is seen";
    }
}

TEST(Albedo, CheckerTimesBandsPixelForPixel) {
    const image::GBuffer g = checkerGBuffer();
    for (const char* space : {"linear", "srgb"}) {
        const FrameUniforms frame = resolveFrame(bandsStyle(space), cpu::frameContextFor(g, 0));
        ASSERT_TRUE(frame.needsAlbedo);
        // Linear blend space: a K exactly (multiply at a = 1 is C (1 - 1 + K) = C K). sRGB: a
        // is encoded first; the engine's pow is Highway's (a few float ulps).
        const bool linear = std::string(space) == "linear";
        expectCheckerTimesBands(g, frame, cpu::shadeReference(g, frame, aovs()), 0.0f, space);
        expectCheckerTimesBands(g, frame, cpu::shade(g, frame, aovs()), linear ? 0.0f : 2e-6f, space);
    }
}

// Pixels of the checker in the linear blend space with the file encodings: linear light is
// C itself, the display encoding sRGB-encodes it.
TEST(Albedo, KnownValueOfOnePixelInBothBlendSpaces) {
    image::GBuffer g;
    g.allocate(1, 1);
    g.nz[0] = 1.0f;
    g.a[0] = 1.0f;
    g.cr = {0.2f}, g.cg = {0.5f}, g.cb = {1.0f};
    // Only the base: C = a (linear) or encode(a) (sRGB); either file encoding is linear a.
    for (const char* space : {"linear", "srgb"}) {
        const Style style = parseStyle(std::string(R"({"primshade_style": 1, "base": "material", "blend_space": ")") +
                                       space + R"(", "layers": []})");
        const FrameUniforms frame = resolveFrame(style, {});
        const cpu::ShadedImage shaded = cpu::shade(g, frame);
        const image::ImageF lin = cpu::encodeLinear(shaded, frame, 3);
        EXPECT_NEAR(lin.data[0], 0.2f, 1e-6f) << space;
        EXPECT_NEAR(lin.data[1], 0.5f, 1e-6f) << space;
        EXPECT_NEAR(lin.data[2], 1.0f, 1e-6f) << space;
        const float expect0 = std::string(space) == "srgb" ? linearToSrgb(0.2f) : 0.2f;
        EXPECT_NEAR(shaded.color.data[0], expect0, 1e-6f) << space;
    }
}

// tint t: K becomes K ((1 - t) + t a), alpha unchanged.
TEST(Albedo, TintMixesTheLayerColourWithTheAlbedo) {
    image::GBuffer g;
    g.allocate(4, 1);
    for (std::size_t i = 0; i < 4; ++i) {
        g.nz[i] = 1.0f;
        g.a[i] = 1.0f;
    }
    g.cr = {0.2f, 0.2f, 0.2f, 0.2f}, g.cg = {0.4f, 0.4f, 0.4f, 0.4f}, g.cb = {0.8f, 0.8f, 0.8f, 0.8f};
    for (const double t : {0.0, 0.25, 0.5, 1.0}) {
        const Style style =
            parseStyle(R"({"primshade_style": 1, "blend_space": "linear", "base": [0, 0, 0], "layers": [
            {"light": {"direction": [0, 0, 1]}, "cutoff": 180, "falloff": 180, "opacity": 0.5, "tint": )" +
                       std::to_string(t) + R"(, "ramp": {"stops": [{"pos": 0, "color": [1, 0.5, 0.25]}]}}]})");
        const FrameUniforms frame = resolveFrame(style, {});
        EXPECT_EQ(frame.needsAlbedo, t != 0.0);
        // The ramp colour as the linear blend space holds it (decoded), the albedo as it is.
        const float K[3] = {1.0f, srgbToLinear(0.5f), srgbToLinear(0.25f)}, a[3] = {0.2f, 0.4f, 0.8f};
        for (const bool reference : {false, true}) {
            const cpu::ShadedImage shaded = reference ? cpu::shadeReference(g, frame) : cpu::shade(g, frame);
            for (int c = 0; c < 3; ++c) {  // over black at opacity 1/2: C = K ((1 - t) + t a) / 2
                const float expected = 0.5f * K[c] * static_cast<float>((1 - t) + t * a[c]);
                EXPECT_NEAR(shaded.color.data[static_cast<std::size_t>(c)], expected, 1e-6f)
                    << "t " << t << " channel " << c << (reference ? " reference" : " engine");
            }
        }
    }
}

// A tint driven per pixel (facing) agrees between the engine and the reference, with and
// without edge smoothing.
TEST(Albedo, DrivenTintEngineMatchesReference) {
    const image::GBuffer g = checkerGBuffer();
    const Style style = parseStyle(R"({"primshade_style": 1, "layers": [
        {"light": {"direction": [0.3, 0.5, 0.8], "space": "view"}, "cutoff": 100, "falloff": 50,
         "tint": {"driver": "facing", "keys": [[0.2, 1], [0.9, 0]]},
         "ramp": {"stops": [{"pos": 0, "color": "#ffeedd"}, {"pos": 0.5, "color": "#4060a0"}]}}]})");
    const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(g, 0));
    ASSERT_TRUE(frame.needsAlbedo);
    for (const bool smooth : {false, true}) {
        const cpu::ShadedImage a = cpu::shade(g, frame, aovs(smooth));
        const cpu::ShadedImage b = cpu::shadeReference(g, frame, aovs(smooth));
        double worst = 0;
        for (std::size_t i = 0; i < a.color.data.size(); ++i) {
            worst = std::max(worst, static_cast<double>(std::abs(a.color.data[i] - b.color.data[i])));
        }
        EXPECT_LT(worst, 1e-4) << "smooth " << smooth;  // a continuous profile and ramp
    }
}

bool sameBits(const image::ImageF& a, const image::ImageF& b) {
    return a.data.size() == b.data.size() &&
           std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

// Without base "material" and tints, an albedo in the G-buffer changes no bit; a tint of 0
// written out is no tint.
TEST(Albedo, StylesWithoutTheKeysIgnoreTheAlbedoBitForBit) {
    const image::GBuffer withAlbedo = checkerGBuffer();
    const image::GBuffer plain = cpu::analyticGBuffer(kW, kH);
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#203040", "layers": [
        {"light": {"direction": [0.3, 0.5, 0.8], "space": "view"}, "cutoff": 80, "falloff": 80,
         "ramp": {"stops": [{"pos": 0, "color": "#ffeedd"}, {"pos": 0.5, "color": "#4060a0"}]}},
        {"blend": "multiply", "tint": 0, "light": {"direction": [0, 0, 1]}, "specularity": 1, "cutoff": 20}]})");
    const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(plain, 0));
    EXPECT_FALSE(frame.needsAlbedo);
    for (const bool smooth : {false, true}) {
        EXPECT_TRUE(
            sameBits(cpu::shade(withAlbedo, frame, aovs(smooth)).color, cpu::shade(plain, frame, aovs(smooth)).color));
        EXPECT_TRUE(sameBits(cpu::shadeReference(withAlbedo, frame, aovs(smooth)).color,
                             cpu::shadeReference(plain, frame, aovs(smooth)).color));
    }
}

// "base": "material" on a G-buffer without albedo starts from a = 1: a white base.
TEST(Albedo, MissingAlbedoIsWhite) {
    const image::GBuffer g = cpu::analyticGBuffer(kW, kH);
    const std::string layers = R"(, "layers": [{"blend": "multiply", "light": {"direction": [0.3, 0.5, 0.8]},
        "tint": 0.5, "ramp": {"stops": [{"pos": 0, "color": "#80c0ff"}]}}]})";
    const FrameUniforms material =
        resolveFrame(parseStyle(R"({"primshade_style": 1, "base": "material")" + layers), cpu::frameContextFor(g, 0));
    const FrameUniforms white =
        resolveFrame(parseStyle(R"({"primshade_style": 1, "base": "#ffffff")" + layers), cpu::frameContextFor(g, 0));
    for (const bool smooth : {false, true}) {
        EXPECT_TRUE(sameBits(cpu::shade(g, material, aovs(smooth)).color, cpu::shade(g, white, aovs(smooth)).color));
        EXPECT_TRUE(sameBits(cpu::shadeReference(g, material, aovs(smooth)).color,
                             cpu::shadeReference(g, white, aovs(smooth)).color));
    }
}

// Two materials (left and right of x = 20, and a third index with no name) with two styles.
TEST(Materials, EachPixelTakesItsMaterialsStyle) {
    image::GBuffer g = checkerGBuffer();
    g.m.resize(g.pixelCount());
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const std::size_t x = i % kW;
        g.m[i] = x < 20 ? 0.0f : x < 40 ? 1.0f : 7.0f;
    }
    g.materials = {"Skin", "Cloth.001"};
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#336699", "background": "#101010",
        "layers": [{"light": {"direction": [0.3, 0.5, 0.8], "space": "view"}, "cutoff": 90, "falloff": 90,
                    "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.5, "color": "#ff0000"}],
                             "interpolation": "constant"}}],
        "materials": {"Cloth*": {"base": "material", "layers": [{"blend": "multiply", "light": {"direction": [0, 1, 0]},
            "cutoff": 120, "falloff": 120, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.4, "color": "#8080ff"}],
            "interpolation": "constant"}}]}}})");
    const FrameContext ctx = cpu::frameContextFor(g, 0);
    const FrameSet set = resolveFrames(style, g.materials, ctx);
    ASSERT_EQ(set.styles.size(), 2u);
    Style cloth = style.materials[0].style;
    cloth.background = style.background;
    const FrameUniforms clothFrame = resolveFrame(cloth, ctx);
    EXPECT_EQ(set.styles[1], clothFrame);
    for (const bool smooth : {false, true}) {
        for (const bool reference : {false, true}) {
            const auto run = [&](const auto& frames) {
                return reference ? cpu::shadeReference(g, frames, aovs(smooth)) : cpu::shade(g, frames, aovs(smooth));
            };
            const cpu::ShadedImage both = run(set);
            const cpu::ShadedImage top = run(set.styles[0]);
            const cpu::ShadedImage clothOnly = run(clothFrame);
            int clothPixels = 0;
            for (std::size_t i = 0; i < g.pixelCount(); ++i) {
                const bool isCloth = image::isCovered(g, i) && g.m[i] == 1.0f;
                clothPixels += isCloth ? 1 : 0;
                const float* want = (isCloth ? clothOnly : top).color.data.data() + 4 * i;
                const float* got = both.color.data.data() + 4 * i;
                for (int c = 0; c < 4; ++c) {
                    ASSERT_EQ(got[c], want[c])  // bit-exact (the same arithmetic), NaN-free
                        << "pixel " << i << " channel " << c << " smooth " << smooth << " reference " << reference;
                }
            }
            EXPECT_GT(clothPixels, 100);
            // AOVs are the top-level style's, everywhere.
            EXPECT_TRUE(sameBits(both.u.at(0), top.u.at(0)));
        }
    }
    // shade into reused buffers gives the same.
    cpu::ShadedImage reused;
    cpu::shade(g, set, aovs(true), reused);
    cpu::shade(g, set, aovs(true), reused);
    EXPECT_TRUE(sameBits(reused.color, cpu::shade(g, set, aovs(true)).color));
}

}  // namespace
}  // namespace primshade
