// The SIMD kernel's model is written once (src/cpu/kernel_steps-inl.h) as templates over a
// Uniform policy (static layers) and a Lanes policy (layers with per-pixel curves). These
// tests hold the two instantiations to each other bit for bit on static values, and the
// per-lane γ to the double one of frame.cpp, on every Highway target this machine runs.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/cpu/shade.hpp"
#include "src/cpu/kernel.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade {
namespace {

// The frame with every layer sent through the Lanes policy on its own static values: one
// single-key curve per target that does not touch γ (a curve holds its one key's value
// everywhere), and a keyed ramp of one key (the layer's own stops). Cut-off and fall-off
// stay static: driving them computes γ per pixel in float instead of once in double.
FrameUniforms throughLanes(const FrameUniforms& frame) {
    FrameUniforms out = frame;
    out.curves.clear();
    out.keys.clear();
    for (LayerUniforms& L : out.layers) {
        const std::pair<CurveTarget, float> fields[] = {
            {CurveTarget::Specularity, L.specularity},
            {CurveTarget::Extent, L.extent},
            {CurveTarget::Anisotropy, L.anisotropy},
            {CurveTarget::Enhancement, L.enhancement},
            {CurveTarget::Transition, L.transition},
            {CurveTarget::Opacity, L.opacity},
            {CurveTarget::Tint, L.tint},  // a driven tint reads the albedo (1 here: a weight of exactly 1)
            {CurveTarget::Ramp, 0.0f},
        };
        L.curveOffset = static_cast<std::int32_t>(out.curves.size());
        L.curveCount = 0;
        for (const auto& [target, value] : fields) {
            CurveUniform c{};
            c.target = static_cast<std::int32_t>(target);
            c.driver = static_cast<std::int32_t>(PixelDriver::Facing);
            c.interpolation = static_cast<std::int32_t>(Interpolation::Linear);
            c.keyOffset = static_cast<std::int32_t>(out.keys.size());
            c.keyCount = 1;
            out.keys.push_back({0.5f, value, {0, 0}});
            out.curves.push_back(c);
            ++L.curveCount;
        }
    }
    out.needsFacing = true;
    out.needsAlbedo = true;
    return out;
}

// Runs body() once per Highway target compiled in and supported here (the engine's dynamic
// dispatch follows the mock), then restores the normal choice.
template <class Body>
void forEachTarget(const Body& body) {
    for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
        hwy::SetSupportedTargetsForTest(target);
        SCOPED_TRACE(hwy::TargetName(target));
        body();
    }
    hwy::SetSupportedTargetsForTest(0);
}

std::size_t bitDifferences(const std::vector<float>& a, const std::vector<float>& b) {
    EXPECT_EQ(a.size(), b.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        n += std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i]) ? 1 : 0;
    }
    return n;
}

TEST(Kernel, UniformAndLanesAgreeBitForBitOnStaticLayers) {
    std::size_t compared = 0;
    forEachTarget([&] {
        for (std::uint32_t seed = 1; seed <= 24; ++seed) {
            const bool perspective = seed % 3 != 0;
            // odd sizes: vector tails, a lone top band
            const image::GBuffer g = test::randomGBuffer(61, 37, seed, perspective, seed % 4 != 0);
            const FrameUniforms frame =
                resolveFrame(test::randomStyle(7000 + seed, 1 + static_cast<int>(seed % 8)), {});
            const FrameUniforms lanes = throughLanes(frame);
            ASSERT_TRUE(lanes.hasPixelDrivers() || lanes.layers.empty());
            for (const bool smooth : {false, true}) {
                cpu::ShadeOptions options;
                options.aovs = true;
                options.smooth = smooth;
                const cpu::ShadedImage a = cpu::shade(g, frame, options);
                const cpu::ShadedImage b = cpu::shade(g, lanes, options);
                SCOPED_TRACE(::testing::Message() << "seed " << seed << " smooth " << smooth);
                EXPECT_EQ(bitDifferences(a.color.data, b.color.data), 0u);
                ASSERT_EQ(a.u.size(), b.u.size());
                for (std::size_t l = 0; l < a.u.size(); ++l) {
                    EXPECT_EQ(bitDifferences(a.u[l].data, b.u[l].data), 0u) << "layer " << l;
                    EXPECT_EQ(bitDifferences(a.intensity[l].data, b.intensity[l].data), 0u) << "layer " << l;
                }
                compared += a.color.data.size();
            }
        }
    });
    EXPECT_GT(compared, 100000u);
}

// γ per pixel (a driven cut-off or fall-off) against intensityExponent in double, over
// f and c from 0 to 180° in quarter degrees: exactly 0 where f_eff >= c; elsewhere the
// float 1 - s(f)^2 bounds the agreement: relative 2e-5 where 1 - s(f)^2 >= 0.01 (measured
// 6.1e-6), 1.5e-3 everywhere (5.9e-4, with f a fraction of a degree below c near 180°,
// where 1 - s^2 is below 1e-4), and what γ is for, I(f) = 1/2, within 4e-4 (2.0e-4; the
// engine's bar on I is 1e-3).
TEST(Kernel, PerLaneGammaMatchesTheDoubleOne) {
    constexpr double kDeg = std::numbers::pi / 180.0;
    std::vector<float> falloff, cutoff;
    for (int c = 1; c <= 720; ++c) {
        for (int f = 0; f <= 720; ++f) {
            falloff.push_back(static_cast<float>(0.25 * f * kDeg));
            cutoff.push_back(static_cast<float>(0.25 * c * kDeg));
        }
    }
    forEachTarget([&] {
        std::vector<float> gamma(falloff.size());
        cpu::detail::intensityExponents(falloff.data(), cutoff.data(), gamma.data(), falloff.size());
        double worstWellConditioned = 0, worstRelative = 0, worstHalf = 0;
        std::size_t soft = 0;
        for (std::size_t i = 0; i < gamma.size(); ++i) {
            const double f = falloff[i], c = cutoff[i];
            const double expected = intensityExponent(f, c);
            if (expected == 0.0) {
                EXPECT_EQ(gamma[i], 0.0f) << "f " << f / kDeg << " c " << c / kDeg;
                continue;
            }
            ++soft;
            ASSERT_GT(gamma[i], 0.0f) << "f " << f / kDeg << " c " << c / kDeg;
            const double fEff = std::max(f, 0.01 * kDeg);
            const double s = std::sin(fEff / 2) / std::sin(c / 2);
            const double relative = std::abs(gamma[i] / expected - 1.0);
            worstRelative = std::max(worstRelative, relative);
            if (1 - s * s >= 0.01) {
                worstWellConditioned = std::max(worstWellConditioned, relative);
            }
            // I(f_eff) with this γ, in double: 1/2 for the exact γ.
            worstHalf = std::max(worstHalf, std::abs(std::exp(gamma[i] * std::log1p(-s * s)) - 0.5));
        }
        EXPECT_GT(soft, 200000u);
        EXPECT_LE(worstWellConditioned, 2e-5);
        EXPECT_LE(worstRelative, 1.5e-3);
        EXPECT_LE(worstHalf, 4e-4);
        std::printf("%s per-lane γ: relative error %.2e where 1 - s(f)^2 >= 0.01, %.2e everywhere; |I(f) - 1/2| %.2e\n",
                    hwy::TargetName(hwy::SupportedTargets() & -hwy::SupportedTargets()), worstWellConditioned,
                    worstRelative, worstHalf);
    });
}

// γ = 1 exactly (c = 90°, f = 60°: Lambert; c = 180°, f = 90°: the wrapped (1 + n.l)/2) takes
// the kernel's product path, q itself: the SPEC's checks in closed form per pixel, on every
// target, within 3e-7 (measured 1.8e-7; the general path's exp and log are not involved).
TEST(Kernel, GammaOneIsTheClosedForm) {
    const image::GBuffer g = test::randomGBuffer(64, 33, 5, false, false);
    struct Profile {
        double c, f;
        bool wrapped;
    };
    for (const Profile& profile : {Profile{90.0, 60.0, false}, Profile{180.0, 90.0, true}}) {
        const double c = profile.c, f = profile.f;  // variables, not structured bindings, which clang 14 cannot capture
        const bool wrapped = profile.wrapped;
        Style style;
        Layer L;
        L.light.space = LightSpace::View;
        L.light.direction = Vec3d{0.3, 0.5, 0.8};
        L.cutoff = c;
        L.falloff = f;
        style.layers.push_back(L);
        const FrameUniforms frame = resolveFrame(style, {});
        ASSERT_EQ(frame.layers[0].gamma, 1.0f);
        const double ln = std::sqrt(0.3 * 0.3 + 0.5 * 0.5 + 0.8 * 0.8);
        forEachTarget([&] {
            cpu::ShadeOptions options;
            options.aovs = true;
            const cpu::ShadedImage out = cpu::shade(g, frame, options);
            double worst = 0;
            for (std::size_t i = 0; i < g.pixelCount(); ++i) {
                if (g.a[i] <= 0.0f) {
                    continue;
                }
                const double nl = std::sqrt(1.0 / (g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i])) *
                                  (0.3 * g.nx[i] + 0.5 * g.ny[i] + 0.8 * g.nz[i]) / ln;
                const double expected = wrapped ? (1 + nl) / 2 : std::max(nl, 0.0);
                worst = std::max(worst, std::abs(out.intensity[0].data[i] - expected));
            }
            EXPECT_LE(worst, 3e-7) << "c " << c << " f " << f;
            std::printf("gamma = 1, c %g: |I - closed form| %.2e\n", c, worst);
        });
    }
}

// The kernel's own elementary functions (kernel_steps-inl.h) against libm in double, densely
// over their domains, on every target: known answers exactly where the model needs them
// (acos(1) = 0 at a highlight's centre, acos(-1) = π, ln 1 = 0, exp 0 = 1, tanh 0 = 0), and
// their error bounds, far below the engine's bars against the SPEC oracle (1e-3 on u and I)
// and the scalar reference (1e-4). Measured on every target (the printed figures): acos
// within 4.2e-7 absolute; ln(1 + x) within 1.2e-7 relative; exp within 8.3e-8 relative;
// tanh within 3.3e-7 absolute and relative; 1/sqrt within 2.0e-7 relative.
TEST(Kernel, ElementaryFunctionsStayWithinTheirBounds) {
    using cpu::detail::KernelFunction;
    const auto apply = [](KernelFunction f, const std::vector<float>& x) {
        std::vector<float> y(x.size());
        cpu::detail::kernelFunction(f, x.data(), y.data(), x.size());
        return y;
    };
    const auto grid = [](double lo, double hi, int n) {
        std::vector<float> x;
        for (int i = 0; i <= n; ++i) {
            x.push_back(static_cast<float>(lo + (hi - lo) * i / n));
        }
        return x;
    };
    forEachTarget([&] {
        // acos on [-1, 1], and within 1e-3 of ±1 where the argument of the sqrt is small.
        std::vector<float> x = grid(-1, 1, 400000);
        for (const float e : grid(0, 1e-3, 20000)) {
            x.push_back(1.0f - e);
            x.push_back(-1.0f + e);
        }
        std::vector<float> y = apply(KernelFunction::Acos, x);
        double acosWorst = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            acosWorst = std::max(acosWorst, std::abs(y[i] - std::acos(static_cast<double>(x[i]))));
        }
        EXPECT_LE(acosWorst, 5e-7);
        const std::vector<float> known = apply(KernelFunction::Acos, {1.0f, -1.0f, 0.0f});
        EXPECT_EQ(known[0], 0.0f);
        EXPECT_EQ(known[1], std::numbers::pi_v<float>);
        EXPECT_NEAR(known[2], std::numbers::pi / 2, 2e-7);

        // ln(1 + x) on (-1, 0]: relative, also for tiny x (s² near a highlight's centre).
        x = grid(-1 + 1.0 / 4096, 0, 400000);
        for (double e = 1e-30; e < 1; e *= 1.01) {
            x.push_back(static_cast<float>(-e));
        }
        y = apply(KernelFunction::Log1pNeg, x);
        double logWorst = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double expected = std::log1p(static_cast<double>(x[i]));
            if (expected != 0.0) {
                logWorst = std::max(logWorst, std::abs(y[i] / expected - 1));
            } else {
                EXPECT_EQ(y[i], 0.0f);
            }
        }
        EXPECT_LE(logWorst, 2e-7);

        // exp on [-87, 0].
        x = grid(-87, 0, 400000);
        y = apply(KernelFunction::ExpNeg, x);
        double expWorst = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            expWorst = std::max(expWorst, std::abs(y[i] / std::exp(static_cast<double>(x[i])) - 1));
        }
        EXPECT_LE(expWorst, 3e-7);
        EXPECT_EQ(apply(KernelFunction::ExpNeg, {0.0f})[0], 1.0f);

        // tanh over κχ: absolute and relative (small arguments), saturating to ±1.
        x = grid(-20, 20, 400000);
        for (double e = 1e-20; e < 1; e *= 1.01) {
            x.push_back(static_cast<float>(e));
        }
        y = apply(KernelFunction::Tanh, x);
        double tanhAbs = 0, tanhRel = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double expected = std::tanh(static_cast<double>(x[i]));
            tanhAbs = std::max(tanhAbs, std::abs(y[i] - expected));
            if (expected != 0.0) {
                tanhRel = std::max(tanhRel, std::abs(y[i] / expected - 1));
            }
        }
        EXPECT_LE(tanhAbs, 4e-7);
        EXPECT_LE(tanhRel, 4e-7);
        const std::vector<float> t = apply(KernelFunction::Tanh, {0.0f, 30.0f, -30.0f});
        EXPECT_EQ(t[0], 0.0f);
        EXPECT_NEAR(t[1], 1.0f, 3e-7);  // tanh(7.905) beyond the clamp
        EXPECT_EQ(t[2], -t[1]);

        // 1/sqrt of squared lengths, 1e-12 to 4.
        x.clear();
        for (double e = 1e-12; e < 4; e *= 1.0001) {
            x.push_back(static_cast<float>(e));
        }
        y = apply(KernelFunction::Rsqrt, x);
        double rsqrtWorst = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            rsqrtWorst = std::max(rsqrtWorst, std::abs(y[i] * std::sqrt(static_cast<double>(x[i])) - 1));
        }
        EXPECT_LE(rsqrtWorst, 3e-7);

        // 1/x of a driven layer's sin(c/2), c and ln(1 - s(f)^2): magnitudes 1e-30 to 1e4, both signs.
        x.clear();
        for (double e = 1e-30; e < 1e4; e *= 1.0001) {
            x.push_back(static_cast<float>(e));
            x.push_back(static_cast<float>(-e));
        }
        y = apply(KernelFunction::Reciprocal, x);
        double reciprocalWorst = 0;
        for (std::size_t i = 0; i < x.size(); ++i) {
            reciprocalWorst = std::max(reciprocalWorst, std::abs(y[i] * static_cast<double>(x[i]) - 1));
        }
        EXPECT_LE(reciprocalWorst, 2.5e-7);
        std::printf(
            "%s: acos %.2e abs; ln(1+x) %.2e rel; exp %.2e rel; tanh %.2e abs, %.2e rel; 1/sqrt %.2e rel; 1/x %.2e "
            "rel\n",
            hwy::TargetName(hwy::SupportedTargets() & -hwy::SupportedTargets()), acosWorst, logWorst, expWorst, tanhAbs,
            tanhRel, rsqrtWorst, reciprocalWorst);
    });
}

}  // namespace
}  // namespace primshade
