// SPEC §4c in the G-buffer pass: albedo (material factor x base-colour texture, sampled
// mipmapped trilinear and sRGB-decoded, x vertex colour), material index and normal maps,
// on procedural assets written here (tests/support/test_assets.hpp) and imported.
//
// Known answers: the texture's cells land where the image puts them (an asymmetric
// checker: a flip or turn of the UVs fails), each cell's albedo is the sRGB-decoded texel
// x the factor within 2e-3 (8-bit texels, trilinear weights of one uniform cell); vertex
// colours give each cube face its colour; a normal map's tilt is the G-buffer's normal
// within 1.5° (8-bit normal map) and a hard band follows it.
#include <gtest/gtest.h>

#include <cmath>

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

constexpr int kSize = 96;

// Camera on +Z looking at the origin (view x = world x, y = world y), orthographic, the
// [-1, 1]^2 quad filling most of the frame.
Camera frontCamera(double radius = 1.5) {
    OrbitParams p;
    p.azimuthDeg = 0;
    p.elevationDeg = 0;
    p.orthographic = true;
    return orbitCamera(BoundingSphere{{0, 0, 0}, radius}, p, 1.0);
}

image::GBuffer renderMesh(const geometry::Mesh& mesh, const Camera& camera, bool normalMaps = true, int size = kSize) {
    gl::Renderer r(test::glContext());
    r.setNormalMaps(normalMaps);
    r.setMesh(mesh);
    r.renderGBuffer(camera, identityMatrix(), size, size, CurvatureSource::Object);
    return r.readBackGBuffer();
}

float decoded(std::uint8_t v) { return srgbToLinear(static_cast<float>(v) / 255.0f); }

TEST(GlAppearance, CheckerLandsWhereTheImagePutsIt) {
    test::TempDir dir;
    test::writePng(dir.path() / "checker.png", test::asymmetricChecker(64));
    test::GltfQuad q;
    q.baseColorImage = "checker.png";
    q.factor = {0.5f, 1.0f, 0.75f, 1.0f};
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    const image::GBuffer g = renderMesh(geometry::importMesh(dir.path() / "quad.gltf"), frontCamera());
    ASSERT_TRUE(g.hasAlbedo());
    ASSERT_TRUE(g.hasMaterial());
    ASSERT_EQ(g.materials, (std::vector<std::string>{"Checker"}));
    int checked[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0)) {
            continue;
        }
        const float x = g.px[i], y = g.py[i];
        if (std::abs(x) < 0.15f || std::abs(y) < 0.15f || std::abs(x) > 0.85f || std::abs(y) > 0.85f) {
            continue;  // near a cell's edge, where filtering mixes cells
        }
        const int cell = (y > 0 ? 0 : 2) + (x > 0 ? 1 : 0);
        const test::Rgba8 c = cell == 0   ? test::kTopLeft
                              : cell == 1 ? test::kTopRight
                              : cell == 2 ? test::kBottomLeft
                                          : test::kBottomRight;
        ++checked[cell];
        ASSERT_NEAR(g.cr[i], decoded(c[0]) * q.factor[0], 2e-3) << "cell " << cell << " at " << x << ", " << y;
        ASSERT_NEAR(g.cg[i], decoded(c[1]) * q.factor[1], 2e-3) << "cell " << cell;
        ASSERT_NEAR(g.cb[i], decoded(c[2]) * q.factor[2], 2e-3) << "cell " << cell;
        ASSERT_EQ(g.m[i], 0.0f);
    }
    for (int n : checked) {
        EXPECT_GT(n, 200);
    }
}

TEST(GlAppearance, MeshWithoutAppearanceHasNoAlbedoPlanes) {
    const image::GBuffer g = renderMesh(test::uvSphere(1, {0, 0, 0}, 32, 16), frontCamera());
    EXPECT_FALSE(g.hasAlbedo());
    EXPECT_FALSE(g.hasMaterial());
    EXPECT_TRUE(g.materials.empty());
}

// A unit cube with one colour per face (24 vertices; OBJ's per-vertex colours).
void writeColouredCube(const std::filesystem::path& path) {
    struct Face {
        std::array<int, 3> n;
        std::array<float, 3> color;
    };
    const Face faces[6] = {{{1, 0, 0}, {1, 0, 0}},  {{-1, 0, 0}, {0, 1, 1}}, {{0, 1, 0}, {0, 1, 0}},
                           {{0, -1, 0}, {1, 0, 1}}, {{0, 0, 1}, {0, 0, 1}},  {{0, 0, -1}, {1, 1, 0}}};
    std::string obj, f;
    int v = 1;
    for (const Face& face : faces) {
        // Two axes spanning the face, counter-clockwise seen from outside.
        const int axisA = face.n[0] != 0 ? 1 : (face.n[1] != 0 ? 2 : 0);
        const int axisB = face.n[0] != 0 ? 2 : (face.n[1] != 0 ? 0 : 1);
        const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto& c : corners) {
            float p[3] = {0.5f * static_cast<float>(face.n[0]), 0.5f * static_cast<float>(face.n[1]),
                          0.5f * static_cast<float>(face.n[2])};
            p[axisA] = 0.5f * c[0];
            p[axisB] = 0.5f * c[1];
            obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + " " +
                   std::to_string(face.color[0]) + " " + std::to_string(face.color[1]) + " " +
                   std::to_string(face.color[2]) + "\n";
        }
        // Authored normals: without them Debian's Assimp shares the vertices of one position
        // across the faces (and their colours with them).
        obj += "vn " + std::to_string(face.n[0]) + " " + std::to_string(face.n[1]) + " " + std::to_string(face.n[2]) +
               "\n";
        const int sign = face.n[0] + face.n[1] + face.n[2];
        const int vn = (v + 3) / 4;
        const auto corner = [&](int k) { return " " + std::to_string(k) + "//" + std::to_string(vn); };
        f += sign > 0 ? "f" + corner(v) + corner(v + 1) + corner(v + 2) + corner(v + 3) + "\n"
                      : "f" + corner(v + 3) + corner(v + 2) + corner(v + 1) + corner(v) + "\n";
        v += 4;
    }
    test::writeText(path, obj + f);
}

TEST(GlAppearance, VertexColouredCubeShowsEachFaceColour) {
    test::TempDir dir;
    writeColouredCube(dir.path() / "cube.obj");
    const geometry::Mesh mesh = geometry::importMesh(dir.path() / "cube.obj");
    ASSERT_EQ(mesh.colors.size(), 4 * mesh.vertexCount());
    OrbitParams p;
    p.azimuthDeg = 35;
    p.elevationDeg = 25;
    const Camera camera = orbitCamera(geometry::boundingSphere(mesh), p, 1.0);
    const image::GBuffer g = renderMesh(mesh, camera);
    ASSERT_TRUE(g.hasAlbedo());
    // Each covered pixel: its face from the view normal, that face's colour.
    const std::array<std::pair<Vec3d, Vec3d>, 6> faces{{{{1, 0, 0}, {1, 0, 0}},
                                                        {{-1, 0, 0}, {0, 1, 1}},
                                                        {{0, 1, 0}, {0, 1, 0}},
                                                        {{0, -1, 0}, {1, 0, 1}},
                                                        {{0, 0, 1}, {0, 0, 1}},
                                                        {{0, 0, -1}, {1, 1, 0}}}};
    int seen[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0)) {
            continue;
        }
        const Vec3d n{g.nx[i], g.ny[i], g.nz[i]};
        for (std::size_t f = 0; f < faces.size(); ++f) {
            const Vec3d fn = transformDirection(faces[f].first, camera.worldToCamera);
            if (dot(n, fn) > 0.999) {
                ++seen[f];
                EXPECT_NEAR(g.cr[i], faces[f].second[0], 1e-5) << "face " << f;
                EXPECT_NEAR(g.cg[i], faces[f].second[1], 1e-5) << "face " << f;
                EXPECT_NEAR(g.cb[i], faces[f].second[2], 1e-5) << "face " << f;
            }
        }
    }
    EXPECT_GT(seen[0], 100);  // +X, +Y and +Z face the camera
    EXPECT_GT(seen[2], 100);
    EXPECT_GT(seen[4], 100);
}

TEST(GlAppearance, TwoMaterialsKeepTheirIndexAndColour) {
    test::TempDir dir;
    test::writePng(dir.path() / "left.png", test::asymmetricChecker(32));
    test::writeTwoMaterialObj(dir.path() / "two.obj", "left.png", {0.3f, 0.3f, 0.3f}, {0.8f, 0.1f, 0.2f});
    const geometry::Mesh mesh = geometry::importMesh(dir.path() / "two.obj");
    const image::GBuffer g = renderMesh(mesh, frontCamera(2.5));
    ASSERT_EQ(g.materials.size(), 2u);
    int left = 0, right = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0) || std::abs(g.px[i]) < 0.1f) {
            continue;
        }
        const auto index = static_cast<std::size_t>(g.m[i]);
        ASSERT_LT(index, 2u);
        ASSERT_EQ(g.m[i], static_cast<float>(index));
        if (g.px[i] < 0) {
            ++left;
            EXPECT_EQ(g.materials[index], "Left");
        } else {
            ++right;
            EXPECT_EQ(g.materials[index], "Right");
            EXPECT_NEAR(g.cr[i], 0.8f, 1e-6);
            EXPECT_NEAR(g.cg[i], 0.1f, 1e-6);
            EXPECT_NEAR(g.cb[i], 0.2f, 1e-6);
        }
    }
    EXPECT_GT(left, 500);
    EXPECT_GT(right, 500);
}

TEST(GlAppearance, NormalMapTiltsTheNormalAndTheBandFollows) {
    test::TempDir dir;
    constexpr double kTilt = 40;
    test::writePng(dir.path() / "normal.png", test::halfTiltedNormalMap(64, kTilt));
    test::GltfQuad q;
    q.normalImage = "normal.png";
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    const geometry::Mesh mesh = geometry::importMesh(dir.path() / "quad.gltf");
    const image::GBuffer g = renderMesh(mesh, frontCamera());
    const image::GBuffer flat = renderMesh(mesh, frontCamera(), false);
    const double t = kTilt * 3.14159265358979 / 180;
    const double cosTol = std::cos(1.5 * 3.14159265358979 / 180);
    int tilted = 0, straight = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0) || std::abs(g.px[i]) < 0.1f || std::abs(g.px[i]) > 0.9f) {
            continue;
        }
        const Vec3d n = normalized(Vec3d{g.nx[i], g.ny[i], g.nz[i]});
        // Image left = u < 0.5 = x < 0 (the image is upright on the quad): tilted toward -u = -x.
        const Vec3d expect = g.px[i] < 0 ? Vec3d{-std::sin(t), 0, std::cos(t)} : Vec3d{0, 0, 1};
        EXPECT_GT(dot(n, expect), cosTol) << g.px[i] << ": " << n[0] << " " << n[1] << " " << n[2];
        (g.px[i] < 0 ? tilted : straight) += 1;
        EXPECT_NEAR(flat.nz[i], 1.0f, 1e-6);  // --no-normal-maps: the mesh's normal
    }
    EXPECT_GT(tilted, 500);
    EXPECT_GT(straight, 500);

    // A hard band of 20° about the view direction: lit where the map is flat only.
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#000000", "background": "#808080",
        "layers": [{"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 20, "falloff": 20,
                    "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}]})");
    FrameContext ctx;
    const FrameUniforms frame = resolveFrame(style, ctx);
    cpu::ShadedImage out;
    cpu::shade(g, frame, {}, out);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!(g.a[i] > 0) || std::abs(g.px[i]) < 0.1f || std::abs(g.px[i]) > 0.9f) {
            continue;
        }
        const float c = out.color.data[4 * i];
        EXPECT_EQ(c, g.px[i] < 0 ? 0.0f : 1.0f) << g.px[i];
    }
}

}  // namespace
}  // namespace primshade
