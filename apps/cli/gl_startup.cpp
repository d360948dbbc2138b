// The GL renderer started beside the import (gl_startup.hpp).
#include "apps/cli/gl_startup.hpp"

#include <pthread.h>

#include <condition_variable>
#include <mutex>
#include <stdexcept>

#include "primshade/core/stopwatch.hpp"

namespace primshade::cli {

namespace {

// Held by the GL thread through the driver's start-up; a fork takes it first.
std::mutex gStartingDriver;
// Whether the GL thread may begin: after a fork, once the scene is loaded, or when cancelled.
std::mutex gGate;
std::condition_variable gOpen;
bool gMayStart = false;
bool gCancelled = false;

void open(bool cancel) {
    {
        const std::lock_guard<std::mutex> lock(gGate);
        gMayStart = true;
        gCancelled = gCancelled || cancel;
    }
    gOpen.notify_all();
}

// Under GCC 12's AddressSanitizer a fork does not take the sanitizer's allocator lock, so a
// thread created just before it (its allocator cache being set up) can leave the child
// with that lock held: the import's child hung in asan-gl. There the thread is created
// only once the scene is loaded, after the import's forks.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kStartAfterFork = false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kStartAfterFork = false;
#else
constexpr bool kStartAfterFork = true;
#endif
#else
constexpr bool kStartAfterFork = true;
#endif

void beforeFork() { gStartingDriver.lock(); }
void afterForkInParent() {
    gStartingDriver.unlock();
    open(false);
}
void afterForkInChild() { gStartingDriver.unlock(); }  // the forking thread's own lock

}  // namespace

GlStartup::GlStartup(const Style& style, const render::RenderSettings& settings) : style_(style), settings_(settings) {
    static std::once_flag registered;
    std::call_once(registered, [] { pthread_atfork(beforeFork, afterForkInParent, afterForkInChild); });
    {
        const std::lock_guard<std::mutex> lock(gGate);
        gMayStart = false;
        gCancelled = false;
    }
    if (kStartAfterFork) {
        start();
    }
}

void GlStartup::start() {
    if (thread_.joinable()) {
        return;
    }
    thread_ = std::thread([this, style = style_, settings = settings_] {
        {
            std::unique_lock<std::mutex> lock(gGate);
            gOpen.wait(lock, [] { return gMayStart; });
            if (gCancelled) {
                return;
            }
        }
        try {
            const std::lock_guard<std::mutex> starting(gStartingDriver);
            auto t = SteadyClock::now();
            renderer_ = std::make_unique<render::SceneRenderer>();
            contextMs_ = msSince(t);
            t = SteadyClock::now();
            try {
                renderer_->warmUp(style, settings);
            } catch (const std::exception&) {
                // What the frame cannot draw, the frame reports (render's own error).
            }
            warmMs_ = msSince(t);
            renderer_->releaseContext();
        } catch (...) {
            error_ = std::current_exception();
            renderer_.reset();
        }
    });
}

GlStartup::~GlStartup() {
    if (thread_.joinable()) {
        open(true);
        thread_.join();
    }
}

void GlStartup::sceneLoaded() {
    start();
    open(false);
}

std::unique_ptr<render::SceneRenderer> GlStartup::take() {
    start();
    if (thread_.joinable()) {
        open(false);
        thread_.join();
    }
    if (error_) {
        std::rethrow_exception(error_);
    }
    return std::move(renderer_);
}

}  // namespace primshade::cli
