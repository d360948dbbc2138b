// "sci mode": the inspection mode of the view. Our reading of the prototype's item (no
// source says what it was; docs/editor.md): the view shows one quantity in false colour
// instead of the shaded picture, with a colour bar and the value under the cursor:
// - n: the view-space normal, x y z in [-1, 1] as red green blue (n/2 + 1/2);
// - κ: the curvature the layers see (the G-buffer's κ times the style's curvature scale,
//   SPEC §5), a diverging map (blue concave, white flat, red convex) over ±the 98th
//   percentile of |κ| in the view (so a few extreme vertices do not wash it out);
// - u: the selected layer's angle from its primitive's centre (SPEC §2), 0° to 180°;
// - I: the selected layer's intensity I(u), 0 to 1.
// - a: the albedo of SPEC §4c (the G-buffer's C: textures, vertex colours, base-colour
//   factors), linear RGB shown sRGB-encoded; 1 (white) where the model has none.
// u and I are the engine's AOVs (cpu::ShadeOptions::aovs); uncovered pixels are grey.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::editor {

enum class Colormap {
    Sequential,  // dark blue-violet to yellow (viridis' control points)
    Diverging,   // blue, white at the middle, red
    Normal,      // n/2 + 1/2 as RGB (no bar)
};

// The 8-bit sRGB colour of t in [0, 1] (clamped; NaN gives the low end) on `map`
// (Sequential and Diverging: linear between their control points).
std::array<unsigned char, 3> falseColour(Colormap map, double t);

struct ColourBar {
    Colormap map = Colormap::Sequential;
    double lo = 0, hi = 1;  // the values at the bar's ends, in the unit shown
    std::string label;      // "κ", "u", "I", "n"
    std::string unit;       // "°" or ""
};

// Where value v sits on the bar, in [0, 1] (clamped).
double barPosition(const ColourBar& bar, double v);

// The grey of uncovered pixels.
inline constexpr std::array<unsigned char, 3> kUncovered{48, 48, 52};

struct Inspection {
    InspectChannel channel = InspectChannel::None;
    ColourBar bar;
    int width = 0, height = 0;
    std::vector<unsigned char> rgba;  // width x height x 4, row 0 at the top
    // The values, row 0 at the top: 3 per pixel for n, else 1 (NaN where uncovered).
    std::vector<float> values;
    int components = 1;
    std::string note;  // why there is nothing to show ("the layer is switched off"), else empty
};

// The inspection of `channel` on the view's G-buffer and its shaded frame (with AOVs for
// u and I). `layer` is the selected layer (an index in Style::layers); frame.layers'
// sourceIndex finds its AOV. The G-buffer and the AOVs must have one size.
Inspection inspect(InspectChannel channel, const image::GBuffer& gbuffer, const cpu::ShadedImage& shaded,
                   const FrameUniforms& frame, int layer);

// "κ = 0.52", "u = 37.5°", "I = 0.81", "n = (0.10, -0.32, 0.94)"; "" outside or uncovered.
std::string valueAt(const Inspection& inspection, int x, int y);

// The channel's name for menus ("n (normal)").
const char* inspectChannelName(InspectChannel channel);

}  // namespace primshade::editor
