// The BADF grid of the editor ("show badf"): real shaded values on the analytic sphere.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/editor/badf.hpp"

using namespace primshade;
using namespace primshade::editor;

namespace {

// A glossy highlight (α = 1) lit from the camera (view space), white at its centre fading
// to black at the cut-off, over black.
Layer highlight() {
    Layer L;
    L.name = "highlight";
    L.specularity = 1.0;
    L.cutoff = 40.0;
    L.falloff = 20.0;
    L.light.space = LightSpace::View;
    L.light.direction = Vec3d{0, 0, 1};
    Ramp ramp;
    ramp.stops = {RampStop{0.0, Color{1, 1, 1}, 1.0}, RampStop{1.0, Color{0, 0, 0}, 1.0}};
    L.ramp = ramp;
    return L;
}

Style oneHighlight() {
    Style s;
    s.base = Color{0, 0, 0};
    s.background.color = Color{0.2, 0.2, 0.2};
    s.layers = {highlight()};
    return s;
}

float luminance(const image::ImageF& img, int x, int y) {
    const float* p = img.row(y) + static_cast<std::size_t>(4 * x);
    return p[0] + p[1] + p[2];
}

// The brightest pixel of cell (row, col).
std::pair<int, int> brightest(const BadfGrid& g, int row, int col) {
    const int n = g.settings.cell;
    float best = -1;
    std::pair<int, int> at{-1, -1};
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const float v = luminance(g.color, col * n + x, row * n + y);
            if (v > best) {
                best = v;
                at = {x, y};
            }
        }
    }
    return at;
}

}  // namespace

TEST(EditorBadf, TheSphereIsTheUnitSphereSeenOrthographically) {
    const image::GBuffer g = badfSphere(40);
    ASSERT_EQ(g.width, 40);
    ASSERT_TRUE(g.projection && *g.projection == Projection::Orthographic);
    // Centre pixel (19.5 from the middle is half a pixel off): n almost (0, 0, 1), κ = 1.
    const std::size_t c = 20 * 40 + 20;
    EXPECT_NEAR(g.nz[c], 1.0f, 1e-3f);
    EXPECT_FLOAT_EQ(g.k[c], 1.0f);
    EXPECT_FLOAT_EQ(g.a[c], 1.0f);
    // Corners are background; the covered area is π r² with r = 0.45 * 40 pixels.
    EXPECT_EQ(g.a[0], 0.0f);
    double covered = 0;
    for (const float a : g.a) {
        covered += a;
    }
    EXPECT_NEAR(covered, std::numbers::pi * 18.0 * 18.0, 6.0);
    // Tangents along the parallels: orthogonal to n and to +Y.
    const std::size_t i = 10 * 40 + 30;
    EXPECT_NEAR(g.nx[i] * g.tx[i] + g.ny[i] * g.ty[i] + g.nz[i] * g.tz[i], 0.0f, 1e-5f);
    EXPECT_EQ(g.ty[i], 0.0f);
}

TEST(EditorBadf, LightEqualToTheViewPutsTheHighlightAtTheSphereCentre) {
    BadfSettings s;  // 5 rows (60, 30, 0, -30, -60), 7 columns (-90 ... 90)
    s.cell = 49;     // odd: a pixel at the exact centre
    const BadfGrid g = computeBadf(oneHighlight(), s);
    ASSERT_EQ(g.color.width, 7 * 49);
    ASSERT_EQ(g.color.height, 5 * 49);
    ASSERT_DOUBLE_EQ(g.lightDeg[2], 0.0);
    ASSERT_DOUBLE_EQ(g.viewDeg[3], 0.0);
    ASSERT_DOUBLE_EQ(g.viewDeg[5], 60.0);
    ASSERT_DOUBLE_EQ(g.lightDeg[1], 30.0);
    const double R = 0.45 * 49;
    // Light = view: the mirror direction is the normal at the centre.
    const auto [cx, cy] = brightest(g, 2, 3);
    EXPECT_NEAR(cx + 0.5, 24.5, 1.0);
    EXPECT_NEAR(cy + 0.5, 24.5, 1.0);
    // Nearly white there (I(u) = 1, K(0) white).
    EXPECT_GT(luminance(g.color, 3 * 49 + cx, 2 * 49 + cy), 2.95f);
    // The camera 60° to the right: the light comes 60° from the left, the highlight sits
    // where n is the half vector, 30° to the left: x = 24 - R sin 30°.
    const auto [rx, ry] = brightest(g, 2, 5);
    EXPECT_NEAR(rx + 0.5, 24.5 - R * std::sin(std::numbers::pi / 6), 1.0);
    EXPECT_NEAR(ry + 0.5, 24.5, 1.0);
    // The light raised by 30°: the highlight 15° up (rows go down).
    const auto [ux, uy] = brightest(g, 1, 3);
    EXPECT_NEAR(ux + 0.5, 24.5, 1.0);
    EXPECT_NEAR(uy + 0.5, 24.5 - R * std::sin(std::numbers::pi / 12), 1.0);
    // The camera 90° to the right: the light grazes from the left (the highlight at 45°).
    const auto [gx, gy] = brightest(g, 2, 6);
    EXPECT_NEAR(gx + 0.5, 24.5 - R * std::sin(std::numbers::pi / 4), 1.0);
}

TEST(EditorBadf, TheSelectedLayerGridIsTheOneLayerStyle) {
    Style s = oneHighlight();
    Layer fill;
    fill.name = "fill";
    fill.cutoff = 120.0;
    fill.falloff = 90.0;
    fill.light.space = LightSpace::World;
    fill.light.direction = Vec3d{-1, 1, 1};
    Ramp red;
    red.stops = {RampStop{0.0, Color{0.9, 0.1, 0.1}, 1.0}};
    fill.ramp = red;
    s.layers.insert(s.layers.begin(), fill);  // fill below the highlight
    BadfSettings settings;
    settings.rows = 3;
    settings.columns = 3;
    settings.cell = 24;
    const BadfGrid whole = computeBadf(s, settings);
    const BadfGrid alone = computeBadf(s, settings, 0);
    // The centre cell of the layer grid: the fill layer alone shaded on the sphere as seen
    // from the reference camera.
    Style one = s;
    one.layers = {fill};
    const FrameUniforms frame = resolveFrame(one, badfCamera(0));
    cpu::ShadeOptions options;
    options.smooth = true;
    const cpu::ShadedImage expected = cpu::shade(badfSphere(24), frame, options);
    int differentFromWhole = 0;
    for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 4 * 24; ++x) {
            const float a = alone.color.row(24 + y)[4 * 24 + x];
            EXPECT_FLOAT_EQ(a, expected.color.row(y)[x]) << "pixel " << x / 4 << ", " << y;
            differentFromWhole += std::abs(a - whole.color.row(24 + y)[4 * 24 + x]) > 1e-3f ? 1 : 0;
        }
    }
    EXPECT_GT(differentFromWhole, 50);  // the highlight is missing
    // A red layer lit from the upper left: the top-left of the centre sphere is red.
    const float* p = alone.color.row(24 + 7) + 4 * (24 + 7);
    EXPECT_NEAR(p[0], 0.9f, 0.02f);
    EXPECT_NEAR(p[1], 0.1f, 0.02f);
    EXPECT_THROW(computeBadf(s, settings, 2), Error);
}
