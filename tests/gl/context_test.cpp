// Headless context creation and program compilation.
#include <gtest/gtest.h>

#include <string>

#include "gl_test_support.hpp"
#include "primshade/core/error.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {
namespace {

TEST(GlContext, HeadlessContextReportsItsPlatformAndRenderer) {
    const gl::ContextInfo& info = test::glContext().info();
    std::printf("platform: %s\nvendor: %s\nrenderer: %s\nversion: %s\nsoftware: %d\n", info.platform.c_str(),
                info.vendor.c_str(), info.renderer.c_str(), info.version.c_str(), info.software ? 1 : 0);
    const bool known = info.platform == "EGL device (hardware)" || info.platform == "EGL device (software)" ||
                       info.platform == "EGL surfaceless" || info.platform == "EGL default display";
    EXPECT_TRUE(known) << info.platform;
    EXPECT_FALSE(info.renderer.empty());
    EXPECT_GE(info.version.substr(0, 3), std::string("4.5")) << info.version;
    // On this project's CI (no GPU) the context is Mesa's llvmpipe on the software device.
    if (info.renderer.find("llvmpipe") != std::string::npos) {
        EXPECT_TRUE(info.software);
        EXPECT_EQ(info.platform, "EGL device (software)");
    }
    if (info.platform == "EGL device (software)") {
        EXPECT_TRUE(info.software);
    }
}

TEST(GlContext, ProgramsCompileOncePerContext) {
    gl::Context& ctx = test::glContext();
    gl::Renderer first(ctx);
    gl::Renderer second(ctx);
    std::printf("first renderer compile: %.1f ms, second: %.1f ms\n", first.lastTimings().compileMs,
                second.lastTimings().compileMs);
    EXPECT_EQ(second.lastTimings().compileMs, 0.0);  // cached
}

TEST(GlContext, ShadingWithoutGBufferIsAnError) {
    gl::Renderer r(test::glContext());
    EXPECT_THROW(r.shade(FrameUniforms{}, false), Error);
    EXPECT_THROW(r.readBackGBuffer(), Error);
}

TEST(GlContext, PerspectiveGBufferWithoutPositionsIsAnError) {
    gl::Renderer r(test::glContext());
    image::GBuffer g;
    g.width = g.height = 2;
    g.nx.assign(4, 0), g.ny.assign(4, 0), g.nz.assign(4, 1);
    g.projection = Projection::Perspective;
    EXPECT_THROW(r.setGBuffer(g), Error);
}

}  // namespace
}  // namespace primshade
