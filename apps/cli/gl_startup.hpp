// The GL renderer of `primshade render`, started on a thread of its own while the scene is
// imported and prepared: loading the driver (llvmpipe and LLVM), creating the context and
// the first draws of the frame's programs cost about as much as the import, and neither
// needs the other.
//
// The import runs Assimp in a forked child (geometry/isolate.cpp). A fork while another
// thread is inside the dynamic loader or the driver's start-up could leave the child with
// locks nobody releases, so the GL thread begins only once the import's fork has happened
// (or the scene is loaded without one), and any later fork waits until the GL thread is
// through its start-up (pthread_atfork handlers, apps/cli/gl_startup.cpp).
#pragma once

#include <exception>
#include <memory>
#include <thread>

#include "primshade/core/style.hpp"
#include "primshade/render/render.hpp"

namespace primshade::cli {

class GlStartup {
public:
    // Starts the thread: SceneRenderer, then warmUp(style, settings), then the context is
    // released for the calling thread.
    GlStartup(const Style& style, const render::RenderSettings& settings);
    // Stops waiting (a failed import): joins the thread, which then does nothing.
    ~GlStartup();
    GlStartup(const GlStartup&) = delete;
    GlStartup& operator=(const GlStartup&) = delete;

    // The scene is loaded (whether or not the import forked): the thread may start now.
    void sceneLoaded();
    // Waits for the renderer (rethrows the thread's error: no GL context). Once.
    std::unique_ptr<render::SceneRenderer> take();

    double contextMs() const { return contextMs_; }  // the thread's SceneRenderer construction
    double warmMs() const { return warmMs_; }        // its warmUp

private:
    void start();  // the thread, once
    Style style_;
    render::RenderSettings settings_;
    std::unique_ptr<render::SceneRenderer> renderer_;
    std::exception_ptr error_;
    double contextMs_ = 0, warmMs_ = 0;
    std::thread thread_;
};

}  // namespace primshade::cli
