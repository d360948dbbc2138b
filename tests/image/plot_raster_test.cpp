// The profile plot rasteriser (plot_raster.hpp): bands, curve, markers and labels land
// where the plot's coordinates say.
#include <gtest/gtest.h>

#include <cmath>

#include "primshade/core/error.hpp"
#include "primshade/core/profile_plot.hpp"
#include "primshade/image/plot_raster.hpp"

namespace primshade {
namespace {

// A hard-step layer (c = 90°, f >= c) on a two-stop constant ramp: orange up to 45°,
// then purple; the curve runs along I = 1 and drops at x = 0.5.
ProfilePlot hardStepPlot() {
    Layer L;
    L.name = "cel";
    L.cutoff = 90;
    L.falloff = 90;
    Ramp r;
    r.stops = {{0.0, {1.0, 0.6, 0.2}, 1.0}, {0.5, {0.4, 0.2, 0.6}, 1.0}};
    r.interpolation = Interpolation::Constant;
    L.ramp = r;
    Style s;
    s.layers = {L};
    return buildProfilePlot(s, 0, FrameContext{}, 128);
}

struct Px {
    float r, g, b, a;
};

Px at(const image::ImageF& img, float x, float y) {
    const float* p = img.row(static_cast<int>(y)) + static_cast<std::ptrdiff_t>(static_cast<int>(x)) * 4;
    return {p[0], p[1], p[2], p[3]};
}

TEST(PlotRaster, BandsCurveAndMarkersWhereThePlotSays) {
    const ProfilePlot plot = hardStepPlot();
    const image::ImageF img = image::rasterizeProfilePlots({plot}, 400, 200);
    ASSERT_EQ(img.width, 400);
    ASSERT_EQ(img.height, 200);
    ASSERT_EQ(img.channels, 4);
    const image::PlotArea a = image::profilePlotArea(0, 0, 400, 200);
    ASSERT_LT(a.left, a.right);
    ASSERT_LT(a.top, a.bottom);
    const auto X = [&](float x) { return a.left + x * (a.right - a.left); };
    const auto Y = [&](float i) { return a.bottom - i * (a.bottom - a.top); };

    // Inside the first band, away from the curve and grid lines: the band's colour.
    const Px band0 = at(img, X(0.11f), Y(0.3f));
    EXPECT_NEAR(band0.r, 1.0f, 1e-4);
    EXPECT_NEAR(band0.g, 0.6f, 1e-4);
    EXPECT_NEAR(band0.b, 0.2f, 1e-4);
    const Px band1 = at(img, X(0.36f), Y(0.3f));
    EXPECT_NEAR(band1.r, 0.4f, 1e-4);
    EXPECT_NEAR(band1.b, 0.6f, 1e-4);
    // Beyond c the band is washed with white (60%).
    const Px beyond = at(img, X(0.7f), Y(0.3f));
    EXPECT_NEAR(beyond.r, 0.4f + 0.6f * (1.0f - 0.4f), 1e-4);
    EXPECT_NEAR(beyond.g, 0.2f + 0.6f * (1.0f - 0.2f), 1e-4);
    // The curve at I = 1 before c and at I = 0 after it: dark.
    const Px top = at(img, X(0.2f), Y(1.0f));
    EXPECT_LT(top.r + top.g + top.b, 0.5f);
    const Px floor = at(img, X(0.8f), Y(0.0f));
    EXPECT_LT(floor.r + floor.g + floor.b, 0.5f);
    // The f and c markers of a smooth profile: blue and red vertical lines.
    Style smooth;
    smooth.layers.emplace_back();
    smooth.layers[0].cutoff = 120;
    smooth.layers[0].falloff = 40;
    const ProfilePlot sp = buildProfilePlot(smooth, 0, FrameContext{}, 128);
    const image::ImageF simg = image::rasterizeProfilePlots({sp}, 400, 200);
    const Px f = at(simg, X(sp.falloff.x), Y(0.9f));
    EXPECT_GT(f.b, 0.7f);
    EXPECT_LT(f.r, 0.3f);
    const Px c = at(simg, X(sp.cutoff.x), Y(0.6f));
    EXPECT_GT(c.r, 0.7f);
    EXPECT_LT(c.g, 0.3f);
    // Every pixel opaque and in [0, 1].
    for (const float v : img.data) {
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
    }
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            ASSERT_FLOAT_EQ(img.row(y)[x * 4 + 3], 1.0f);
        }
    }
}

TEST(PlotRaster, LabelsAreDrawn) {
    const ProfilePlot plot = hardStepPlot();
    const image::ImageF img = image::rasterizeProfilePlots({plot}, 400, 200);
    const image::PlotArea a = image::profilePlotArea(0, 0, 400, 200);
    // Title row (above the plot area) and the u axis labels (below it) contain ink.
    const auto inkIn = [&](int y0, int y1) {
        int dark = 0;
        for (int y = y0; y < y1; ++y) {
            for (int x = 0; x < img.width; ++x) {
                const float* p = img.row(y) + static_cast<std::ptrdiff_t>(x) * 4;
                dark += (p[0] + p[1] + p[2] < 1.2f) ? 1 : 0;
            }
        }
        return dark;
    };
    EXPECT_GT(inkIn(0, static_cast<int>(a.top)), 20);
    EXPECT_GT(inkIn(static_cast<int>(a.bottom) + 2, img.height), 20);
}

TEST(PlotRaster, StacksPlotsAndRejectsBadSizes) {
    const ProfilePlot plot = hardStepPlot();
    const image::ImageF img = image::rasterizeProfilePlots({plot, plot, plot}, 300, 120);
    EXPECT_EQ(img.height, 360);
    // The three plots are identical, so are their pixels.
    for (int y = 0; y < 120; ++y) {
        for (int x = 0; x < 300 * 4; ++x) {
            ASSERT_EQ(img.row(y)[x], img.row(y + 240)[x]);
        }
    }
    EXPECT_THROW(image::rasterizeProfilePlots({plot}, 10, 120), Error);
    EXPECT_THROW(image::rasterizeProfilePlots({plot}, 300, 20), Error);
    EXPECT_THROW(image::rasterizeProfilePlots(std::vector<ProfilePlot>(200, plot), 300, 120), Error);
}

}  // namespace
}  // namespace primshade
