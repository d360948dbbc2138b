// The SIMD engine against the SPEC oracle (double precision) and the scalar reference,
// on random G-buffers and styles: the "Done when" agreement of issue 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "tests/support/oracle.hpp"
#include "tests/support/random_scenes.hpp"
#include "tests/support/steps.hpp"

namespace primshade {
namespace {

// Fraction of |a - b| > tol, and the largest difference.
struct Agreement {
    std::size_t total = 0;
    std::size_t over = 0;
    double worst = 0;
    void add(double a, double b, double tol) {
        const double d = std::abs(a - b);
        ++total;
        over += d > tol ? 1 : 0;
        worst = std::max(worst, std::isnan(d) ? 1e30 : d);
    }
    double fraction() const { return total == 0 ? 0 : static_cast<double>(over) / static_cast<double>(total); }
};

// The engine against the scalar reference on one G-buffer: colour and every layer's u
// within 1e-4.
void engineAgainstReference(const image::GBuffer& g, const FrameUniforms& frame, const cpu::ShadeOptions& options,
                            Agreement& color, Agreement& u) {
    const auto a = cpu::shade(g, frame, options);
    const auto b = cpu::shadeReference(g, frame, options);
    for (std::size_t i = 0; i < a.color.data.size(); ++i) {
        color.add(a.color.data[i], b.color.data[i], 1e-4);
    }
    for (std::size_t l = 0; l < a.u.size(); ++l) {
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            u.add(a.u[l].data[i], b.u[l].data[i], 1e-4);
        }
    }
}

oracle::D3 at(const std::vector<float>& x, const std::vector<float>& y, const std::vector<float>& z, std::size_t i) {
    return {x[i], y[i], z[i]};
}

struct OracleComparison {
    Agreement u, I, composite;
    double compositeWorstOffStep = 0;  // the largest composite difference off the model's steps
};

OracleComparison compareWithOracle(const image::GBuffer& g, const Style& style, const cpu::ShadedImage& shaded,
                                   const FrameUniforms& frame) {
    OracleComparison out;
    const image::ImageF linear = cpu::encodeLinear(shaded, frame);
    const std::vector<bool> step = test::stepPixels(frame, shaded.u);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const oracle::D3 N = at(g.nx, g.ny, g.nz, i);
        const oracle::D3 v =
            g.hasPosition() ? oracle::norm(oracle::mul(-1, at(g.px, g.py, g.pz, i))) : oracle::D3{0, 0, 1};
        const oracle::D3 T = g.hasTangent() ? at(g.tx, g.ty, g.tz, i) : oracle::D3{0, 0, 0};
        const double A = g.a[i];
        double depth = 0;  // SPEC §6, from the style's depth_range
        if (style.depthRange && g.hasPosition()) {
            depth = std::clamp((-g.pz[i] - style.depthRange->near) / (style.depthRange->far - style.depthRange->near),
                               0.0, 1.0);
        }
        const oracle::Pixel px = oracle::shadePixel(style, N, v, T, g.k[i], A, depth);
        for (int c = 0; c < 4; ++c) {
            const double a = linear.data[4 * i + static_cast<std::size_t>(c)];
            const double b = px.linearRgba[static_cast<std::size_t>(c)];
            out.composite.add(a, b, 2e-3);
            if (!step[i]) {
                out.compositeWorstOffStep = std::max(out.compositeWorstOffStep, std::abs(a - b));
            }
        }
        if (A <= 0) {
            continue;
        }
        for (std::size_t l = 0; l < frame.layers.size(); ++l) {
            out.u.add(shaded.u[l].data[i], px.layers[l].u, 1e-3);
            out.I.add(shaded.intensity[l].data[i], px.layers[l].I, 1e-3);
        }
    }
    return out;
}

// The composite (linear light) off the steps of the model (tests/support/steps.hpp), where
// only float rounding separates the engine from the double oracle. Pixels on a step may be
// off by a whole layer's contrast, within the 0.5% fraction bar.
// Measured: 1.05e-5 (24 random scenes, every pixel: no step pixel flipped there).
constexpr double kCompositeWorstOffStep = 1e-4;

TEST(Engine, MatchesTheSpecOnRandomGBuffersAndStyles) {
    OracleComparison all;
    double worstOffStep = 0;
    for (std::uint32_t seed = 1; seed <= 24; ++seed) {
        const bool perspective = seed % 3 != 0;
        const image::GBuffer g = test::randomGBuffer(61, 37, seed, perspective, seed % 4 != 0);
        const Style style = test::randomStyle(1000 + seed, 1 + static_cast<int>(seed % 8));
        const FrameUniforms frame = resolveFrame(style, {});
        cpu::ShadeOptions options;
        options.aovs = true;
        const auto shaded = cpu::shade(g, frame, options);
        const auto cmp = compareWithOracle(g, style, shaded, frame);
        SCOPED_TRACE(::testing::Message() << "seed " << seed);
        EXPECT_LE(cmp.u.fraction(), 0.005) << "u worst " << cmp.u.worst;
        EXPECT_LE(cmp.u.worst, 2e-2);
        EXPECT_LE(cmp.I.fraction(), 0.005) << "I worst " << cmp.I.worst;
        EXPECT_LE(cmp.I.worst, 2e-2);
        EXPECT_LE(cmp.composite.fraction(), 0.005) << "composite worst " << cmp.composite.worst;
        EXPECT_LE(cmp.compositeWorstOffStep, kCompositeWorstOffStep);
        worstOffStep = std::max(worstOffStep, cmp.compositeWorstOffStep);
        for (auto [sum, part] : {std::pair{&all.u, &cmp.u}, {&all.I, &cmp.I}, {&all.composite, &cmp.composite}}) {
            sum->total += part->total;
            sum->over += part->over;
            sum->worst = std::max(sum->worst, part->worst);
        }
    }
    std::printf(
        "agreement over %zu layer samples: u over 1e-3: %.4f%% (worst %.2e), I over 1e-3: %.4f%% (worst %.2e); "
        "composite over 2e-3: %.4f%% of %zu channels (worst %.2e)\n",
        all.u.total, 100 * all.u.fraction(), all.u.worst, 100 * all.I.fraction(), all.I.worst,
        100 * all.composite.fraction(), all.composite.total, all.composite.worst);
    std::printf("composite worst off the steps %.2e\n", worstOffStep);
}

TEST(Engine, ReferenceMatchesTheSpecToo) {
    for (std::uint32_t seed = 1; seed <= 8; ++seed) {
        const image::GBuffer g = test::randomGBuffer(40, 30, seed);
        const Style style = test::randomStyle(2000 + seed, 6);
        const FrameUniforms frame = resolveFrame(style, {});
        cpu::ShadeOptions options;
        options.aovs = true;
        const auto cmp = compareWithOracle(g, style, cpu::shadeReference(g, frame, options), frame);
        EXPECT_LE(cmp.u.fraction(), 0.005);
        EXPECT_LE(cmp.I.fraction(), 0.005);
        EXPECT_LE(cmp.composite.fraction(), 0.005);
        EXPECT_LE(cmp.compositeWorstOffStep, kCompositeWorstOffStep) << "seed " << seed;
    }
}

TEST(Engine, AgreesWithTheScalarReference) {
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
        const image::GBuffer g = test::randomGBuffer(97, 13, seed, seed % 2 == 0);  // odd width: vector tails
        const Style style = test::randomStyle(3000 + seed, 8);
        const FrameUniforms frame = resolveFrame(style, {});
        cpu::ShadeOptions options;
        options.aovs = true;
        Agreement color, u;
        engineAgainstReference(g, frame, options, color, u);
        EXPECT_LE(color.fraction(), 0.002) << "seed " << seed << " worst " << color.worst;
        EXPECT_LE(u.fraction(), 0.002) << "seed " << seed << " worst " << u.worst;
    }
}

// SPEC §6 per-pixel drivers: the engine and the reference against the oracle, and the
// engine against the reference (exact and smoothed), on random G-buffers and styles.
TEST(Drivers, EngineAndReferenceMatchTheSpecOnRandomGBuffers) {
    for (std::uint32_t seed = 1; seed <= 16; ++seed) {
        const image::GBuffer g = test::randomGBuffer(53, 29, seed, true, seed % 4 != 0);
        const Style style = test::drivenStyle(5000 + seed, 1 + static_cast<int>(seed % 8));
        const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(g, 0));
        ASSERT_TRUE(frame.hasPixelDrivers() || frame.layers.empty()) << "seed " << seed;
        cpu::ShadeOptions options;
        options.aovs = true;
        for (const bool reference : {false, true}) {
            const auto shaded = reference ? cpu::shadeReference(g, frame, options) : cpu::shade(g, frame, options);
            const auto cmp = compareWithOracle(g, style, shaded, frame);
            SCOPED_TRACE(::testing::Message() << "seed " << seed << (reference ? " reference" : " engine"));
            EXPECT_LE(cmp.u.fraction(), 0.005) << "u worst " << cmp.u.worst;
            EXPECT_LE(cmp.I.fraction(), 0.005) << "I worst " << cmp.I.worst;
            EXPECT_LE(cmp.composite.fraction(), 0.005) << "composite worst " << cmp.composite.worst;
        }
    }
}

TEST(Drivers, EngineAgreesWithTheReference) {
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
        const image::GBuffer g = test::randomGBuffer(97, 14, seed, true);  // odd width: vector tails
        const Style style = test::drivenStyle(6000 + seed, 8);
        const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(g, 0));
        for (const bool smooth : {false, true}) {
            cpu::ShadeOptions options;
            options.aovs = true;
            options.smooth = smooth;
            Agreement color, u;
            engineAgainstReference(g, frame, options, color, u);
            EXPECT_LE(color.fraction(), 0.002) << "seed " << seed << " smooth " << smooth << " worst " << color.worst;
            EXPECT_LE(u.fraction(), 0.002) << "seed " << seed << " smooth " << smooth << " worst " << u.worst;
        }
    }
}

TEST(Drivers, ConstantCurvesGiveTheStaticImage) {
    // A per-pixel curve whose keys all hold the static value shades as the static layer
    // (γ per pixel in float: within 1e-5 of the static float image).
    const image::GBuffer g = test::randomGBuffer(64, 32, 9);
    Style stat = test::randomStyle(77, 6);
    for (Layer& L : stat.layers) {
        L.anisotropy = 0.0;  // keep the comparison away from the anisotropic branch's rounding
    }
    Style driven = stat;
    for (Layer& L : driven.layers) {
        const double c = L.cutoff.constant();
        L.cutoff = Param(Curve{Driver::Facing, {{0, c}, {0.5, c}, {1, c}}, Interpolation::Linear});
        const double o = L.opacity.constant();
        L.opacity = Param(Curve{Driver::Depth, {{0.2, o}, {0.8, o}}, Interpolation::Smooth});
    }
    driven.depthRange = DepthRange{1, 11};
    const auto a = cpu::shade(g, resolveFrame(stat, {}));
    const auto b = cpu::shade(g, resolveFrame(driven, {}));
    double worst = 0;
    for (std::size_t i = 0; i < a.color.data.size(); ++i) {
        worst = std::max(worst, static_cast<double>(std::abs(a.color.data[i] - b.color.data[i])));
    }
    EXPECT_LE(worst, 1e-4);
}

TEST(Drivers, DepthWithoutPositionsIsAnError) {
    const image::GBuffer g = test::randomGBuffer(8, 8, 1, false);
    Style s = test::drivenStyle(1, 1);
    s.layers[0].enabled = true;
    s.layers[0].extent = Param(Curve{Driver::Depth, {{0, 1}, {1, 2}}, Interpolation::Linear});
    const FrameUniforms frame = resolveFrame(s, cpu::frameContextFor(g, 0));
    EXPECT_THROW((void)cpu::shade(g, frame), Error);
}

TEST(Engine, UncoveredPixelsAreBackgroundAndNeverNaN) {
    image::GBuffer g = test::randomGBuffer(33, 9, 7);
    for (std::size_t i = 0; i < g.pixelCount(); i += 3) {
        g.nx[i] = g.ny[i] = g.nz[i] = 0;  // degenerate normal
    }
    Style style = test::randomStyle(77, 8);
    style.background.transparent = false;
    style.background.color = Color{0.25, 0.5, 0.75};
    style.blendSpace = BlendSpace::Srgb;
    const FrameUniforms frame = resolveFrame(style, {});
    cpu::ShadeOptions options;
    options.aovs = true;
    const auto out = cpu::shade(g, frame, options);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        for (int c = 0; c < 4; ++c) {
            ASSERT_TRUE(std::isfinite(out.color.data[4 * i + static_cast<std::size_t>(c)]));
        }
        if (i % 3 == 0 || g.a[i] == 0) {
            EXPECT_FLOAT_EQ(out.color.data[4 * i], 0.25f);
            EXPECT_FLOAT_EQ(out.color.data[4 * i + 2], 0.75f);
            for (std::size_t l = 0; l < out.u.size(); ++l) {
                EXPECT_FLOAT_EQ(out.u[l].data[i], std::numbers::pi_v<float>);
                EXPECT_EQ(out.intensity[l].data[i], 0.0f);
            }
        }
    }
}

TEST(Engine, ThreadCountDoesNotChangeTheResult) {
    const image::GBuffer g = test::randomGBuffer(300, 100, 9);
    const FrameUniforms frame = resolveFrame(test::randomStyle(99, 8), {});
    cpu::ShadeOptions one;
    one.threads = 1;
    cpu::ShadeOptions all;
    EXPECT_EQ(cpu::shade(g, frame, one).color.data, cpu::shade(g, frame, all).color.data);
}

TEST(Engine, ShadingIntoReusedBuffersWritesEveryValue) {
    // shade(..., out) into buffers of the right size full of NaN, and into buffers of
    // other sizes and AOV counts: the same values as a fresh shade(), smoothed or not.
    const image::GBuffer g = test::randomGBuffer(45, 22, 17, true, true);
    const FrameUniforms frame = resolveFrame(test::randomStyle(17, 5), {});
    for (const bool smooth : {true, false}) {
        cpu::ShadeOptions options;
        options.aovs = true;
        options.smooth = smooth;
        const cpu::ShadedImage fresh = cpu::shade(g, frame, options);
        cpu::ShadedImage reused = fresh;
        const float nan = std::numeric_limits<float>::quiet_NaN();
        std::fill(reused.color.data.begin(), reused.color.data.end(), nan);
        for (std::size_t l = 0; l < reused.u.size(); ++l) {
            std::fill(reused.u[l].data.begin(), reused.u[l].data.end(), nan);
            std::fill(reused.intensity[l].data.begin(), reused.intensity[l].data.end(), nan);
        }
        const float* before = reused.color.data.data();
        cpu::shade(g, frame, options, reused);
        EXPECT_EQ(reused.color.data.data(), before) << "the buffer was reallocated";
        EXPECT_EQ(reused.color.data, fresh.color.data) << "smooth " << smooth;
        ASSERT_EQ(reused.u.size(), fresh.u.size());
        for (std::size_t l = 0; l < fresh.u.size(); ++l) {
            EXPECT_EQ(reused.u[l].data, fresh.u[l].data) << "layer " << l;
            EXPECT_EQ(reused.intensity[l].data, fresh.intensity[l].data) << "layer " << l;
        }
        // Other sizes: an image of another size and no AOVs, then one without AOVs asked.
        cpu::ShadedImage other = cpu::shade(test::randomGBuffer(7, 3, 2), frame);
        cpu::shade(g, frame, options, other);
        EXPECT_EQ(other.color.width, g.width);
        EXPECT_EQ(other.color.data, fresh.color.data);
        options.aovs = false;
        cpu::shade(g, frame, options, other);
        EXPECT_TRUE(other.u.empty());
        EXPECT_EQ(other.color.data, fresh.color.data);
    }
}

TEST(Engine, PerspectiveWithoutPositionsIsAnError) {
    image::GBuffer g = test::randomGBuffer(8, 8, 1, false);
    g.projection = Projection::Perspective;
    EXPECT_THROW((void)cpu::shade(g, resolveFrame(test::randomStyle(1, 2), {})), Error);
}

TEST(Engine, DefaultCoverageFollowsTheNormalLength) {
    image::GBuffer g = test::randomGBuffer(16, 1, 3, false, false);
    g.a.clear();
    for (std::size_t i = 0; i < 16; ++i) {
        const float len = i < 8 ? 0.4f : 1.0f;
        const float inv = len / std::sqrt(g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i]);
        g.nx[i] *= inv, g.ny[i] *= inv, g.nz[i] *= inv;
    }
    Style style = test::randomStyle(5, 1);
    style.background.transparent = true;
    const auto out = cpu::shade(g, resolveFrame(style, {}));
    for (std::size_t i = 0; i < 16; ++i) {
        EXPECT_EQ(out.color.data[4 * i + 3], i < 8 ? 0.0f : 1.0f);
    }
}

TEST(ScreenCurvature, SphereIsConvexAndScalesWithZoom) {
    const image::GBuffer g = cpu::analyticGBuffer(320, 180);
    const std::vector<float> k = cpu::screenCurvature(g);
    // Interior of the sphere (left shape, centre around x = 0.28 W): positive and smooth.
    double sum = 0;
    int n = 0;
    for (int y = 80; y < 100; ++y) {
        for (int x = 80; x < 100; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * 320 + static_cast<std::size_t>(x);
            ASSERT_GT(g.a[i], 0.99f);
            EXPECT_GT(k[i], 0.0f);
            sum += k[i];
            ++n;
        }
    }
    const double mean = sum / n;
    // Twice the resolution: the sphere covers twice the pixels, and κ_s in pixel units
    // times H/2 stays the same (zoom, not resolution, changes it).
    const image::GBuffer g2 = cpu::analyticGBuffer(640, 360);
    const std::vector<float> k2 = cpu::screenCurvature(g2);
    double sum2 = 0;
    int n2 = 0;
    for (int y = 160; y < 200; ++y) {
        for (int x = 160; x < 200; ++x) {
            sum2 += k2[static_cast<std::size_t>(y) * 640 + static_cast<std::size_t>(x)];
            ++n2;
        }
    }
    EXPECT_NEAR(sum2 / n2, mean, 0.05 * mean);
}

TEST(AnalyticGBuffer, CurvatureIsNormalisedAndTangentsOrthogonal) {
    const image::GBuffer g = cpu::analyticGBuffer(160, 90);
    int concave = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (g.a[i] == 0) {
            continue;
        }
        const float dotNT = g.nx[i] * g.tx[i] + g.ny[i] * g.ty[i] + g.nz[i] * g.tz[i];
        EXPECT_NEAR(dotNT, 0.0f, 1e-4f);
        concave += g.k[i] < 0 ? 1 : 0;
    }
    EXPECT_GT(concave, 0);  // the torus's inner rim
}

}  // namespace
}  // namespace primshade

namespace primshade {
namespace {

Style hardStepStyle() {
    Style s;
    s.base = Color{0.1, 0.1, 0.2};
    Layer L;
    L.light.direction = Vec3d{0.3, 0.4, 0.9};
    L.light.space = LightSpace::View;
    L.cutoff = 60;
    L.falloff = 60;  // γ = 0: a hard step
    Ramp r;
    r.interpolation = Interpolation::Constant;
    r.stops = {{0, Color{1, 0.9, 0.7}, 1}, {0.5, Color{0.9, 0.4, 0.3}, 1}};
    L.ramp = r;
    s.layers = {L};
    return s;
}

TEST(Smoothing, EngineMatchesTheReference) {
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        const image::GBuffer g =
            test::randomGBuffer(37 + static_cast<int>(seed % 2), 20 + static_cast<int>(seed % 2), seed);
        const Style style = test::randomStyle(4000 + seed, 6);
        const FrameUniforms frame = resolveFrame(style, {});
        cpu::ShadeOptions options;
        options.smooth = true;
        options.aovs = true;
        const auto a = cpu::shade(g, frame, options);
        const auto b = cpu::shadeReference(g, frame, options);
        Agreement color;
        for (std::size_t i = 0; i < a.color.data.size(); ++i) {
            color.add(a.color.data[i], b.color.data[i], 1e-4);
        }
        EXPECT_LE(color.fraction(), 0.002) << "seed " << seed << " worst " << color.worst;
    }
}

TEST(Smoothing, SpreadsHardStepsOnlyNearTheStepAndKeepsAovsExact) {
    const image::GBuffer g = cpu::analyticGBuffer(320, 181);  // odd height: a lone top band
    const FrameUniforms frame = resolveFrame(hardStepStyle(), cpu::frameContextFor(g, 0));
    cpu::ShadeOptions exact;
    exact.aovs = true;
    cpu::ShadeOptions smooth = exact;
    smooth.smooth = true;
    const auto a = cpu::shade(g, frame, exact);
    const auto b = cpu::shade(g, frame, smooth);
    EXPECT_EQ(a.u[0].data, b.u[0].data);
    EXPECT_EQ(a.intensity[0].data, b.intensity[0].data);
    std::set<float> exactLevels, smoothLevels;
    std::size_t changed = 0, covered = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (g.a[i] < 1.0f) {
            continue;
        }
        ++covered;
        exactLevels.insert(a.color.data[4 * i]);
        smoothLevels.insert(b.color.data[4 * i]);
        if (a.color.data[4 * i] != b.color.data[4 * i]) {
            ++changed;
            // only where a step (u = c, or the ramp stop at u = c/2) lies within the pixel's
            // footprint: |u - step| at most the largest change of u to a neighbour.
            const float u = a.u[0].data[i];
            const float c = frame.layers[0].cutoff;
            const int x = static_cast<int>(i % 320), y = static_cast<int>(i / 320);
            float variation = 0;
            for (int dy = -1; dy <= 1; ++dy) {
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = std::clamp(x + dx, 0, 319), ny = std::clamp(y + dy, 0, 180);
                    variation = std::max(
                        variation,
                        std::abs(a.u[0].data[static_cast<std::size_t>(ny) * 320 + static_cast<std::size_t>(nx)] - u));
                }
            }
            const float toStep = std::min(std::abs(u - c), std::abs(u - 0.5f * c));
            EXPECT_LE(toStep, variation + 1e-3f) << "u " << u << " at " << x << "," << y;
        }
    }
    EXPECT_EQ(exactLevels.size(), 3u);  // base, two ramp colours
    EXPECT_GT(smoothLevels.size(), 20u);
    EXPECT_GT(changed, 100u);
    EXPECT_LT(changed, covered / 5);
}

}  // namespace
}  // namespace primshade
