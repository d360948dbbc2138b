// Small helpers on GL objects shared by the passes (internal to primshade::gl).
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <cstddef>
#include <vector>

#include "primshade/core/math.hpp"

namespace primshade::gl::detail {

// A Mat4d's 16 numbers in row-major order: GL's column-major storage (math.hpp).
inline std::array<float, 16> glMatrix(const Mat4d& m) {
    std::array<float, 16> out{};
    for (std::size_t r = 0; r < 4; ++r) {
        for (std::size_t c = 0; c < 4; ++c) {
            out[4 * r + c] = static_cast<float>(m[r][c]);
        }
    }
    return out;
}

// A single-level w x h texture of `format`, nearest filtering, clamped.
inline GLuint makeTexture(GLenum format, int w, int h) {
    GLuint t = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &t);
    glTextureStorage2D(t, 1, format, w, h);
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return t;
}

inline void deleteTexture(GLuint& t) {
    if (t != 0) {
        glDeleteTextures(1, &t);
        t = 0;
    }
}

inline void deleteBuffer(GLuint& b) {
    if (b != 0) {
        glDeleteBuffers(1, &b);
        b = 0;
    }
}

inline void deleteFramebuffer(GLuint& f) {
    if (f != 0) {
        glDeleteFramebuffers(1, &f);
        f = 0;
    }
}

// RGBA float image of the lower-left w x h texels of texture `t`, GL rows (row 0 bottom),
// into `data` (resized; its memory is reused from call to call).
inline void readTexture(GLuint t, int w, int h, std::vector<float>& data) {
    data.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureSubImage(t, 0, 0, 0, 0, w, h, 1, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(data.size() * sizeof(float)),
                         data.data());
}

}  // namespace primshade::gl::detail
