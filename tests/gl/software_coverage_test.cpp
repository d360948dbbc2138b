// The coverage pass computed on the CPU (src/gl/software_coverage.hpp) against llvmpipe's
// multisampled coverage pass (PRIMSHADE_GL_COVERAGE=multisample): the same meshes, views and
// bands give the same G-buffer, every plane bit for bit (A, and the rim pixels that take a
// neighbour's attributes where some sample is covered), both drawn by the GL G-buffer pass.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/gl/renderer.hpp"
#include "src/gl/gl_objects.hpp"
#include "src/gl/software_coverage.hpp"

namespace primshade {
namespace {

// PRIMSHADE_GL_COVERAGE for the scope of one object, with the G-buffer pass drawn by GL
// (PRIMSHADE_GL_GBUFFER=gl: these tests compare two GL passes; software_gbuffer_test.cpp
// the G-buffer computed on the CPU with them).
class CoverageChoice {
public:
    explicit CoverageChoice(const char* value)
        : coverage_("PRIMSHADE_GL_COVERAGE", value), gbuffer_("PRIMSHADE_GL_GBUFFER", "gl") {}

private:
    test::ScopedEnv coverage_, gbuffer_;
};

struct View {
    double azimuth = 30, elevation = 20, fov = 30;
    int width = 640, height = 360;
    int bandRows = 0;  // 0: the whole frame at once
};

// The G-buffer of every band of `view`, read back, with the coverage pass of `choice`.
std::vector<image::GBuffer> gbuffers(gl::Renderer& r, const geometry::Mesh& mesh, const View& view,
                                     const char* choice) {
    const CoverageChoice scoped(choice);
    OrbitParams p;
    p.azimuthDeg = view.azimuth, p.elevationDeg = view.elevation, p.fovYDeg = view.fov;
    const Camera camera = orbitCamera(geometry::boundingSphere(mesh), p, static_cast<double>(view.width) / view.height);
    const int rows = view.bandRows > 0 ? view.bandRows : view.height;
    std::vector<image::GBuffer> out;
    for (int bottom = 0; bottom < view.height; bottom += rows) {
        const gl::Renderer::FrameRows band{bottom, std::min(rows, view.height - bottom), rows};
        r.renderGBuffer(camera, identityMatrix(), view.width, view.height, band, CurvatureSource::Object, 4);
        out.push_back(r.readBackGBuffer());
    }
    return out;
}

// How many pixels of `a` and `b` differ in some plane.
int differingPixels(image::GBuffer a, image::GBuffer b) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    const auto pa = a.planes();
    const auto pb = b.planes();
    int differ = 0;
    for (std::size_t i = 0; i < a.pixelCount(); ++i) {
        bool same = true;
        for (std::size_t p = 0; p < pa.size(); ++p) {
            if (!pa[p]->empty() &&
                std::bit_cast<std::uint32_t>((*pa[p])[i]) != std::bit_cast<std::uint32_t>((*pb[p])[i])) {
                same = false;
            }
        }
        differ += same ? 0 : 1;
    }
    return differ;
}

int rimPixels(const image::GBuffer& g) {
    int n = 0;
    for (const float a : g.a) {
        n += a > 0.0f && a < 1.0f ? 1 : 0;
    }
    return n;
}

void expectSameAsMultisampled(const geometry::Mesh& mesh, const View& view, const std::string& what) {
    gl::Renderer r(test::glContext());
    r.setMesh(mesh);
    const std::vector<image::GBuffer> ms = gbuffers(r, mesh, view, "multisample");
    const std::vector<image::GBuffer> sw = gbuffers(r, mesh, view, nullptr);
    ASSERT_EQ(ms.size(), sw.size());
    int partial = 0;
    for (std::size_t b = 0; b < ms.size(); ++b) {
        EXPECT_EQ(differingPixels(ms[b], sw[b]), 0) << what << ", band " << b;
        partial += rimPixels(ms[b]);
    }
    EXPECT_GT(partial, 100) << what << ": the silhouettes' partly covered pixels compared";
}

TEST(SoftwareCoverage, AppliesToLlvmpipeAtFourSamples) {
    EXPECT_TRUE(gl::detail::SoftwareCoveragePass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 4));
    EXPECT_FALSE(gl::detail::SoftwareCoveragePass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 8));
    EXPECT_FALSE(gl::detail::SoftwareCoveragePass::applies("softpipe", 4));
    EXPECT_FALSE(gl::detail::SoftwareCoveragePass::applies("NVIDIA H100/PCIe/SSE2", 4));
    const CoverageChoice multisample("multisample");
    EXPECT_FALSE(gl::detail::SoftwareCoveragePass::applies("llvmpipe (LLVM 15.0.6, 256 bits)", 4));
}

TEST(SoftwareCoverage, MakesTheCoverageCheapOnLlvmpipe) {
    const gl::Renderer r(test::glContext());
    const gl::ContextInfo& info = test::glContext().info();
    const bool llvmpipe = info.renderer.find("llvmpipe") != std::string::npos;
    EXPECT_TRUE(r.coverageIsCheap(1));
    EXPECT_EQ(r.coverageIsCheap(4), llvmpipe || !info.software);
    const CoverageChoice multisample("multisample");
    EXPECT_EQ(r.coverageIsCheap(4), !info.software);
}

TEST(SoftwareCoverage, GivesTheMultisampledPassesGBuffer) {
    if (!test::glContext().info().software) {
        GTEST_SKIP() << "the CPU coverage stands in for llvmpipe's only";
    }
    const geometry::Mesh scene = geometry::makeDefaultScene();
    expectSameAsMultisampled(scene, View{30, 20, 30, 1280, 720}, "default scene");
    expectSameAsMultisampled(scene, View{75, -10, 40, 1280, 720}, "default scene, low");
    expectSameAsMultisampled(scene, View{200, 45, 40, 801, 333, 50}, "default scene in bands");
    expectSameAsMultisampled(geometry::makeTorusKnot(2, 3, 1.0, 0.25, 256, 24), View{10, 60, 25, 720, 405},
                             "torus knot");
    expectSameAsMultisampled(geometry::makeSphere(1.0, 48, 24), View{0, 0, 60, 333, 211}, "sphere");
}

TEST(SoftwareCoverage, GivesTheMultisampledPassesGBufferOnAFileMesh) {
    const std::filesystem::path wuson = "/usr/share/assimp/models/PLY/Wuson.ply";  // assimp-testmodels
    if (!test::glContext().info().software || !std::filesystem::exists(wuson)) {
        GTEST_SKIP() << "needs llvmpipe and assimp-testmodels";
    }
    const geometry::Mesh mesh = geometry::importMesh(wuson);
    expectSameAsMultisampled(mesh, View{30, 20, 30, 1280, 720, 68}, "Wuson in bands of 68 rows");
}

TEST(SoftwareCoverage, LeavesAFrameWithVerticesOutsideTheViewToTheGlPass) {
    // A camera close to the sphere: some vertices are beyond the sides of the view volume,
    // which llvmpipe clips; the CPU pass declines and the multisampled pass draws.
    const geometry::Mesh sphere = geometry::makeSphere(1.0, 32, 16);
    OrbitParams p;
    p.distanceRadii = 1.6;
    p.fovYDeg = 40;
    const Camera camera = orbitCamera(geometry::boundingSphere(sphere), p, 1.5);
    const std::array<float, 16> toView = gl::detail::glMatrix(camera.worldToCamera);
    const std::array<float, 16> projection = gl::detail::glMatrix(camera.projectionMatrix());
    gl::detail::SoftwareCoverageInput in;
    in.positions = sphere.positions.data();
    in.vertexCount = sphere.vertexCount();
    in.indices = sphere.indices.data();
    in.indexCount = sphere.indices.size();
    in.objectToView = toView.data();
    in.projection = projection.data();
    in.frameWidth = 300, in.frameHeight = 200;
    std::vector<std::uint8_t> counts(300 * 200, 7);
    gl::detail::SoftwareCoverageWork work;
    EXPECT_FALSE(gl::detail::softwareCoverage(in, {0, 0, 300, 200}, 300, counts, work));
    EXPECT_EQ(counts[150 * 300 + 100], 7) << "nothing written";
    if (test::glContext().info().software) {
        expectSameAsMultisampled(sphere, View{30, 20, 30, 300, 200}, "sphere, framed");
        gl::Renderer r(test::glContext());
        r.setMesh(sphere);
        std::vector<image::GBuffer> g[2];
        for (int k = 0; k < 2; ++k) {
            const CoverageChoice scoped(k == 0 ? "multisample" : nullptr);
            r.renderGBuffer(camera, identityMatrix(), 300, 200, CurvatureSource::Object, 4);
            g[k].push_back(r.readBackGBuffer());
        }
        EXPECT_EQ(differingPixels(g[0][0], g[1][0]), 0) << "the close view, through the GL pass both times";
    }
}

TEST(SoftwareCoverage, BreaksTiesOnEdgesAsLlvmpipe) {
    if (!test::glContext().info().software) {
        GTEST_SKIP() << "the CPU coverage stands in for llvmpipe's only";
    }
    // An orthographic 16 x 16 frame with window x = world x + 8 (y likewise): quads and
    // triangles whose horizontal, vertical and diagonal edges run exactly through sample
    // positions (offsets 32, 96, 160, 224 of 256), both windings, so every tie of the fill
    // convention is decided.
    geometry::Mesh mesh;
    const auto vertex = [&](double xw, double yw) {
        mesh.positions.insert(mesh.positions.end(), {static_cast<float>(xw - 8), static_cast<float>(yw - 8), -1.0f});
        mesh.normals.insert(mesh.normals.end(), {0.0f, 0.0f, 1.0f});
        return static_cast<std::uint32_t>(mesh.positions.size() / 3 - 1);
    };
    const auto quad = [&](double x0, double y0, double x1, double y1, bool flip) {
        const std::uint32_t a = vertex(x0, y0), b = vertex(x1, y0), c = vertex(x1, y1), d = vertex(x0, y1);
        if (flip) {
            mesh.indices.insert(mesh.indices.end(), {a, c, b, a, d, c});
        } else {
            mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
        }
    };
    quad(1.375, 1.125, 4.875, 3.625, false);  // every edge through samples of its pixels
    quad(5.125, 1.375, 7.625, 4.875, true);
    quad(8.875, 2.625, 11.375, 6.125, false);  // neighbours sharing the edge x = 11.375
    quad(11.375, 2.625, 13.125, 6.125, true);
    const std::uint32_t p = vertex(2.375, 7.125), q = vertex(6.375, 11.125), r = vertex(2.375, 11.125);
    mesh.indices.insert(mesh.indices.end(), {p, q, r, p + 0, r, q});  // a diagonal through samples, twice
    const std::uint32_t u = vertex(9.125, 8.375), v = vertex(14.125, 8.375), w = vertex(9.125, 13.375);
    mesh.indices.insert(mesh.indices.end(), {u, w, v});
    Camera camera;
    camera.projection = Projection::Orthographic;
    camera.orthoHeight = 16;
    camera.aspect = 1;
    camera.near = 0.5, camera.far = 2;
    gl::Renderer renderer(test::glContext());
    renderer.setMesh(mesh);
    image::GBuffer g[2];
    for (int k = 0; k < 2; ++k) {
        const CoverageChoice scoped(k == 0 ? "multisample" : nullptr);
        renderer.renderGBuffer(camera, identityMatrix(), 16, 16, CurvatureSource::Object, 4);
        g[k] = renderer.readBackGBuffer();
    }
    int partial = 0;
    for (std::size_t i = 0; i < g[0].a.size(); ++i) {
        EXPECT_EQ(g[0].a[i], g[1].a[i]) << "pixel " << i % 16 << ", " << i / 16 << " (rows from the top)";
        partial += g[0].a[i] > 0 && g[0].a[i] < 1 ? 1 : 0;
    }
    EXPECT_GT(partial, 20);
}

TEST(SoftwareCoverage, CountsTheSamplesOfATriangle) {
    // One triangle in window coordinates (identity matrices, a 4 x 4 frame: x_w = 2 x + 2):
    // the corners (0.5, 0.5), (3.5, 0.5), (0.5, 3.5) of the frame.
    const std::vector<float> positions{-0.75f, -0.75f, 0, 0.75f, -0.75f, 0, -0.75f, 0.75f, 0};
    const std::vector<std::uint32_t> indices{0, 1, 2};
    const std::array<float, 16> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    gl::detail::SoftwareCoverageInput in;
    in.positions = positions.data();
    in.vertexCount = 3;
    in.indices = indices.data();
    in.indexCount = 3;
    in.objectToView = identity.data();
    in.projection = identity.data();
    in.frameWidth = 4, in.frameHeight = 4;
    std::vector<std::uint8_t> counts(16, 0);
    gl::detail::SoftwareCoverageWork work;
    ASSERT_TRUE(gl::detail::softwareCoverage(in, {0, 0, 4, 4}, 4, counts, work));
    // Samples at (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) of a pixel;
    // inside where x > 0.5, y > 0.5 and x + y < 4 (frame units).
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 4; ++x) {
            int expected = 0;
            for (const auto& [sx, sy] : {std::pair{0.375, 0.125}, {0.875, 0.375}, {0.125, 0.625}, {0.625, 0.875}}) {
                const double X = x + sx, Y = y + sy;
                expected += X > 0.5 && Y > 0.5 && X + Y < 4.0 ? 1 : 0;
            }
            EXPECT_EQ(counts[static_cast<std::size_t>(y) * 4 + x], expected) << "pixel " << x << ", " << y;
        }
    }
}

}  // namespace
}  // namespace primshade
