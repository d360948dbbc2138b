// Known-answer tests of the C++ reference (shading.hpp) against SPEC §2 and §4.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <set>

#include "primshade/core/error.hpp"

#include "primshade/core/anchor.hpp"
#include "primshade/core/camera.hpp"

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"

namespace primshade {
namespace {

using shading::Vec3f;

constexpr double kPi = std::numbers::pi;

Layer viewLayer(Vec3d dir) {
    Layer L;
    L.light.direction = dir;
    L.light.space = LightSpace::View;
    return L;
}

FrameUniforms frameOf(const std::vector<Layer>& layers, BlendSpace space = BlendSpace::Srgb) {
    Style s;
    s.blendSpace = space;
    s.layers = layers;
    return resolveFrame(s, FrameContext{});
}

Vec3f randomUnit(std::mt19937& rng) {
    std::normal_distribution<float> g;
    return shading::normalize(Vec3f{g(rng), g(rng), g(rng)});
}

// I for normal n and the layer's light, α = 0 (u depends on n.l only).
float diffuseI(const FrameUniforms& F, Vec3f n) {
    const auto s = shading::makeSurface(n, {0, 0, 1}, {}, 0);
    return shading::shadeLayer(F, F.layers[0], s).intensity;
}

TEST(Intensity, LambertSpecialCase) {
    Layer L = viewLayer({0.3, 0.5, 0.8});
    L.cutoff = 90;
    L.falloff = 60;
    const auto F = frameOf({L});
    const Vec3f l{F.layers[0].light[0], F.layers[0].light[1], F.layers[0].light[2]};
    std::mt19937 rng(1);
    for (int i = 0; i < 2000; ++i) {
        const Vec3f n = randomUnit(rng);
        EXPECT_NEAR(diffuseI(F, n), std::max(shading::dot(n, l), 0.0f), 2e-5f);
    }
}

TEST(Intensity, WrappedDiffuseSpecialCase) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = 180;
    L.falloff = 90;
    const auto F = frameOf({L});
    std::mt19937 rng(2);
    for (int i = 0; i < 2000; ++i) {
        const Vec3f n = randomUnit(rng);
        EXPECT_NEAR(diffuseI(F, n), (1 + n.z) / 2, 2e-5f);
    }
}

TEST(Intensity, ValveHalfLambertSpecialCase) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = 180;
    L.falloff = std::acos(std::sqrt(2.0) - 1) * 180 / kPi;  // 65.53°
    const auto F = frameOf({L});
    std::mt19937 rng(3);
    for (int i = 0; i < 2000; ++i) {
        const Vec3f n = randomUnit(rng);
        const float h = (1 + n.z) / 2;
        EXPECT_NEAR(diffuseI(F, n), h * h, 2e-5f);
    }
}

// I at an exact angle u from the centre, through the whole evaluation.
float intensityAt(const FrameUniforms& F, double uRad) {
    const Vec3f n{static_cast<float>(std::sin(uRad)), 0, static_cast<float>(std::cos(uRad))};
    return diffuseI(F, n);
}

TEST(Intensity, ProfileAnchors) {
    for (double c : {0.5, 1.0, 5.0, 30.0, 90.0, 135.0, 180.0}) {
        for (double frac : {0.03, 0.2, 0.5, 0.9, 0.999}) {
            Layer L = viewLayer({0, 0, 1});
            L.cutoff = c;
            L.falloff = c * frac;
            const auto F = frameOf({L});
            const auto& U = F.layers[0];
            SCOPED_TRACE(::testing::Message() << "c=" << c << " f=" << c * frac);
            EXPECT_FLOAT_EQ(shading::intensity(U, 0.0f), 1.0f);
            EXPECT_NEAR(shading::intensity(U, static_cast<float>(c * frac * kPi / 180)), 0.5f, 2e-3f);
            EXPECT_EQ(shading::intensity(U, static_cast<float>(c * kPi / 180)), 0.0f);
            EXPECT_EQ(shading::intensity(U, static_cast<float>(std::min(c * 1.01, 180.0) * kPi / 180)), 0.0f);
        }
    }
}

TEST(Intensity, SmallCutoffsStayAccurateInFloat) {
    // The naive (cos u - cos c) / (1 - cos c) loses every digit here in float.
    for (double c : {0.05, 0.2, 1.0}) {
        Layer L = viewLayer({0, 0, 1});
        L.cutoff = c;
        L.falloff = c / 3;
        const auto F = frameOf({L});
        const auto& U = F.layers[0];
        SCOPED_TRACE(c);
        EXPECT_NEAR(shading::intensity(U, static_cast<float>(c / 3 * kPi / 180)), 0.5f, 1e-3f);
        // Against the double-precision profile at a few points.
        for (double frac : {0.1, 0.5, 0.8}) {
            const double u = frac * c * kPi / 180;
            const double cr = c * kPi / 180;
            const double fr = c / 3 * kPi / 180;
            const double q = (std::cos(u) - std::cos(cr)) / (1 - std::cos(cr));
            const double qf = (std::cos(fr) - std::cos(cr)) / (1 - std::cos(cr));
            const double expected = std::pow(q, std::log(0.5) / std::log(qf));
            EXPECT_NEAR(shading::intensity(U, static_cast<float>(u)), expected, 1e-4);
        }
    }
}

TEST(Intensity, TheSmallestCutoffIsAHardStep) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = 0.01;  // f_eff = max(f, 0.01°) >= c
    L.falloff = 0.001;
    EXPECT_EQ(frameOf({L}).layers[0].gamma, 0.0f);
}

TEST(Intensity, FalloffZeroUsesTheMinimum) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = 10;
    L.falloff = 0;
    const auto F = frameOf({L});
    EXPECT_NEAR(shading::intensity(F.layers[0], static_cast<float>(0.01 * kPi / 180)), 0.5f, 2e-3f);
}

TEST(Intensity, FalloffAtOrBeyondCutoffIsAHardStep) {
    for (double f : {40.0, 50.0, 180.0}) {
        Layer L = viewLayer({0, 0, 1});
        L.cutoff = 40;
        L.falloff = f;
        const auto F = frameOf({L});
        EXPECT_EQ(F.layers[0].gamma, 0.0f);
        for (double u = 0; u < 39.99; u += 0.5) {
            EXPECT_EQ(intensityAt(F, u * kPi / 180), 1.0f) << u;
        }
        EXPECT_EQ(shading::intensity(F.layers[0], static_cast<float>(40 * kPi / 180)), 0.0f);
        EXPECT_EQ(intensityAt(F, 41 * kPi / 180), 0.0f);
    }
}

TEST(Primitive, ExtentMakesAPlateauAndNegativeExtentNeverReachesFull) {
    Layer L = viewLayer({0, 0, 1});
    L.extent = 20;
    const auto F = frameOf({L});
    EXPECT_EQ(intensityAt(F, 15 * kPi / 180), 1.0f);
    EXPECT_LT(intensityAt(F, 25 * kPi / 180), 1.0f);
    L.extent = -20;
    const auto G = frameOf({L});
    EXPECT_LT(intensityAt(G, 0), 1.0f);
}

TEST(Primitive, EnhancementGrowsConvexAndShrinksConcave) {
    Layer L = viewLayer({0, 0, 1});
    L.enhancement = 30;
    L.transition = 5;
    const auto F = frameOf({L});
    const float uRad = static_cast<float>(60 * kPi / 180);
    const Vec3f n{std::sin(uRad), 0, std::cos(uRad)};
    const auto at = [&](float kappa) {
        return shading::shadeLayer(F, F.layers[0], shading::makeSurface(n, {0, 0, 1}, {}, kappa)).u;
    };
    EXPECT_NEAR(at(0), uRad, 1e-5);
    EXPECT_NEAR(at(1), uRad - 30 * std::tanh(5.0) * kPi / 180, 1e-4);
    EXPECT_NEAR(at(-1), uRad + 30 * std::tanh(5.0) * kPi / 180, 1e-4);
}

TEST(Primitive, SpecularityOnePeaksOnTheMirrorDirection) {
    std::mt19937 rng(5);
    for (int i = 0; i < 200; ++i) {
        Vec3f n = randomUnit(rng);
        Vec3f v = randomUnit(rng);
        if (shading::dot(n, v) < 0.2f) {
            continue;
        }
        const Vec3f mirror = shading::reflect(-v, n);
        Layer L = viewLayer({mirror.x, mirror.y, mirror.z});
        L.specularity = 1;
        L.cutoff = 20;
        L.falloff = 10;
        const auto F = frameOf({L});
        const auto s = shading::makeSurface(n, v, {}, 0);
        const auto sample = shading::shadeLayer(F, F.layers[0], s);
        EXPECT_LT(sample.u, 2e-3f);
        EXPECT_GT(sample.intensity, 0.999f);
    }
}

TEST(Primitive, ZeroAnisotropyLeavesTheHalfVectorUnchanged) {
    // λ = 0: v' = reflect(-l, h) = v, so d is the plain mirror direction of v.
    std::mt19937 rng(6);
    for (int i = 0; i < 200; ++i) {
        const Vec3f n = randomUnit(rng);
        const Vec3f v = randomUnit(rng);
        const Vec3f l = randomUnit(rng);
        Layer L = viewLayer({l.x, l.y, l.z});
        L.specularity = 1;
        const auto F = frameOf({L});
        const auto s = shading::makeSurface(n, v, randomUnit(rng), 0);
        const Vec3f d = shading::centreDirection(F.layers[0], s, l);
        const Vec3f expected = shading::normalize(shading::reflect(-v, n));
        EXPECT_NEAR(d.x, expected.x, 1e-5f);
        EXPECT_NEAR(d.y, expected.y, 1e-5f);
        EXPECT_NEAR(d.z, expected.z, 1e-5f);
        // and the full anisotropic formula with λ = 0 agrees (h' = h).
        const Vec3f h = shading::normalize(l + v);
        const Vec3f hp =
            shading::normalize(shading::dot(h, s.t) * s.t + shading::dot(h, s.b) * s.b + shading::dot(h, s.n) * s.n);
        EXPECT_NEAR(shading::dot(h, hp), 1.0f, 1e-5f);
    }
}

// I of a mirror-centred highlight when the light turns by `deg` toward `axis`.
float highlightAfterTurn(float anisotropy, Vec3f axis, float deg, float specularity = 1) {
    const Vec3f n{0, 0, 1};
    const Vec3f v{0, 0, 1};
    const float a = deg * static_cast<float>(kPi / 180);
    const Vec3f l = shading::normalize(std::cos(a) * n + std::sin(a) * axis);
    Layer L = viewLayer({l.x, l.y, l.z});
    L.specularity = specularity;
    L.anisotropy = anisotropy;
    L.cutoff = 40;
    L.falloff = 20;
    const auto F = frameOf({L});
    const auto s = shading::makeSurface(n, v, {1, 0, 0}, 0);  // t = +X, b = n x t = +Y
    return shading::shadeLayer(F, F.layers[0], s).intensity;
}

TEST(Primitive, PositiveAnisotropyElongatesAlongB) {
    const Vec3f t{1, 0, 0}, b{0, 1, 0};
    EXPECT_GT(highlightAfterTurn(0.6f, b, 8), highlightAfterTurn(0.6f, t, 8) + 0.05f);
    // isotropic: the same both ways
    EXPECT_NEAR(highlightAfterTurn(0.0f, b, 8), highlightAfterTurn(0.0f, t, 8), 1e-5f);
}

TEST(Primitive, NegativeAnisotropyElongatesAlongT) {
    const Vec3f t{1, 0, 0}, b{0, 1, 0};
    EXPECT_GT(highlightAfterTurn(-0.6f, t, 8), highlightAfterTurn(-0.6f, b, 8) + 0.05f);
}

TEST(Primitive, AnisotropyLeavesDiffusePrimitivesUntouched) {
    const Vec3f t{1, 0, 0}, b{0, 1, 0};
    for (float anisotropy : {-0.9f, -0.3f, 0.4f, 0.9f}) {
        EXPECT_EQ(highlightAfterTurn(anisotropy, b, 30, 0), highlightAfterTurn(0, b, 30, 0));
        EXPECT_EQ(highlightAfterTurn(anisotropy, t, 30, 0), highlightAfterTurn(0, t, 30, 0));
    }
}

TEST(Tangent, FallbackWhenMissingOrParallel) {
    const Vec3f n = shading::normalize(Vec3f{0.2f, 0.3f, 0.9f});
    for (const Vec3f t : {Vec3f{}, n, 5.0f * n}) {
        const Vec3f r = shading::orthonormalTangent(n, t);
        EXPECT_NEAR(shading::length(r), 1.0f, 1e-6f);
        EXPECT_NEAR(shading::dot(r, n), 0.0f, 1e-6f);
        EXPECT_GT(r.y, 0.9f);  // from +Y
    }
    const Vec3f up{0, 1, 0};
    const Vec3f r = shading::orthonormalTangent(up, {});
    EXPECT_NEAR(r.x, 1.0f, 1e-6f);  // from +X where |n_y| > 0.9999
    const Vec3f any = shading::orthonormalTangent(n, Vec3f{3, 0, 0});
    EXPECT_NEAR(shading::dot(any, n), 0.0f, 1e-6f);
    EXPECT_NEAR(shading::length(any), 1.0f, 1e-6f);
}

TEST(Blend, EveryModeOnKnownValues) {
    using shading::blendChannel;
    const float C = 0.6f, K = 0.2f, a = 0.5f;
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Over, C, K, a), 0.4f);
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Add, C, K, a), 0.7f);
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Multiply, C, K, a), 0.6f * (0.5f + 0.1f));
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Screen, C, K, a), 0.6f + 0.5f * (0.2f - 0.12f));
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Lighten, C, K, a), 0.6f);
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Darken, C, K, a), 0.6f + 0.5f * (0.2f - 0.6f));
    // a = 0 leaves C; a = 1 gives the pure operation
    for (auto m : {BlendMode::Over, BlendMode::Add, BlendMode::Multiply, BlendMode::Screen, BlendMode::Lighten,
                   BlendMode::Darken}) {
        EXPECT_FLOAT_EQ(blendChannel(m, C, K, 0), C);
    }
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Over, C, K, 1), K);
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Multiply, C, K, 1), C * K);
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Screen, C, K, 1), 1 - (1 - C) * (1 - K));
    // no clamping between layers
    EXPECT_FLOAT_EQ(blendChannel(BlendMode::Add, 0.9f, 0.9f, 1), 1.8f);
}

TEST(Composite, LayersStackBottomFirstOverBackground) {
    Layer a = viewLayer({0, 0, 1});
    a.cutoff = 180;
    a.falloff = 180;  // I = 1 everywhere but the exact back
    std::get<Ramp>(a.ramp).stops = {{0, Color{1, 0, 0}, 1}};
    Layer b = a;
    b.blend = BlendMode::Add;
    b.opacity = 0.5;
    std::get<Ramp>(b.ramp).stops = {{0, Color{0, 0.4, 0}, 1}};
    Style s;
    s.base = Color{0, 0, 1};
    s.background.color = Color{1, 1, 1};
    s.layers = {a, b};
    const auto F = resolveFrame(s, {});
    const auto surf = shading::makeSurface({0, 0, 1}, {0, 0, 1}, {}, 0);
    const auto C = shading::compositeLayers(F, surf);
    EXPECT_FLOAT_EQ(C.r, 1.0f);
    EXPECT_FLOAT_EQ(C.g, 0.2f);
    EXPECT_FLOAT_EQ(C.b, 0.0f);
    const auto out = shading::overBackground(F, C, 0.25f);
    EXPECT_FLOAT_EQ(out.r, 1.0f);
    EXPECT_FLOAT_EQ(out.g, 0.75f + 0.05f);
    EXPECT_FLOAT_EQ(out.b, 0.75f);
    EXPECT_FLOAT_EQ(out.a, 1.0f);
}

TEST(Srgb, TransferFunctionKnownValues) {
    EXPECT_DOUBLE_EQ(srgbToLinear(0.0), 0.0);
    EXPECT_DOUBLE_EQ(srgbToLinear(1.0), 1.0);
    EXPECT_NEAR(srgbToLinear(0.5), 0.214041, 1e-6);
    EXPECT_NEAR(srgbToLinear(0.04045), 0.0031308, 1e-7);
    EXPECT_NEAR(linearToSrgb(0.0031308), 0.04045, 1e-6);
    EXPECT_NEAR(linearToSrgb(0.214041), 0.5, 1e-6);
    EXPECT_NEAR(linearToSrgb(2.0), 1.055 * std::pow(2.0, 1 / 2.4) - 0.055, 1e-12);  // above 1: same formula
    for (double x = 0; x <= 1.5; x += 0.01) {
        EXPECT_NEAR(linearToSrgb(srgbToLinear(x)), x, 1e-12);
        const float xf = static_cast<float>(x);
        EXPECT_NEAR(linearToSrgb(srgbToLinear(xf)), xf, 2e-6f);
    }
}

// A layer whose ramp is sampled at p = u / c for a normal at angle u from the light.
struct RampProbe {
    FrameUniforms frame;
    shading::Rgba at(float p) const { return shading::rampColor(frame, frame.layers[0], p); }
};

RampProbe rampProbe(Ramp ramp, BlendSpace space = BlendSpace::Srgb) {
    Layer L = viewLayer({0, 0, 1});
    L.ramp = std::move(ramp);
    return {frameOf({L}, space)};
}

TEST(Ramp, ConstantRampWithNStopsGivesNColours) {
    Ramp r;
    r.interpolation = Interpolation::Constant;
    r.stops = {
        {0, Color{1, 0, 0}, 1}, {0.25, Color{0, 1, 0}, 1}, {0.5, Color{0, 0, 1}, 1}, {0.75, Color{1, 1, 0}, 0.5}};
    const auto probe = rampProbe(r);
    std::set<std::array<float, 4>> colours;
    for (int i = 0; i <= 1000; ++i) {
        const auto c = probe.at(static_cast<float>(i) / 1000);
        colours.insert({c.r, c.g, c.b, c.a});
    }
    EXPECT_EQ(colours.size(), 4u);
    EXPECT_EQ(probe.at(0.2f).g, 0.0f);
    EXPECT_EQ(probe.at(0.25f).g, 1.0f);  // the stop at or below p
    EXPECT_EQ(probe.at(0.9f).a, 0.5f);   // constant after the last stop
}

TEST(Ramp, LinearAndSmoothBetweenStopsConstantOutside) {
    Ramp r;
    r.stops = {{0.2, Color{0, 0, 0}, 1}, {0.6, Color{1, 0.5, 0}, 0}};
    const auto lin = rampProbe(r);
    EXPECT_FLOAT_EQ(lin.at(0.0f).r, 0.0f);
    EXPECT_FLOAT_EQ(lin.at(0.4f).r, 0.5f);
    EXPECT_FLOAT_EQ(lin.at(0.4f).a, 0.5f);
    EXPECT_FLOAT_EQ(lin.at(0.3f).g, 0.125f);
    EXPECT_FLOAT_EQ(lin.at(1.0f).r, 1.0f);
    r.interpolation = Interpolation::Smooth;
    const auto smooth = rampProbe(r);
    EXPECT_FLOAT_EQ(smooth.at(0.4f).r, 0.5f);
    EXPECT_NEAR(smooth.at(0.3f).r, 0.15625f, 1e-6f);  // smoothstep(0.25)
}

TEST(Ramp, LinearBlendSpaceDecodesStopColours) {
    Ramp r;
    r.stops = {{0, Color{0.5, 0.5, 0.5}, 1}};
    EXPECT_NEAR(rampProbe(r, BlendSpace::Linear).at(0).r, 0.214041f, 1e-6f);
    EXPECT_FLOAT_EQ(rampProbe(r, BlendSpace::Srgb).at(0).r, 0.5f);
}

TEST(Ramp, DomainsOffsetAndSlope) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = 60;
    Ramp r;
    r.domain = RampDomain::Cutoff;
    L.ramp = r;
    const float u = static_cast<float>(30 * kPi / 180);
    EXPECT_NEAR(shading::rampPosition(frameOf({L}).layers[0], u), 0.5f, 1e-6f);
    r.domain = RampDomain::Full;
    L.ramp = r;
    EXPECT_NEAR(shading::rampPosition(frameOf({L}).layers[0], u), 30.0f / 180.0f, 1e-6f);
    r.offset = 0.1;
    r.slope = 2;
    L.ramp = r;
    EXPECT_NEAR(shading::rampPosition(frameOf({L}).layers[0], u), 0.1f + 2 * 30.0f / 180.0f, 1e-6f);
    r.offset = 0.9;
    L.ramp = r;
    EXPECT_EQ(shading::rampPosition(frameOf({L}).layers[0], u), 1.0f);  // clamped
}

TEST(Frame, LightsWorldAndObjectFollowTheCamera) {
    Layer L = viewLayer({0, 0, 1});
    L.light.space = LightSpace::World;
    Style s;
    s.layers = {L};
    // No camera: world coincides with view.
    EXPECT_FLOAT_EQ(resolveFrame(s, {}).layers[0].light[2], 1.0f);
    // Camera turned 90° about Y: world +Z appears along view +X (row vectors).
    FrameContext ctx;
    ctx.worldToCamera = std::array<std::array<double, 4>, 4>{{{0, 0, -1, 0}, {0, 1, 0, 0}, {1, 0, 0, 0}, {0, 0, 0, 1}}};
    const auto F = resolveFrame(s, ctx);
    EXPECT_NEAR(F.layers[0].light[0], 1.0f, 1e-6f);
    EXPECT_NEAR(F.layers[0].light[2], 0.0f, 1e-6f);
    s.layers[0].light.space = LightSpace::View;
    EXPECT_NEAR(resolveFrame(s, ctx).layers[0].light[2], 1.0f, 1e-6f);
    s.layers[0].light.space = LightSpace::Object;
    ctx.objectToWorld = std::array<std::array<double, 4>, 4>{
        {{0, 0, 1, 0}, {0, 1, 0, 0}, {-1, 0, 0, 0}, {5, 0, 0, 1}}};  // undoes the camera turn
    EXPECT_NEAR(resolveFrame(s, ctx).layers[0].light[2], 1.0f, 1e-6f);
}

TEST(Frame, AzimuthElevationAndTimeCurves) {
    Layer L = viewLayer({0, 0, 1});
    Curve az;
    az.keys = {{0, 0}, {2, 90}};
    L.light.direction = AzimuthElevation{Param(az), Param(0.0)};
    Curve cut;
    cut.keys = {{0, 10}, {1, 20}};
    L.cutoff = Param(cut);
    Style s;
    s.layers = {L};
    FrameContext ctx;
    ctx.time = 1;
    const auto F = resolveFrame(s, ctx);
    EXPECT_NEAR(F.layers[0].light[0], std::sin(kPi / 4), 1e-6);
    EXPECT_NEAR(F.layers[0].light[2], std::cos(kPi / 4), 1e-6);
    EXPECT_NEAR(F.layers[0].cutoff, 20 * kPi / 180, 1e-6);
}

TEST(Frame, PerPixelDriversBecomeCurvesEvaluatedPerPixel) {
    Layer L = viewLayer({0, 0, 1});
    L.cutoff = Param(Curve{Driver::Facing, {{0, 10}, {1, 90}}, Interpolation::Linear});
    L.opacity = Param(Curve{Driver::Depth, {{0, 1}, {1, 0.2}}, Interpolation::Smooth});
    L.falloff = 45;
    Style s;
    s.layers = {L};
    s.depthRange = DepthRange{2, 6};
    const auto F = resolveFrame(s, {});
    ASSERT_EQ(F.curves.size(), 2u);
    EXPECT_TRUE(F.needsDepth);
    EXPECT_TRUE(F.needsFacing);
    EXPECT_FLOAT_EQ(F.depthNear, 2.0f);
    EXPECT_FLOAT_EQ(F.depthScale, 0.25f);
    EXPECT_EQ(F.layers[0].curveCount, 2);
    EXPECT_EQ(static_cast<CurveTarget>(F.curves[0].target), CurveTarget::Cutoff);
    EXPECT_FLOAT_EQ(F.keys[F.curves[0].keyOffset + 1].y, static_cast<float>(90 * kPi / 180));  // radians
    // At a pixel with n.v = 0.5 and depth 4 (0.5 of the range): c = 50°, opacity smooth.
    shading::Surface surf = shading::makeSurface({0.0f, std::sqrt(0.75f), 0.5f}, {0, 0, 1}, {}, 0);
    surf.depth = shading::depthDriver(F, -4.0f);
    EXPECT_FLOAT_EQ(surf.depth, 0.5f);
    shading::PixelLayer px;
    const LayerUniforms& P = shading::layerAtPixel(F, F.layers[0], surf, px);
    EXPECT_NEAR(P.cutoff, 50 * kPi / 180, 1e-6);
    EXPECT_NEAR(P.opacity, 0.6, 1e-6);
    EXPECT_NEAR(P.gamma, intensityExponent(45 * kPi / 180, 50 * kPi / 180), 1e-6);  // γ per pixel
    EXPECT_NEAR(P.sinHalfCutoff, std::sin(25 * kPi / 180), 1e-7);
    EXPECT_NEAR(P.rampScale, 1 / (50 * kPi / 180), 1e-5);
    // I(f) = 1/2 at the pixel's own c.
    EXPECT_NEAR(shading::intensity(P, static_cast<float>(45 * kPi / 180)), 0.5f, 1e-5f);
}

TEST(Frame, DrivenParameterAtAKeyEqualsTheStaticValue) {
    // Time: resolved per frame, the same uniforms at a key.
    Layer stat = viewLayer({0.3, 0.4, 0.8});
    stat.cutoff = 70;
    stat.falloff = 30;
    Layer timed = stat;
    timed.cutoff = Param(Curve{Driver::Time, {{0, 20}, {2, 70}, {3, 90}}, Interpolation::Smooth});
    Style a, b;
    a.layers = {stat};
    b.layers = {timed};
    FrameContext at2;
    at2.time = 2;
    const auto Fa = resolveFrame(a, {});
    const auto Fb = resolveFrame(b, at2);
    const LayerUniforms& La = Fa.layers[0];
    const LayerUniforms& Lb = Fb.layers[0];
    EXPECT_EQ(La.cutoff, Lb.cutoff);
    EXPECT_EQ(La.falloff, Lb.falloff);
    EXPECT_EQ(La.gamma, Lb.gamma);
    EXPECT_EQ(La.sinHalfCutoff, Lb.sinHalfCutoff);
    EXPECT_EQ(La.rampScale, Lb.rampScale);
    EXPECT_EQ(La.curveCount, Lb.curveCount);
    for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(La.light[i], Lb.light[i]);
    }
    // Facing: at a pixel whose n.v is a key's x, the layer equals the static one.
    Layer faced = stat;
    faced.cutoff = Param(Curve{Driver::Facing, {{0, 20}, {0.5, 70}, {1, 90}}, Interpolation::Linear});
    Style c;
    c.layers = {faced};
    const auto Fc = resolveFrame(c, {});
    const shading::Surface surf = shading::makeSurface({0.0f, std::sqrt(0.75f), 0.5f}, {0, 0, 1}, {}, 0);
    shading::PixelLayer px;
    const LayerUniforms& P = shading::layerAtPixel(Fc, Fc.layers[0], surf, px);
    EXPECT_EQ(P.cutoff, Fa.layers[0].cutoff);
    EXPECT_EQ(P.sinHalfCutoff, Fa.layers[0].sinHalfCutoff);
    EXPECT_NEAR(P.gamma, Fa.layers[0].gamma, 1e-6f * Fa.layers[0].gamma);
    EXPECT_NEAR(P.rampScale, Fa.layers[0].rampScale, 1e-6f * Fa.layers[0].rampScale);
}

TEST(Frame, DepthDriversNeedARange) {
    Layer L = viewLayer({0, 0, 1});
    L.extent = Param(Curve{Driver::Depth, {{0, 10}, {1, 20}}, Interpolation::Linear});
    Style s;
    s.layers = {L};
    try {
        (void)resolveFrame(s, {});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("layers[0]: the \"depth\" driver needs a depth range"), std::string::npos)
            << e.what();
    }
    FrameContext flat;
    flat.depthRange = std::array<double, 2>{3, 3};
    EXPECT_THROW((void)resolveFrame(s, flat), Error);
    FrameContext ok;
    ok.depthRange = std::array<double, 2>{1, 5};
    EXPECT_FLOAT_EQ(resolveFrame(s, ok).depthScale, 0.25f);
    // A disabled depth-driven layer needs nothing.
    s.layers[0].enabled = false;
    EXPECT_NO_THROW((void)resolveFrame(s, {}));
}

TEST(Frame, KeyedRampPerPixelInterpolatesStopByStop) {
    Layer L = viewLayer({0, 0, 1});
    Ramp r0, r1;
    r0.stops = {{0, Color{1, 0, 0}, 1}, {0.5, Color{0, 1, 0}, 0.5}};
    r1.stops = {{0.2, Color{0, 0, 1}, 0}, {1, Color{1, 1, 1}, 1}};
    L.ramp = RampCurve{Driver::Facing, {{0, r0}, {1, r1}}, Interpolation::Linear};
    Style s;
    s.layers = {L};
    const auto F = resolveFrame(s, {});
    ASSERT_EQ(F.stops.size(), 4u);  // both key ramps
    EXPECT_EQ(F.layers[0].stopCount, 2);
    const shading::Surface surf = shading::makeSurface({0.0f, std::sqrt(0.75f), 0.5f}, {0, 0, 1}, {}, 0);
    shading::PixelLayer px;
    (void)shading::layerAtPixel(F, F.layers[0], surf, px);
    EXPECT_NEAR(px.stops[0].pos, 0.1f, 1e-6f);
    EXPECT_NEAR(px.stops[0].color[0], 0.5f, 1e-6f);
    EXPECT_NEAR(px.stops[0].color[2], 0.5f, 1e-6f);
    EXPECT_NEAR(px.stops[0].color[3], 0.5f, 1e-6f);
    EXPECT_NEAR(px.stops[1].pos, 0.75f, 1e-6f);
    EXPECT_NEAR(px.stops[1].color[3], 0.75f, 1e-6f);
}

TEST(Frame, LightDirectionsCannotBeDrivenPerPixel) {
    Layer L = viewLayer({0, 0, 1});
    L.light.direction = AzimuthElevation{Param(Curve{Driver::Facing, {{0, 10}}, Interpolation::Linear}), Param(0)};
    Style s;
    s.layers = {L};
    try {
        (void)resolveFrame(s, {});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("layers[0].light.azimuth"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("per-pixel driver \"facing\""), std::string::npos) << e.what();
    }
}

TEST(Frame, AnchoredLightsAreSolvedAtTheirPoint) {
    Layer L = viewLayer({0, 0, 1});
    L.light.space = LightSpace::World;
    L.specularity = 0.5;
    L.light.anchor = LightAnchor{{0.2, 0.3, 0.1}, Vec3d{0, 1, 1}, std::nullopt};
    Style s;
    s.layers = {L};
    // No camera: an error naming the anchor.
    try {
        (void)resolveFrame(s, {});
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("layers[0].light.anchor: an anchored light needs the camera"),
                  std::string::npos)
            << e.what();
    }
    FrameContext ctx;
    ctx.worldToCamera = orbitCamera(BoundingSphere{{0, 0, 0}, 1}, OrbitParams{30, 20, std::nullopt}, 1).worldToCamera;
    ctx.objectToWorld = identityMatrix();
    const auto F = resolveFrame(s, ctx);
    const Vec3d l{F.layers[0].light[0], F.layers[0].light[1], F.layers[0].light[2]};
    const Vec3d P = objectPointToView({0.2, 0.3, 0.1}, ctx);
    const AnchorSurface at = anchorSurfaceAt(P, objectNormalToView({0, 1, 1}, ctx), {0, 0, 0}, false);
    EXPECT_LT(anchorAngle(at, 0.5, 0.0, l), 1e-6);
    // Without a normal the frame's surface callback gives it; none there is an error.
    s.layers[0].light.anchor->normal.reset();
    EXPECT_THROW((void)resolveFrame(s, ctx), Error);
    ctx.anchorSurface = [&](const Vec3d&, const Vec3d&) {
        return std::optional<AnchorSample>(AnchorSample{objectNormalToView({0, 1, 1}, ctx), {0, 0, 0}});
    };
    const auto G = resolveFrame(s, ctx);
    EXPECT_NEAR(G.layers[0].light[0], F.layers[0].light[0], 1e-6);
    EXPECT_NEAR(G.layers[0].light[1], F.layers[0].light[1], 1e-6);
}

TEST(Frame, DisabledLayersAreSkippedButKeepTheirIndex) {
    Layer a = viewLayer({0, 0, 1});
    Layer b = a;
    a.enabled = false;
    Style s;
    s.layers = {a, b};
    const auto F = resolveFrame(s, {});
    ASSERT_EQ(F.layers.size(), 1u);
    EXPECT_EQ(F.layers[0].sourceIndex, 1);
}

TEST(Frame, IntensityExponentInDoublePrecision) {
    EXPECT_EQ(intensityExponent(1.0, 1.0), 0.0);
    EXPECT_EQ(intensityExponent(2.0, 1.0), 0.0);
    EXPECT_NEAR(intensityExponent(kPi / 3, kPi / 2), 1.0, 1e-12);  // Lambert
    EXPECT_NEAR(intensityExponent(kPi / 2, kPi), 1.0, 1e-12);      // wrapped
}

}  // namespace
}  // namespace primshade
