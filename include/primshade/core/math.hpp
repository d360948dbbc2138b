// Small double-precision matrix helpers for cameras and transforms.
//
// Convention: row vectors, as OpenEXR's worldToCamera: p' = p * M, m[row][col]; the
// translation is in row 3. The 16 numbers in row-major order are exactly OpenGL's
// column-major storage of the equivalent column-vector matrix, so a Mat4d can be handed
// to glUniformMatrix4 (after conversion to float) without transposing.
#pragma once

#include <array>

namespace primshade {

using Mat4d = std::array<std::array<double, 4>, 4>;
using Vec3d = std::array<double, 3>;

Mat4d identityMatrix();
// a then b: p * (a * b) = (p * a) * b.
Mat4d multiply(const Mat4d& a, const Mat4d& b);
// The inverse of an affine matrix (last column 0, 0, 0, 1). Precondition: invertible.
Mat4d affineInverse(const Mat4d& m);
Vec3d transformPoint(const Vec3d& p, const Mat4d& m);
Vec3d transformDirection(const Vec3d& v, const Mat4d& m);  // linear part only

double dot(const Vec3d& a, const Vec3d& b);
Vec3d cross(const Vec3d& a, const Vec3d& b);
Vec3d normalized(const Vec3d& v);  // Precondition: |v| > 0

}  // namespace primshade
