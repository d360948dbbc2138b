// The shading programs of ShadingProgram: specialized programs compile once per distinct
// frame and stay bounded per context; frames too large to specialize fall back; the
// specialized source is valid GLSL for glslangValidator as well as for the driver.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gl_test_support.hpp"
#include "primshade/gl/renderer.hpp"
#include "src/gl/programs.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade {
namespace {

FrameUniforms frameOf(std::uint32_t seed, int layers) {
    return resolveFrame(test::randomStyle(seed, layers), FrameContext{});
}

TEST(GlPrograms, SpecializedProgramsAreCachedPerFrame) {
    gl::Renderer r(test::glContext());
    r.setGBuffer(test::randomGBuffer(16, 12, 3));
    const FrameUniforms a = frameOf(1, 3);
    const FrameUniforms b = frameOf(2, 3);
    r.renderShading(a, false);
    r.renderShading(b, false);
    r.renderShading(a, false);
    EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Specialized);
    EXPECT_EQ(r.lastTimings().shadeCompileMs, 0.0) << "frame a's program was compiled again";
    r.renderShading(a, true);  // the smoothed variant is another program
    EXPECT_GT(r.lastTimings().shadeCompileMs, 0.0);

    // Beyond kMaxSpecializedPrograms distinct frames, the least recently used goes.
    auto& cache = test::glContext().programCache();
    for (std::uint32_t seed = 100; seed < 100 + gl::detail::kMaxSpecializedPrograms; ++seed) {
        r.renderShading(frameOf(seed, 2), false);
        EXPECT_LE(cache.specialized.size(), gl::detail::kMaxSpecializedPrograms);
    }
    r.renderShading(b, false);  // b was the least recently used: compiled again
    EXPECT_GT(r.lastTimings().shadeCompileMs, 0.0);
}

TEST(GlPrograms, UniformProgramCompilesOnceForEveryFrame) {
    gl::Renderer r(test::glContext());
    r.setShadingProgram(gl::ShadingProgram::Uniform);
    r.setGBuffer(test::randomGBuffer(16, 12, 4));
    r.renderShading(frameOf(5, 2), false);
    for (std::uint32_t seed = 6; seed < 10; ++seed) {
        r.renderShading(frameOf(seed, 1 + static_cast<int>(seed % 4)), false);
        EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Uniform);
        EXPECT_EQ(r.lastTimings().shadeCompileMs, 0.0);
    }
}

TEST(GlPrograms, FramesBeyondTheLimitsFallBack) {
    gl::Renderer r(test::glContext());
    r.setGBuffer(test::randomGBuffer(16, 12, 5));
    FrameUniforms many = frameOf(11, 1);
    while (many.stops.size() <= gl::detail::kMaxSpecializedStops) {
        many.stops.push_back(many.stops.back());
    }
    many.layers[0].stopCount = static_cast<std::int32_t>(many.stops.size());
    ASSERT_FALSE(gl::detail::canSpecialize(many));
    r.renderShading(many, false);
    EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Uniform);
    while (many.stops.size() <= 2048) {
        many.stops.push_back(many.stops.back());
    }
    many.layers[0].stopCount = static_cast<std::int32_t>(many.stops.size());
    r.renderShading(many, false);
    EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Storage);
}

TEST(GlPrograms, SpecializedFrameWithoutLayers) {
    gl::Renderer r(test::glContext());
    const GBuffer g = test::randomGBuffer(8, 6, 6);
    r.setGBuffer(g);
    FrameUniforms none = frameOf(12, 1);
    none.layers.clear();
    none.stops.clear();
    const ImageF img = r.shade(none, true);
    EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Specialized);
    for (std::size_t i = 0; i < g.a.size(); ++i) {
        if (g.a[i] > 0) {  // the base colour over the background
            EXPECT_NEAR(img.data[4 * i], none.base[0] * g.a[i] + none.background[0] * (1 - g.a[i]), 1e-5);
        }
    }
}

#ifdef PRIMSHADE_GLSLANG_VALIDATOR
// What the driver compiles for an 8-layer frame, smoothed and not, through glslang's
// reference front end (stricter than Mesa in places), so that other drivers take it too.
TEST(GlPrograms, SpecializedSourceValidatesWithGlslang) {
    for (const bool smooth : {false, true}) {
        const std::string text =
            gl::detail::shaderText("shade.frag.glsl", gl::detail::specializedDefines(frameOf(21, 8), smooth));
        const std::filesystem::path file = std::string("specialized_shade") + (smooth ? "_smooth" : "") + ".frag";
        std::ofstream(file) << text;
        const std::string command = std::string(PRIMSHADE_GLSLANG_VALIDATOR) + " -S frag " + file.string() + " > " +
                                    file.string() + ".log 2>&1";
        EXPECT_EQ(std::system(command.c_str()), 0) << "glslangValidator rejects " << file << " (see its .log)";
    }
}
#endif

}  // namespace
}  // namespace primshade
