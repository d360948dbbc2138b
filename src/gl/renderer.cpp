// The mesh, the G-buffer pass and its read-back (SPEC §4, §5, §7) on OpenGL 4.5, or on the
// CPU where the renderer is llvmpipe (software_gbuffer.hpp).
#include "primshade/gl/renderer.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gbuffer_pack.hpp"
#include "primshade/core/stopwatch.hpp"
#include "renderer_impl.hpp"

namespace primshade::gl {
using detail::glMatrix;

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
    m.softwareGBuffer.setMesh(mesh);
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
    // On llvmpipe, the frames that software_gbuffer.hpp reproduces are computed on the CPU.
    m.cpuGBuffer = false;
    if (m.vao != 0 && m.indexCount > 0 && m.softwareGBuffer.reproducesMesh() && source == CurvatureSource::Object &&
        detail::SoftwareGBufferPass::applies(m.context.info().renderer, coverageSamples)) {
        detail::SoftwareGBufferInput in;
        in.coverage.objectToView = toView.data(), in.coverage.projection = projection.data();
        in.coverage.frameWidth = width, in.coverage.frameHeight = height, in.coverage.bottom = rows.bottom;
        in.normalMatrix = normalMatrix;
        in.perspective = camera.projection == Projection::Perspective, in.frontIsClockwise = det < 0;
        in.samples = coverageSamples;
        m.cpuGBuffer = m.softwareGBuffer.draw(in, rect, width, rows.count);
    }
    using detail::CoverageSource;
    CoverageSource coverageFrom = CoverageSource::None;
    if (coverage && !m.cpuGBuffer) {
        detail::CoverageDraw draw;
        draw.vao = m.vao, draw.indexCount = m.indexCount;
        draw.objectToView = toView.data(), draw.normalMatrix = normalMatrix, draw.projection = projection.data();
        draw.bottom = rows.bottom, draw.frameWidth = width, draw.frameHeight = height;
        coverageFrom = detail::drawCoverage(draw, m.coverage, m.softwareCoverage, m.programs, m.context.info().renderer,
                                            coverageSamples, rect, m.targetWidth, m.targetHeight);
    }

    const bool albedo = m.appearance.active();
    if (m.cpuGBuffer) {  // the GL targets are not written: ensureGpuGBuffer uploads them when a pass reads them
        m.written = rect;
        m.cpuUploaded = false;
    } else {
        if (albedo) {
            detail::ensureAlbedoPrograms(m.programs, coverageFrom);
            m.ensureAlbedoTarget();
        }
        m.setGBufferTargets(albedo);
        const int counts = coverageFrom == CoverageSource::Counts ? 1 : 0;
        const GLuint program =
            albedo ? m.programs.gbufferAlbedo[static_cast<int>(coverageFrom)]
                   : (coverage ? m.programs.gbufferCoverage[counts] : detail::gbufferProgram(m.programs));
        glUseProgram(program);
        glUniformMatrix4fv(glGetUniformLocation(program, "uObjectToView"), 1, GL_FALSE, toView.data());
        glUniformMatrix3fv(glGetUniformLocation(program, "uNormalMatrix"), 1, GL_FALSE, normalMatrix);
        glUniformMatrix4fv(glGetUniformLocation(program, "uProjection"), 1, GL_FALSE, projection.data());
        glUniform1i(glGetUniformLocation(program, "uPerspective"),
                    camera.projection == Projection::Perspective ? 1 : 0);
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
        m.written = m.gpuWritten = rect;
        if (albedo) {
            m.albedoWritten = rect;
        }
        if (coverage) {
            const bool withAlbedo = m.appearance.active();
            detail::fillCoverageRim(
                {m.normalView, m.tangentCover[0], m.position, m.depth, withAlbedo ? m.albedo : 0u,
                 counts != 0 ? m.softwareCoverage.texture() : m.coverage.target(),
                 withAlbedo ? m.programs.coverageFillAlbedo[counts] : m.programs.coverageFill[counts], m.fillFbo,
                 m.emptyVao, m.width, m.height, counts != 0 ? m.softwareCoverage.rimVao() : 0u,
                 m.softwareCoverage.rimPoints()},
                rect);
        }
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
    m.timings.gbufferOnCpu = m.cpuGBuffer;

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
    if (m.cpuGBuffer) {
        m.softwareGBuffer.readBack(window, g, zMin, zMax);
    } else {
        detail::readBackRect(textures, m.hasAlbedo ? 4 : 3, detail::intersect(m.written, {0, 0, W, H}), window,
                             m.readBuffers, g, zMin, zMax);
    }
    const std::optional<std::array<double, 2>> range = detail::depthRangeOf(zMin, zMax);
    if (m.rendered && range) {
        g.depthRange = range;
    }
    g.shadows.clear();                                  // SPEC §3b S<i>: those of the last renderShadows
    m.shadows.readBack(m.programs, g.shadows, window);  // resolved from the maps here
    m.timings.readbackMs = msSince(start);
}

const image::GBuffer* Renderer::lendGBuffer(const std::array<int, 4>& window) {
    Impl& m = *impl_;
    if (!m.hasGBuffer || !m.cpuGBuffer || !m.shadows.empty() || window != m.softwareGBuffer.rect() || window[2] <= 0 ||
        window[3] <= 0) {
        return nullptr;
    }
    // The header readBackGBuffer sets, on the pass's own planes.
    float zMin = std::numeric_limits<float>::infinity(), zMax = -zMin;
    image::GBuffer& g = m.softwareGBuffer.lend(zMin, zMax);
    g.worldToCamera = m.header.worldToCamera;
    g.objectToWorld = m.header.objectToWorld;
    g.projection = m.header.projection;
    g.depthRange = m.header.depthRange;
    g.materials = m.rendered ? m.appearance.materialNames() : m.header.materials;
    const std::optional<std::array<double, 2>> range = detail::depthRangeOf(zMin, zMax);
    if (m.rendered && range) {
        g.depthRange = range;
    }
    g.shadows.clear();
    return &g;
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
    m.written = m.gpuWritten = {0, 0, W, H};  // the depth target keeps what it held: only the G-buffer pass reads it
    m.cpuGBuffer = false;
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

}  // namespace primshade::gl
