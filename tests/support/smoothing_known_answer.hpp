// The SPEC §4b known-answer case shared by the CPU (tests/cpu/smoothing_test.cpp) and GL
// (tests/gl/shading_test.cpp) tests: a hand-built 4x3 G-buffer and its hand-worked values.
// SPEC §4b edge smoothing on a hand-built 4x3 G-buffer whose u is known at every pixel,
// with every expected value worked out by hand below (not by primshade):
//
//   w = |dx| + |dy| per 2x2 quad of window coordinates, from the quad's lower-left pixel:
//   dx = f(1,0) - f(0,0), dy = f(0,1) - f(0,0), each only where both pixels are shaded;
//   an odd height leaves the top row a quad row of its own (dy = 0 there).
//   Hard step: I = clamp((c - u) / max(w_u, 1e-6) + 0.5, 0, 1).
//   Constant ramp: the jump at stop i > 0 spread linearly over |p - pos_i| < w_p / 2.
//
// The G-buffer is orthographic (v = (0,0,1)), the light is the view direction and α = 0,
// so u is the angle θ between the normal (sin θ, 0, cos θ) and +Z. θ in degrees, memory
// rows top first (window row 2 is memory row 0):
//
//   memory row 0 (top, alone):  29   33   30.1  [uncovered]
//   memory row 1:               26   30   34    50
//   memory row 2 (bottom):      20   28   32    40
//
// The ratios (c - u) / w are the same in degrees and radians, so the arithmetic is done in
// degrees. These values pin the +0.5 offset, the lower-left origin of the quad (an origin
// at the upper-left pixel would give w = 4 + 6 = 10 for the left quad, not 14), and the
// "both pixels shaded" rule (the uncovered pixel would otherwise give the top-right quad
// w = 180 - 30.1).
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::test::smoothing {

inline constexpr int kW = 4, kH = 3;
inline constexpr double kUncovered = -1;
inline constexpr std::array<double, kW * kH> kTheta{
    29, 33, 30.1, kUncovered,  //
    26, 30, 34,   50,          //
    20, 28, 32,   40,          //
};

inline image::GBuffer handBuiltGBuffer() {
    image::GBuffer g;
    g.width = kW;
    g.height = kH;
    const std::size_t n = g.pixelCount();
    g.nx.resize(n);
    g.ny.assign(n, 0.0f);
    g.nz.resize(n);
    g.a.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool covered = kTheta[i] != kUncovered;
        const double t = covered ? kTheta[i] * std::numbers::pi / 180.0 : 0.0;
        g.nx[i] = static_cast<float>(std::sin(t));
        g.nz[i] = static_cast<float>(std::cos(t));
        g.a[i] = covered ? 1.0f : 0.0f;
    }
    return g;
}

// Black base and background, one white layer over it: the colour is I (hard step) or K.
inline FrameUniforms frameFor(const std::string& layer) {
    const std::string json =
        R"({"primshade_style": 1, "base": "#000000", "background": "#000000", "layers": [)" + layer + "]}";
    return resolveFrame(parseStyle(json), {});
}

// A hard step at c = 30° (falloff = cutoff: γ = 0), white.
inline const char* const kHardStep =
    R"({"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 30, "falloff": 30,
        "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}})";

// Always fully on (c = 180°, and c - u >= 130° against w <= 14°), with a constant ramp
// over the full domain (p = u / 180°) that jumps from black to white at p = 30/180.
inline const char* const kRampJump =
    R"({"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 180, "falloff": 180,
        "ramp": {"stops": [{"pos": 0, "color": "#000000"}, {"pos": 0.16666666666666666, "color": "#ffffff"}],
                 "interpolation": "constant", "domain": "full"}})";

// Worked by hand (see the top of the file). Left quad of rows 1-2: lower-left 20, dx =
// 28 - 20 = 8, dy = 26 - 20 = 6, w = 14. Right quad: lower-left 32, dx = 40 - 32 = 8,
// dy = 34 - 32 = 2, w = 10. Top row, left: dx = 33 - 29 = 4, dy = 0, w = 4. Top row,
// right: its right pixel is not shaded, so dx = 0 and w = 0: the exact step.
// clang-format off
inline constexpr std::array<double, kW * kH> kHardStepExpected{
    // (30-29)/4+.5, (30-33)/4+.5 -> 0, 30.1 > 30 exact, uncovered
    0.75,           0.0,            0.0, 0.0,
    // (30-26)/14+.5, (30-30)/14+.5, (30-34)/10+.5, (30-50)/10+.5 -> 0
    4.0 / 14 + 0.5, 0.5,            0.1, 0.0,
    // (30-20)/14+.5 -> 1, (30-28)/14+.5, (30-32)/10+.5, (30-40)/10+.5 -> 0
    1.0,            2.0 / 14 + 0.5, 0.3, 0.0,
};
// The ramp's jump at 30 degrees with the same footprints: clamp((θ - 30) / w + 0.5).
inline constexpr std::array<double, kW * kH> kRampJumpExpected{
    // (29-30)/4+.5, (33-30)/4+.5 -> 1, w = 0: the exact step (white), uncovered
    0.25,           1.0,            1.0, 0.0,
    // (26-30)/14+.5, (30-30)/14+.5, (34-30)/10+.5, (50-30)/10+.5 -> 1
    0.5 - 4.0 / 14, 0.5,            0.9, 1.0,
    // (20-30)/14+.5 -> 0, (28-30)/14+.5, (32-30)/10+.5, (40-30)/10+.5 -> 1
    0.0,            0.5 - 2.0 / 14, 0.7, 1.0,
};
// clang-format on

}  // namespace primshade::test::smoothing
