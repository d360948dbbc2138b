// "show badf": the style's appearance over light and view directions (the prototype's
// BADF preview), a grid of shaded spheres computed with the library (cpu::shade).
//
// Every cell is the unit sphere seen orthographically (badfSphere: exact normals, tangents
// along the parallels around +Y, κ = 1, 4-sample coverage). The reference is the camera
// in front of the sphere (azimuth 0, elevation 0, +Y up): a view-space light is its
// direction as written, a world or object light its direction seen from that camera (an
// anchored light: the direction it has now). Then
// - row i turns every layer's light up or down by lightDeg[i] about the camera's
//   horizontal axis (+: toward +Y, the top row);
// - column j turns the camera around the sphere by viewDeg[j] of azimuth (+: to the
//   right), the lights staying in the scene, as a world light does while you orbit.
// The cell with lightDeg = viewDeg = 0 is the style as it is.
#pragma once

#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::editor {

struct BadfSettings {
    int rows = 5;
    int columns = 7;
    int cell = 48;              // pixels per cell side
    double lightSweepDeg = 60;  // rows from +sweep (top) to -sweep (bottom)
    double viewSweepDeg = 90;   // columns from -sweep (left) to +sweep (right)
    bool smooth = true;         // SPEC §4b edge smoothing
    double time = 0;            // seconds (time curves)
    bool operator==(const BadfSettings&) const = default;
};

struct BadfGrid {
    BadfSettings settings;
    std::vector<double> lightDeg;  // per row, degrees
    std::vector<double> viewDeg;   // per column, degrees
    // RGBA in the style's blend space (cpu::ShadedImage::color), columns x rows cells,
    // row 0 at the top.
    image::ImageF color;
    FrameUniforms frame;  // the centre cell's frame (blend space, background: displayBytes)
};

// The unit sphere filling `size` x `size` pixels with a margin (radius 0.45 size),
// orthographic, view space with the sphere's centre at (0, 0, -3).
image::GBuffer badfSphere(int size);

// The camera of column angle `viewDeg` (the sphere at the world origin, 3 units away).
FrameContext badfCamera(double viewDeg);

// `style` with only layer `index` (enabled), the background and base kept.
Style singleLayerStyle(const Style& style, int index);

// The grid for `style`; onlyLayer >= 0: that layer alone (singleLayerStyle). Throws Error
// where resolveFrame does (a curve the reference frame cannot evaluate).
BadfGrid computeBadf(const Style& style, const BadfSettings& settings, int onlyLayer = -1);

}  // namespace primshade::editor
