// The G-buffer passes' view arithmetic (internal to primshade::gl): the normal matrix of an
// object-to-view transform and the window rectangle a mesh's box projects to.
#pragma once

#include <array>

#include "primshade/core/math.hpp"

namespace primshade::gl::detail {

// The normal matrix of objectToView's linear part L (row vectors, math.hpp): L⁻¹ as GL's
// column-major mat3 (the column-vector matrix A = Lᵀ has the normal matrix (A⁻¹)ᵀ = L⁻¹),
// and det L (negative for a mirroring transform, which flips the winding).
struct NormalMatrix {
    float m[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double det = 0;
};
NormalMatrix normalMatrix(const Mat4d& objectToView);

// A window rectangle {x, y, w, h} in pixels (GL rows); w or h 0: empty.
using PixelRect = std::array<int, 4>;
// The intersection of a and b ({0, 0, 0, 0} where empty).
PixelRect intersect(const PixelRect& a, const PixelRect& b);

// The window rectangle {x, y, w, h} that holds a mesh of object-space box [boundsMin,
// boundsMax]: its corners projected (the convex hull of the corners' images when all are in
// front of the eye), 2 pixels of margin; {0, 0, width, height} where a corner is not in
// front of the eye. In the frame's frameWidth x frameHeight window, then moved down by
// `bottom` and kept to a width x height G-buffer (a band of the frame).
PixelRect meshRect(const float* boundsMin, const float* boundsMax, const Mat4d& objectToView, const Mat4d& projection,
                   int frameWidth, int frameHeight, int bottom, int width, int height);

}  // namespace primshade::gl::detail
