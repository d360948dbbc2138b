// The coverage pass (coverage_pass.hpp).
#include "coverage_pass.hpp"

#include <algorithm>
#include <string>

#include "gl_objects.hpp"
#include "primshade/core/error.hpp"

namespace primshade::gl::detail {

void CoveragePass::ensure(const std::string& renderer, int samples, int width, int height) {
    if (samples == samples_ && width == width_ && height == height_ && target_ != 0) {
        return;
    }
    release();
    GLint maxSamples = 0, maxColorSamples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    glGetIntegerv(GL_MAX_COLOR_TEXTURE_SAMPLES, &maxColorSamples);
    const int most = std::min(maxSamples, maxColorSamples);
    if (samples > most) {
        throw Error("coverage samples " + std::to_string(samples) + ": this OpenGL (" + renderer +
                    ") supports at most " + std::to_string(most));
    }
    glCreateTextures(GL_TEXTURE_2D_MULTISAMPLE, 1, &target_);
    glTextureStorage2DMultisample(target_, samples, GL_R8, width, height, GL_TRUE);
    glCreateFramebuffers(1, &fbo_);
    glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, target_, 0);
    if (glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        release();
        throw Error("GL coverage framebuffer of " + std::to_string(width) + "x" + std::to_string(height) + " with " +
                    std::to_string(samples) + " samples is incomplete");
    }
    samples_ = samples, width_ = width, height_ = height;
}

void CoveragePass::draw(const CoverageDraw& d, const PixelRect& rect) const {
    const float zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(fbo_, GL_COLOR, 0, zero);
    if (rect[2] <= 0 || rect[3] <= 0) {
        return;
    }
    glUseProgram(d.program);
    glUniformMatrix4fv(glGetUniformLocation(d.program, "uObjectToView"), 1, GL_FALSE, d.objectToView);
    glUniformMatrix3fv(glGetUniformLocation(d.program, "uNormalMatrix"), 1, GL_FALSE, d.normalMatrix);
    glUniformMatrix4fv(glGetUniformLocation(d.program, "uProjection"), 1, GL_FALSE, d.projection);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
    glViewport(0, -d.bottom, d.frameWidth, d.frameHeight);
    glEnable(GL_SCISSOR_TEST);  // after the clear; rows of a taller target above a band stay uncovered
    glScissor(rect[0], rect[1], rect[2], rect[3]);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_MULTISAMPLE);
    glBindVertexArray(d.vao);
    glDrawElements(GL_TRIANGLES, d.indexCount, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_SCISSOR_TEST);
}

void CoveragePass::release() {
    deleteTexture(target_);
    deleteFramebuffer(fbo_);
    samples_ = width_ = height_ = 0;
}

void fillCoverageRim(const RimFill& f, const PixelRect& rect) {
    if (rect[2] <= 0 || rect[3] <= 0) {
        return;
    }
    glTextureBarrier();  // the G-buffer pass's writes, read below through samplers
    glBindTextureUnit(0, f.normalView);
    glBindTextureUnit(1, f.tangentCover);
    glBindTextureUnit(2, f.position);
    glBindTextureUnit(3, f.depth);
    glBindTextureUnit(4, f.coverage);
    if (f.albedo != 0) {
        glBindTextureUnit(5, f.albedo);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, f.fbo);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect[0], rect[1], rect[2], rect[3]);
    glUseProgram(f.program);
    if (f.pointsVao != 0) {
        // One-pixel points at the pixel centres: each of their pixels, no other.
        glViewport(0, 0, f.width, f.height);
        glUniform2f(glGetUniformLocation(f.program, "uSize"), static_cast<float>(f.width),
                    static_cast<float>(f.height));
        glBindVertexArray(f.pointsVao);
        if (f.points > 0) {
            glDrawArrays(GL_POINTS, 0, f.points);
        }
    } else {
        GLint maxViewport[2] = {0, 0};
        glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
        glViewport(0, 0, std::min(2 * f.width, maxViewport[0]), std::min(2 * f.height, maxViewport[1]));
        glBindVertexArray(f.emptyVao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
    glDisable(GL_SCISSOR_TEST);
    glTextureBarrier();
    glBindTextureUnit(3, 0);
    glBindTextureUnit(4, 0);
}

}  // namespace primshade::gl::detail
