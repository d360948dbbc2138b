// The G-buffer pass computed on the CPU (src/gl/software_gbuffer.hpp) against llvmpipe's GL
// G-buffer pass (PRIMSHADE_GL_GBUFFER=gl) on the same meshes, views and bands: the same
// covered pixels and coverage A bit for bit (the same rasterisation rules), and the
// attributes within float rounding of llvmpipe's interpolation, except at the few pixels
// where two surfaces meet at nearly the same depth (an intersection) and the depth tests
// may keep different triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/gl/renderer.hpp"
#include "src/gl/software_gbuffer.hpp"

namespace primshade {
namespace {

// PRIMSHADE_GL_GBUFFER=gl (the GL pass) or unset (the CPU's) for the scope of one object.
class GBufferChoice {
public:
    explicit GBufferChoice(bool gl) : env_("PRIMSHADE_GL_GBUFFER", gl ? "gl" : nullptr) {}

private:
    test::ScopedEnv env_;
};

struct View {
    double azimuth = 30, elevation = 20, fov = 30;
    int width = 640, height = 360;
    int bandRows = 0;  // 0: the whole frame at once
    bool orthographic = false;
    Mat4d objectToWorld = identityMatrix();
};

// Every band of `view` read back, through the GL pass (gl) or the CPU's.
std::vector<image::GBuffer> gbuffers(gl::Renderer& r, const geometry::Mesh& mesh, const View& view, bool gl) {
    const GBufferChoice scoped(gl);
    OrbitParams p;
    p.azimuthDeg = view.azimuth, p.elevationDeg = view.elevation, p.fovYDeg = view.fov;
    Camera camera = orbitCamera(geometry::boundingSphere(mesh), p, static_cast<double>(view.width) / view.height);
    if (view.orthographic) {
        camera.projection = Projection::Orthographic;
        camera.orthoHeight = 2.4 * geometry::boundingSphere(mesh).radius;
    }
    const int rows = view.bandRows > 0 ? view.bandRows : view.height;
    std::vector<image::GBuffer> out;
    for (int bottom = 0; bottom < view.height; bottom += rows) {
        const gl::Renderer::FrameRows band{bottom, std::min(rows, view.height - bottom), rows};
        r.renderGBuffer(camera, view.objectToWorld, view.width, view.height, band, CurvatureSource::Object, 4);
        EXPECT_EQ(r.lastTimings().gbufferOnCpu, !gl) << "the pass asked for";
        out.push_back(r.readBackGBuffer());
    }
    return out;
}

struct Comparison {
    std::size_t covered = 0;                                      // pixels with A > 0 in both
    std::size_t coverDiffer = 0;                                  // pixels whose A differs in some bit
    std::size_t otherSurface = 0;                                 // covered pixels whose n or P differs beyond rounding
    double normal = 0, position = 0, tangent = 0, curvature = 0;  // the largest differences of the others
    double albedo = 0;                                            // SPEC §4c, where both have it
    std::size_t materialDiffer = 0;
    std::size_t loose = 0;  // covered pixels with some attribute more than 5e-4 apart
};

double length3(float x, float y, float z) { return std::sqrt(double{x} * x + double{y} * y + double{z} * z); }

Comparison compare(const image::GBuffer& gl, const image::GBuffer& cpu) {
    EXPECT_EQ(gl.width, cpu.width);
    EXPECT_EQ(gl.height, cpu.height);
    Comparison c;
    for (std::size_t i = 0; i < gl.pixelCount(); ++i) {
        if (std::bit_cast<std::uint32_t>(gl.a[i]) != std::bit_cast<std::uint32_t>(cpu.a[i])) {
            ++c.coverDiffer;
            continue;
        }
        if (!(gl.a[i] > 0.0f)) {
            continue;
        }
        ++c.covered;
        const double dn = length3(gl.nx[i] - cpu.nx[i], gl.ny[i] - cpu.ny[i], gl.nz[i] - cpu.nz[i]);
        const double dp = length3(gl.px[i] - cpu.px[i], gl.py[i] - cpu.py[i], gl.pz[i] - cpu.pz[i]) /
                          length3(gl.px[i], gl.py[i], gl.pz[i]);
        if (dn > 1e-2 || dp > 1e-3) {
            ++c.otherSurface;
            continue;
        }
        const double dt = length3(gl.tx[i] - cpu.tx[i], gl.ty[i] - cpu.ty[i], gl.tz[i] - cpu.tz[i]);
        const double dk =
            static_cast<double>(std::abs(gl.k[i] - cpu.k[i])) / std::max(1.0, static_cast<double>(std::abs(gl.k[i])));
        c.normal = std::max(c.normal, dn);
        c.position = std::max(c.position, dp);
        c.tangent = std::max(c.tangent, dt);
        c.curvature = std::max(c.curvature, dk);
        c.loose += dn > 5e-4 || dp > 5e-4 || dt > 5e-4 || dk > 5e-4 ? 1 : 0;
        EXPECT_EQ(gl.cr.empty(), cpu.cr.empty());
        if (!gl.cr.empty() && !cpu.cr.empty()) {
            c.albedo = std::max(c.albedo, length3(gl.cr[i] - cpu.cr[i], gl.cg[i] - cpu.cg[i], gl.cb[i] - cpu.cb[i]));
            c.materialDiffer += gl.m[i] != cpu.m[i] ? 1 : 0;
        }
    }
    return c;
}

// The tolerances. Measured when this test was written (Mesa 22.3 llvmpipe): the largest
// differences of a view were normals 1.4e-4 (1.4e-6 for Wuson), positions 1.5e-5
// relative, tangents 2.1e-4, κ 7e-5 relative, albedo 8e-6, with no pixel over 5e-4 and no
// covered pixel on another surface, but for 2CylinderEngine (CAD slivers, tangents that turn
// across a triangle): normals 2e-3, tangents 0.075, κ 2.5e-3 at a few pixels. llvmpipe sets
// up its attribute planes in float, so on a thin triangle its value at a pixel centre is off
// by up to about 1e-4 of the attribute's range (the CPU interpolates its weights in double),
// and a normalised tangent that nearly cancels amplifies that. Held to: the covered pixels,
// A and the material index bit for bit; at most 0.1% of the covered pixels with an
// attribute more than 5e-4 apart; positions within 1e-4 relative, tangents 0.2, albedo 5e-4;
// at most 0.02% of the covered pixels on another surface (a depth tie at an intersection,
// or at a silhouette where the GL pass's depth test kept a closed part's far side by
// rounding and the CPU skips that side: 0 to 2 pixels a view, the normals opposite).
// coverTolerance: the fraction of covered pixels whose A may differ (0: bit for bit; a
// close-up's triangles cut by the frame's sides, which llvmpipe clips and the CPU does not).
void expectSameAsGl(const geometry::Mesh& mesh, const View& view, const std::string& what,
                    double coverTolerance = 0.0) {
    gl::Renderer r(test::glContext());
    r.setMesh(mesh);
    const std::vector<image::GBuffer> glPass = gbuffers(r, mesh, view, true);
    const std::vector<image::GBuffer> cpuPass = gbuffers(r, mesh, view, false);
    ASSERT_EQ(glPass.size(), cpuPass.size());
    Comparison all;
    for (std::size_t b = 0; b < glPass.size(); ++b) {
        const Comparison c = compare(glPass[b], cpuPass[b]);
        all.covered += c.covered, all.coverDiffer += c.coverDiffer, all.otherSurface += c.otherSurface;
        all.normal = std::max(all.normal, c.normal), all.position = std::max(all.position, c.position);
        all.tangent = std::max(all.tangent, c.tangent), all.curvature = std::max(all.curvature, c.curvature);
        all.albedo = std::max(all.albedo, c.albedo), all.materialDiffer += c.materialDiffer;
        all.loose += c.loose;
        EXPECT_EQ(glPass[b].depthRange.has_value(), cpuPass[b].depthRange.has_value()) << what;
    }
    std::cout << what << ": " << all.covered << " covered, A differs at " << all.coverDiffer << ", other surface at "
              << all.otherSurface << ", largest differences n " << all.normal << " P " << all.position << " t "
              << all.tangent << " k " << all.curvature << " albedo " << all.albedo << "; " << all.loose
              << " pixels over 5e-4\n";
    EXPECT_GT(all.covered, 1000U) << what;
    EXPECT_LE(static_cast<double>(all.coverDiffer), coverTolerance * static_cast<double>(all.covered)) << what;
    EXPECT_LE(static_cast<double>(all.otherSurface), 2e-4 * static_cast<double>(all.covered)) << what;
    EXPECT_LE(static_cast<double>(all.loose), 1e-3 * static_cast<double>(all.covered)) << what;
    EXPECT_LE(all.position, 1e-4) << what;
    EXPECT_LE(all.tangent, 0.2) << what;
    EXPECT_LE(all.albedo, 5e-4) << what;
    EXPECT_EQ(all.materialDiffer, 0U) << what;
}

bool llvmpipe() { return test::glContext().info().renderer.find("llvmpipe") != std::string::npos; }

// The default scene on a renderer, and the default orbit's camera at 16:9.
struct DefaultSceneView {
    geometry::Mesh scene = geometry::makeDefaultScene();
    gl::Renderer renderer{test::glContext()};
    Camera camera = orbitCamera(geometry::boundingSphere(scene), OrbitParams{}, 16.0 / 9.0);
    DefaultSceneView() { renderer.setMesh(scene); }
};

TEST(SoftwareGBuffer, AppliesOnLlvmpipeAtOneAndFourSamplesUnlessAskedForGl) {
    EXPECT_TRUE(gl::detail::SoftwareGBufferPass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 4));
    EXPECT_TRUE(gl::detail::SoftwareGBufferPass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 1));
    EXPECT_FALSE(gl::detail::SoftwareGBufferPass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 8));
    EXPECT_FALSE(gl::detail::SoftwareGBufferPass::applies("NVIDIA H100/PCIe/SSE2", 4));
    const GBufferChoice gl(true);
    EXPECT_FALSE(gl::detail::SoftwareGBufferPass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 4));
}

TEST(SoftwareGBuffer, GivesTheGlPassesGBuffer) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    const geometry::Mesh scene = geometry::makeDefaultScene();
    expectSameAsGl(scene, View{30, 20, 30, 1280, 720}, "default scene");
    expectSameAsGl(scene, View{75, -10, 40, 1280, 720}, "default scene, low");
    expectSameAsGl(scene, View{200, 45, 40, 801, 333, 50}, "default scene in bands");
    expectSameAsGl(scene, View{120, 10, 30, 640, 360, 0, true}, "default scene, orthographic");
    View mirrored{30, 20, 30, 640, 360};
    mirrored.objectToWorld[0][0] = -1.0;  // x mirrored: the winding flips
    expectSameAsGl(scene, mirrored, "default scene, mirrored");
    expectSameAsGl(geometry::makeTorusKnot(2, 3, 1.0, 0.25, 256, 24), View{10, 60, 25, 720, 405}, "torus knot");
    expectSameAsGl(geometry::makeSphere(1.0, 48, 24), View{0, 0, 60, 333, 211}, "sphere");
}

TEST(SoftwareGBuffer, LendsWhatTheReadBackOfItsRectangleCopies) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // gl::Renderer::lendGBuffer: the planes of the CPU's G-buffer of its rectangle (the mesh's,
    // widened to whole quads) as they are, the same bits as readBackGBuffer of that window.
    DefaultSceneView view;
    gl::Renderer& r = view.renderer;
    const Camera& camera = view.camera;
    for (const bool gl : {false, true}) {
        const GBufferChoice scoped(gl);
        r.renderGBuffer(camera, identityMatrix(), 641, 361, CurvatureSource::Object, 4);
        const std::array<int, 4> window = image::quadAligned(r.coveredRect(), 641, 361);
        const image::GBuffer* lent = r.lendGBuffer(window);
        if (gl) {
            EXPECT_EQ(lent, nullptr) << "the GL pass's G-buffer is read back";
            continue;
        }
        ASSERT_NE(lent, nullptr);
        EXPECT_EQ(r.lendGBuffer({window[0], window[1], window[2] - 2, window[3]}), nullptr) << "another window";
        image::GBuffer copy;
        r.readBackGBuffer(copy, window);
        ASSERT_EQ(lent->width, copy.width);
        ASSERT_EQ(lent->height, copy.height);
        EXPECT_EQ(lent->depthRange, copy.depthRange);
        EXPECT_EQ(lent->projection, copy.projection);
        EXPECT_EQ(lent->materials, copy.materials);
        image::GBuffer held = *lent;  // planes() is a non-const accessor
        const auto a = held.planes();
        const auto b = copy.planes();
        for (std::size_t k = 0; k < a.size(); ++k) {
            ASSERT_EQ(a[k]->size(), b[k]->size()) << "plane " << k;
            if (!a[k]->empty()) {  // an absent plane's data() may be null, which memcmp may not take
                EXPECT_EQ(std::memcmp(a[k]->data(), b[k]->data(), a[k]->size() * sizeof(float)), 0) << "plane " << k;
            }
        }
    }
}

TEST(SoftwareGBuffer, SkipsTheHiddenFacesOfClosedPartsOnly) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // The CPU G-buffer skips the faces of closed parts turned away from the viewer
    // (software_coverage.hpp): the default scene's parts are closed and face outward; wound
    // the other way they face inward (the faces skipped are the others), mirrored too; cut
    // open (a part missing a triangle) nothing of it is skipped. Each still the GL pass's
    // G-buffer: the same covered pixels and A, the same surfaces but at a silhouette tie.
    const geometry::Mesh scene = geometry::makeDefaultScene();
    const std::vector<std::int8_t> outward = geometry::closedOrientation(scene.positions, scene.indices);
    EXPECT_EQ(std::count(outward.begin(), outward.end(), std::int8_t{1}),
              static_cast<std::ptrdiff_t>(scene.triangleCount()))
        << "the default scene's parts are closed";
    geometry::Mesh inward = scene;
    for (std::size_t t = 0; t + 2 < inward.indices.size(); t += 3) {
        std::swap(inward.indices[t + 1], inward.indices[t + 2]);
    }
    const std::vector<std::int8_t> flipped = geometry::closedOrientation(inward.positions, inward.indices);
    EXPECT_EQ(std::count(flipped.begin(), flipped.end(), std::int8_t{-1}),
              static_cast<std::ptrdiff_t>(scene.triangleCount()));
    expectSameAsGl(inward, View{30, 20, 30, 960, 540}, "default scene wound inward");
    View mirrored{150, -20, 30, 640, 360};
    mirrored.objectToWorld[1][1] = -1.0;
    expectSameAsGl(inward, mirrored, "default scene wound inward, mirrored");
    geometry::Mesh open = scene;
    open.indices.resize(open.indices.size() - 3);
    expectSameAsGl(open, View{30, 20, 30, 960, 540}, "default scene with a triangle missing");
}

TEST(SoftwareGBuffer, GivesTheGlPassesGBufferOnFileMeshes) {
    const std::filesystem::path wuson = "/usr/share/assimp/models/PLY/Wuson.ply";  // assimp-testmodels
    if (!llvmpipe() || !std::filesystem::exists(wuson)) {
        GTEST_SKIP() << "needs llvmpipe and assimp-testmodels";
    }
    expectSameAsGl(geometry::importMesh(wuson), View{30, 20, 30, 1280, 720, 68}, "Wuson in bands of 68 rows");
}

TEST(SoftwareGBuffer, GivesTheGlPassesGBufferInCloseUps) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // The mesh cut by the frame's sides (narrow fields of view): llvmpipe clips the cut
    // triangles against the sides and snaps the new vertices again, the CPU covers them
    // unclipped, so A may differ at a few pixels along cut edges (measured when written: no
    // A differs in these views; one pixel shows another surface in a 2-degree view, a
    // depth tie along an intersection; the coverage counts alone differed at 1 pixel of a
    // 2-degree view at 250 degrees, where the counts were tried unclipped).
    const geometry::Mesh scene = geometry::makeDefaultScene();
    for (const double fov : {12.0, 5.0, 2.0}) {
        for (const double azimuth : {10.0, 160.0, 250.0}) {
            expectSameAsGl(scene, View{azimuth, 25, fov, 640, 360},
                           "default scene, " + std::to_string(fov) + " degrees at " + std::to_string(azimuth), 1e-3);
        }
    }
    expectSameAsGl(geometry::makeTorusKnot(2, 3, 1.0, 0.25, 256, 24), View{10, 60, 6, 720, 405, 60},
                   "torus knot, close, bands", 1e-3);
}

TEST(SoftwareGBuffer, GivesTheGlPassesAlbedoAndMaterials) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // SPEC §4c without textures: vertex colours, three materials with their factors (the
    // triangles drawn sorted by material), the material index.
    geometry::Mesh scene = geometry::makeDefaultScene();
    const std::size_t n = scene.vertexCount();
    scene.colors.resize(4 * n);
    scene.materialIds.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        const float* p = &scene.positions[3 * v];
        scene.colors[4 * v] = 0.5f + 0.5f * std::sin(3.0f * p[0]);
        scene.colors[4 * v + 1] = 0.5f + 0.5f * std::cos(2.0f * p[1]);
        scene.colors[4 * v + 2] = 0.7f, scene.colors[4 * v + 3] = 1.0f;
    }
    for (std::size_t t = 0; t < scene.triangleCount(); ++t) {  // a triangle's vertices share one
        for (int k = 0; k < 3; ++k) {
            scene.materialIds[scene.indices[3 * t + k]] = static_cast<std::uint32_t>(t % 7 == 0 ? 2 : t % 3 == 0);
        }
    }
    scene.materials.resize(3);
    const float factors[3][4] = {{1, 0.8f, 0.6f, 1}, {0.3f, 0.9f, 0.4f, 1}, {0.5f, 0.5f, 1, 1}};
    for (int m = 0; m < 3; ++m) {
        scene.materials[static_cast<std::size_t>(m)].name = "m" + std::to_string(m);
        std::copy_n(factors[m], 4, scene.materials[static_cast<std::size_t>(m)].baseColor);
    }
    ASSERT_TRUE(scene.hasAppearance());
    expectSameAsGl(scene, View{30, 20, 30, 640, 360}, "default scene with colours and materials");
    expectSameAsGl(scene, View{200, 45, 40, 401, 233, 50}, "the same in bands");
    const std::filesystem::path engine =
        "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";  // assimp-testmodels
    if (std::filesystem::exists(engine)) {
        expectSameAsGl(geometry::importMesh(engine), View{30, 20, 30, 960, 540}, "2CylinderEngine (materials)");
    }
}

TEST(SoftwareGBuffer, ShowsBackFacesFlippedAsTheGlPass) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // An open hemisphere-like bowl: half a sphere's triangles, seen from inside and outside.
    geometry::Mesh sphere = geometry::makeSphere(1.0, 48, 24);
    geometry::Mesh bowl = sphere;
    bowl.indices.clear();
    for (std::size_t t = 0; t + 2 < sphere.indices.size(); t += 3) {
        const std::uint32_t* v = &sphere.indices[t];
        if (sphere.positions[3 * v[0] + 1] + sphere.positions[3 * v[1] + 1] + sphere.positions[3 * v[2] + 1] < 0.0f) {
            bowl.indices.insert(bowl.indices.end(), {v[0], v[1], v[2]});
        }
    }
    geometry::computeTangents(bowl);
    expectSameAsGl(bowl, View{30, 50, 40, 400, 300}, "bowl from above (inside)");
    expectSameAsGl(bowl, View{30, -50, 40, 400, 300}, "bowl from below (outside)");
}

TEST(SoftwareGBuffer, FeedsTheGlPassesThatReadTheTargets) {
    if (!llvmpipe()) {
        GTEST_SKIP() << "the CPU G-buffer stands in for llvmpipe's only";
    }
    // The GLSL shading pass reads the G-buffer targets: after the CPU's G-buffer it shades
    // what it shades after the GL pass's, within the float rounding above.
    DefaultSceneView view;
    gl::Renderer& r = view.renderer;
    const Camera& camera = view.camera;
    const FrameUniforms frame = resolveFrame(loadStyleOrPreset("builtin:comic"), FrameContext{});
    image::ImageF shaded[2];
    for (int k = 0; k < 2; ++k) {
        const GBufferChoice scoped(k == 0);
        r.renderGBuffer(camera, identityMatrix(), 320, 180, CurvatureSource::Object, 4);
        shaded[k] = r.shade(frame, true);
    }
    ASSERT_EQ(shaded[0].data.size(), shaded[1].data.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < shaded[0].data.size(); ++i) {
        differ += std::abs(shaded[0].data[i] - shaded[1].data[i]) > 2.0f / 255.0f ? 1 : 0;
    }
    EXPECT_LE(differ, shaded[0].data.size() / 2000) << "channels more than 2/255 apart";
}

}  // namespace
}  // namespace primshade
