// SPEC §3b cast shadows in the C++ reference and the SIMD engine, against known answers:
// the style key (read, written, checked), u' = u + strength s (π - u) pixel for pixel from
// a shadow plane, a hard layer going dark where s = 1, a fully lit shadow plane (s = 0)
// equal to the layer without shadows bit for bit, and a casting layer without its plane
// shaded fully lit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"

namespace primshade {
namespace {

constexpr int kW = 40;
constexpr int kH = 30;
constexpr float kPi = std::numbers::pi_v<float>;

// Two layers: a soft diffuse (layer 0, casting with `shadows0`), a hard toon band (layer 1,
// casting with strength 1 when `hard` casts). "" casts nothing.
Style twoLayers(const std::string& shadows0, const std::string& shadows1) {
    const auto light = [](const std::string& shadows, const char* dir) {
        return std::string(R"("light": {"direction": )") + dir + R"(, "space": "view")" +
               (shadows.empty() ? "" : ", \"shadows\": " + shadows) + "}";
    };
    return parseStyle(R"({"primshade_style": 1, "base": "#202020", "background": "#ffffff", "layers": [
        {"name": "soft", )" +
                      light(shadows0, "[0.3, 0.5, 0.8]") +
                      R"(, "cutoff": 120, "falloff": 40, "ramp": {"stops": [{"pos": 0, "color": "#ffd0a0"},
        {"pos": 1, "color": "#4060a0"}]}},
        {"name": "hard", "blend": "add", )" +
                      light(shadows1, "[-0.4, 0.4, 0.8]") + R"(, "cutoff": 60, "falloff": 60,
        "ramp": {"stops": [{"pos": 0, "color": "#606060"}, {"pos": 0.5, "color": "#303030"}],
                 "interpolation": "constant"}}]})");
}

// A shadow plane: s = 1 left of x = 14, a ramp 0..1 over x in [14, 26), 0 beyond; NaN
// where the pixel is not covered (renderers may leave anything there).
std::vector<float> shadowPlane(const image::GBuffer& g) {
    std::vector<float> s(g.pixelCount());
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto x = static_cast<float>(i % kW);
        s[i] = x < 14 ? 1.0f : x < 26 ? (26.0f - x) / 12.0f : 0.0f;
        if (!image::isCovered(g, i)) {
            s[i] = std::nanf("");
        }
    }
    return s;
}

cpu::ShadeOptions options(bool smooth, bool aovs = true) {
    cpu::ShadeOptions o;
    o.aovs = aovs;
    o.smooth = smooth;
    return o;
}

void expectBitEqual(const image::ImageF& a, const image::ImageF& b, const char* what) {
    ASSERT_EQ(a.data.size(), b.data.size()) << what;
    EXPECT_EQ(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)), 0) << what;
}

TEST(Shadows, StyleKeyReadWriteAndDomain) {
    const Style style = twoLayers(R"({"softness": 3.5, "strength": 0.75})", "{}");
    ASSERT_TRUE(style.layers[0].light.shadows.has_value());
    EXPECT_EQ(style.layers[0].light.shadows->softness, 3.5);
    EXPECT_EQ(style.layers[0].light.shadows->strength, 0.75);
    ASSERT_TRUE(style.layers[1].light.shadows.has_value());  // {}: the defaults
    EXPECT_EQ(*style.layers[1].light.shadows, LightShadows{});
    EXPECT_EQ(parseStyle(serializeStyle(style)), style);
    EXPECT_FALSE(twoLayers("", "").layers[0].light.shadows.has_value());
    EXPECT_EQ(serializeStyle(twoLayers("", "")).find("shadows"), std::string::npos);

    for (const auto& [bad, message] :
         {std::pair{R"({"softness": 46})", "layers[0].light.shadows.softness: 46 is outside [0, 45]"},
          std::pair{R"({"strength": -0.1})", "layers[0].light.shadows.strength: -0.1 is outside [0, 1]"},
          std::pair{R"({"softnes": 1})", "unknown key \"softnes\" (did you mean \"softness\"?)"},
          std::pair{R"(true)", "layers[0].light.shadows: expected an object"}}) {
        try {
            (void)twoLayers(bad, "");
            ADD_FAILURE() << bad << " parsed";
        } catch (const StyleError& e) {
            EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
        }
    }
}

TEST(Shadows, FrameSlotsFollowTheCastingLayers) {
    const FrameUniforms frame = resolveFrame(twoLayers("", R"({"softness": 2, "strength": 0.5})"), {});
    EXPECT_EQ(frame.layers[0].shadowSlot, -1);
    EXPECT_EQ(frame.layers[0].shadowStrength, 0.0f);
    EXPECT_EQ(frame.layers[1].shadowSlot, 0);
    EXPECT_EQ(frame.layers[1].shadowStrength, 0.5f);
    EXPECT_FLOAT_EQ(frame.layers[1].shadowSoftness, static_cast<float>(2 * std::numbers::pi / 180));
    EXPECT_EQ(frame.shadowLayers(), std::vector<std::size_t>{1});
}

// u' = u + strength s (π - u) at every covered pixel, in both engines, with and without
// SPEC §4b smoothing; the hard layer is dark (I = 0) wherever s = 1 and strength 1.
TEST(Shadows, AngleMovesTowardPiByTheShadowAmount) {
    image::GBuffer g = cpu::analyticGBuffer(kW, kH);
    const FrameUniforms lit = resolveFrame(twoLayers("", ""), {});
    const FrameUniforms cast = resolveFrame(twoLayers(R"({"strength": 0.6})", R"({"softness": 0, "strength": 1})"), {});
    const cpu::ShadedImage base = cpu::shadeReference(g, lit, options(false));
    g.shadows[0] = shadowPlane(g);
    g.shadows[1] = shadowPlane(g);
    const float strength[2] = {0.6f, 1.0f};
    int dark = 0;
    for (const bool smooth : {false, true}) {
        const cpu::ShadedImage ref = cpu::shadeReference(g, cast, options(smooth));
        const cpu::ShadedImage eng = cpu::shade(g, cast, options(smooth));
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            const float s = image::isCovered(g, i) ? g.shadows[0][i] : 0.0f;
            for (std::size_t l = 0; l < 2; ++l) {
                const float u = base.u[l].data[i];
                const float expected = u + strength[l] * s * (kPi - u);
                ASSERT_NEAR(ref.u[l].data[i], expected, 1e-6f) << "reference pixel " << i << " layer " << l;
                ASSERT_NEAR(eng.u[l].data[i], expected, 2e-6f) << "engine pixel " << i << " layer " << l;
            }
            if (image::isCovered(g, i) && s == 1.0f) {
                EXPECT_EQ(ref.intensity[1].data[i], 0.0f) << i;
                EXPECT_EQ(eng.intensity[1].data[i], 0.0f) << i;
                dark += base.intensity[1].data[i] > 0.0f ? 1 : 0;
            }
        }
        for (std::size_t k = 0; k < ref.color.data.size(); ++k) {
            ASSERT_NEAR(ref.color.data[k], eng.color.data[k], 2e-5f) << "colour value " << k;
        }
    }
    EXPECT_GT(dark, 20) << "the shadow should darken lit pixels of the hard band";
}

// A shadow plane of zeros (a fully lit scene) and a casting layer without its plane both
// give the pixels of the style without shadows, bit for bit, in both engines.
TEST(Shadows, FullyLitEqualsNoShadowsBitForBit) {
    image::GBuffer g = cpu::analyticGBuffer(kW, kH);
    const FrameUniforms lit = resolveFrame(twoLayers("", ""), {});
    const FrameUniforms cast = resolveFrame(twoLayers(R"({"softness": 5, "strength": 1})", R"({"strength": 0.3})"), {});
    for (const bool smooth : {false, true}) {
        const cpu::ShadedImage want = cpu::shade(g, lit, options(smooth));
        const cpu::ShadedImage wantRef = cpu::shadeReference(g, lit, options(smooth));
        expectBitEqual(cpu::shade(g, cast, options(smooth)).color, want.color, "no planes: engine");
        expectBitEqual(cpu::shadeReference(g, cast, options(smooth)).color, wantRef.color, "no planes: reference");
        image::GBuffer zeros = g;
        zeros.shadows[0].assign(g.pixelCount(), 0.0f);
        zeros.shadows[1].assign(g.pixelCount(), 0.0f);
        const cpu::ShadedImage eng = cpu::shade(zeros, cast, options(smooth));
        expectBitEqual(eng.color, want.color, "zeros: engine");
        expectBitEqual(eng.u[0], want.u[0], "zeros: engine u");
        expectBitEqual(cpu::shadeReference(zeros, cast, options(smooth)).color, wantRef.color, "zeros: reference");
        // Planes present, but the style casts none: ignored.
        expectBitEqual(cpu::shade(zeros, lit, options(smooth)).color, want.color, "planes, no casting");
    }
}

// shading::shadeLayer (the single-point reference the editor's inspector uses) agrees.
TEST(Shadows, SinglePointReference) {
    using namespace shading;
    const FrameUniforms cast = resolveFrame(twoLayers(R"({"strength": 0.5})", ""), {});
    Surface s = makeSurface({0.2f, 0.3f, 0.9f}, {0, 0, 1}, {}, 0);
    const LayerSample lit = shadeLayer(cast, cast.layers[0], s);
    const float amount[1] = {0.8f};
    s.shadow = amount;
    const LayerSample dark = shadeLayer(cast, cast.layers[0], s);
    EXPECT_FLOAT_EQ(dark.u, lit.u + 0.5f * 0.8f * (kPi - lit.u));
    EXPECT_LT(dark.intensity, lit.intensity);
}

}  // namespace
}  // namespace primshade
