// The file encodings of SPEC §4 ("Files") against known values of the sRGB transfer
// functions of IEC 61966-2-1, in every combination of blend space (srgb, linear) and
// background (opaque, transparent) and for each file kind (PNG display values, EXR RGBA
// and PFM RGB linear light). The expected values are a table, not the implementation:
//   encode(x) = 12.92 x (x <= 0.0031308), 1.055 x^(1/2.4) - 0.055 otherwise
//   decode(x) = x / 12.92 (x <= 0.04045), ((x + 0.055) / 1.055)^2.4 otherwise
// evaluated in double precision outside primshade (Python 3, `1.055*x**(1/2.4)-0.055`),
// 1.25 included (SPEC §4: above 1 by the same formula). Kills, e.g., an encode exponent of
// 1/2.2 in the SIMD engine (0.5 encodes to 0.7297 instead of 0.7354), a decode slope of 12
// or a missing premultiplication.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"

namespace primshade {
namespace {

struct Known {
    double x, encoded, decoded;
};

// x, encode(x), decode(x) (IEC 61966-2-1, double precision).
constexpr std::array<Known, 9> kKnown{{
    {0.0, 0.0, 0.0},
    {0.002, 0.02584, 0.00015479876160990713},
    {0.0031308, 0.040449936, 0.00024232198142414861},
    {0.01, 0.09985282273412832, 0.0007739938080495357},
    {0.18, 0.46135612950044164, 0.027211780951381357},
    {0.5, 0.7353569830524495, 0.21404114048223255},
    {0.9, 0.9546871718858662, 0.7874122893956174},
    {1.0, 1.0, 1.0},
    {1.25, 1.1027948987207226, 1.6659398809545145},
}};
constexpr std::array<double, 9> kAlpha{1.0, 0.5, 0.25, 0.75, 1.0, 0.1, 1.0, 0.6, 0.9};

// Channel c of pixel i takes value index (i + 3c) mod 9, so every value meets every channel.
std::size_t valueIndex(std::size_t i, std::size_t c) { return (i + 3 * c) % kKnown.size(); }

FrameUniforms frameFor(const std::string& blendSpace, bool transparent) {
    const std::string json = R"({"primshade_style": 1, "blend_space": ")" + blendSpace + R"(", "background": )" +
                             (transparent ? R"("transparent")" : R"("#808080")") + R"(, "layers": []})";
    return resolveFrame(parseStyle(json), {});
}

// A shaded image as the engine leaves it (SPEC §4, blend space): straight colour with alpha
// = coverage over a transparent background, alpha 1 over an opaque one.
cpu::ShadedImage shadedImage(bool transparent) {
    cpu::ShadedImage s;
    s.color = image::ImageF(static_cast<int>(kKnown.size()), 1, 4);
    for (std::size_t i = 0; i < kKnown.size(); ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            s.color.data[4 * i + c] = static_cast<float>(kKnown[valueIndex(i, c)].x);
        }
        s.color.data[4 * i + 3] = transparent ? static_cast<float>(kAlpha[i]) : 1.0f;
    }
    return s;
}

// Float against the double value: a few float ulps relative.
void expectNear(float actual, double expected, const std::string& what) {
    EXPECT_NEAR(actual, expected, 2e-6 + 2e-6 * std::abs(expected)) << what;
}

enum class Want { Encoded, Decoded, Same };

double want(const Known& k, Want w) {
    switch (w) {
        case Want::Encoded: return k.encoded;
        case Want::Decoded: return k.decoded;
        case Want::Same: return k.x;
    }
    return 0;
}

// Checks `image` (channels 3 or 4): rgb = want(value) (times alpha when premultiplied),
// alpha channel = the pixel's alpha (1 when opaque).
void expectEncoded(const image::ImageF& image, int channels, Want w, bool transparent, bool premultiplied,
                   const std::string& name) {
    ASSERT_EQ(image.channels, channels) << name;
    ASSERT_EQ(image.width, static_cast<int>(kKnown.size())) << name;
    const auto ch = static_cast<std::size_t>(channels);
    for (std::size_t i = 0; i < kKnown.size(); ++i) {
        const double alpha = transparent ? kAlpha[i] : 1.0;
        for (std::size_t c = 0; c < 3; ++c) {
            const Known& k = kKnown[valueIndex(i, c)];
            const double expected = want(k, w) * (premultiplied ? alpha : 1.0);
            expectNear(
                image.data[ch * i + c], expected,
                name + " pixel " + std::to_string(i) + " channel " + std::to_string(c) + " x " + std::to_string(k.x));
        }
        if (channels == 4) {
            expectNear(image.data[ch * i + 3], alpha, name + " alpha of pixel " + std::to_string(i));
        }
    }
}

TEST(Encode, TheKnownValuesAreTheIecCurves) {
    // The table itself, against the curve's defining points: the linear segment meets the
    // power segment at 0.0031308 / 0.04045 (12.92 x), and 1 maps to 1.
    for (const Known& k : kKnown) {
        if (k.x <= 0.0031308) {
            EXPECT_NEAR(k.encoded, 12.92 * k.x, 1e-12);
        }
        if (k.x <= 0.04045) {
            EXPECT_NEAR(k.decoded, k.x / 12.92, 1e-12);
        }
    }
    EXPECT_EQ(kKnown[7].encoded, 1.0);
    EXPECT_EQ(kKnown[7].decoded, 1.0);
}

TEST(Encode, SrgbBlendSpaceOpaque) {
    const FrameUniforms frame = frameFor("srgb", false);
    const cpu::ShadedImage s = shadedImage(false);
    expectEncoded(cpu::encodeDisplay(s, frame), 3, Want::Same, false, false, "PNG (display)");
    expectEncoded(cpu::encodeLinear(s, frame, 4), 4, Want::Decoded, false, false, "EXR (linear RGBA)");
    expectEncoded(cpu::encodeLinear(s, frame, 3), 3, Want::Decoded, false, false, "PFM (linear RGB)");
}

TEST(Encode, LinearBlendSpaceOpaque) {
    const FrameUniforms frame = frameFor("linear", false);
    const cpu::ShadedImage s = shadedImage(false);
    expectEncoded(cpu::encodeDisplay(s, frame), 3, Want::Encoded, false, false, "PNG (display)");
    expectEncoded(cpu::encodeLinear(s, frame, 4), 4, Want::Same, false, false, "EXR (linear RGBA)");
    expectEncoded(cpu::encodeLinear(s, frame, 3), 3, Want::Same, false, false, "PFM (linear RGB)");
}

TEST(Encode, SrgbBlendSpaceTransparentIsStraightForPngPremultipliedForExrAndPfm) {
    const FrameUniforms frame = frameFor("srgb", true);
    const cpu::ShadedImage s = shadedImage(true);
    expectEncoded(cpu::encodeDisplay(s, frame), 4, Want::Same, true, false, "PNG (display, straight alpha)");
    expectEncoded(cpu::encodeLinear(s, frame, 4), 4, Want::Decoded, true, true, "EXR (linear, premultiplied)");
    expectEncoded(cpu::encodeLinear(s, frame, 3), 3, Want::Decoded, true, true, "PFM (linear, premultiplied)");
}

TEST(Encode, LinearBlendSpaceTransparentIsStraightForPngPremultipliedForExrAndPfm) {
    const FrameUniforms frame = frameFor("linear", true);
    const cpu::ShadedImage s = shadedImage(true);
    expectEncoded(cpu::encodeDisplay(s, frame), 4, Want::Encoded, true, false, "PNG (display, straight alpha)");
    expectEncoded(cpu::encodeLinear(s, frame, 4), 4, Want::Same, true, true, "EXR (linear, premultiplied)");
    expectEncoded(cpu::encodeLinear(s, frame, 3), 3, Want::Same, true, true, "PFM (linear, premultiplied)");
}

TEST(Encode, LongRowsTakeTheVectorPathEverywhere) {
    // 9 values repeated over 1000 pixels: every SIMD lane and the partial last vector.
    const FrameUniforms frame = frameFor("linear", false);
    cpu::ShadedImage s;
    s.color = image::ImageF(1000, 1, 4);
    for (std::size_t i = 0; i < 1000; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            s.color.data[4 * i + c] = static_cast<float>(kKnown[valueIndex(i, c)].x);
        }
        s.color.data[4 * i + 3] = 1.0f;
    }
    const image::ImageF png = cpu::encodeDisplay(s, frame);
    for (std::size_t i = 0; i < 1000; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            expectNear(png.data[3 * i + c], kKnown[valueIndex(i, c)].encoded, "pixel " + std::to_string(i));
        }
    }
}

}  // namespace
}  // namespace primshade
