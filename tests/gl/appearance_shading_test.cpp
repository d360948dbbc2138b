// SPEC §4c on the GL shading path: "base": "material", layer tint and per-material styles
// in the GLSL against the C++ engine (cpu::shade) on G-buffers rendered from textured,
// vertex-coloured and two-material meshes written here (tests/support/test_assets.hpp),
// and known answers: the asymmetric checker times the band colour pixel for pixel, each
// material with its own style.
//
// Tolerance: the parity bar of tests/gl/shading_test.cpp (mean |GL - CPU| <= 1/255 over
// every channel, at most 0.5% of pixels with a channel off by more than 8/255); known
// answers within 2/255 (8-bit texels through sRGB decode and encode, trilinear weights of
// one uniform cell).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "gl_test_support.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/gl/renderer.hpp"
#include "tests/geometry/test_util.hpp"
#include "tests/support/test_assets.hpp"

namespace primshade {
namespace {

constexpr double kMeanBar = 1.0 / 255;
constexpr double kOverBar = 8.0 / 255;
constexpr double kFractionBar = 0.005;
constexpr int kSize = 128;

Camera frontCamera(double radius) {
    OrbitParams p;
    p.azimuthDeg = 10;
    p.elevationDeg = 8;
    p.orthographic = true;
    return orbitCamera(BoundingSphere{{0, 0, 0}, radius}, p, 1.0);
}

// The textured quad of the known answers (the checker, a factor) and a G-buffer of it.
image::GBuffer checkerGBuffer(gl::Renderer& r, const test::TempDir& dir, std::array<float, 4> factor) {
    test::writePng(dir.path() / "checker.png", test::asymmetricChecker(64));
    test::GltfQuad q;
    q.baseColorImage = "checker.png";
    q.factor = factor;
    q.vertexColors = false;
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    r.setMesh(geometry::importMesh(dir.path() / "quad.gltf"));
    r.renderGBuffer(frontCamera(1.5), identityMatrix(), kSize, kSize, CurvatureSource::Object);
    return r.readBackGBuffer();
}

void expectParity(const image::ImageF& gl, const image::ImageF& cpu, const std::string& name) {
    const test::ImageDiff d = test::compareImages(gl, cpu, kOverBar);
    EXPECT_LE(d.meanAbs, kMeanBar) << name;
    EXPECT_LE(d.fractionOver, kFractionBar) << name << " (max " << d.maxAbs * 255 << "/255)";
    if (d.meanAbs > kMeanBar || d.fractionOver > kFractionBar) {
        test::writeDiffImages(name, gl, cpu);
    }
}

const char* kTexturedStyle = R"({"primshade_style": 1, "base": "material", "blend_space": "BLEND",
  "background": "#203040",
  "layers": [
    {"name": "bands", "blend": "multiply", "light": {"direction": [0.5, 0.4, 0.75], "space": "view"},
     "cutoff": 180, "falloff": 180,
     "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.3, "color": "#b0a0d0"},
                        {"pos": 0.5, "color": "#506090"}], "interpolation": "constant", "domain": "full"}},
    {"name": "tinted rim", "blend": "over", "tint": 0.7, "opacity": 0.8,
     "light": {"direction": [-0.6, 0.2, 0.3], "space": "view"}, "cutoff": 60, "falloff": 30,
     "ramp": {"stops": [{"pos": 0, "color": "#ffd080"}]}},
    {"name": "highlight", "specularity": 1, "light": {"direction": [0.3, 0.5, 0.8], "space": "view"},
     "cutoff": 15, "falloff": 8, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}
  ]})";

Style texturedStyle(const std::string& blendSpace) {
    std::string text = kTexturedStyle;
    text.replace(text.find("BLEND"), 5, blendSpace);
    return parseStyle(text);
}

TEST(GlAppearanceShading, BaseMaterialAndTintMatchCpuOnTexturedQuad) {
    test::TempDir dir;
    gl::Renderer r(test::glContext());
    const image::GBuffer g = checkerGBuffer(r, dir, {0.9f, 0.8f, 1.0f, 1.0f});
    ASSERT_TRUE(g.hasAlbedo());
    for (const char* space : {"srgb", "linear"}) {
        const FrameUniforms frame = resolveFrame(texturedStyle(space), FrameContext{});
        ASSERT_EQ(frame.baseFromAlbedo, 1);
        for (const gl::ShadingProgram kind :
             {gl::ShadingProgram::Specialized, gl::ShadingProgram::Uniform, gl::ShadingProgram::Storage}) {
            for (const bool smooth : {false, true}) {
                r.setShadingProgram(kind);
                const image::ImageF gl = r.shade(frame, smooth);
                cpu::ShadeOptions options;
                options.smooth = smooth;
                const cpu::ShadedImage cpu = cpu::shade(g, frame, options);
                expectParity(gl, cpu.color,
                             std::string("textured_") + space + "_" + std::to_string(static_cast<int>(kind)) +
                                 (smooth ? "_smooth" : ""));
            }
        }
    }
}

// One multiply layer of constant colour K lit everywhere: C = a K, the checker's texel
// (sRGB-encoded in the blend space, so texel / 255) times K, cell by cell.
TEST(GlAppearanceShading, CheckerTimesTheBandColourPixelForPixel) {
    test::TempDir dir;
    gl::Renderer r(test::glContext());
    const image::GBuffer g = checkerGBuffer(r, dir, {1, 1, 1, 1});
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "material", "background": "#000000",
        "layers": [{"blend": "multiply", "light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 180,
                    "falloff": 180, "ramp": {"stops": [{"pos": 0, "color": "#80c0ff"}]}}]})");
    const FrameUniforms frame = resolveFrame(style, FrameContext{});
    const float K[3] = {128.0f / 255, 192.0f / 255, 1.0f};
    const image::ImageF gl = r.shade(frame, false);
    const cpu::ShadedImage cpu = cpu::shade(g, frame, {});
    int checked = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0)) {
            continue;
        }
        const float x = g.px[i], y = g.py[i];
        if (std::abs(x) < 0.15f || std::abs(y) < 0.15f || std::abs(x) > 0.85f || std::abs(y) > 0.85f) {
            continue;
        }
        const test::Rgba8 t =
            y > 0 ? (x > 0 ? test::kTopRight : test::kTopLeft) : (x > 0 ? test::kBottomRight : test::kBottomLeft);
        for (int c = 0; c < 3; ++c) {
            const float expect = static_cast<float>(t[static_cast<std::size_t>(c)]) / 255.0f * K[c];
            ASSERT_NEAR(gl.data[4 * i + static_cast<std::size_t>(c)], expect, 2.0 / 255) << "GL at " << x << ", " << y;
            ASSERT_NEAR(cpu.color.data[4 * i + static_cast<std::size_t>(c)], expect, 2.0 / 255)
                << "C++ at " << x << ", " << y;
        }
        ++checked;
    }
    EXPECT_GT(checked, 2000);
}

TEST(GlAppearanceShading, VertexColoursMatchCpu) {
    test::TempDir dir;
    test::GltfQuad q;
    q.vertexColors = true;
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    gl::Renderer r(test::glContext());
    r.setMesh(geometry::importMesh(dir.path() / "quad.gltf"));
    r.renderGBuffer(frontCamera(1.5), identityMatrix(), kSize, kSize, CurvatureSource::Object);
    const image::GBuffer g = r.readBackGBuffer();
    const FrameUniforms frame = resolveFrame(texturedStyle("srgb"), FrameContext{});
    r.setShadingProgram(gl::ShadingProgram::Specialized);
    expectParity(r.shade(frame, true), cpu::shade(g, frame, cpu::ShadeOptions{.smooth = true}).color, "colours");
}

// Two quads, two materials: the top-level style paints Left, "Right" has its own.
TEST(GlAppearanceShading, TwoMaterialsTwoStyles) {
    test::TempDir dir;
    test::writeTwoMaterialObj(dir.path() / "two.obj", "", {0.3f, 0.3f, 0.3f}, {0.8f, 0.1f, 0.2f});
    gl::Renderer r(test::glContext());
    r.setMesh(geometry::importMesh(dir.path() / "two.obj"));
    r.renderGBuffer(frontCamera(2.5), identityMatrix(), kSize, kSize, CurvatureSource::Object);
    const image::GBuffer g = r.readBackGBuffer();
    ASSERT_EQ(g.materials.size(), 2u);
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#204080", "background": "#000000",
        "layers": [{"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 180, "falloff": 180,
                    "ramp": {"stops": [{"pos": 0, "color": "#ff0000"}]}}],
        "materials": {"Ri*": {"base": "#000000", "layers": [
            {"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 180, "falloff": 180,
             "ramp": {"stops": [{"pos": 0, "color": "#00ff00"}]}}]}}})");
    const FrameSet frames = resolveFrames(style, g.materials, FrameContext{});
    ASSERT_EQ(frames.styles.size(), 2u);
    for (const bool smooth : {false, true}) {
        const image::ImageF gl = r.shade(frames, smooth);
        cpu::ShadedImage cpu;
        cpu::ShadeOptions options;
        options.smooth = smooth;
        cpu::shade(g, frames, options, cpu);
        expectParity(gl, cpu.color, smooth ? "two_materials_smooth" : "two_materials");
        int left = 0, right = 0;
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            if (!(g.a[i] > 0) || std::abs(g.px[i]) < 0.1f) {
                continue;
            }
            const bool isRight = g.px[i] > 0;
            (isRight ? right : left) += 1;
            EXPECT_NEAR(gl.data[4 * i], isRight ? 0.0f : 1.0f, 1e-6) << g.px[i];
            EXPECT_NEAR(gl.data[4 * i + 1], isRight ? 1.0f : 0.0f, 1e-6) << g.px[i];
        }
        EXPECT_GT(left, 1000);
        EXPECT_GT(right, 1000);
    }
}

}  // namespace
}  // namespace primshade
