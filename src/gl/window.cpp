// GL for window hosts (include/primshade/gl/window.hpp).
#include "primshade/gl/window.hpp"

#include <epoxy/gl.h>

#include <cstring>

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

void beginWindowFrame(int width, int height, float r, float g, float b) {
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, width, height);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(r, g, b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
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
