// SPEC §4b edge smoothing on the hand-built G-buffer of tests/support/smoothing_known_answer.hpp
// (every expected value worked out by hand there), through the engine and the reference.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "primshade/cpu/shade.hpp"
#include "tests/support/smoothing_known_answer.hpp"

namespace primshade {
namespace {

using namespace test::smoothing;  // NOLINT(google-build-using-namespace): the shared case's names

void expectColors(const cpu::ShadedImage& shaded, const std::array<double, kW * kH>& expected,
                  const std::string& name) {
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const std::string where = name + " pixel (" + std::to_string(i % kW) + ", " + std::to_string(i / kW) + ")";
        for (std::size_t c = 0; c < 3; ++c) {
            EXPECT_NEAR(shaded.color.data[4 * i + c], expected[i], 2e-5) << where;
        }
        EXPECT_EQ(shaded.color.data[4 * i + 3], 1.0f) << where;
    }
}

TEST(SmoothingKnownAnswer, HandBuiltGBufferHasTheWorkedU) {
    // The premise: u is θ (exact AOVs), π where not shaded.
    const image::GBuffer g = handBuiltGBuffer();
    cpu::ShadeOptions options;
    options.aovs = true;
    const auto shaded = cpu::shade(g, frameFor(kHardStep), options);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const double expected = kTheta[i] == kUncovered ? std::numbers::pi : kTheta[i] * std::numbers::pi / 180.0;
        EXPECT_NEAR(shaded.u[0].data[i], expected, 1e-6) << "pixel " << i;
    }
}

TEST(SmoothingKnownAnswer, HardStepEngineAndReference) {
    const image::GBuffer g = handBuiltGBuffer();
    const FrameUniforms frame = frameFor(kHardStep);
    cpu::ShadeOptions options;
    options.smooth = true;
    expectColors(cpu::shade(g, frame, options), kHardStepExpected, "engine");
    expectColors(cpu::shadeReference(g, frame, options), kHardStepExpected, "reference");
}

TEST(SmoothingKnownAnswer, ConstantRampJumpEngineAndReference) {
    const image::GBuffer g = handBuiltGBuffer();
    const FrameUniforms frame = frameFor(kRampJump);
    cpu::ShadeOptions options;
    options.smooth = true;
    expectColors(cpu::shade(g, frame, options), kRampJumpExpected, "engine");
    expectColors(cpu::shadeReference(g, frame, options), kRampJumpExpected, "reference");
}

TEST(SmoothingKnownAnswer, WithoutSmoothingTheStepIsExact) {
    const image::GBuffer g = handBuiltGBuffer();
    const FrameUniforms frame = frameFor(kHardStep);
    std::array<double, kW * kH> exact{};
    for (std::size_t i = 0; i < exact.size(); ++i) {
        exact[i] = kTheta[i] != kUncovered && kTheta[i] < 30 ? 1.0 : 0.0;
    }
    expectColors(cpu::shade(g, frame, {}), exact, "engine");
    expectColors(cpu::shadeReference(g, frame, {}), exact, "reference");
}

}  // namespace
}  // namespace primshade
