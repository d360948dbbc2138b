// The shadow, shading and display passes of gl::Renderer (SPEC §2–§4c, §3b) on OpenGL 4.5.
#include <epoxy/gl.h>

#include <cstring>
#include <vector>

#include "primshade/core/stopwatch.hpp"
#include "renderer_impl.hpp"

namespace primshade::gl {
using detail::readTexture;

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
        m.ensureGpuGBuffer();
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
