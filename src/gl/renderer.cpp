// The G-buffer, screen-curvature and shading passes (SPEC §2–§5, §7) on OpenGL 4.5.
#include "primshade/gl/renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <tbb/parallel_for.h>

#include "appearance.hpp"
#include "coverage_pass.hpp"
#include "depth_pass.hpp"
#include "gbuffer_pack.hpp"
#include "gl_objects.hpp"
#include "packing.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/gl/context.hpp"
#include "programs.hpp"
#include "shadow_pass.hpp"
#include "software_coverage.hpp"
#include "view_math.hpp"

namespace primshade::gl {
using detail::deleteBuffer;
using detail::deleteFramebuffer;
using detail::deleteTexture;
using detail::glMatrix;
using detail::makeTexture;
using detail::readTexture;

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
            deleteBuffer(b);
        }
        appearance.release();
        if (emptyVao != 0) {
            glDeleteVertexArrays(1, &emptyVao);
        }
        deleteBuffer(layerBuffer);
        deleteBuffer(stopBuffer);
        deleteBuffer(curveBuffer);
        deleteBuffer(keyBuffer);
        deleteTexture(displayTarget);
        deleteFramebuffer(displayFbo);
        deleteTexture(styleTable);
        shadows.release();
        viewDepth.release();
    }

    void ensureDisplay(int w, int h) {
        if (w == displayWidth && h == displayHeight && displayTarget != 0) {
            return;
        }
        deleteTexture(displayTarget);
        deleteFramebuffer(displayFbo);
        displayTarget = makeTexture(GL_RGBA8, w, h);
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
        albedo = makeTexture(GL_RGBA32F, targetWidth, targetHeight);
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
        deleteTexture(albedo);
        deleteTexture(normalView);
        deleteTexture(tangentCover[0]);
        deleteTexture(tangentCover[1]);
        deleteTexture(position);
        deleteTexture(shadeTarget);
        deleteTexture(depth);
        deleteFramebuffer(gbufferFbo);
        deleteFramebuffer(fillFbo);
        coverage.release();
        softwareCoverage.release();
        deleteFramebuffer(curvatureFbo);
        deleteFramebuffer(shadeFbo);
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
        normalView = makeTexture(GL_RGBA32F, w, h);
        tangentCover[0] = makeTexture(GL_RGBA32F, w, h);
        position = makeTexture(GL_RGBA32F, w, h);
        depth = makeTexture(GL_DEPTH_COMPONENT32F, w, h);
        written = {0, 0, w, h};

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
        inside(written, [&] {
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 0, zero);
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 1, noTangent);
            glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 2, zero);
            glClearNamedFramebufferfv(gbufferFbo, GL_DEPTH, 0, &one);
        });
        written = {};
        if (withAlbedo) {  // the fourth draw buffer (setGBufferTargets)
            inside(albedoWritten, [&] { glClearNamedFramebufferfv(gbufferFbo, GL_COLOR, 3, zero); });
            albedoWritten = {};
        }
    }

    // The κ_s target (tangentCover[1]) and the shading pass's target, of the targets' size,
    // made on first use: a frame that needs neither (object κ, the C++ engine) touches no
    // memory for them (fresh pages cost more than the work on them on llvmpipe).
    void ensureCurvatureTarget() {
        if (curvatureFbo != 0) {
            return;
        }
        tangentCover[1] = makeTexture(GL_RGBA32F, targetWidth, targetHeight);
        glCreateFramebuffers(1, &curvatureFbo);
        glNamedFramebufferTexture(curvatureFbo, GL_COLOR_ATTACHMENT0, tangentCover[1], 0);
        checkComplete(curvatureFbo);
    }
    void ensureShadeTarget() {
        if (shadeFbo != 0) {
            return;
        }
        shadeTarget = makeTexture(GL_RGBA32F, targetWidth, targetHeight);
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

Renderer::Renderer(Context& context) : impl_(std::make_unique<Impl>(context)) {
    context.makeCurrent();
    const bool wasCompiled = impl_->programs.compiled;
    detail::ensurePrograms(impl_->programs);
    impl_->timings.compileMs = wasCompiled ? 0.0 : impl_->programs.compileMs;
    glCreateVertexArrays(1, &impl_->emptyVao);
    glCreateBuffers(1, &impl_->layerBuffer);
    glCreateBuffers(1, &impl_->stopBuffer);
    glCreateBuffers(1, &impl_->curveBuffer);
    glCreateBuffers(1, &impl_->keyBuffer);
}

Renderer::~Renderer() = default;

const Renderer::Timings& Renderer::lastTimings() const { return impl_->timings; }

void Renderer::setMesh(const geometry::Mesh& mesh) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    ++m.meshGeneration;
    const std::size_t n = mesh.vertexCount();
    if (mesh.indices.size() > static_cast<std::size_t>(std::numeric_limits<GLsizei>::max())) {
        throw Error("mesh has too many indices for GL: " + std::to_string(mesh.indices.size()));
    }
    if (m.vao == 0) {
        glCreateVertexArrays(1, &m.vao);
        glCreateBuffers(5, m.buffers);
    }
    const std::vector<float> zeros3(mesh.normals.size() == 3 * n && mesh.tangents.size() == 3 * n ? 0 : 3 * n, 0.0f);
    const std::vector<float> zeros1(mesh.curvature.size() == n ? 0 : n, 0.0f);
    const auto upload = [](GLuint buffer, const void* data, std::size_t bytes) {
        // A zero-sized store is valid GL; keep at least 4 bytes so the binding is usable.
        static const float dummy = 0.0f;
        glNamedBufferData(buffer, static_cast<GLsizeiptr>(std::max<std::size_t>(bytes, 4)), bytes > 0 ? data : &dummy,
                          GL_STATIC_DRAW);
    };
    upload(m.buffers[0], mesh.positions.data(), 3 * n * sizeof(float));
    upload(m.buffers[1], mesh.normals.size() == 3 * n ? mesh.normals.data() : zeros3.data(), 3 * n * sizeof(float));
    upload(m.buffers[2], mesh.tangents.size() == 3 * n ? mesh.tangents.data() : zeros3.data(), 3 * n * sizeof(float));
    upload(m.buffers[3], mesh.curvature.size() == n ? mesh.curvature.data() : zeros1.data(), n * sizeof(float));
    upload(m.buffers[4], mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    const GLint sizes[4] = {3, 3, 3, 1};
    for (GLuint i = 0; i < 4; ++i) {
        glVertexArrayVertexBuffer(m.vao, i, m.buffers[i], 0, sizes[i] * static_cast<GLsizei>(sizeof(float)));
        glVertexArrayAttribFormat(m.vao, i, sizes[i], GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(m.vao, i, i);
        glEnableVertexArrayAttrib(m.vao, i);
    }
    glVertexArrayElementBuffer(m.vao, m.buffers[4]);
    m.indexCount = static_cast<GLsizei>(mesh.indices.size());
    m.appearance.set(mesh, m.vao, m.buffers[4]);
    m.softwareCoverage.setMesh(mesh.positions, mesh.indices);
    for (std::size_t c = 0; c < 3; ++c) {
        m.boundsMin[c] = std::numeric_limits<float>::infinity();
        m.boundsMax[c] = -std::numeric_limits<float>::infinity();
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            m.boundsMin[c] = std::min(m.boundsMin[c], mesh.positions[3 * i + c]);
            m.boundsMax[c] = std::max(m.boundsMax[c], mesh.positions[3 * i + c]);
        }
    }
}

void Renderer::renderGBuffer(const Camera& camera, const Mat4d& objectToWorld, int width, int height,
                             CurvatureSource source, int coverageSamples) {
    renderGBuffer(camera, objectToWorld, width, height, FrameRows{0, height, 0}, source, coverageSamples);
}

void Renderer::renderGBuffer(const Camera& camera, const Mat4d& objectToWorld, int width, int height, FrameRows rows,
                             CurvatureSource source, int coverageSamples) {
    Impl& m = *impl_;
    if (rows.bottom < 0 || rows.count < 1 || rows.bottom + rows.count > height || rows.capacity < 0) {
        throw Error("renderGBuffer: rows " + std::to_string(rows.bottom) + " to " +
                    std::to_string(rows.bottom + rows.count) + " are not inside the frame's " + std::to_string(height));
    }
    m.context.makeCurrent();
    GLint maxViewport[2] = {0, 0};
    GLfloat bounds[2] = {0, 0};
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, maxViewport);
    glGetFloatv(GL_VIEWPORT_BOUNDS_RANGE, bounds);
    if (width > maxViewport[0] || height > maxViewport[1] || -static_cast<float>(rows.bottom) < bounds[0]) {
        throw Error("a frame of " + std::to_string(width) + "x" + std::to_string(height) +
                    " is beyond this GL context's viewport (at most " + std::to_string(maxViewport[0]) + "x" +
                    std::to_string(maxViewport[1]) + ")");
    }
    m.hasGBuffer = false;
    m.ensureTargets(width, rows.count, rows.capacity);
    m.frameHeight = height;
    const auto start = SteadyClock::now();

    const Mat4d objectToView = multiply(objectToWorld, camera.worldToCamera);
    const detail::NormalMatrix normals = detail::normalMatrix(objectToView);
    const float* normalMatrix = normals.m;
    const double det = normals.det;
    const std::array<float, 16> toView = glMatrix(objectToView);
    const std::array<float, 16> projection = glMatrix(camera.projectionMatrix());

    // Anti-aliased silhouettes: the coverage pass first, which the G-buffer pass reads.
    const bool coverage = coverageSamples > 1 && m.vao != 0 && m.indexCount > 0;
    // The window rectangle of the mesh (no covered sample outside it).
    const detail::PixelRect rect = m.meshRect(objectToView, camera.projectionMatrix(), width, height, rows.bottom);
    using detail::CoverageSource;
    CoverageSource coverageFrom = CoverageSource::None;
    if (coverage) {
        detail::CoverageDraw draw;
        draw.vao = m.vao, draw.indexCount = m.indexCount;
        draw.objectToView = toView.data(), draw.normalMatrix = normalMatrix, draw.projection = projection.data();
        draw.bottom = rows.bottom, draw.frameWidth = width, draw.frameHeight = height;
        coverageFrom = detail::drawCoverage(draw, m.coverage, m.softwareCoverage, m.programs, m.context.info().renderer,
                                            coverageSamples, rect, m.targetWidth, m.targetHeight);
    }

    const bool albedo = m.appearance.active();
    if (albedo) {
        detail::ensureAlbedoPrograms(m.programs, coverageFrom);
        m.ensureAlbedoTarget();
    }
    m.setGBufferTargets(albedo);
    const int counts = coverageFrom == CoverageSource::Counts ? 1 : 0;
    const GLuint program = albedo
                               ? m.programs.gbufferAlbedo[static_cast<int>(coverageFrom)]
                               : (coverage ? m.programs.gbufferCoverage[counts] : detail::gbufferProgram(m.programs));
    glUseProgram(program);
    glUniformMatrix4fv(glGetUniformLocation(program, "uObjectToView"), 1, GL_FALSE, toView.data());
    glUniformMatrix3fv(glGetUniformLocation(program, "uNormalMatrix"), 1, GL_FALSE, normalMatrix);
    glUniformMatrix4fv(glGetUniformLocation(program, "uProjection"), 1, GL_FALSE, projection.data());
    glUniform1i(glGetUniformLocation(program, "uPerspective"), camera.projection == Projection::Perspective ? 1 : 0);
    m.clearWritten(albedo);

    glBindFramebuffer(GL_FRAMEBUFFER, m.gbufferFbo);
    // The frame's viewport, moved down so that the band's rows land on rows 0..count-1:
    // each pixel sees what it sees in the whole frame. Taller targets: draw the band only
    // (the rows above it stay cleared, uncovered, as beyond the frame's edge). The mesh's
    // rectangle holds every fragment: the scissor makes it the bound of what is written.
    glViewport(0, -rows.bottom, width, height);
    glEnable(GL_SCISSOR_TEST);
    glScissor(rect[0], rect[1], rect[2], rect[3]);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    glFrontFace(det < 0 ? GL_CW : GL_CCW);  // a mirroring transform flips the winding
    if (m.vao != 0 && m.indexCount > 0) {
        glBindVertexArray(m.vao);
        if (coverage) {
            glBindTextureUnit(4, counts != 0 ? m.softwareCoverage.texture() : m.coverage.target());
        }
        if (albedo) {
            m.appearance.draw(program, m.normalMaps);
        } else {
            glDrawElements(GL_TRIANGLES, m.indexCount, GL_UNSIGNED_INT, nullptr);
        }
    }
    glFrontFace(GL_CCW);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_SCISSOR_TEST);
    m.written = rect;
    if (albedo) {
        m.albedoWritten = rect;
    }
    if (coverage) {
        const bool withAlbedo = m.appearance.active();
        detail::fillCoverageRim({m.normalView, m.tangentCover[0], m.position, m.depth, withAlbedo ? m.albedo : 0u,
                                 counts != 0 ? m.softwareCoverage.texture() : m.coverage.target(),
                                 withAlbedo ? m.programs.coverageFillAlbedo[counts] : m.programs.coverageFill[counts],
                                 m.fillFbo, m.emptyVao, m.width, m.height,
                                 counts != 0 ? m.softwareCoverage.rimVao() : 0u, m.softwareCoverage.rimPoints()},
                                rect);
    }

    m.hasGBuffer = true;
    m.hasAlbedo = albedo;
    m.kTexture = 0;
    m.screenReady = false;
    if (source == CurvatureSource::Screen) {
        m.computeScreenCurvature();
        m.kTexture = 1;
    }
    glFinish();
    m.timings.gbufferMs = msSince(start);

    m.header = image::GBuffer{};
    m.header.worldToCamera = camera.worldToCamera;
    m.header.objectToWorld = objectToWorld;
    m.header.projection = camera.projection;
    m.rendered = true;
    m.shadows.invalidate(), m.externalShadows.clear();
    m.shadowObjectToView = objectToView;
    m.shadowPixelsPerUnit = detail::shadowPixelsPerUnit(m.boundsMin, m.boundsMax, objectToView, camera, height);
}

void Renderer::renderViewDepth(const Camera& camera, const Mat4d& objectToWorld, int width, int height, FrameRows rows,
                               float* into) {
    Impl& m = *impl_;
    if (rows.bottom < 0 || rows.count < 1 || rows.bottom + rows.count > height || rows.capacity < 0) {
        throw Error("renderViewDepth: rows " + std::to_string(rows.bottom) + " to " +
                    std::to_string(rows.bottom + rows.count) + " are not inside the frame's " + std::to_string(height));
    }
    m.context.makeCurrent();
    detail::DepthScene scene;
    scene.vao = m.vao, scene.indexCount = m.indexCount;
    scene.objectToView = multiply(objectToWorld, camera.worldToCamera);
    scene.projection = camera.projectionMatrix();
    m.viewDepth.render(m.programs, scene, width, height, rows.bottom, rows.count, rows.capacity, into);
}

image::GBuffer Renderer::readBackGBuffer() {
    image::GBuffer g;
    readBackGBuffer(g);
    return g;
}

void Renderer::readBackGBuffer(image::GBuffer& into) {
    if (!impl_->hasGBuffer) {
        throw Error("readBackGBuffer: no G-buffer was rendered or set");
    }
    readBackGBuffer(into, {0, 0, impl_->width, impl_->height});
}

bool Renderer::coverageIsCheap(int samples) const {
    const ContextInfo& info = impl_->context.info();
    return samples <= 1 || !info.software || detail::SoftwareCoveragePass::applies(info.renderer, samples);
}

std::array<int, 4> Renderer::coveredRect() const {
    return impl_->hasGBuffer ? detail::intersect(impl_->written, {0, 0, impl_->width, impl_->height})
                             : std::array<int, 4>{};
}

void Renderer::readBackGBuffer(image::GBuffer& into, const std::array<int, 4>& window) {
    image::GBuffer& g = into;
    Impl& m = *impl_;
    if (!m.hasGBuffer) {
        throw Error("readBackGBuffer: no G-buffer was rendered or set");
    }
    const int W = m.width, H = m.height;
    if (window[0] < 0 || window[1] < 0 || window[2] < 0 || window[3] < 0 || window[0] + window[2] > W ||
        window[1] + window[3] > H) {
        throw Error("readBackGBuffer: the rectangle is not inside the " + std::to_string(W) + "x" + std::to_string(H) +
                    " G-buffer");
    }
    m.context.makeCurrent();
    const auto start = SteadyClock::now();
    g.worldToCamera = m.header.worldToCamera;
    g.objectToWorld = m.header.objectToWorld;
    g.projection = m.header.projection;
    g.depthRange = m.header.depthRange;
    // Sized only: the unpack writes every pixel of every plane (a cleared frame of planes
    // first would write them twice).
    g.width = window[2], g.height = window[3];
    const auto planes = g.planes();
    for (std::size_t p = 0; p < planes.size(); ++p) {
        if (p < image::GBuffer::kGeometryPlanes || m.hasAlbedo) {
            planes[p]->resize(g.pixelCount());
        } else {
            planes[p]->clear();
        }
    }
    g.materials = m.rendered ? m.appearance.materialNames() : m.header.materials;
    // Only the texels of the written rectangle are read; the rest is uncovered (zeros).
    const GLuint textures[4] = {m.normalView, m.tangentCover[m.kTexture], m.position, m.albedo};
    float zMin = std::numeric_limits<float>::infinity(), zMax = -zMin;
    detail::readBackRect(textures, m.hasAlbedo ? 4 : 3, detail::intersect(m.written, {0, 0, W, H}), window,
                         m.readBuffers, g, zMin, zMax);
    const std::optional<std::array<double, 2>> range = detail::depthRangeOf(zMin, zMax);
    if (m.rendered && range) {
        g.depthRange = range;
    }
    g.shadows.clear();                                  // SPEC §3b S<i>: those of the last renderShadows
    m.shadows.readBack(m.programs, g.shadows, window);  // resolved from the maps here
    m.timings.readbackMs = msSince(start);
}

void Renderer::setGBuffer(const image::GBuffer& g) {
    Impl& m = *impl_;
    m.hasGBuffer = false;
    const detail::PackedGBuffer packed = detail::packGBuffer(g);  // checks the planes first
    m.context.makeCurrent();
    m.ensureTargets(g.width, g.height);
    m.frameHeight = g.height;
    const int W = g.width, H = g.height;
    const std::vector<float>&t0 = packed.t0, &t1 = packed.t1, &tp = packed.position, &ta = packed.albedo;
    const bool withAlbedo = !ta.empty();
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m.normalView, 0, 0, 0, W, H, GL_RGBA, GL_FLOAT, t0.data());
    glTextureSubImage2D(m.tangentCover[0], 0, 0, 0, W, H, GL_RGBA, GL_FLOAT, t1.data());
    glTextureSubImage2D(m.position, 0, 0, 0, W, H, GL_RGBA, GL_FLOAT, tp.data());
    m.written = {0, 0, W, H};  // the depth target keeps what it held: only the G-buffer pass reads it
    if (withAlbedo) {
        m.ensureAlbedoTarget();
        glTextureSubImage2D(m.albedo, 0, 0, 0, W, H, GL_RGBA, GL_FLOAT, ta.data());
        m.albedoWritten = {0, 0, W, H};
    }
    m.hasAlbedo = withAlbedo;
    m.hasGBuffer = true;
    m.kTexture = 0;
    m.screenReady = false;
    m.header = image::GBuffer{};
    m.header.worldToCamera = g.worldToCamera;
    m.header.objectToWorld = g.objectToWorld;
    m.header.projection = g.projection;
    m.header.depthRange = g.depthRange;
    m.header.materials = g.materials;
    m.rendered = false;
    m.shadows.invalidate(), m.externalShadows = g.shadows;
}

void Renderer::renderShadows(const FrameUniforms& frame) {
    Impl& m = *impl_;
    if (!m.hasGBuffer) {
        throw Error("renderShadows: no G-buffer was rendered or set");
    }
    if (frame.shadowLayers().empty() || m.shadows.holds(frame)) {
        return;
    }
    m.context.makeCurrent();
    const auto start = SteadyClock::now();
    if (m.rendered) {
        detail::ShadowScene s;
        s.positions = m.buffers[0], s.indices = m.buffers[4], s.indexCount = m.indexCount;
        s.meshGeneration = m.meshGeneration;
        std::copy_n(m.boundsMin, 3, s.boundsMin.begin()), std::copy_n(m.boundsMax, 3, s.boundsMax.begin());
        s.objectToView = m.shadowObjectToView;
        s.normalView = m.normalView, s.tangentCover = m.tangentCover[0], s.position = m.position;
        s.width = m.width, s.height = m.height, s.targetWidth = m.targetWidth, s.targetHeight = m.targetHeight;
        s.emptyVao = m.emptyVao, s.pixelsPerUnit = m.shadowPixelsPerUnit;
        m.shadows.render(m.programs, frame, s);
    } else {
        m.shadows.upload(frame, m.externalShadows, m.width, m.height, m.targetWidth, m.targetHeight);
    }
    glFinish();
    m.timings.shadowMs = msSince(start);
}

void Renderer::renderShading(const FrameUniforms& frame, bool smooth, bool finish) {
    Impl& m = *impl_;
    if (!m.hasGBuffer) {
        throw Error("shade: no G-buffer was rendered or set");
    }
    m.context.makeCurrent();
    const auto start = SteadyClock::now();
    const bool screen = static_cast<CurvatureSource>(frame.curvatureSource) == CurvatureSource::Screen;
    if (screen && !m.screenReady) {
        m.computeScreenCurvature();
    }
    if (detail::castsShadows(frame)) {
        renderShadows(frame);
    }
    m.timings.shadeCompileMs = 0;
    m.shadingPass(frame, smooth, screen, -1);
    if (finish) {
        glFinish();
    }
    m.timings.shadeMs = msSince(start);
}

void Renderer::renderShading(const FrameSet& frames, bool smooth, bool finish) {
    Impl& m = *impl_;
    if (frames.styles.empty()) {
        throw Error("shade: a frame set without styles");
    }
    if (frames.single() || !m.hasAlbedo) {
        // One style, or no material plane: every pixel is material 0 (SPEC §4c).
        renderShading(frames.styles[frames.single() ? 0 : frames.styleFor(0)], smooth, finish);
        return;
    }
    if (!m.hasGBuffer) {
        throw Error("shade: no G-buffer was rendered or set");
    }
    m.context.makeCurrent();
    const auto start = SteadyClock::now();
    const FrameUniforms& top = frames.styles[0];
    const bool screen = static_cast<CurvatureSource>(top.curvatureSource) == CurvatureSource::Screen;
    if (screen && !m.screenReady) {
        m.computeScreenCurvature();
    }
    // The material -> style table, one texel a material.
    std::vector<std::int32_t> table(frames.styleOfMaterial.begin(), frames.styleOfMaterial.end());
    if (table.empty()) {
        table.push_back(0);
    }
    if (m.styleTable != 0) {
        glDeleteTextures(1, &m.styleTable);
    }
    glCreateTextures(GL_TEXTURE_2D, 1, &m.styleTable);
    glTextureStorage2D(m.styleTable, 1, GL_R32I, static_cast<GLsizei>(table.size()), 1);
    glTextureParameteri(m.styleTable, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // integer: complete without mipmaps
    glTextureParameteri(m.styleTable, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m.styleTable, 0, 0, 0, static_cast<GLsizei>(table.size()), 1, GL_RED_INTEGER, GL_INT,
                        table.data());
    renderShadows(top);  // SPEC §3b: the top level's casting layers; material styles read them by layer index
    m.timings.shadeCompileMs = 0;
    for (std::size_t k = 0; k < frames.styles.size(); ++k) {
        m.shadingPass(k == 0 ? top : detail::withShadowSlotsOf(frames.styles[k], top), smooth, screen,
                      static_cast<int>(k));
    }
    if (finish) {
        glFinish();
    }
    m.timings.shadeMs = msSince(start);
}

image::ImageF Renderer::shade(const FrameSet& frames, bool smooth) {
    renderShading(frames, smooth, true);
    return readShading();
}

image::ImageF Renderer::readShading() {
    image::ImageF out;
    readShading(out);
    return out;
}

void Renderer::readShading(image::ImageF& into) {
    image::ImageF& out = into;
    Impl& m = *impl_;
    m.context.makeCurrent();
    const auto start = SteadyClock::now();
    m.ensureShadeTarget();
    readTexture(m.shadeTarget, m.width, m.height, m.readBuffers[0]);
    const std::vector<float>& data = m.readBuffers[0];
    out.width = m.width, out.height = m.height, out.channels = 4;
    out.data.resize(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 4);
    const std::size_t rowFloats = 4 * static_cast<std::size_t>(m.width);
    for (int y = 0; y < m.height; ++y) {
        std::memcpy(out.row(y), data.data() + static_cast<std::size_t>(m.height - 1 - y) * rowFloats,
                    rowFloats * sizeof(float));
    }
    m.timings.readbackMs = msSince(start);
}

void Renderer::displayShading(bool encodeSrgb, bool checkerboard) {
    Impl& m = *impl_;
    if (!m.hasGBuffer) {
        throw Error("display: no G-buffer was rendered or set");
    }
    m.context.makeCurrent();
    m.ensureDisplay(m.width, m.height);
    const GLuint program = detail::displayProgram(m.programs);
    glUseProgram(program);
    glUniform1i(glGetUniformLocation(program, "uEncodeSrgb"), encodeSrgb ? 1 : 0);
    glUniform1i(glGetUniformLocation(program, "uCheckerboard"), checkerboard ? 1 : 0);
    glUniform1f(glGetUniformLocation(program, "uCheckerSize"), 8.0f);
    m.ensureShadeTarget();
    glBindTextureUnit(0, m.shadeTarget);
    m.drawFullscreen(program, m.displayFbo);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::uploadDisplay(const unsigned char* rgba, int width, int height) {
    uploadDisplay(rgba, width, height, {0, 0, width, height});
}

void Renderer::uploadDisplay(const unsigned char* rgba, int width, int height, const std::array<int, 4>& rect) {
    Impl& m = *impl_;
    m.context.makeCurrent();
    m.ensureDisplay(width, height);
    const detail::PixelRect r = detail::intersect(rect, {0, 0, width, height});
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, width);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, r[0]);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, r[1]);
    if (r[2] > 0) {
        glTextureSubImage2D(m.displayTarget, 0, r[0], r[1], r[2], r[3], GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    }
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glPixelStorei(GL_UNPACK_SKIP_PIXELS, 0);
    glPixelStorei(GL_UNPACK_SKIP_ROWS, 0);
}

unsigned Renderer::displayTexture() const { return impl_->displayTarget; }

void Renderer::setShadingProgram(ShadingProgram kind) { impl_->shadingProgram = kind; }

void Renderer::setNormalMaps(bool on) { impl_->normalMaps = on; }

image::ImageF Renderer::shade(const FrameUniforms& frame, bool smooth) {
    renderShading(frame, smooth, true);
    return readShading();
}

}  // namespace primshade::gl
