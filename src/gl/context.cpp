// Headless OpenGL 4.5 core contexts through EGL (ENGINEERING.md: the EGL device platform,
// hardware devices first, then Mesa's software device; then Mesa's surfaceless platform;
// then the default display). Rendering goes into FBOs only: no surface is made.
#include "primshade/gl/context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "programs.hpp"

namespace primshade::gl {

Context::Context() = default;
Context::~Context() = default;

detail::ProgramCache& Context::programCache() {
    if (!programs_) {
        programs_ = std::make_unique<detail::ProgramCache>();
    }
    return *programs_;
}

namespace {

std::string eglErrorName(EGLint e) {
    switch (e) {
        case EGL_SUCCESS: return "EGL_SUCCESS";
        case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
        case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
        case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
        case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
        case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
        case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
        case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
        case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
        case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
        case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
        default: {
            char buf[32];
            std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(e));
            return buf;
        }
    }
}

bool hasWord(const char* list, const char* word) {
    if (list == nullptr) {
        return false;
    }
    const std::size_t n = std::strlen(word);
    for (const char* p = std::strstr(list, word); p != nullptr; p = std::strstr(p + 1, word)) {
        const bool startOk = p == list || p[-1] == ' ';
        const bool endOk = p[n] == '\0' || p[n] == ' ';
        if (startOk && endOk) {
            return true;
        }
    }
    return false;
}

std::string glString(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

class EglContext final : public Context {
public:
    EglContext(EGLDisplay display, EGLContext context, ContextInfo info)
        : display_(display), context_(context), info_(std::move(info)) {}
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    EglContext(EglContext&&) = delete;
    EglContext& operator=(EglContext&&) = delete;

    ~EglContext() override {
        // The display is not terminated: EGL displays are per device and shared by every
        // context on it (Mesa does not reference-count eglTerminate).
        if (eglGetCurrentContext() == context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
        eglDestroyContext(display_, context_);
    }

    const ContextInfo& info() const override { return info_; }

    void makeCurrent() override {
        if (eglGetCurrentContext() != context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_);
        }
    }

    void releaseCurrent() override {
        if (eglGetCurrentContext() == context_) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        }
    }

private:
    EGLDisplay display_;
    EGLContext context_;
    ContextInfo info_;
};

// A 4.5 core context on `display`, made current; null with `why` set on failure.
std::unique_ptr<Context> tryDisplay(EGLDisplay display, const std::string& platform, bool softwareDevice,
                                    std::string& why) {
    if (display == EGL_NO_DISPLAY) {
        why = "no display (" + eglErrorName(eglGetError()) + ")";
        return nullptr;
    }
    EGLint major = 0, minor = 0;
    if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
        why = "eglInitialize failed (" + eglErrorName(eglGetError()) + ")";
        return nullptr;
    }
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (!hasWord(extensions, "EGL_KHR_surfaceless_context")) {
        why = "no EGL_KHR_surfaceless_context";
        return nullptr;
    }
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
        why = "no desktop OpenGL API (" + eglErrorName(eglGetError()) + ")";
        return nullptr;
    }
    EGLConfig config = EGL_NO_CONFIG_KHR;
    if (!hasWord(extensions, "EGL_KHR_no_config_context")) {
        const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
        EGLint count = 0;
        if (eglChooseConfig(display, attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
            why = "no OpenGL config";
            return nullptr;
        }
    }
    const EGLint contextAttribs[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT) {
        why = "no 4.5 core context (" + eglErrorName(eglGetError()) + ")";
        return nullptr;
    }
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE) {
        why = "eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")";
        eglDestroyContext(display, context);
        return nullptr;
    }
    if (epoxy_gl_version() < 45) {
        why = "GL version " + glString(GL_VERSION) + " is below 4.5";
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(display, context);
        return nullptr;
    }
    ContextInfo info;
    info.platform = platform;
    info.vendor = glString(GL_VENDOR);
    info.renderer = glString(GL_RENDERER);
    info.version = glString(GL_VERSION);
    const bool softwareRenderer = info.renderer.find("llvmpipe") != std::string::npos ||
                                  info.renderer.find("softpipe") != std::string::npos ||
                                  info.renderer.find("swrast") != std::string::npos;
    info.software = softwareDevice || softwareRenderer;
    return std::make_unique<EglContext>(display, context, std::move(info));
}

}  // namespace

std::unique_ptr<Context> Context::createHeadless() {
    std::vector<std::string> tried;
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    eglGetError();  // EGL_BAD_DISPLAY where client extensions are unsupported

    // 1. The EGL device platform: hardware devices, then software ones.
    if (hasWord(clientExtensions, "EGL_EXT_device_enumeration") &&
        hasWord(clientExtensions, "EGL_EXT_platform_device")) {
        EGLint count = 0;
        eglQueryDevicesEXT(0, nullptr, &count);
        std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(std::max(count, 0)));
        if (count > 0) {
            eglQueryDevicesEXT(count, devices.data(), &count);
        }
        std::vector<EGLDeviceEXT> hardware, software;
        for (EGLDeviceEXT d : devices) {
            const char* ext = eglQueryDeviceStringEXT(d, EGL_EXTENSIONS);
            (hasWord(ext, "EGL_MESA_device_software") ? software : hardware).push_back(d);
        }
        for (int pass = 0; pass < 2; ++pass) {
            const bool soft = pass == 1;
            const std::string platform = soft ? "EGL device (software)" : "EGL device (hardware)";
            for (EGLDeviceEXT d : soft ? software : hardware) {
                std::string why;
                EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, d, nullptr);
                if (auto ctx = tryDisplay(display, platform, soft, why)) {
                    return ctx;
                }
                tried.emplace_back(platform + ": " + why);
            }
        }
        if (devices.empty()) {
            tried.emplace_back("EGL device: no devices");
        }
    } else {
        tried.emplace_back("EGL device: no EGL_EXT_device_enumeration/EGL_EXT_platform_device");
    }

    // 2. Mesa's surfaceless platform.
    if (hasWord(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        std::string why;
        EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (auto ctx = tryDisplay(display, "EGL surfaceless", false, why)) {
            return ctx;
        }
        tried.emplace_back("EGL surfaceless: " + why);
    } else {
        tried.emplace_back("EGL surfaceless: no EGL_MESA_platform_surfaceless");
    }

    // 3. The default display.
    {
        std::string why;
        if (auto ctx = tryDisplay(eglGetDisplay(EGL_DEFAULT_DISPLAY), "EGL default display", false, why)) {
            return ctx;
        }
        tried.emplace_back("EGL default display: " + why);
    }

    std::string message = "no OpenGL 4.5 context: ";
    for (std::size_t i = 0; i < tried.size(); ++i) {
        message += (i ? "; " : "") + tried[i];
    }
    throw Error(message);
}

}  // namespace primshade::gl
