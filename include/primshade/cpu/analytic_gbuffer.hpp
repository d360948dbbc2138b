// A built-in G-buffer of analytic shapes, ray-cast exactly: the default scene of
// `primshade shade builtin:shapes`, and test and benchmark input with known geometry.
#pragma once

#include <string>

#include "primshade/image/gbuffer.hpp"

namespace primshade::cpu {

// "shapes": a sphere and a tilted torus (convex outside, concave inside the hole), in
// perspective (vertical field of view 30°), with positions, tangents along the parallels,
// analytic mean curvature normalised as SPEC §5 says (times the scene radius), and
// coverage from 4 samples per pixel. World = view (worldToCamera is the identity).
image::GBuffer analyticGBuffer(int width, int height);

}  // namespace primshade::cpu
