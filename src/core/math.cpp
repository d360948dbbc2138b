#include "primshade/core/math.hpp"

#include <cmath>

namespace primshade {

Mat4d identityMatrix() {
    Mat4d m{};
    for (std::size_t i = 0; i < 4; ++i) {
        m[i][i] = 1.0;
    }
    return m;
}

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
    Mat4d out{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            double s = 0;
            for (std::size_t k = 0; k < 4; ++k) {
                s += a[r][k] * b[k][c];
            }
            out[r][c] = s;
        }
    }
    return out;
}

Mat4d affineInverse(const Mat4d& m) {
    // Row-vector affine: p' = p L + t, with L the upper 3x3 and t row 3.
    const double a = m[0][0], b = m[0][1], c = m[0][2];
    const double d = m[1][0], e = m[1][1], f = m[1][2];
    const double g = m[2][0], h = m[2][1], i = m[2][2];
    const double A = e * i - f * h, B = -(d * i - f * g), C = d * h - e * g;
    const double det = a * A + b * B + c * C;
    const double inv = 1.0 / det;
    Mat4d out{};
    out[0][0] = A * inv;
    out[1][0] = B * inv;
    out[2][0] = C * inv;
    out[0][1] = -(b * i - c * h) * inv;
    out[1][1] = (a * i - c * g) * inv;
    out[2][1] = -(a * h - b * g) * inv;
    out[0][2] = (b * f - c * e) * inv;
    out[1][2] = -(a * f - c * d) * inv;
    out[2][2] = (a * e - b * d) * inv;
    for (std::size_t col = 0; col < 3; ++col) {
        out[3][col] = -(m[3][0] * out[0][col] + m[3][1] * out[1][col] + m[3][2] * out[2][col]);
    }
    out[3][3] = 1.0;
    return out;
}

Vec3d transformPoint(const Vec3d& p, const Mat4d& m) {
    Vec3d out{};
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = p[0] * m[0][c] + p[1] * m[1][c] + p[2] * m[2][c] + m[3][c];
    }
    return out;
}

Vec3d transformDirection(const Vec3d& v, const Mat4d& m) {
    Vec3d out{};
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = v[0] * m[0][c] + v[1] * m[1][c] + v[2] * m[2][c];
    }
    return out;
}

double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec3d normalized(const Vec3d& v) {
    const double len = std::sqrt(dot(v, v));
    return {v[0] / len, v[1] / len, v[2] / len};
}

}  // namespace primshade
