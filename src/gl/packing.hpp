// C++ side of src/shaders/packing.glsl (internal): the same octahedral code, so that
// setGBuffer packs and readBackGBuffer unpacks exactly what the shaders write and read.
#pragma once

#include <algorithm>
#include <cmath>

namespace primshade::gl::detail {

inline constexpr float kNoTangent = 4.0f;  // packing.glsl's "no tangent" marker

struct Oct {
    float x = 0, y = 0;
};

// Precondition: (x, y, z) unit length (or at least non-zero).
inline Oct octEncode(float x, float y, float z) {
    const float s = std::abs(x) + std::abs(y) + std::abs(z);
    x /= s, y /= s, z /= s;
    if (z < 0.0f) {
        const float ex = (1.0f - std::abs(y)) * (x >= 0.0f ? 1.0f : -1.0f);
        const float ey = (1.0f - std::abs(x)) * (y >= 0.0f ? 1.0f : -1.0f);
        return {ex, ey};
    }
    return {x, y};
}

// The unit vector of an octahedral code, into out[3].
inline void octDecode(float ex, float ey, float* out) {
    float x = ex, y = ey;
    const float z = 1.0f - std::abs(ex) - std::abs(ey);
    const float t = std::max(-z, 0.0f);
    x += x >= 0.0f ? -t : t;
    y += y >= 0.0f ? -t : t;
    const float inv = 1.0f / std::sqrt(x * x + y * y + z * z);
    out[0] = x * inv, out[1] = y * inv, out[2] = z * inv;
}

}  // namespace primshade::gl::detail
