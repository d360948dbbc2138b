// gl::Renderer's state and its passes' helpers (internal to primshade::gl): renderer.cpp
// (the mesh, the G-buffer pass and its read-back, setGBuffer) and renderer_shading.cpp
// (shadows, the shading passes, the display) share it.
#pragma once

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "appearance.hpp"
#include "coverage_pass.hpp"
#include "depth_pass.hpp"
#include "gl_objects.hpp"
#include "packing.hpp"
#include "primshade/core/error.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/renderer.hpp"
#include "programs.hpp"
#include "shadow_pass.hpp"
#include "software_coverage.hpp"
#include "software_gbuffer.hpp"
#include "view_math.hpp"

namespace primshade::gl {

struct Renderer::Impl {
    Context& context;
    detail::ProgramCache& programs;
    Timings timings;

    // Mesh.
    GLuint vao = 0;
    GLuint buffers[5] = {0, 0, 0, 0, 0};  // positions, normals, tangents, curvature, indices
    GLsizei indexCount = 0;
    detail::MeshAppearance appearance;  // SPEC §4c: colours, UVs, materials, textures
    bool normalMaps = true;
    float boundsMin[3] = {0, 0, 0}, boundsMax[3] = {0, 0, 0};  // object-space box of the positions
    GLuint emptyVao = 0;                                       // full-screen triangle

    // G-buffer targets (GL rows: row 0 is the image's bottom). width x height is the
    // current G-buffer; the targets are targetWidth x targetHeight (taller for a band
    // rendered into targets made for a taller one: FrameRows::capacity).
    int width = 0, height = 0;
    int targetWidth = 0, targetHeight = 0;
    int frameHeight = 0;              // the whole frame's height: H of κ_s (SPEC §5)
    GLuint normalView = 0;            // texel 0: oct n, oct v
    GLuint tangentCover[2] = {0, 0};  // texel 1: oct t, A, κ; [1] holds κ_s
    GLuint position = 0;              // view-space P
    GLuint depth = 0;                 // depth texture (the coverage resolve reads it)
    GLuint albedo = 0;                // albedo rgb, material index (SPEC §4c), on first use
    GLuint styleTable = 0;            // R32I, material index -> style (renderShading of a FrameSet)
    bool hasAlbedo = false;           // the current G-buffer has albedo (rendered or set)
    // The rectangles (x, y, w, h, GL rows of the targets) of the colour and depth targets and
    // of the albedo target that may hold other values than their clear values (the last
    // G-buffer pass's meshRect, the whole targets when fresh or uploaded): a G-buffer pass
    // clears only those, a read-back reads only the first (every pixel outside it is
    // uncovered), and every pass reading the targets still sees cleared pixels everywhere else.
    detail::PixelRect written{}, albedoWritten{};
    // The G-buffer computed on the CPU (software_gbuffer.hpp, llvmpipe): the current one when
    // cpuGBuffer, its texels in the GL targets once uploaded (cpuUploaded). gpuWritten is
    // `written` of the GL colour and depth targets themselves (what their next clear clears).
    detail::SoftwareGBufferPass softwareGBuffer;
    bool cpuGBuffer = false, cpuUploaded = false;
    detail::PixelRect gpuWritten{};
    // SPEC §3b (shadow_pass.hpp): the amounts of the current G-buffer, an external one's
    // planes (setGBuffer), the rendered one's object-to-view and the mesh's generation.
    detail::ShadowPass shadows;
    detail::ViewDepthPass viewDepth;  // SPEC §6b line visibility (depth_pass.hpp)
    std::map<int, std::vector<float>> externalShadows;
    Mat4d shadowObjectToView = identityMatrix();
    double shadowPixelsPerUnit = 0;  // frame pixels per view-space unit at the mesh's nearest depth
    std::uint64_t meshGeneration = 0;
    // Read-back staging (GL rows), kept between frames so a sequence or the editor's view
    // allocates and clears nothing per read.
    std::vector<float> readBuffers[4];
    GLuint gbufferFbo = 0;
    GLuint fillFbo = 0;                             // the three G-buffer textures, no depth (coverage resolve)
    detail::CoveragePass coverage;                  // the multisampled coverage target (coverage_pass.hpp)
    detail::SoftwareCoveragePass softwareCoverage;  // the same on the CPU, for llvmpipe
    GLuint curvatureFbo = 0;
    GLuint shadeTarget = 0;
    // The shade target holds shadeBackground outside shadeWritten (shadeInside), unless
    // shadeSpecial (fresh, or written by a FrameSet's passes).
    bool shadeSpecial = true;
    std::array<float, 4> shadeBackground{};
    detail::PixelRect shadeWritten{};
    GLuint shadeFbo = 0;
    GLuint layerBuffer = 0;
    GLuint stopBuffer = 0;
    GLuint curveBuffer = 0;
    GLuint keyBuffer = 0;
    GLuint displayTarget = 0;  // RGBA8, the interactive view
    GLuint displayFbo = 0;
    int displayWidth = 0, displayHeight = 0;

    bool hasGBuffer = false;
    int kTexture = 0;          // which tangentCover holds the G-buffer's K
    bool screenReady = false;  // tangentCover[1] holds κ_s of the current normals
    image::GBuffer header;     // header attributes for readBackGBuffer
    bool rendered = false;     // header came from renderGBuffer
    ShadingProgram shadingProgram = ShadingProgram::Specialized;

    Impl(Context& c) : context(c), programs(c.programCache()) {}

    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;
    Impl(Impl&&) = delete;
    Impl& operator=(Impl&&) = delete;
    ~Impl() {
        context.makeCurrent();
        releaseTargets();
        if (vao != 0) {
            glDeleteVertexArrays(1, &vao);
        }
        for (GLuint& b : buffers) {
            detail::deleteBuffer(b);
        }
        appearance.release();
        if (emptyVao != 0) {
            glDeleteVertexArrays(1, &emptyVao);
        }
        detail::deleteBuffer(layerBuffer);
        detail::deleteBuffer(stopBuffer);
        detail::deleteBuffer(curveBuffer);
        detail::deleteBuffer(keyBuffer);
        detail::deleteTexture(displayTarget);
        detail::deleteFramebuffer(displayFbo);
        detail::deleteTexture(styleTable);
        shadows.release();
        viewDepth.release();
    }

    void ensureDisplay(int w, int h) {
        if (w == displayWidth && h == displayHeight && displayTarget != 0) {
            return;
        }
        detail::deleteTexture(displayTarget);
        detail::deleteFramebuffer(displayFbo);
        displayTarget = detail::makeTexture(GL_RGBA8, w, h);
        glTextureParameteri(displayTarget, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(displayTarget, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glCreateFramebuffers(1, &displayFbo);
        glNamedFramebufferTexture(displayFbo, GL_COLOR_ATTACHMENT0, displayTarget, 0);
        displayWidth = w, displayHeight = h;
    }

    // The albedo target of the targets' size, attached as the fourth colour target of the
    // G-buffer and rim-fill framebuffers.
    void ensureAlbedoTarget() {
        if (albedo != 0) {
            return;
        }
        albedo = detail::makeTexture(GL_RGBA32F, targetWidth, targetHeight);
        albedoWritten = {0, 0, targetWidth, targetHeight};
        glNamedFramebufferTexture(gbufferFbo, GL_COLOR_ATTACHMENT3, albedo, 0);
        glNamedFramebufferTexture(fillFbo, GL_COLOR_ATTACHMENT3, albedo, 0);
    }

    // The G-buffer and rim-fill framebuffers write 3 targets, or 4 with the albedo.
    void setGBufferTargets(bool withAlbedo) {  // NOLINT(readability-make-member-function-const): changes GL state
        const GLenum draw[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
        glNamedFramebufferDrawBuffers(gbufferFbo, withAlbedo ? 4 : 3, draw);
        glNamedFramebufferDrawBuffers(fillFbo, withAlbedo ? 4 : 3, draw);
    }

    void releaseTargets() {
        detail::deleteTexture(albedo);
        detail::deleteTexture(normalView);
        detail::deleteTexture(tangentCover[0]);
        detail::deleteTexture(tangentCover[1]);
        detail::deleteTexture(position);
        detail::deleteTexture(shadeTarget);
        detail::deleteTexture(depth);
        detail::deleteFramebuffer(gbufferFbo);
        detail::deleteFramebuffer(fillFbo);
        coverage.release();
        softwareCoverage.release();
        detail::deleteFramebuffer(curvatureFbo);
        detail::deleteFramebuffer(shadeFbo);
        width = height = 0;
        targetWidth = targetHeight = 0;
    }

    // Targets for a w x h G-buffer: exactly that size, or (capacity > 0, a band) at least
    // w x max(h, capacity), reusing taller targets of the same width.
    void ensureTargets(int w, int h, int capacity = 0) {
        GLint maxSize = 0;
        glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
        const int rows = std::max(h, capacity);
        if (w <= 0 || h <= 0 || w > maxSize || rows > maxSize) {
            throw Error("G-buffer size " + std::to_string(w) + "x" + std::to_string(rows) +
                        " is outside what this GL context supports (1 to " + std::to_string(maxSize) + ")");
        }
        if (w == targetWidth && (capacity > 0 ? rows <= targetHeight : rows == targetHeight)) {
            width = w, height = h;
            return;
        }
        releaseTargets();
        width = w, height = h;
        targetWidth = w, targetHeight = rows;
        h = rows;
        normalView = detail::makeTexture(GL_RGBA32F, w, h);
        tangentCover[0] = detail::makeTexture(GL_RGBA32F, w, h);
        position = detail::makeTexture(GL_RGBA32F, w, h);
        depth = detail::makeTexture(GL_DEPTH_COMPONENT32F, w, h);
        written = gpuWritten = {0, 0, w, h};

        glCreateFramebuffers(1, &gbufferFbo);
        glNamedFramebufferTexture(gbufferFbo, GL_COLOR_ATTACHMENT0, normalView, 0);
        glNamedFramebufferTexture(gbufferFbo, GL_COLOR_ATTACHMENT1, tangentCover[0], 0);
        glNamedFramebufferTexture(gbufferFbo, GL_COLOR_ATTACHMENT2, position, 0);
        glNamedFramebufferTexture(gbufferFbo, GL_DEPTH_ATTACHMENT, depth, 0);
        const GLenum draw3[] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
        glNamedFramebufferDrawBuffers(gbufferFbo, 3, draw3);
        glCreateFramebuffers(1, &fillFbo);
        glNamedFramebufferTexture(fillFbo, GL_COLOR_ATTACHMENT0, normalView, 0);
        glNamedFramebufferTexture(fillFbo, GL_COLOR_ATTACHMENT1, tangentCover[0], 0);
        glNamedFramebufferTexture(fillFbo, GL_COLOR_ATTACHMENT2, position, 0);
        glNamedFramebufferDrawBuffers(fillFbo, 3, draw3);
        for (GLuint fbo : {gbufferFbo, fillFbo}) {
            checkComplete(fbo);
        }
    }

    void checkComplete(GLuint fbo) {
        if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
            const std::string size = std::to_string(targetWidth) + "x" + std::to_string(targetHeight);
            releaseTargets();
            throw Error("GL framebuffer of " + size + " is incomplete");
        }
    }

    // The G-buffer pass's clears (the SPEC §7 read-back's uncovered texels: 0, no tangent,
    // depth 1), inside the written rectangles only: outside them the targets hold these
    // values already. A scissored clear is a draw on llvmpipe; the whole targets clear faster.
    void clearWritten(bool withAlbedo) {
        const float zero[4] = {0, 0, 0, 0};
        const float noTangent[4] = {detail::kNoTangent, detail::kNoTangent, 0, 0};
        const float one = 1.0f;
        glBindFramebuffer(GL_FRAMEBUFFER, gbufferFbo);  // the G-buffer pass draws into it next
        const auto inside = [this](const detail::PixelRect& r, const auto& clear) {
            if (r[2] <= 0 || r[3] <= 0) {
                return;
            }
            const bool whole = r == detail::PixelRect{0, 0, targetWidth, targetHeight};
            if (!whole) {
                glEnable(GL_SCISSOR_TEST);
                glScissor(r[0], r[1], r[2], r[3]);
            }
            clear();
            glDisable(GL_SCISSOR_TEST);
        };
        inside(gpuWritten, [&] {
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 0, zero);
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 1, noTangent);
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 2, zero);
            glClearNamedFramebufferfv(gbufferFbo, GL_DEPTH, 0, &one);
        });
        gpuWritten = {};
        if (withAlbedo) {  // the fourth draw buffer (setGBufferTargets)
            inside(albedoWritten, [&] { glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 3, zero); });
            albedoWritten = {};
        }
    }

    // A G-buffer computed on the CPU into the GL targets, for a pass that reads them: the
    // targets cleared where they were written, then the CPU's texels of its rectangle.
    void ensureGpuGBuffer() {
        if (!cpuGBuffer || cpuUploaded) {
            return;
        }
        if (hasAlbedo) {  // SPEC §4c: the fourth target
            ensureAlbedoTarget();
        }
        setGBufferTargets(hasAlbedo);
        clearWritten(hasAlbedo);
        softwareGBuffer.upload(normalView, tangentCover[0], position, hasAlbedo ? albedo : 0u);
        gpuWritten = softwareGBuffer.rect();
        if (hasAlbedo) {
            albedoWritten = softwareGBuffer.rect();
        }
        cpuUploaded = true;
    }

    // The κ_s target (tangentCover[1]) and the shading pass's target, of the targets' size,
    // made on first use: a frame that needs neither (object κ, the C++ engine) touches no
    // memory for them (fresh pages cost more than the work on them on llvmpipe).
    void ensureCurvatureTarget() {
        if (curvatureFbo != 0) {
            return;
        }
        tangentCover[1] = detail::makeTexture(GL_RGBA32F, targetWidth, targetHeight);
        glCreateFramebuffers(1, &curvatureFbo);
        glNamedFramebufferTexture(curvatureFbo, GL_COLOR_ATTACHMENT0, tangentCover[1], 0);
        checkComplete(curvatureFbo);
    }
    void ensureShadeTarget() {
        if (shadeFbo != 0) {
            return;
        }
        shadeTarget = detail::makeTexture(GL_RGBA32F, targetWidth, targetHeight);
        shadeSpecial = true;
        glCreateFramebuffers(1, &shadeFbo);
        glNamedFramebufferTexture(shadeFbo, GL_COLOR_ATTACHMENT0, shadeTarget, 0);
        checkComplete(shadeFbo);
    }

    // A full-screen pass: one triangle (0,0), (2W,0), (0,2H) in window pixels, inside a
    // 2W x 2H viewport, so that no clipper splits it and no triangle edge crosses the
    // image (the framebuffer keeps only W x H). An edge inside the image would split
    // 2x2 quads, and their helper fragments break the SPEC §4b derivatives on llvmpipe.
    void drawFullscreen(GLuint program, GLuint fbo) const {
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        GLint maxViewport[2] = {0, 0};
        glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
        glViewport(0, 0, std::min(2 * width, maxViewport[0]), std::min(2 * height, maxViewport[1]));
        glDisable(GL_DEPTH_TEST);
        glDisable(GL_BLEND);
        glDisable(GL_CULL_FACE);
        glUseProgram(program);
        glBindVertexArray(emptyVao);
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }

    // The window rectangle that holds the mesh in the current G-buffer (view_math.hpp).
    detail::PixelRect meshRect(const Mat4d& objectToView, const Mat4d& projection, int fullWidth, int fullHeight,
                               int bottom) const {
        return detail::meshRect(boundsMin, boundsMax, objectToView, projection, fullWidth, fullHeight, bottom, width,
                                height);
    }

    // One shading pass of `frame` into the shade target (renderShading): every pixel, or
    // (style >= 0, a FrameSet) the pixels of that style (shade.frag.glsl).
    void shadingPass(const FrameUniforms& frame, bool smooth, bool screen, int style) {
        ensureGpuGBuffer();
        const ShadingProgram kind = detail::usableProgram(programs, shadingProgram, frame);
        const GLuint program =
            detail::shadeProgram(programs, kind, frame, smooth, &timings.shadeCompileMs, style >= 0, shadows.source());
        timings.shadingProgram = kind;
        glUseProgram(program);
        if (kind != ShadingProgram::Specialized) {
            const GLuint blocks[4] = {layerBuffer, stopBuffer, curveBuffer, keyBuffer};
            detail::uploadFrameBlocks(kind, frame, program, blocks);
        }
        glUniform4fv(glGetUniformLocation(program, "uBase"), 1, frame.base);
        glUniform4fv(glGetUniformLocation(program, "uBackground"), 1, frame.background);
        glUniform1i(glGetUniformLocation(program, "uTransparent"), frame.transparent != 0 ? 1 : 0);
        glUniform1f(glGetUniformLocation(program, "uCurvatureScale"), frame.curvatureScale);
        glUniform1i(glGetUniformLocation(program, "uNeedsDepth"), frame.needsDepth ? 1 : 0);
        glUniform1f(glGetUniformLocation(program, "uDepthNear"), frame.depthNear);
        glUniform1f(glGetUniformLocation(program, "uDepthScale"), frame.depthScale);
        // SPEC §4c: the albedo and material planes, the style's use of them, this pass's style.
        glUniform1i(glGetUniformLocation(program, "uHasAlbedo"), hasAlbedo ? 1 : 0);
        glUniform1i(glGetUniformLocation(program, "uBaseFromAlbedo"), frame.baseFromAlbedo != 0 ? 1 : 0);
        glUniform1i(glGetUniformLocation(program, "uNeedsAlbedo"), frame.needsAlbedo ? 1 : 0);
        glUniform1i(glGetUniformLocation(program, "uAlbedoSrgb"),
                    static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Srgb ? 1 : 0);
        glUniform1i(glGetUniformLocation(program, "uStyle"), style);
        glBindTextureUnit(3, hasAlbedo ? albedo : 0);
        glBindTextureUnit(7, style >= 0 ? styleTable : 0);
        shadows.bind(program, detail::castsShadows(frame));  // SPEC §3b: the maps and their lookup, or the amounts
        glBindTextureUnit(0, normalView);
        glBindTextureUnit(1, tangentCover[screen ? 1 : kTexture]);
        glBindTextureUnit(2, position);
        ensureShadeTarget();
        if (style < 0) {
            shadeInside(frame, program);
        } else {
            shadeSpecial = true;  // a FrameSet's passes write every pixel of their style
            drawFullscreen(program, shadeFbo);
        }
        shadows.unbind();
    }

    // One style's shading pass inside the written rectangle only: every pixel outside it is
    // uncovered (A = 0), which shade.frag writes as overBackground(background, transparent,
    // 0, 0): the background's rgb with alpha 1, or 0 where transparent. The shade target
    // holds that value outside shadeWritten; a frame with another value clears it whole.
    void shadeInside(const FrameUniforms& frame, GLuint program) {
        const bool transparent = frame.transparent != 0;
        const std::array<float, 4> background =
            transparent ? std::array<float, 4>{0, 0, 0, 0}
                        : std::array<float, 4>{frame.background[0], frame.background[1], frame.background[2], 1.0f};
        const detail::PixelRect inside = detail::intersect(written, {0, 0, width, height});
        glDisable(GL_SCISSOR_TEST);
        if (shadeSpecial || background != shadeBackground) {
            glClearNamedFramebufferfv(shadeFbo, GL_COLOR, 0, background.data());
        } else if (detail::intersect(shadeWritten, inside) != shadeWritten) {  // not inside this frame's
            glEnable(GL_SCISSOR_TEST);
            glScissor(shadeWritten[0], shadeWritten[1], shadeWritten[2], shadeWritten[3]);
            glClearNamedFramebufferfv(shadeFbo, GL_COLOR, 0, background.data());
        }
        shadeSpecial = false, shadeBackground = background, shadeWritten = inside;
        if (inside[2] > 0 && inside[3] > 0) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(inside[0], inside[1], inside[2], inside[3]);
            drawFullscreen(program, shadeFbo);
        }
        glDisable(GL_SCISSOR_TEST);
    }

    void computeScreenCurvature() {
        ensureGpuGBuffer();
        const GLuint program = detail::screenCurvatureProgram(programs);
        ensureCurvatureTarget();
        glProgramUniform1f(program, glGetUniformLocation(program, "uHalfHeight"),
                           0.5f * static_cast<float>(frameHeight));
        glBindTextureUnit(0, normalView);
        glBindTextureUnit(1, tangentCover[0]);
        glBindTextureUnit(2, position);
        drawFullscreen(program, curvatureFbo);
        screenReady = true;
    }
};

}  // namespace primshade::gl
