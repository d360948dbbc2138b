// The G-buffer passes' view arithmetic (view_math.hpp).
#include "view_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace primshade::gl::detail {

NormalMatrix normalMatrix(const Mat4d& objectToView) {
    double L[3][3];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            L[r][c] = objectToView[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        }
    }
    NormalMatrix out;
    const double det = L[0][0] * (L[1][1] * L[2][2] - L[1][2] * L[2][1]) -
                       L[0][1] * (L[1][0] * L[2][2] - L[1][2] * L[2][0]) +
                       L[0][2] * (L[1][0] * L[2][1] - L[1][1] * L[2][0]);
    out.det = det;
    // inv = L⁻¹ (adjugate / det), row-major.
    double inv[3][3];
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) {
            const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
            inv[r][c] = (L[r1][c1] * L[r2][c2] - L[r1][c2] * L[r2][c1]) / det;
        }
    }
    // GL takes columns: column c of L⁻¹ is inv[0..2][c].
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) {
            out.m[3 * c + r] = static_cast<float>(inv[r][c]);
        }
    }
    return out;
}

PixelRect intersect(const PixelRect& a, const PixelRect& b) {
    const int x0 = std::max(a[0], b[0]), y0 = std::max(a[1], b[1]);
    const int x1 = std::min(a[0] + a[2], b[0] + b[2]), y1 = std::min(a[1] + a[3], b[1] + b[3]);
    if (x1 <= x0 || y1 <= y0) {
        return {0, 0, 0, 0};
    }
    return {x0, y0, x1 - x0, y1 - y0};
}

PixelRect meshRect(const float* boundsMin, const float* boundsMax, const Mat4d& objectToView, const Mat4d& projection,
                   int frameWidth, int frameHeight, int bottom, int width, int height) {
    const PixelRect whole{0, 0, width, height};
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int corner = 0; corner < 8; ++corner) {
        const double p[4] = {(corner & 1) != 0 ? boundsMax[0] : boundsMin[0],
                             (corner & 2) != 0 ? boundsMax[1] : boundsMin[1],
                             (corner & 4) != 0 ? boundsMax[2] : boundsMin[2], 1.0};
        double view[4] = {0, 0, 0, 0}, clip[4] = {0, 0, 0, 0};
        for (std::size_t c = 0; c < 4; ++c) {
            for (std::size_t r = 0; r < 4; ++r) {
                view[c] += p[r] * objectToView[r][c];  // row vectors (math.hpp)
            }
        }
        for (std::size_t c = 0; c < 4; ++c) {
            for (std::size_t r = 0; r < 4; ++r) {
                clip[c] += view[r] * projection[r][c];
            }
        }
        if (!(clip[3] > 1e-9)) {
            return whole;
        }
        const double wx = (clip[0] / clip[3] * 0.5 + 0.5) * frameWidth;
        const double wy = (clip[1] / clip[3] * 0.5 + 0.5) * frameHeight - bottom;
        lo[0] = std::min(lo[0], wx), hi[0] = std::max(hi[0], wx);
        lo[1] = std::min(lo[1], wy), hi[1] = std::max(hi[1], wy);
    }
    const auto clampTo = [](double v, int n) { return static_cast<int>(std::clamp(v, 0.0, static_cast<double>(n))); };
    const int x0 = clampTo(std::floor(lo[0]) - 2, width), x1 = clampTo(std::ceil(hi[0]) + 2, width);
    const int y0 = clampTo(std::floor(lo[1]) - 2, height), y1 = clampTo(std::ceil(hi[1]) + 2, height);
    return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace primshade::gl::detail
