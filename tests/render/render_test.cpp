// The render pipeline on Mesa's llvmpipe (headless EGL): the default scene, GL-versus-CPU
// shading, the G-buffer round trip through `shade`, supersampling, real meshes, goldens.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <stb_image.h>
#include <stb_image_write.h>
#include <unistd.h>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"
#include "tests/support/steps.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

Style preset(const char* name) { return parseStyle(*presetStyleJson(name), name); }

// One renderer (one GL context) for the whole test program.
render::SceneRenderer& renderer() {
    static render::SceneRenderer r;
    return r;
}

const geometry::Mesh& defaultScene() {
    static const geometry::Mesh m = geometry::makeDefaultScene();
    return m;
}

render::RenderSettings small(render::ShadingBackend backend) {
    render::RenderSettings s;
    s.width = 320;
    s.height = 180;
    s.shading = backend;
    return s;
}

struct Diff {
    double mean = 0;          // mean abs difference over all channels, in 1/255 units
    double fractionOver = 0;  // pixels with any channel off by more than `tol`/255
    double worst = 0;
};

// Display-encoded comparison (what a PNG would hold), in 1/255 units.
Diff compareDisplay(const image::ImageF& a, const image::ImageF& b, double tol) {
    Diff d;
    const std::size_t pixels = a.data.size() / static_cast<std::size_t>(a.channels);
    std::size_t over = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        bool bad = false;
        for (int c = 0; c < a.channels; ++c) {
            const std::size_t k = i * static_cast<std::size_t>(a.channels) + static_cast<std::size_t>(c);
            const double x = std::abs(std::clamp(a.data[k], 0.0f, 1.0f) - std::clamp(b.data[k], 0.0f, 1.0f)) * 255.0;
            d.mean += x;
            d.worst = std::max(d.worst, x);
            bad = bad || x > tol;
        }
        over += bad ? 1 : 0;
    }
    d.mean /= static_cast<double>(a.data.size());
    d.fractionOver = static_cast<double>(over) / static_cast<double>(pixels);
    return d;
}

TEST(Render, DefaultSceneLooksLikeAnIllustration) {
    renderer().setMesh(defaultScene());
    const render::RenderResult r = renderer().render(preset("default"), small(render::ShadingBackend::Cpu));
    const image::ImageF png = cpu::encodeDisplay(r.image, r.frame);
    ASSERT_EQ(png.width, 320);
    std::size_t covered = 0;
    std::set<std::array<long, 3>> colours;
    for (std::size_t i = 0; i < png.data.size() / 3; ++i) {
        for (int c = 0; c < 3; ++c) {
            ASSERT_TRUE(std::isfinite(png.data[3 * i + static_cast<std::size_t>(c)]));
        }
        const std::array<long, 3> rgb{std::lround(png.data[3 * i] * 255), std::lround(png.data[3 * i + 1] * 255),
                                      std::lround(png.data[3 * i + 2] * 255)};
        colours.insert(rgb);
    }
    for (const float a : r.image.color.data) {
        ASSERT_TRUE(std::isfinite(a));
    }
    // The scene fills a good part of the frame but not all of it.
    const render::RenderResult withG = [&] {
        render::RenderSettings s = small(render::ShadingBackend::Cpu);
        s.keepGBuffer = true;
        return renderer().render(preset("default"), s);
    }();
    ASSERT_TRUE(withG.gbuffer.has_value());
    for (const float a : withG.gbuffer->a) {
        covered += a > 0 ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / (320.0 * 180.0);
    EXPECT_GT(coverage, 0.11);  // 0.129 with the auto-fit margin (kFitMargin)
    EXPECT_LT(coverage, 0.8);
    EXPECT_GT(colours.size(), 30u);  // bands, highlights and smoothed edges, not flat
}

// In 1/255, display values; measured worst 1.98/255 (comic, smoothed), 0.27 for the others.
constexpr double kGlCpuWorstOffStep = 4.0;

TEST(Render, GlAndCpuShadingAgree) {
    renderer().setMesh(defaultScene());
    for (const char* name : {"default", "comic", "wrapped", "sunset"}) {
        for (bool smooth : {false, true}) {
            render::RenderSettings s = small(render::ShadingBackend::Cpu);
            s.smooth = smooth;
            s.time = 1.5;
            s.aovs = true;  // u per layer, to find the pixels on a step of the model
            const render::RenderResult cpu = renderer().render(preset(name), s);
            s.shading = render::ShadingBackend::Gl;
            const render::RenderResult gl = renderer().render(preset(name), s);
            EXPECT_EQ(gl.backend, "gl");
            const image::ImageF a = cpu::encodeDisplay(cpu.image, cpu.frame),
                                b = cpu::encodeDisplay(gl.image, gl.frame);
            const Diff d = compareDisplay(a, b, 8);
            EXPECT_LE(d.mean, 1.0) << name << " smooth " << smooth;
            EXPECT_LE(d.fractionOver, 0.005) << name << " smooth " << smooth << " worst " << d.worst;
            // Off the steps (tests/support/steps.hpp) a worst case: only rounding separates the
            // two there; step pixels may differ by a layer's contrast, within the fraction above.
            const std::vector<bool> step = test::stepPixels(cpu.frame, cpu.image.u);
            double worst = 0;
            for (std::size_t i = 0; i < step.size(); ++i) {
                for (std::size_t c = 0; c < 3 && !step[i]; ++c) {
                    worst =
                        std::max(worst, 255.0 * std::abs(static_cast<double>(a.data[3 * i + c]) - b.data[3 * i + c]));
                }
            }
            std::printf("%s smooth %d: worst off the steps %.2f/255\n", name, smooth ? 1 : 0, worst);
            EXPECT_LE(worst, kGlCpuWorstOffStep) << name << " smooth " << smooth;
        }
    }
}

TEST(Render, GBufferOutThenShadeReproducesTheRender) {
    renderer().setMesh(defaultScene());
    render::RenderSettings s = small(render::ShadingBackend::Cpu);
    s.keepGBuffer = true;
    const Style style = preset("default");
    const render::RenderResult r = renderer().render(style, s);
    const fs::path dir = fs::temp_directory_path() / ("primshade_render_gbuffer_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    image::writeGBufferExr(dir / "g.exr", *r.gbuffer);
    const image::GBuffer g = image::readGBuffer(dir / "g.exr");
    ASSERT_TRUE(g.worldToCamera.has_value());
    ASSERT_TRUE(g.objectToWorld.has_value());
    ASSERT_TRUE(g.depthRange.has_value());
    cpu::ShadeOptions options;
    options.smooth = true;
    const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(g, 0));
    const cpu::ShadedImage shaded = cpu::shade(g, frame, options);
    const Diff d = compareDisplay(cpu::encodeDisplay(r.image, r.frame), cpu::encodeDisplay(shaded, frame), 8);
    EXPECT_LE(d.mean, 1.0);
    EXPECT_LE(d.fractionOver, 0.005);
    fs::remove_all(dir);
}

TEST(Render, SupersamplingSoftensEdgesAndKeepsTheSize) {
    renderer().setMesh(defaultScene());
    render::RenderSettings one = small(render::ShadingBackend::Cpu);
    render::RenderSettings four = one;
    four.samples = 4;
    four.aovs = true;
    // comic's shading without its ink lines, which are drawn at the output size after the
    // resolve (so not the 2x2 filter of a render at twice the size).
    Style comic = preset("comic");
    comic.lines.clear();
    const render::RenderResult a = renderer().render(comic, one);
    const render::RenderResult b = renderer().render(comic, four);
    EXPECT_EQ(b.image.color.width, 320);
    EXPECT_EQ(b.image.color.height, 180);
    ASSERT_EQ(b.image.u.size(), b.frame.layers.size());
    EXPECT_EQ(b.image.u[0].width, 320);
    // Expected values: 4 samples are the 2x2 box filter, in linear light, of the same frame
    // rendered at twice the size (comic blends in sRGB: decode, average, encode).
    render::RenderSettings twice = one;
    twice.width = 640;
    twice.height = 360;
    const render::RenderResult big = renderer().render(comic, twice);
    ASSERT_EQ(b.frame.blendSpace, static_cast<std::int32_t>(BlendSpace::Srgb));
    const auto decode = [](double x) { return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4); };
    const auto encode = [](double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055; };
    double worst = 0;
    std::size_t edges = 0, softened = 0;
    for (int y = 0; y < 180; ++y) {
        for (int x = 0; x < 320; ++x) {
            for (int c = 0; c < 3; ++c) {
                double sum = 0, lo = 1e30, hi = -1e30;
                for (int sy = 0; sy < 2; ++sy) {
                    for (int sx = 0; sx < 2; ++sx) {
                        const double v = big.image.color.row(2 * y + sy)[4 * (2 * x + sx) + c];
                        sum += decode(v);
                        lo = std::min(lo, v);
                        hi = std::max(hi, v);
                    }
                }
                const double got = b.image.color.row(y)[4 * x + c];
                worst = std::max(worst, std::abs(got - encode(sum / 4)));
                if (c == 0 && hi - lo > 0.1) {
                    ++edges;  // the four samples differ: an edge the filter softens
                    softened += got > lo + 0.01 && got < hi - 0.01 ? 1 : 0;
                }
            }
        }
    }
    EXPECT_LT(worst, 1e-4);
    EXPECT_GT(edges, 500u);
    EXPECT_GT(softened, edges / 2) << "edge pixels strictly between their samples";
    // Against one sample per pixel only edges move: a few percent of the pixels.
    const Diff d = compareDisplay(cpu::encodeDisplay(a.image, a.frame), cpu::encodeDisplay(b.image, b.frame), 8);
    EXPECT_GT(d.fractionOver, 0.005);
    EXPECT_LT(d.fractionOver, 0.1);
}

TEST(Render, SameFrameTwiceIsIdentical) {
    renderer().setMesh(defaultScene());
    for (render::ShadingBackend b : {render::ShadingBackend::Cpu, render::ShadingBackend::Gl}) {
        const render::RenderResult x = renderer().render(preset("default"), small(b));
        const render::RenderResult y = renderer().render(preset("default"), small(b));
        EXPECT_EQ(x.image.color.data, y.image.color.data);
    }
}

// One file per accepted format from Debian's assimp-testmodels.
TEST(Render, RealMeshesFromAssimpTestModels) {
    for (const char* file :
         {"OBJ/spider.obj", "PLY/Wuson.ply", "STL/Spider_binary.stl", "OFF/Wuson.off",
          "glTF2/BoxTextured-glTF/BoxTextured.gltf", "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb",
          "FBX/spider.fbx", "Collada/duck.dae", "3DS/fels.3ds", "BLEND/Suzanne_248.blend"}) {
        const fs::path path = fs::path("/usr/share/assimp/models") / file;
        if (!fs::exists(path)) {
            ADD_FAILURE() << path << " missing (Debian package assimp-testmodels)";
            continue;
        }
        renderer().setMesh(geometry::importMesh(path));
        render::RenderSettings s = small(render::ShadingBackend::Auto);
        s.keepGBuffer = true;
        const render::RenderResult r = renderer().render(preset("default"), s);
        std::size_t covered = 0;
        for (const float a : r.gbuffer->a) {
            covered += a > 0 ? 1 : 0;
        }
        EXPECT_GT(covered, 320u * 180u / 30) << file;  // framed (with the auto-fit margin): the model is visible
    }
}

// Golden image: a small frame of the default scene and style, CPU shading, compared with
// tests/data/golden/default_scene.png. Tolerance: 5/255 on at most 0.5% of pixels (the
// rasteriser's and libm's last bits move edge pixels and band boundaries). Re-made for the
// anti-aliased silhouettes (issue 9): 0.78% of the pixels moved against the hard-edged one.
TEST(Render, GoldenDefaultScene) {
    renderer().setMesh(defaultScene());
    const render::RenderResult r = renderer().render(preset("default"), small(render::ShadingBackend::Cpu));
    const image::ImageF actual = cpu::encodeDisplay(r.image, r.frame);
    const fs::path golden = fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/golden/default_scene.png";
    const auto toBytes = [](const image::ImageF& img) {
        std::vector<unsigned char> bytes(img.data.size());
        for (std::size_t i = 0; i < bytes.size(); ++i) {
            bytes[i] = static_cast<unsigned char>(std::floor(255.0f * std::clamp(img.data[i], 0.0f, 1.0f) + 0.5f));
        }
        return bytes;
    };
    const std::vector<unsigned char> got = toBytes(actual);
    if (std::getenv("PRIMSHADE_UPDATE_GOLDEN") != nullptr) {
        stbi_write_png(golden.c_str(), actual.width, actual.height, 3, got.data(), actual.width * 3);
        GTEST_SKIP() << "golden updated";
    }
    int w = 0, h = 0, n = 0;
    unsigned char* ref = stbi_load(golden.c_str(), &w, &h, &n, 3);
    ASSERT_NE(ref, nullptr) << golden << " (run with PRIMSHADE_UPDATE_GOLDEN=1 to create it)";
    ASSERT_EQ(w, actual.width);
    ASSERT_EQ(h, actual.height);
    std::size_t over = 0;
    std::vector<unsigned char> diff(got.size());
    for (std::size_t i = 0; i < got.size() / 3; ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(static_cast<int>(got[3 * i + static_cast<std::size_t>(c)]) -
                                             static_cast<int>(ref[3 * i + static_cast<std::size_t>(c)])));
        }
        over += worst > 5 ? 1 : 0;
        const auto v = static_cast<unsigned char>(std::min(255, worst * 16));
        diff[3 * i] = v, diff[3 * i + 1] = v, diff[3 * i + 2] = v;
    }
    stbi_image_free(ref);
    const double fraction = static_cast<double>(over) / (static_cast<double>(got.size()) / 3);
    if (fraction > 0.005) {
        stbi_write_png("default_scene.actual.png", actual.width, actual.height, 3, got.data(), actual.width * 3);
        stbi_write_png("default_scene.diff.png", actual.width, actual.height, 3, diff.data(), actual.width * 3);
    }
    EXPECT_LE(fraction, 0.005) << "see default_scene.actual.png and default_scene.diff.png in " << fs::current_path();
}

// Issue 9, framing: a sphere keeps a margin at the top and bottom of the frame (perspective
// and --ortho), and at a narrow field of view every covered pixel is on the sphere's front
// (no depth fighting with the back).
TEST(Render, AutoFitMarginAndNoDepthFightingAtNarrowFov) {
    static const geometry::Mesh sphere = geometry::makeSphere(1.0, 96, 48);
    renderer().setMesh(sphere);
    for (const auto& [fov, ortho] : std::vector<std::pair<double, bool>>{{30, false}, {1, false}, {30, true}}) {
        render::RenderSettings s = small(render::ShadingBackend::Cpu);
        s.width = 160, s.height = 100;
        s.camera.fovYDeg = fov;
        s.camera.orthographic = ortho;
        s.keepGBuffer = true;
        const render::RenderResult r = renderer().render(preset("default"), s);
        const image::GBuffer& g = *r.gbuffer;
        int top = g.height, bottom = -1;
        std::size_t back = 0, covered = 0;
        // The sphere's centre (the world origin) in view space.
        const Vec3d c = transformPoint(Vec3d{0, 0, 0}, *g.worldToCamera);
        for (int y = 0; y < g.height; ++y) {
            for (int x = 0; x < g.width; ++x) {
                const std::size_t i =
                    static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x);
                if (!image::isCovered(g, i)) {
                    continue;
                }
                ++covered;
                top = std::min(top, y);
                bottom = std::max(bottom, y);
                // Outward direction (P - c) against the direction to the camera.
                const double ox = g.px[i] - c[0], oy = g.py[i] - c[1], oz = g.pz[i] - c[2];
                const double toEye = ortho ? oz : -(ox * g.px[i] + oy * g.py[i] + oz * g.pz[i]);
                back += toEye < -0.02 ? 1 : 0;
            }
        }
        ASSERT_GT(covered, 0u);
        // 1/1.1 of the height: 4.5 rows of 100 free at each side (the tessellation a little more).
        EXPECT_GE(top, 3) << fov << (ortho ? " ortho" : "");
        EXPECT_LE(bottom, g.height - 4) << fov << (ortho ? " ortho" : "");
        EXPECT_LE(top, 6) << fov << (ortho ? " ortho" : "");
        EXPECT_EQ(back, 0u) << fov << (ortho ? " ortho" : "");
    }
}

}  // namespace
}  // namespace primshade

namespace primshade {
namespace {

// SPEC §3: an anchored light keeps the primitive's centre on its object-space point while
// the camera moves: u's minimum over the image stays at the point's pixel (its value
// about 0), with the normal from the anchor and from the closest mesh point alike.
TEST(Anchors, CentreStaysOnThePointUnderCameraMotion) {
    render::SceneRenderer& r = renderer();
    const geometry::Mesh sphere = geometry::makeSphere(1.0, 96, 48);  // centred at the origin
    r.setMesh(sphere);
    const Vec3d point = normalized(Vec3d{0.35, 0.45, 0.8});
    for (const bool withNormal : {true, false}) {
        Style style;
        Layer L;
        L.specularity = 0.6;
        L.anisotropy = 0.3;
        L.cutoff = 40;
        L.light.direction = Vec3d{0, 0, 1};
        L.light.space = LightSpace::World;
        L.light.anchor = LightAnchor{point, withNormal ? std::optional<Vec3d>(point) : std::nullopt, std::nullopt};
        style.layers = {L};
        for (const double az : {-10.0, 20.0, 45.0}) {
            render::RenderSettings s = small(render::ShadingBackend::Cpu);
            s.camera.azimuthDeg = az;
            s.camera.elevationDeg = 15;
            s.aovs = true;
            const render::RenderResult res = r.render(style, s);
            ASSERT_EQ(res.image.u.size(), 1u);
            // The point's pixel, projected with the frame's camera.
            const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, geometry::boundingSphere(sphere).radius}, s.camera,
                                           static_cast<double>(s.width) / s.height);
            const Vec3d pv = transformPoint(point, cam.worldToCamera);
            const double ndcX = -pv[0] / pv[2] / std::tan(cam.fovY / 2) / cam.aspect;
            const double ndcY = -pv[1] / pv[2] / std::tan(cam.fovY / 2);
            const int px = static_cast<int>((ndcX * 0.5 + 0.5) * s.width);
            const int py = static_cast<int>((0.5 - ndcY * 0.5) * s.height);  // row 0 at the top
            const image::ImageF& u = res.image.u[0];
            std::size_t best = 0;
            for (std::size_t i = 1; i < u.data.size(); ++i) {
                best = u.data[i] < u.data[best] ? i : best;
            }
            const int bx = static_cast<int>(best % static_cast<std::size_t>(u.width));
            const int by = static_cast<int>(best / static_cast<std::size_t>(u.width));
            SCOPED_TRACE(::testing::Message() << "azimuth " << az << " normal " << withNormal);
            EXPECT_LE(std::abs(bx - px), 2);
            EXPECT_LE(std::abs(by - py), 2);
            EXPECT_LT(u.data[static_cast<std::size_t>(py) * static_cast<std::size_t>(u.width) + px], 0.05f);
        }
    }
    r.setMesh(defaultScene());
}

// SPEC §6 depth and facing drivers in a render, GL against the C++ engine.
TEST(Drivers, GlAndCpuRendersAgree) {
    render::SceneRenderer& r = renderer();
    r.setMesh(defaultScene());
    Style style = preset("default");
    for (Layer& L : style.layers) {
        L.cutoff = Param(Curve{Driver::Facing, {{0, 30}, {1, 100}}, Interpolation::Smooth});
        L.opacity = Param(Curve{Driver::Depth, {{0, 1}, {1, 0.2}}, Interpolation::Linear});
    }
    const render::RenderResult gl = r.render(style, small(render::ShadingBackend::Gl));
    const render::RenderResult cpu = r.render(style, small(render::ShadingBackend::Cpu));
    ASSERT_TRUE(gl.frame.needsDepth);
    const Diff d = compareDisplay(gl.image.color, cpu.image.color, 8);
    EXPECT_LE(d.mean, 1.0);
    EXPECT_LE(d.fractionOver, 0.005);
}

}  // namespace
}  // namespace primshade
