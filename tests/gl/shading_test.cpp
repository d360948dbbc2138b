// The GLSL shading pass against the C++ shading (cpu::shade, cpu::shadeReference), with
// and without SPEC §4b smoothing, and what llvmpipe's coarse derivatives are.
//
// Tolerance (the issue's): mean |GL - CPU| <= 1/255 over all RGBA channels, and at most
// 0.5% of pixels with a channel off by more than 8/255; beside it a worst case of 2/255 on
// every pixel that is not on a step of the model (tests/support/steps.hpp: u within 2e-3
// rad of a cut-off, or a constant ramp's stop within that range of p). Only those step
// pixels may be off by more (float rounding puts GL and CPU on different sides of a hard
// step: up to 113/255 measured), and only within the fraction bar. Failures write actual,
// expected and diff PNGs into the test folder.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "gl_test_support.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/gl/renderer.hpp"
#include "tests/support/random_scenes.hpp"
#include "tests/support/smoothing_known_answer.hpp"
#include "tests/support/steps.hpp"

namespace primshade {
namespace {

constexpr double kMeanBar = 1.0 / 255;
constexpr double kOverBar = 8.0 / 255;
constexpr double kFractionBar = 0.005;
// Off the steps: measured worst 0.51/255 over every comparison below (llvmpipe, Mesa 22.3).
constexpr double kWorstOffStepBar = 2.0 / 255;

// Random styles that together use every blend mode, both blend spaces and both
// background kinds.
Style parityStyle(std::uint32_t seed) {
    Style s = test::randomStyle(seed, 1 + static_cast<int>(seed % 8));
    for (std::size_t i = 0; i < s.layers.size(); ++i) {
        s.layers[i].blend = static_cast<BlendMode>((seed + i) % 6);
    }
    s.blendSpace = seed % 2 == 0 ? BlendSpace::Srgb : BlendSpace::Linear;
    s.background.transparent = seed % 3 == 0;
    return s;
}

gl::ShadingProgram programFor(std::uint32_t seed) { return static_cast<gl::ShadingProgram>(seed % 3); }

const char* programName(gl::ShadingProgram kind) {
    switch (kind) {
        case gl::ShadingProgram::Specialized: return "specialized";
        case gl::ShadingProgram::Uniform: return "uniform";
        case gl::ShadingProgram::Storage: return "storage";
    }
    return "?";
}

// The largest channel difference over pixels not on a step of the model (steps.hpp):
// there GL and CPU compute the same continuous function in float, so the difference is
// rounding (and the GPU's transcendental functions), never a wrong branch.
double worstOffStep(const image::ImageF& gl, const image::ImageF& cpu, const image::GBuffer& g,
                    const FrameUniforms& frame, bool smooth) {
    cpu::ShadeOptions options;
    options.aovs = true;
    options.smooth = smooth;
    const std::vector<bool> step = test::stepPixels(frame, cpu::shade(g, frame, options).u);
    double worst = 0;
    for (std::size_t i = 0; i < step.size(); ++i) {
        for (std::size_t c = 0; c < 4 && !step[i]; ++c) {
            worst = std::max(worst, static_cast<double>(std::abs(gl.data[4 * i + c] - cpu.data[4 * i + c])));
        }
    }
    return worst;
}

// Mean and fraction bars over every pixel, and a worst case off the model's steps.
void expectClose(const image::ImageF& gl, const image::ImageF& cpu, const std::string& name, const image::GBuffer& g,
                 const FrameUniforms& frame, bool smooth) {
    const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
    const double worst = worstOffStep(gl, cpu, g, frame, smooth);
    std::printf("%s: mean %.2e (%.3f/255), over 8/255 %.3f%%, max %.3g, max off steps %.3g/255\n", name.c_str(),
                d.meanAbs, d.meanAbs * 255, 100 * d.fractionOver, d.maxAbs, worst * 255);
    const bool ok = d.meanAbs <= kMeanBar && d.fractionOver <= kFractionBar && worst <= kWorstOffStepBar;
    EXPECT_TRUE(ok) << name << ": mean " << d.meanAbs << ", fraction over " << d.fractionOver << ", worst off steps "
                    << worst * 255 << "/255";
    if (!ok) {
        test::writeDiffImages(name, gl, cpu);
    }
}

TEST(GlShading, MatchesCpuShadeOnRandomGBuffers) {
    gl::Renderer r(test::glContext());
    double worstMean = 0, worstFraction = 0;
    for (std::uint32_t seed = 1; seed <= 24; ++seed) {
        const Style style = parityStyle(seed);
        const FrameUniforms frame = resolveFrame(style, FrameContext{});
        // Odd sizes catch row flips; some G-buffers orthographic or without tangents.
        const image::GBuffer g = test::randomGBuffer(97, 61, 100 + seed, seed % 5 != 0, seed % 4 != 0);
        r.setGBuffer(g);
        r.setShadingProgram(programFor(seed));  // every way of passing layers and stops
        const image::ImageF gl = r.shade(frame, false);
        const image::ImageF cpu = cpu::shade(g, frame).color;
        ASSERT_EQ(gl.width, cpu.width);
        ASSERT_EQ(gl.height, cpu.height);
        expectClose(gl, cpu, "parity_seed" + std::to_string(seed) + "_" + programName(programFor(seed)), g, frame,
                    false);
        const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
        worstMean = std::max(worstMean, d.meanAbs);
        worstFraction = std::max(worstFraction, d.fractionOver);
    }
    std::printf("random G-buffers, 24 styles: worst mean %.3f/255, worst over-8/255 %.3f%%\n", worstMean * 255,
                100 * worstFraction);
}

// SPEC §6 per-pixel drivers (depth, facing, keyed ramps) in every program kind, exact and
// smoothed, against the C++ engine.
TEST(GlShading, PerPixelDriversMatchCpuShade) {
    gl::Renderer r(test::glContext());
    for (std::uint32_t seed = 1; seed <= 12; ++seed) {
        Style style = test::drivenStyle(7000 + seed, 1 + static_cast<int>(seed % 8));
        style.blendSpace = seed % 2 == 0 ? BlendSpace::Srgb : BlendSpace::Linear;
        const image::GBuffer g = test::randomGBuffer(67, 41, 300 + seed, true, seed % 4 != 0);
        const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(g, 0));
        r.setGBuffer(g);
        const gl::ShadingProgram kind = programFor(seed);
        r.setShadingProgram(kind);
        const bool smooth = seed % 2 == 1;
        const image::ImageF gl = r.shade(frame, smooth);
        cpu::ShadeOptions options;
        options.smooth = smooth;
        const image::ImageF cpu = cpu::shade(g, frame, options).color;
        // The mean and fraction bars: test::stepPixels finds a layer's steps from its static
        // cut-off, not from a per-pixel one, so the off-step worst case does not apply here.
        const std::string name =
            "drivers_seed" + std::to_string(seed) + "_" + programName(kind) + (smooth ? "_smooth" : "");
        const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
        std::printf("%s: mean %.2e (%.3f/255), over 8/255 %.3f%%, max %.3g\n", name.c_str(), d.meanAbs, d.meanAbs * 255,
                    100 * d.fractionOver, d.maxAbs);
        EXPECT_LE(d.meanAbs, kMeanBar) << name;
        EXPECT_LE(d.fractionOver, kFractionBar) << name;
    }
}

// The rendered sphere end to end: GL render + GL shade against read-back + cpu::shade,
// with both curvature sources (screen: the GL pass against cpu::screenCurvature).
TEST(GlShading, RenderedSphereMatchesCpuShade) {
    gl::Renderer r(test::glContext());
    r.setMesh(test::uvSphere(1.0, {0, 0, 0}, 96, 48));
    OrbitParams p;
    p.azimuthDeg = 25;
    p.elevationDeg = 15;
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, p, 128.0 / 96.0);
    for (CurvatureSource source : {CurvatureSource::Object, CurvatureSource::Screen}) {
        r.renderGBuffer(cam, identityMatrix(), 128, 96, source);
        const image::GBuffer g = r.readBackGBuffer();
        for (std::uint32_t seed = 40; seed < 44; ++seed) {
            Style style = parityStyle(seed);
            style.curvature.source = source;
            FrameContext fc;
            fc.worldToCamera = cam.worldToCamera;
            fc.objectToWorld = identityMatrix();
            const FrameUniforms frame = resolveFrame(style, fc);
            const image::ImageF gl = r.shade(frame, false);
            const image::ImageF cpu = cpu::shade(g, frame).color;
            expectClose(gl, cpu,
                        std::string("sphere_") + (source == CurvatureSource::Screen ? "screen" : "object") +
                            std::to_string(seed),
                        g, frame, false);
        }
    }
}

// Which pixels of its 2x2 quad a fragment's coarse derivatives read, in GL window
// coordinates (x right, y up; quad pixel (0,0) is the lower-left one, at even x and y):
// for the fragment at quad pixel (i, j), dFdxCoarse = f(x0+1, y0+rowForX[j][i]) -
// f(x0, y0+rowForX[j][i]) and dFdyCoarse = f(x0+colForY[j][i], y0+1) - f(x0+colForY[j][i], y0).
// A truly coarse implementation has one row and one column for the whole quad; llvmpipe
// (Mesa 22.3) uses each fragment's own row and column, i.e. dFdxCoarse = dFdxFine.
struct QuadConvention {
    int rowForX[2][2] = {{0, 0}, {0, 0}};
    int colForY[2][2] = {{0, 0}, {0, 0}};
    float fineX[2][2] = {{0, 0}, {0, 0}};  // dFdxFine of f = x y: the fragment's own centre y
    float fineY[2][2] = {{0, 0}, {0, 0}};  // dFdyFine: its own centre x
    bool coarse() const {
        return rowForX[0][0] == rowForX[0][1] && rowForX[0][0] == rowForX[1][0] && rowForX[0][0] == rowForX[1][1] &&
               colForY[0][0] == colForY[0][1] && colForY[0][0] == colForY[1][0] && colForY[0][0] == colForY[1][1];
    }
};

QuadConvention probeCoarseDerivatives() {
    test::glContext();
    const char* vs =
        "#version 450 core\nvoid main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), "
        "float(gl_VertexID & 2)); gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }\n";
    const char* fs =
        "#version 450 core\nout vec4 o; void main() { float f = gl_FragCoord.x * gl_FragCoord.y; "
        "o = vec4(dFdxCoarse(f), dFdyCoarse(f), dFdxFine(f), dFdyFine(f)); }\n";
    const auto compile = [](GLenum stage, const char* src) {
        GLuint s = glCreateShader(stage);
        glShaderSource(s, 1, &src, nullptr);
        glCompileShader(s);
        return s;
    };
    GLuint prog = glCreateProgram();
    GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
    glAttachShader(prog, v);
    glAttachShader(prog, f);
    glLinkProgram(prog);
    GLuint tex = 0, fbo = 0, vao = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &tex);
    glTextureStorage2D(tex, 1, GL_RGBA32F, 8, 8);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, tex, 0);
    glCreateVertexArrays(1, &vao);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, 8, 8);
    glUseProgram(prog);
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<float> px(8 * 8 * 4);
    glGetTextureImage(tex, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(px.size() * sizeof(float)), px.data());
    // Quad at (2, 4): f = x y at pixel centres, so dFdx = the row's centre y, dFdy = the
    // column's centre x.
    QuadConvention q;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            const float* o = &px[4 * static_cast<std::size_t>((4 + j) * 8 + (2 + i))];
            q.rowForX[j][i] = static_cast<int>(std::lround(o[0] - 0.5)) - 4;
            q.colForY[j][i] = static_cast<int>(std::lround(o[1] - 0.5)) - 2;
            q.fineX[j][i] = o[2];
            q.fineY[j][i] = o[3];
        }
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(1, &tex);
    glDeleteVertexArrays(1, &vao);
    glDeleteShader(v);
    glDeleteShader(f);
    glDeleteProgram(prog);
    return q;
}

TEST(GlShading, CoarseDerivativeQuadPixel) {
    const QuadConvention q = probeCoarseDerivatives();
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            std::printf("GL quad pixel (%d,%d): dFdxCoarse reads quad row %d, dFdyCoarse reads quad column %d\n", i, j,
                        q.rowForX[j][i], q.colForY[j][i]);
            // Fine derivatives (GLSL 4.50, derivative functions): the fragment's own row and column. With
            // f = x y at pixel centres, dFdxFine = y + 0.5 and dFdyFine = x + 0.5 exactly.
            EXPECT_EQ(q.fineX[j][i], static_cast<float>(4 + j) + 0.5f) << "dFdxFine at quad pixel " << i << "," << j;
            EXPECT_EQ(q.fineY[j][i], static_cast<float>(2 + i) + 0.5f) << "dFdyFine at quad pixel " << i << "," << j;
            EXPECT_TRUE(q.rowForX[j][i] == 0 || q.rowForX[j][i] == 1);
            EXPECT_TRUE(q.colForY[j][i] == 0 || q.colForY[j][i] == 1);
        }
    }
    // Coarse derivatives are one row and one column for the whole quad, or the fine ones
    // (what llvmpipe does, the reason SPEC §4b is built from fine derivatives).
    bool fine = true;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            fine = fine && q.rowForX[j][i] == j && q.colForY[j][i] == i;
        }
    }
    EXPECT_TRUE(q.coarse() || fine);
    if (test::glContext().info().renderer.find("llvmpipe") != std::string::npos) {
        EXPECT_TRUE(fine) << "llvmpipe's coarse derivatives read each fragment's own row and column";
    }
    std::printf("coarse derivatives are %s on %s\n", q.coarse() ? "one per quad" : "per row/column (= fine)",
                test::glContext().info().renderer.c_str());
}

// SPEC §4b: the GL smoothed pass against cpu::shade with smooth = true (the SIMD engine)
// and cpu::shadeReference (scalar), on rendered spheres of even and odd sizes (odd sizes
// have quads cut by the image border) and on random G-buffers with partial coverage.
TEST(GlShading, SmoothedMatchesCpu) {
    gl::Renderer r(test::glContext());
    r.setMesh(test::uvSphere(1.0, {0, 0, 0}, 96, 48));
    cpu::ShadeOptions smooth;
    smooth.smooth = true;
    const int sizes[2][2] = {{160, 120}, {161, 119}};
    for (const auto& size : sizes) {
        OrbitParams p;
        p.azimuthDeg = -30;
        p.elevationDeg = 25;
        const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, p, static_cast<double>(size[0]) / size[1]);
        r.renderGBuffer(cam, identityMatrix(), size[0], size[1], CurvatureSource::Object);
        const image::GBuffer g = r.readBackGBuffer();
        r.setGBuffer(g);  // shade exactly the read-back values
        for (std::uint32_t seed = 60; seed < 72; ++seed) {
            Style style = parityStyle(seed);
            for (Layer& L : style.layers) {  // hard steps and constant ramps: what §4b smooths
                if (seed % 2 == 0) {
                    L.falloff = L.cutoff.constant();
                }
                if (seed % 3 != 1) {
                    std::get<Ramp>(L.ramp).interpolation = Interpolation::Constant;
                }
            }
            FrameContext fc;
            fc.worldToCamera = cam.worldToCamera;
            fc.objectToWorld = identityMatrix();
            const FrameUniforms frame = resolveFrame(style, fc);
            r.setShadingProgram(programFor(seed));
            const image::ImageF gl = r.shade(frame, true);
            const std::string name =
                "smooth_" + std::to_string(size[0]) + "x" + std::to_string(size[1]) + "_seed" + std::to_string(seed);
            expectClose(gl, cpu::shade(g, frame, smooth).color, name, g, frame, true);
            if (seed == 60) {
                expectClose(gl, cpu::shadeReference(g, frame, smooth).color, name + "_reference", g, frame, true);
            }
        }
    }
    for (std::uint32_t seed = 80; seed < 86; ++seed) {
        Style style = parityStyle(seed);
        for (Layer& L : style.layers) {
            L.falloff = L.cutoff.constant() + 1;
        }
        const FrameUniforms frame = resolveFrame(style, FrameContext{});
        const image::GBuffer g =
            test::randomGBuffer(97 + static_cast<int>(seed % 2), 61 + static_cast<int>(seed % 2), seed);
        r.setGBuffer(g);
        r.setShadingProgram(programFor(seed));
        expectClose(r.shade(frame, true), cpu::shade(g, frame, smooth).color,
                    "smooth_random_seed" + std::to_string(seed) + "_" + programName(programFor(seed)), g, frame, true);
    }
}

// SPEC §4b in GLSL on the hand-built G-buffer with hand-worked values
// (tests/support/smoothing_known_answer.hpp): the quad footprint from the lower-left pixel,
// the +0.5 offset, "both pixels shaded", an odd height's lone top row; every program kind.
TEST(GlShading, SmoothingKnownAnswer) {
    namespace ka = test::smoothing;
    gl::Renderer r(test::glContext());
    r.setGBuffer(ka::handBuiltGBuffer());
    for (const auto& [layer, expected] :
         {std::pair{ka::kHardStep, &ka::kHardStepExpected}, std::pair{ka::kRampJump, &ka::kRampJumpExpected}}) {
        const FrameUniforms frame = ka::frameFor(layer);
        for (std::uint32_t kind = 0; kind < 3; ++kind) {
            r.setShadingProgram(static_cast<gl::ShadingProgram>(kind));
            const image::ImageF img = r.shade(frame, true);
            ASSERT_EQ(img.width, ka::kW);
            ASSERT_EQ(img.height, ka::kH);
            for (std::size_t i = 0; i < expected->size(); ++i) {
                EXPECT_NEAR(img.data[4 * i], (*expected)[i], 1e-3)  // GLSL acos: up to 5e-4 off in u/w
                    << programName(static_cast<gl::ShadingProgram>(kind)) << " pixel (" << i % ka::kW << ", "
                    << i / ka::kW << ")";
            }
        }
    }
}

}  // namespace
}  // namespace primshade
