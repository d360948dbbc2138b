// The GLSL shading pass against the C++ shading: cpu::shade without smoothing, and a
// test-local C++ implementation of SPEC §4b (shading.hpp's smoothed functions with the
// quad-coarse forward differences GLSL's dFdxCoarse/dFdyCoarse use) with smoothing.
//
// Tolerance (the issue's): mean |GL - CPU| <= 1/255 over all RGBA channels, and at most
// 0.5% of pixels with a channel off by more than 8/255. Failures write actual, expected
// and diff PNGs into the test folder.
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

namespace primshade {
namespace {

constexpr double kMeanBar = 1.0 / 255;
constexpr double kOverBar = 8.0 / 255;
constexpr double kFractionBar = 0.005;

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

void expectClose(const ImageF& gl, const ImageF& cpu, const std::string& name) {
    const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
    std::printf("%s: mean %.2e (%.3f/255), over 8/255 %.3f%%, max %.3g\n", name.c_str(), d.meanAbs, d.meanAbs * 255,
                100 * d.fractionOver, d.maxAbs);
    const bool ok = d.meanAbs <= kMeanBar && d.fractionOver <= kFractionBar;
    EXPECT_TRUE(ok) << name << ": mean " << d.meanAbs << ", fraction over " << d.fractionOver;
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
        const GBuffer g = test::randomGBuffer(97, 61, 100 + seed, seed % 5 != 0, seed % 4 != 0);
        r.setGBuffer(g);
        const ImageF gl = r.shade(frame, false);
        const ImageF cpu = cpu::shade(g, frame).color;
        ASSERT_EQ(gl.width, cpu.width);
        ASSERT_EQ(gl.height, cpu.height);
        expectClose(gl, cpu, "parity_seed" + std::to_string(seed));
        const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
        worstMean = std::max(worstMean, d.meanAbs);
        worstFraction = std::max(worstFraction, d.fractionOver);
    }
    std::printf("random G-buffers, 24 styles: worst mean %.3f/255, worst over-8/255 %.3f%%\n", worstMean * 255,
                100 * worstFraction);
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
        const GBuffer g = r.readGBuffer();
        for (std::uint32_t seed = 40; seed < 44; ++seed) {
            Style style = parityStyle(seed);
            style.curvature.source = source;
            FrameContext fc;
            fc.worldToCamera = cam.worldToCamera;
            fc.objectToWorld = identityMatrix();
            const FrameUniforms frame = resolveFrame(style, fc);
            const ImageF gl = r.shade(frame, false);
            const ImageF cpu = cpu::shade(g, frame).color;
            expectClose(gl, cpu, std::string("sphere_") + (source == CurvatureSource::Screen ? "screen" : "object") +
                                     std::to_string(seed));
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
    bool coarse() const {
        return rowForX[0][0] == rowForX[0][1] && rowForX[0][0] == rowForX[1][0] && rowForX[0][0] == rowForX[1][1] &&
               colForY[0][0] == colForY[0][1] && colForY[0][0] == colForY[1][0] && colForY[0][0] == colForY[1][1];
    }
};

QuadConvention probeCoarseDerivatives() {
    test::glContext();
    const char* vs = "#version 450 core\nvoid main() { vec2 p = vec2(float((gl_VertexID << 1) & 2), "
                     "float(gl_VertexID & 2)); gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0); }\n";
    const char* fs = "#version 450 core\nout vec4 o; void main() { float f = gl_FragCoord.x * gl_FragCoord.y; "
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
            EXPECT_TRUE(q.rowForX[j][i] == 0 || q.rowForX[j][i] == 1);
            EXPECT_TRUE(q.colForY[j][i] == 0 || q.colForY[j][i] == 1);
        }
    }
    std::printf("coarse derivatives are %s on %s\n", q.coarse() ? "one per quad" : "per row/column (= fine)",
                test::glContext().info().renderer.c_str());
}

// SPEC §4b in C++, from shading.hpp: u and p per layer and pixel (u = π where not
// shaded), coarse forward differences inside each GL 2x2 quad with the reference pixel
// the probe found, then the smoothed intensity and ramp. Precondition: even sizes.
ImageF shadeSmoothedReference(const GBuffer& g, const FrameUniforms& F, QuadConvention q) {
    using namespace shading;
    const int W = g.width, H = g.height;
    const std::size_t n = g.pixelCount();
    const std::size_t layers = F.layers.size();
    std::vector<float> u(n * layers), pp(n * layers);
    std::vector<Surface> surf(n);
    std::vector<float> cover(n, 0.0f);
    const std::vector<float> kappa = cpu::curvatureFor(g, static_cast<CurvatureSource>(F.curvatureSource));
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3f N{g.nx[i], g.ny[i], g.nz[i]};
        const float A = coverageAt(g, i);
        const bool shaded = isShaded(N, A);
        cover[i] = shaded ? A : 0.0f;
        if (shaded) {
            const Vec3f P = g.isPerspective() ? Vec3f{g.px[i], g.py[i], g.pz[i]} : Vec3f{};
            const Vec3f T = g.hasTangent() ? Vec3f{g.tx[i], g.ty[i], g.tz[i]} : Vec3f{};
            surf[i] = makeSurface(N, viewDirection(g.isPerspective(), P), T, kappa[i] * F.curvatureScale);
        }
        for (std::size_t l = 0; l < layers; ++l) {
            const LayerUniforms& L = F.layers[l];
            const Vec3f lv{L.light[0], L.light[1], L.light[2]};
            u[i * layers + l] = shaded ? angleFromCentre(L, surf[i], lv) : kPi;
            pp[i * layers + l] = rampPosition(L, u[i * layers + l]);
        }
    }
    // Image pixel (x, y) (row 0 top) is GL pixel (x, H-1-y).
    const auto index = [W, H](int x, int yGl) { return static_cast<std::size_t>(H - 1 - yGl) * W + x; };
    ImageF out(W, H, 4);
    for (int yGl = 0; yGl < H; ++yGl) {
        for (int x = 0; x < W; ++x) {
            const int x0 = x & ~1, y0 = yGl & ~1;
            const std::size_t i = index(x, yGl);
            const int ry = y0 + q.rowForX[yGl - y0][x - x0], rx = x0 + q.colForY[yGl - y0][x - x0];
            const std::size_t ax0 = index(x0, ry), ax1 = index(x0 + 1, ry);
            const std::size_t ay0 = index(rx, y0), ay1 = index(rx, y0 + 1);
            float C[3] = {F.base[0], F.base[1], F.base[2]};
            for (std::size_t l = 0; l < layers; ++l) {
                const LayerUniforms& L = F.layers[l];
                const float wu = std::abs(u[ax1 * layers + l] - u[ax0 * layers + l]) +
                                 std::abs(u[ay1 * layers + l] - u[ay0 * layers + l]);
                const float wp = std::abs(pp[ax1 * layers + l] - pp[ax0 * layers + l]) +
                                 std::abs(pp[ay1 * layers + l] - pp[ay0 * layers + l]);
                const float uu = u[i * layers + l];
                const float I = intensitySmoothed(L, uu, wu);
                const Rgba k = rampColorSmoothed(F, L, pp[i * layers + l], wp);
                const float a = I * k.a * L.opacity;
                const auto mode = static_cast<BlendMode>(L.blend);
                C[0] = blendChannel(mode, C[0], k.r * L.lightColor[0], a);
                C[1] = blendChannel(mode, C[1], k.g * L.lightColor[1], a);
                C[2] = blendChannel(mode, C[2], k.b * L.lightColor[2], a);
            }
            const Rgba o = cover[i] > 0 ? overBackground(F, Rgba{C[0], C[1], C[2], 1}, cover[i])
                                        : overBackground(F, Rgba{}, 0.0f);
            float* px = out.data.data() + 4 * i;
            px[0] = o.r, px[1] = o.g, px[2] = o.b, px[3] = o.a;
        }
    }
    return out;
}

TEST(GlShading, SmoothedMatchesCoarseDerivativeReference) {
    const QuadConvention q = probeCoarseDerivatives();
    gl::Renderer r(test::glContext());
    r.setMesh(test::uvSphere(1.0, {0, 0, 0}, 96, 48));
    OrbitParams p;
    p.azimuthDeg = -30;
    p.elevationDeg = 25;
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, p, 160.0 / 120.0);
    r.renderGBuffer(cam, identityMatrix(), 160, 120, CurvatureSource::Object);
    const GBuffer g = r.readGBuffer();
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
        const ImageF gl = r.shade(frame, true);
        const ImageF ref = shadeSmoothedReference(g, frame, q);
        expectClose(gl, ref, "smooth_seed" + std::to_string(seed));
    }
}

}  // namespace
}  // namespace primshade
