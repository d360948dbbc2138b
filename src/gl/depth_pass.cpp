// The view-depth pass (depth_pass.hpp).
#include "depth_pass.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <limits>
#include <string>

#include "gl_objects.hpp"
#include "primshade/core/error.hpp"
#include "view_math.hpp"

namespace primshade::gl::detail {

void ViewDepthPass::ensureTargets(int width, int height) {
    if (width == width_ && height <= height_ && fbo_ != 0) {
        return;
    }
    release();
    target_ = makeTexture(GL_R32F, width, height);
    depth_ = makeTexture(GL_DEPTH_COMPONENT32F, width, height);
    glCreateFramebuffers(1, &fbo_);
    glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, target_, 0);
    glNamedFramebufferTexture(fbo_, GL_DEPTH_ATTACHMENT, depth_, 0);
    if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        release();
        throw Error("GL view-depth framebuffer of " + std::to_string(width) + "x" + std::to_string(height) +
                    " is incomplete");
    }
    width_ = width, height_ = height;
}

void ViewDepthPass::release() {
    deleteTexture(target_);
    deleteTexture(depth_);
    deleteFramebuffer(fbo_);
    width_ = height_ = 0;
}

void ViewDepthPass::render(ProgramCache& programs, const DepthScene& scene, int width, int height, int bottom,
                           int count, int capacity, float* into) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    const auto w = static_cast<std::size_t>(width);
    if (scene.vao == 0 || scene.indexCount <= 0) {
        std::fill_n(into, w * static_cast<std::size_t>(count), kInf);
        return;
    }
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
    const int rows = std::max(count, capacity);
    if (width <= 0 || count <= 0 || width > maxSize || rows > maxSize) {
        throw Error("view-depth size " + std::to_string(width) + "x" + std::to_string(rows) +
                    " is outside what this GL context supports (1 to " + std::to_string(maxSize) + ")");
    }
    ensureTargets(width, rows);
    const GLuint program = depthProgram(programs);
    const NormalMatrix normals = normalMatrix(scene.objectToView);
    const std::array<float, 16> toView = glMatrix(scene.objectToView);
    const std::array<float, 16> projection = glMatrix(scene.projection);
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "uObjectToView"), 1, GL_FALSE, toView.data());
    glUniformMatrix3fv(glGetUniformLocation(program, "uNormalMatrix"), 1, GL_FALSE, normals.m);
    glUniformMatrix4fv(glGetUniformLocation(program, "uProjection"), 1, GL_FALSE, projection.data());
    const float far[4] = {kInf, kInf, kInf, kInf};
    const float one = 1.0f;
    glClearNamedFramebufferfv(fbo_, GL_COLOR, 0, far);
    glClearNamedFramebufferfv(fbo_, GL_DEPTH, 0, &one);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    // As renderGBuffer: the frame's viewport moved down by the band's bottom row, so each
    // pixel sees what the G-buffer pass sees there; the same depth test.
    glViewport(0, -bottom, width, height);
    const bool scissor = rows > count;
    if (scissor) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(0, 0, width, count);
    }
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glBindVertexArray(scene.vao);
    glDrawElements(GL_TRIANGLES, scene.indexCount, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_DEPTH_TEST);
    if (scissor) {
        glDisable(GL_SCISSOR_TEST);
    }
    staging_.resize(w * static_cast<std::size_t>(count));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureSubImage(target_, 0, 0, 0, 0, width, count, 1, GL_RED, GL_FLOAT,
                         static_cast<GLsizei>(staging_.size() * sizeof(float)), staging_.data());
    for (int y = 0; y < count; ++y) {  // GL rows (bottom first) to image rows (top first)
        std::memcpy(into + static_cast<std::size_t>(y) * w,
                    staging_.data() + static_cast<std::size_t>(count - 1 - y) * w, w * sizeof(float));
    }
}

}  // namespace primshade::gl::detail
