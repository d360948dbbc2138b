// primshade::gl contexts: where the GL module's OpenGL 4.5 core contexts come from.
//
// The Renderer only needs a Context that can be made current; how it was created (EGL
// headless here, a GLFW window in the editor) is the Context's business. No GL or EGL
// header is included: the implementations live in src/gl.
#pragma once

#include <memory>
#include <string>

namespace primshade::gl {

namespace detail {
struct ProgramCache;  // compiled programs of one context (src/gl/programs.hpp)
}

struct ContextInfo {
    // How the context was obtained: "EGL device (hardware)", "EGL device (software)",
    // "EGL surfaceless", "EGL default display" (or the window system's name).
    std::string platform;
    std::string vendor, renderer, version;  // GL_VENDOR, GL_RENDERER, GL_VERSION
    bool software = false;                  // a CPU rasteriser (llvmpipe, softpipe, swrast)
};

// An OpenGL 4.5 core context. Not copyable; one thread at a time.
class Context {
public:
    // A headless context rendering into FBOs only. Tries, in this order: the EGL device
    // platform (hardware devices first, then Mesa's software device), the Mesa
    // surfaceless platform, the default EGL display. Throws primshade::Error
    // "no OpenGL 4.5 context: ..." listing what was tried and why each failed.
    static std::unique_ptr<Context> createHeadless();

    virtual ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    virtual const ContextInfo& info() const = 0;
    // Makes this context current on the calling thread (cheap when it already is).
    virtual void makeCurrent() = 0;
    // Makes it current on no thread, if it is the calling thread's: a context set up on one
    // thread (while the scene loads on another) is then made current by its next user.
    virtual void releaseCurrent() {}

    // The programs compiled on this context, shared by every Renderer made with it
    // (compiled once per context; freed with the context). Internal to primshade::gl.
    detail::ProgramCache& programCache();

protected:
    Context();

private:
    std::unique_ptr<detail::ProgramCache> programs_;
};

}  // namespace primshade::gl
