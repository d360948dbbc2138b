// Rasterises intensity profile plots (core/profile_plot.hpp) into display-sRGB RGBA
// images: the ramp's colour bands on a checkerboard (their alpha shows), the region
// beyond c washed out (the layer adds nothing there), the I(u) curve as an anti-aliased
// dark line, f as a blue and c as a red vertical line, labelled, with the u and I axes.
// Text uses a tiny built-in bitmap font (ASCII and the degree sign).
#pragma once

#include <vector>

#include "primshade/core/profile_plot.hpp"
#include "primshade/image/image.hpp"

namespace primshade::image {

// The marker colours (display sRGB), for legends.
inline constexpr PlotColor kPlotFalloffColor{0.10f, 0.42f, 0.85f, 1.0f};
inline constexpr PlotColor kPlotCutoffColor{0.85f, 0.12f, 0.12f, 1.0f};
inline constexpr PlotColor kPlotCurveColor{0.07f, 0.07f, 0.09f, 1.0f};

// Where drawProfilePlot puts the plot area (x = 0 at left, 1 at right; I = 0 at bottom,
// 1 at top) inside the rectangle at (x, y) of size width x height, in pixels; `scale` is
// the text and line scale (1 up to 300x150 pixels, then 2, ...).
struct PlotArea {
    float left = 0, top = 0, right = 0, bottom = 0;
    float scale = 1;
};
PlotArea profilePlotArea(int x, int y, int width, int height);

// Draws `plot` into the rectangle at (x, y) of size width x height of `image` (4
// channels, display sRGB, straight alpha), clipped to the image.
void drawProfilePlot(ImageF& image, const ProfilePlot& plot, int x, int y, int width, int height);

// The plots stacked vertically, each width x heightEach, on an opaque background.
// Throws Error for sizes below 64 x 48 or above the image limits.
ImageF rasterizeProfilePlots(const std::vector<ProfilePlot>& plots, int width, int heightEach);

}  // namespace primshade::image
