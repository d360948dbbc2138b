// cpu::bakeXtoon (cpu/xtoon.hpp): the LUT is exact for diffuse layers with one light and
// a depth or facing driver, and names the layer for everything it loses.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/cpu/xtoon.hpp"

namespace primshade {
namespace {

using cpu::XtoonAxis;

// xtoon-depth's tone layer alone (a diffuse layer, a constant ramp keyed on `driver`),
// with a second diffuse layer under the same light whose opacity follows `driver` too.
Style diffuseStyle(Driver driver) {
    Style s = loadStyleOrPreset("builtin:xtoon-depth");
    s.layers.resize(1);
    std::get<RampCurve>(s.layers[0].ramp).driver = driver;
    s.depthRange = DepthRange{1, 3};
    Layer wash = s.layers[0];
    wash.name = "wash";
    wash.blend = BlendMode::Multiply;
    wash.ramp = Ramp{{RampStop{0, Color{0.4, 0.5, 0.9}, 1}}};
    wash.cutoff = 120;
    wash.falloff = 40;
    wash.opacity = Param(Curve{driver, {{0.2, 0.1}, {0.8, 0.9}}, Interpolation::Smooth});
    s.layers.push_back(wash);
    return s;
}

// A G-buffer whose pixel (i, j) has n.l and the driver of texel (i, j) of a W x H LUT, with
// normals turned about l by an angle that changes from pixel to pixel (X-Toon needs only
// n.l) and the view along -P.
image::GBuffer texelGBuffer(const Style& style, XtoonAxis axis, int w, int h) {
    const FrameUniforms f = resolveFrame(style, FrameContext{});
    const double l[3] = {f.layers[0].light[0], f.layers[0].light[1], f.layers[0].light[2]};
    // e1, e2: an orthonormal basis of the plane orthogonal to l.
    double e1[3] = {l[1], -l[0], 0};
    const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1]);
    for (double& x : e1) {
        x /= n1;
    }
    const double e2[3] = {l[1] * e1[2] - l[2] * e1[1], l[2] * e1[0] - l[0] * e1[2], l[0] * e1[1] - l[1] * e1[0]};
    image::GBuffer g;
    g.allocate(w, h);
    for (int row = 0; row < h; ++row) {
        const int j = h - 1 - row;  // LUT row j counts from the bottom
        const double d = (j + 0.5) / h;
        for (int i = 0; i < w; ++i) {
            const std::size_t p = static_cast<std::size_t>(row) * w + i;
            const double ndl = -1.0 + 2.0 * (i + 0.5) / w;
            const double phi = 0.37 * i + 1.3 * j;
            const double s = std::sqrt(1 - ndl * ndl);
            double n[3];
            for (int k = 0; k < 3; ++k) {
                n[k] = ndl * l[k] + s * (std::cos(phi) * e1[k] + std::sin(phi) * e2[k]);
            }
            g.nx[p] = static_cast<float>(n[0]);
            g.ny[p] = static_cast<float>(n[1]);
            g.nz[p] = static_cast<float>(n[2]);
            // Depth axis: the view depth of driver d in depth_range [1, 3], v = n (P on -n).
            // Facing axis: P with n.v = d, depth 0 (view depth 1).
            double v[3];
            if (axis == XtoonAxis::Depth) {
                for (int k = 0; k < 3; ++k) {
                    v[k] = n[k];
                }
            } else {
                // v = d n + sqrt(1 - d^2) u with u a unit vector orthogonal to n.
                double u[3] = {n[1], -n[0], 0};
                double un = std::sqrt(u[0] * u[0] + u[1] * u[1]);
                if (un < 1e-6) {
                    u[0] = 1;
                    u[1] = 0;
                    un = 1;
                }
                const double q = std::sqrt(1 - d * d);
                for (int k = 0; k < 3; ++k) {
                    v[k] = d * n[k] + q * u[k] / un;
                }
            }
            const double depth = axis == XtoonAxis::Depth ? 1 + 2 * d : 1;
            // P = -t v with -P.z = depth.
            const double t = depth / v[2];
            g.px[p] = static_cast<float>(-t * v[0]);
            g.py[p] = static_cast<float>(-t * v[1]);
            g.pz[p] = static_cast<float>(-t * v[2]);
            g.a[p] = t > 0 ? 1.0f : 0.0f;  // v toward the eye: a surface the camera sees
        }
    }
    return g;
}

TEST(Xtoon, ExactForDiffuseLayersWithTheAxisDriver) {
    const int w = 64, h = 24;
    for (const XtoonAxis axis : {XtoonAxis::Depth, XtoonAxis::Facing}) {
        const Style style = diffuseStyle(axis == XtoonAxis::Depth ? Driver::Depth : Driver::Facing);
        const cpu::XtoonBake bake = cpu::bakeXtoon(style, axis, w, h);
        EXPECT_TRUE(bake.warnings.empty()) << bake.warnings.front();
        ASSERT_EQ(bake.image.width, w);
        ASSERT_EQ(bake.image.height, h);
        // Texels whose v points away from the eye (v.z <= 0) have no pixel (A = 0).
        const image::GBuffer g = texelGBuffer(style, axis, w, h);
        const cpu::ShadedImage shaded = cpu::shadeReference(g, resolveFrame(style, cpu::frameContextFor(g, 0)));
        double worst = 0;
        int compared = 0;
        for (std::size_t p = 0; p < g.pixelCount(); ++p) {
            if (g.a[p] == 0) {
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                worst = std::max(
                    worst, static_cast<double>(std::abs(bake.image.data[p * 3 + c] - shaded.color.data[p * 4 + c])));
            }
            ++compared;
        }
        EXPECT_GT(compared, w * h / 3);  // about half the texels face the camera
        EXPECT_LT(worst, 2e-3) << (axis == XtoonAxis::Depth ? "depth" : "facing");  // float acos, γ
    }
}

TEST(Xtoon, DriverRunsUpAndNdotLAcross) {
    // One constant-ramp diffuse layer keyed on depth: the bottom row is the near key's
    // ramp, the top row the far key's; n.l = 1 (right) is the ramp's first stop.
    const Style style = loadStyleOrPreset("builtin:xtoon-depth");
    const cpu::XtoonBake bake = cpu::bakeXtoon(style, XtoonAxis::Depth, 32, 16);
    const float* bottomRight = bake.image.row(15) + 3 * 31;
    const float* topRight = bake.image.row(0) + 3 * 31;
    EXPECT_NEAR(bottomRight[0], 0xff / 255.0, 0.02);  // #ffe3ba near, lit
    EXPECT_NEAR(bottomRight[1], 0xe3 / 255.0, 0.02);
    EXPECT_NEAR(topRight[2], 0xd6 / 255.0, 0.02);  // #efe3d6 far, lit
}

TEST(Xtoon, WarningsNameTheLayerAndWhatIsLost) {
    const cpu::XtoonBake preset = cpu::bakeXtoon(loadStyleOrPreset("builtin:xtoon-depth"), XtoonAxis::Depth, 8, 4);
    ASSERT_EQ(preset.warnings.size(), 1u);
    EXPECT_EQ(preset.warnings[0].rfind("layers[1] (highlight): specularity > 0", 0), 0u) << preset.warnings[0];

    Style s = diffuseStyle(Driver::Depth);  // baked on the facing axis
    s.layers[1].light.direction = Vec3d{-1, 0.2, 0.5};
    s.layers[0].enhancement = 20;
    const cpu::XtoonBake moved = cpu::bakeXtoon(s, XtoonAxis::Facing, 8, 4, 1.5);
    const auto has = [&](const std::string& text) {
        return std::any_of(moved.warnings.begin(), moved.warnings.end(),
                           [&](const std::string& w) { return w.find(text) != std::string::npos; });
    };
    EXPECT_TRUE(has("layers[0] (tones): the curvature enhancement (κ) is lost"));
    EXPECT_TRUE(has("layers[0] (tones): its depth-driven curves are baked at depth 0"));
    EXPECT_TRUE(has("layers[1] (wash): its light is not layers[0] (tones)'s"));
    EXPECT_EQ(moved.warnings.size(), 4u);  // and the wash's depth-driven opacity
}

}  // namespace
}  // namespace primshade
