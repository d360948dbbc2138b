// The shading programs of ShadingProgram: specialized programs compile once per distinct
// frame and stay bounded per context; frames too large to specialize fall back; the
// specialized source is valid GLSL for glslangValidator as well as for the driver; the
// generated prelude has the C++ layout and values.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "gl_test_support.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/gl/renderer.hpp"
#include "src/gl/prelude.hpp"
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
    const image::GBuffer g = test::randomGBuffer(8, 6, 6);
    r.setGBuffer(g);
    FrameUniforms none = frameOf(12, 1);
    none.layers.clear();
    none.stops.clear();
    const image::ImageF img = r.shade(none, true);
    EXPECT_EQ(r.lastTimings().shadingProgram, gl::ShadingProgram::Specialized);
    for (std::size_t i = 0; i < g.a.size(); ++i) {
        if (g.a[i] > 0) {  // the base colour over the background
            EXPECT_NEAR(img.data[4 * i], none.base[0] * g.a[i] + none.background[0] * (1 - g.a[i]), 1e-5);
        }
    }
}

// The generated prelude declares frame.hpp's structs with the C++ byte layout: every
// member's offset in the uniform-block (std140) and storage-buffer (std430) programs, as
// the driver reports it, is the C++ offset, and the array stride is the C++ size.
TEST(GlPrograms, PreludeStructsHaveTheCppLayout) {
    auto& cache = test::glContext().programCache();
    const FrameUniforms frame = frameOf(31, 2);
    struct Block {
        const char* array;
        const gl::detail::GlslStruct* type;
    };
    const Block blocks[] = {{"layers", &gl::detail::layerUniformsStruct()},
                            {"stops", &gl::detail::rampStopStruct()},
                            {"curves", &gl::detail::curveStruct()},
                            {"keys", &gl::detail::curveKeyStruct()}};
    int checked = 0;
    for (const auto kind : {gl::ShadingProgram::Uniform, gl::ShadingProgram::Storage}) {
        const GLuint program = gl::detail::shadeProgram(cache, kind, frame, false, nullptr);
        const GLenum iface = kind == gl::ShadingProgram::Storage ? GL_BUFFER_VARIABLE : GL_UNIFORM;
        for (const Block& b : blocks) {
            for (const gl::detail::GlslField& f : b.type->fields) {
                const std::string name = std::string(b.array) + "[0]." + f.name;
                const GLuint index = glGetProgramResourceIndex(program, iface, name.c_str());
                ASSERT_NE(index, GL_INVALID_INDEX) << name << " is not in the program";
                const GLenum props[] = {GL_OFFSET, GL_ARRAY_STRIDE, GL_TOP_LEVEL_ARRAY_STRIDE};
                GLint values[3] = {-1, -1, -1};
                glGetProgramResourceiv(program, iface, index, kind == gl::ShadingProgram::Storage ? 3 : 1, props, 3,
                                       nullptr, values);
                EXPECT_EQ(values[0], static_cast<GLint>(f.offset)) << name;
                if (kind == gl::ShadingProgram::Storage) {
                    EXPECT_EQ(values[2], static_cast<GLint>(b.type->size)) << name << ": the array stride";
                }
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 80);
}

// The prelude's constants are the C++ enumerators and limits.
TEST(GlPrograms, PreludeConstantsAreTheCppValues) {
    const std::string& prelude = gl::detail::glslPrelude();
    const auto has = [&](const std::string& name, long long value) {
        return prelude.find("const int " + name + " = " + std::to_string(value) + ";\n") != std::string::npos;
    };
    EXPECT_TRUE(has("kTargetCutoff", static_cast<int>(CurveTarget::Cutoff)));
    EXPECT_TRUE(has("kTargetOpacity", static_cast<int>(CurveTarget::Opacity)));
    EXPECT_TRUE(has("kTargetRamp", static_cast<int>(CurveTarget::Ramp)));
    EXPECT_TRUE(has("kBlendOver", static_cast<int>(BlendMode::Over)));
    EXPECT_TRUE(has("kBlendDarken", static_cast<int>(BlendMode::Darken)));
    EXPECT_TRUE(has("kInterpolationConstant", static_cast<int>(Interpolation::Constant)));
    EXPECT_TRUE(has("kRampDomainCutoff", static_cast<int>(RampDomain::Cutoff)));
    EXPECT_TRUE(has("kDriverDepth", static_cast<int>(PixelDriver::Depth)));
    EXPECT_TRUE(has("kMaxUniformStops", static_cast<long long>(gl::detail::kMaxUniformStops)));
    EXPECT_TRUE(has("kMaxLayers", static_cast<long long>(limits::kMaxLayers)));
    for (const LayerParamInfo& p : kLayerParams) {
        std::string name = std::string("kTarget") + p.key;
        name[7] = static_cast<char>(name[7] - 'a' + 'A');
        EXPECT_TRUE(has(name, static_cast<int>(p.target))) << name;
    }
    for (const EnumName<BlendMode>& e : enumNames<BlendMode>()) {
        std::string name = std::string("kBlend") + e.name;
        name[6] = static_cast<char>(name[6] - 'a' + 'A');
        EXPECT_TRUE(has(name, static_cast<int>(e.value))) << name;
    }
    // No hand-written copy of the layout is left in the sources.
    EXPECT_EQ(gl::detail::shaderText("shade.frag.glsl").find(std::string(gl::detail::kPreludeMarker)),
              std::string::npos);
    EXPECT_EQ(gl::detail::shaderText("shade.frag.glsl").find("struct LayerUniforms"),
              gl::detail::shaderText("shade.frag.glsl").rfind("struct LayerUniforms"));
}

#ifdef PRIMSHADE_GLSLANG_VALIDATOR
// Runs glslangValidator on `text` (written under the test's temporary folder); "" when it
// accepts it, else its log.
std::string glslangErrors(const std::string& text, const std::string& name, const char* stage) {
    const std::filesystem::path file = std::filesystem::path(testing::TempDir()) / name;
    std::ofstream(file) << text;
    const std::filesystem::path log = file.string() + ".log";
    const std::string command = std::string(PRIMSHADE_GLSLANG_VALIDATOR) + " -S " + stage + " " + file.string() +
                                " > " + log.string() + " 2>&1";
    if (std::system(command.c_str()) == 0) {
        return {};
    }
    std::ifstream in(log);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

// What the driver compiles, for every program and define set the renderer uses, through
// glslang's reference front end (stricter than Mesa in places), so that other drivers
// take it too.
TEST(GlPrograms, EveryProgramSourceValidatesWithGlslang) {
    struct Case {
        const char* name;
        const char* stage;
        const char* defines;
        const char* suffix;
    };
    const Case cases[] = {
        {"gbuffer.vert.glsl", "vert", "", ""},
        {"gbuffer.frag.glsl", "frag", "", ""},
        {"fullscreen.vert.glsl", "vert", "", ""},
        {"screen_curvature.frag.glsl", "frag", "", ""},
        {"shade.frag.glsl", "frag", "", ""},
        {"display.frag.glsl", "frag", "", ""},
        {"coverage.frag.glsl", "frag", "", ""},
        {"coverage_fill.frag.glsl", "frag", "", ""},
        {"gbuffer.frag.glsl", "frag", "#define PRIMSHADE_COVERAGE 1\n", "_coverage"},
        // The coverage counted on the CPU (software_coverage.hpp) and its rim pass as points.
        {"gbuffer.frag.glsl", "frag", "#define PRIMSHADE_COVERAGE 1\n#define PRIMSHADE_COVERAGE_COUNTS 1\n",
         "_coverage_counts"},
        {"coverage_fill.frag.glsl", "frag", "#define PRIMSHADE_COVERAGE_COUNTS 1\n", "_counts"},
        {"rim_points.vert.glsl", "vert", "", ""},
        {"shade.frag.glsl", "frag", "#define PRIMSHADE_SMOOTH 1\n", "_smooth"},
        {"shade.frag.glsl", "frag", "#define PRIMSHADE_STORAGE_BUFFERS 1\n", "_storage"},
        {"shade.frag.glsl", "frag", "#define PRIMSHADE_STORAGE_BUFFERS 1\n#define PRIMSHADE_SMOOTH 1\n",
         "_storage_smooth"},
        // SPEC §3b: the shadow pass, its resolve and the shading pass that reads the amounts.
        {"shadow_depth.vert.glsl", "vert", "", ""},
        {"shadow_depth.frag.glsl", "frag", "", ""},
        {"shadow_resolve.frag.glsl", "frag", "", ""},
        {"shadow_resolve.frag.glsl", "frag", "#define PRIMSHADE_SHADOW_CHANNELS 4\n#define PRIMSHADE_SHADOW_SOFT 5\n",
         "_four"},
        // The shading pass that looks s up in the maps itself (soft slots a uniform, or a constant).
        {"shade.frag.glsl", "frag",
         "#define PRIMSHADE_SHADOWS 1\n#define PRIMSHADE_SHADOW_MAPS 1\n#define PRIMSHADE_SMOOTH 1\n",
         "_shadow_maps_smooth"},
        {"shade.frag.glsl", "frag",
         "#define PRIMSHADE_STORAGE_BUFFERS 1\n#define PRIMSHADE_SHADOWS 1\n#define PRIMSHADE_SHADOW_MAPS 1\n"
         "#define PRIMSHADE_SHADOW_SOFT_SLOTS 1u\n",
         "_storage_shadow_maps"},
        {"shade.frag.glsl", "frag",
         "#define PRIMSHADE_SHADOWS 1\n#define PRIMSHADE_SHADOW_MAPS 1\n#define PRIMSHADE_SHADOW_SOFT_SLOTS 0u\n"
         "#define PRIMSHADE_SHADOW_ENTRIES 0,0\n",
         "_shadow_maps_entries"},
        {"shade.frag.glsl", "frag", "#define PRIMSHADE_SHADOWS 1\n#define PRIMSHADE_SMOOTH 1\n", "_shadows_smooth"},
        {"shade.frag.glsl", "frag", "#define PRIMSHADE_STORAGE_BUFFERS 1\n#define PRIMSHADE_SHADOWS 1\n",
         "_storage_shadows"},
    };
    for (const Case& c : cases) {
        const std::string text = gl::detail::shaderText(c.name, c.defines);
        EXPECT_EQ(glslangErrors(text, std::string(c.name) + c.suffix + "." + c.stage, c.stage), "")
            << c.name << c.suffix;
    }
}

// The specialized program for an 8-layer frame, smoothed and not.
TEST(GlPrograms, SpecializedSourceValidatesWithGlslang) {
    for (const bool smooth : {false, true}) {
        const std::string text =
            gl::detail::shaderText("shade.frag.glsl", gl::detail::specializedDefines(frameOf(21, 8), smooth));
        const std::string name = std::string("specialized_shade") + (smooth ? "_smooth" : "") + ".frag";
        EXPECT_EQ(glslangErrors(text, name, "frag"), "") << name;
    }
}
#endif

}  // namespace
}  // namespace primshade
