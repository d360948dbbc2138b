// GL for window hosts (include/primshade/gl/window.hpp).
#include "primshade/gl/window.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstring>
#include <string>

#include "primshade/core/error.hpp"

namespace primshade::gl {

namespace {

std::string glString(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

}  // namespace

ContextInfo describeCurrentContext(const std::string& platform) {
    ContextInfo info;
    info.platform = platform;
    info.vendor = glString(GL_VENDOR);
    info.renderer = glString(GL_RENDERER);
    info.version = glString(GL_VERSION);
    if (epoxy_gl_version() < 45) {
        throw Error("no OpenGL 4.5 context: " + platform + " gave " +
                    (info.version.empty() ? std::string("none") : info.version));
    }
    info.software = info.renderer.find("llvmpipe") != std::string::npos ||
                    info.renderer.find("softpipe") != std::string::npos ||
                    info.renderer.find("swrast") != std::string::npos;
    return info;
}

void bindWindowFramebuffer(int width, int height) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
}

void beginWindowFrame(int width, int height, float r, float g, float b) {
    bindWindowFramebuffer(width, height);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
}

void clearWindowBox(int windowWidth, int windowHeight, int x, int y, int width, int height, float r, float g, float b) {
    bindWindowFramebuffer(windowWidth, windowHeight);
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, width, height);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
}

void blitTextureToWindow(unsigned texture, int width, int height, int x, int y, int clipX, int clipY, int clipW,
                         int clipH) {
    static GLuint fbo = 0;
    if (fbo == 0) {
        glCreateFramebuffers(1, &fbo);
    }
    const int x0 = std::max(x, clipX), y0 = std::max(y, clipY);
    const int x1 = std::min(x + width, clipX + clipW), y1 = std::min(y + height, clipY + clipH);
    if (x1 > x0 && y1 > y0) {
        glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, texture, 0);
        glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
        glDisable(GL_SCISSOR_TEST);
        glBlitFramebuffer(x0 - x, y0 - y, x1 - x, y1 - y, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glEnable(GL_SCISSOR_TEST);
}

WindowLayer::~WindowLayer() {
    if (framebuffer_ != 0) {
        glDeleteFramebuffers(1, &framebuffer_);
    }
    if (texture_ != 0) {
        glDeleteTextures(1, &texture_);
    }
}

void WindowLayer::beginDrawing(int width, int height, float r, float g, float b) {
    if (width <= 0 || height <= 0) {
        throw Error("window layer: size " + std::to_string(width) + "x" + std::to_string(height));
    }
    if (framebuffer_ == 0) {
        glCreateFramebuffers(1, &framebuffer_);
    }
    if (texture_ == 0 || width != width_ || height != height_) {
        if (texture_ != 0) {
            glDeleteTextures(1, &texture_);
        }
        glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
        glTextureStorage2D(texture_, 1, GL_RGBA8, width, height);
        glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, texture_, 0);
        width_ = width;
        height_ = height;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
}

void WindowLayer::copyToWindow(int x, int top, int width, int height) const {
    const int x0 = std::max(x, 0), y0 = std::max(top, 0);
    const int x1 = std::min(x + width, width_), y1 = std::min(top + height, height_);
    if (texture_ == 0 || x1 <= x0 || y1 <= y0) {
        return;
    }
    glDisable(GL_SCISSOR_TEST);  // a blit is scissored too
    // GL's rows run up: the box's rows from the top are GL's rows height - y1 to height - y0.
    glBlitNamedFramebuffer(framebuffer_, 0, x0, height_ - y1, x1, height_ - y0, x0, height_ - y1, x1, height_ - y0,
                           GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

std::vector<unsigned char> readWindowPixels(int width, int height) {
    const std::size_t row = 4 * static_cast<std::size_t>(width);
    std::vector<unsigned char> gl(row * static_cast<std::size_t>(height));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, gl.data());
    std::vector<unsigned char> out(gl.size());
    for (int y = 0; y < height; ++y) {
        std::memcpy(out.data() + static_cast<std::size_t>(y) * row,
                    gl.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
    }
    return out;
}

}  // namespace primshade::gl
