// An X-Toon 2D lookup texture of a style (Barla, Thollot, Markosian, "X-Toon: An
// Extended Toon Shader", NPAR 2006), for single-light engines: `primshade bake xtoon`.
//
// Texel (i, j) of a W x H texture holds the style's composite C (SPEC §4, over its base)
// at n.l = -1 + 2 (i + 1/2) / W across and the driver value D = (j + 1/2) / H up (j = 0
// the bottom row, OpenGL's texture v): D is the SPEC §6 depth driver (depth axis, view
// v = n) or the facing n.v (facing axis). An engine reads it as
// texture(lut, vec2(0.5 * (dot(n, l) + 1.0), D)).
//
// Exact for a style whose enabled layers are diffuse (specularity 0) with one light and
// no curvature enhancement, with curves driven by the axis' driver (or by time, frozen at
// `time`): such a layer's u is acos(n.l), so its I(u) and K(p) are the texel's. Anything
// else is approximate and named in `warnings` (layer and what is lost): highlights and
// anisotropy (they depend on the view and the tangent, baked with the light in the plane
// of n and v's complement), κ (baked as 0), a second light direction (its n.l is taken as
// the first light's), curves driven by the other per-pixel driver (at depth 0 / facing 1).
// A layer lit along the view ((0,0,1) in view space: rims, view-facing washes) keeps
// l = v, so its n.l is n.v (on the facing axis: exact where v = +Z, an orthographic
// camera; facing 1 on the depth axis), with a warning either way.
#pragma once

#include <string>
#include <vector>

#include "primshade/core/style.hpp"
#include "primshade/image/image.hpp"

namespace primshade::cpu {

enum class XtoonAxis { Depth, Facing };

struct XtoonBake {
    image::ImageF image;  // RGB, row 0 at the top (D = 1), in the style's blend space
    std::vector<std::string> warnings;
};

// Throws Error for what resolveFrame rejects (a distance driver, an anchored light).
// Preconditions: width, height >= 1.
XtoonBake bakeXtoon(const Style& input, XtoonAxis axis, int width, int height, double time = 0);

}  // namespace primshade::cpu
