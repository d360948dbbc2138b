// SPEC §5 screen curvature on a hand-built G-buffer with hand-worked values:
// κ_s = ½ (∂(n_x/n_z)/∂x + ∂(n_y/n_z)/∂y) · (H/2), central differences where both
// neighbours count, one-sided where one does, neighbours whose view depth differs by more
// than 1% excluded. Kills a depth test that lets a surface 20% farther count (a silhouette
// against the background would then get a curvature spike).
#include <gtest/gtest.h>

#include <array>

#include "primshade/cpu/shade.hpp"

namespace primshade {
namespace {

// 6x2, orthographic, both rows equal (so ∂/∂y = 0), H/2 = 1. Slopes n_x/n_z per column:
// 0, 0.1, 0.2 at depth 5 (a curving surface), then 0.5, 0.5, 0.5 at depth 6 (a flat surface
// 20% farther, behind the first one's edge).
image::GBuffer twoSurfaces() {
    constexpr std::array<float, 6> kSlope{0.0f, 0.1f, 0.2f, 0.5f, 0.5f, 0.5f};
    image::GBuffer g;
    g.width = 6;
    g.height = 2;
    g.projection = Projection::Orthographic;
    for (int y = 0; y < 2; ++y) {
        for (std::size_t x = 0; x < 6; ++x) {
            g.nx.push_back(kSlope[x]);  // n = (s, 0, 1): n_x / n_z = s exactly
            g.ny.push_back(0.0f);
            g.nz.push_back(1.0f);
            g.px.push_back(static_cast<float>(x));
            g.py.push_back(static_cast<float>(y));
            g.pz.push_back(x < 3 ? -5.0f : -6.0f);
            g.a.push_back(1.0f);
        }
    }
    return g;
}

TEST(ScreenCurvature, KnownAnswerWithADepthJump) {
    const std::vector<float> k = cpu::screenCurvature(twoSurfaces());
    // x = 0: right only, 0.1 - 0 -> ½ 0.1 = 0.05; x = 1: central ½ (0.2 - 0) = 0.1 -> 0.05;
    // x = 2: its right neighbour is 20% farther (excluded): 0.2 - 0.1 -> 0.05;
    // x = 3: its left neighbour excluded: 0.5 - 0.5 -> 0; x = 4, 5: flat -> 0.
    constexpr std::array<float, 6> kExpected{0.05f, 0.05f, 0.05f, 0.0f, 0.0f, 0.0f};
    for (std::size_t y = 0; y < 2; ++y) {
        for (std::size_t x = 0; x < 6; ++x) {
            EXPECT_NEAR(k[y * 6 + x], kExpected[x], 1e-6) << "pixel " << x << "," << y;
        }
    }
}

}  // namespace
}  // namespace primshade
