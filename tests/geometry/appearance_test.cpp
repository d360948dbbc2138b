// SPEC §4c import: vertex colours, materials (names, base-colour factors, textures embedded
// and external, normal maps) through Assimp, on procedural glTF and OBJ + .mtl files written
// here, and on Debian's assimp-testmodels (BoxTextured, the Collada duck, the vertex-coloured cube).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "primshade/core/error.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/shapes.hpp"
#include "test_util.hpp"
#include "tests/support/test_assets.hpp"

namespace primshade::geometry {
namespace {

namespace fs = std::filesystem;
const fs::path kModels = PRIMSHADE_ASSIMP_MODELS;

// The texel (x, y) of a texture, row 0 at the top.
test::Rgba8 texel(const MeshTexture& t, int x, int y) {
    const std::size_t i =
        4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(t.width) + static_cast<std::size_t>(x));
    return {t.rgba[i], t.rgba[i + 1], t.rgba[i + 2], t.rgba[i + 3]};
}

// The UV of the vertex at `position` (x, y), or fails.
std::array<float, 2> uvAt(const Mesh& m, float x, float y) {
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        if (std::abs(m.positions[3 * v] - x) < 1e-5f && std::abs(m.positions[3 * v + 1] - y) < 1e-5f) {
            return {m.uvs[2 * v], m.uvs[2 * v + 1]};
        }
    }
    ADD_FAILURE() << "no vertex at " << x << ", " << y;
    return {-1, -1};
}

TEST(ImportAppearance, GltfWithExternalTextureAndFactor) {
    test::TempDir dir;
    test::writePng(dir.path() / "checker.png", test::asymmetricChecker(8));
    test::GltfQuad q;
    q.baseColorImage = "checker.png";
    q.factor = {0.5f, 0.25f, 1.0f, 1.0f};
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    ImportReport report;
    const Mesh m = importMesh(dir.path() / "quad.gltf", {}, &report);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].name, "Checker");
    EXPECT_FLOAT_EQ(m.materials[0].baseColor[0], 0.5f);
    EXPECT_FLOAT_EQ(m.materials[0].baseColor[1], 0.25f);
    EXPECT_FLOAT_EQ(m.materials[0].baseColor[2], 1.0f);
    ASSERT_EQ(m.materials[0].baseColorTexture, 0);
    EXPECT_EQ(m.materials[0].normalTexture, -1);
    ASSERT_EQ(m.textures.size(), 1u);
    const MeshTexture& t = m.textures[0];
    ASSERT_EQ(t.width, 8);
    ASSERT_EQ(t.height, 8);
    // Row 0 is the image's top: red top-left, green top-right, blue bottom-left.
    EXPECT_EQ(texel(t, 0, 0), test::kTopLeft);
    EXPECT_EQ(texel(t, 7, 0), test::kTopRight);
    EXPECT_EQ(texel(t, 0, 7), test::kBottomLeft);
    EXPECT_EQ(texel(t, 7, 7), test::kBottomRight);
    // Assimp's UVs: v up in the image (glTF's v flipped): the top-left corner (-1, 1) has (0, 1).
    EXPECT_EQ(uvAt(m, -1, 1), (std::array<float, 2>{0, 1}));
    EXPECT_EQ(uvAt(m, 1, -1), (std::array<float, 2>{1, 0}));
    EXPECT_TRUE(m.colors.empty());
    EXPECT_TRUE(m.materialIds.empty());  // one material
    EXPECT_TRUE(m.hasAppearance());
}

TEST(ImportAppearance, EmbeddedTextureDecodesTheSame) {
    test::TempDir dir;
    test::writePng(dir.path() / "checker.png", test::asymmetricChecker(8));
    test::GltfQuad q;
    q.baseColorImage = "data:";
    q.embeddedPng = test::fileBytes(dir.path() / "checker.png");
    fs::create_directories(dir.path() / "alone");
    test::writeGltfQuad(dir.path() / "alone" / "quad.gltf", q);
    const Mesh m = importMesh(dir.path() / "alone" / "quad.gltf");
    ASSERT_EQ(m.textures.size(), 1u);
    EXPECT_EQ(texel(m.textures[0], 0, 0), test::kTopLeft);
    EXPECT_EQ(texel(m.textures[0], 7, 7), test::kBottomRight);
}

TEST(ImportAppearance, MissingTextureIsOneWarningNamingIt) {
    test::TempDir dir;
    test::GltfQuad q;
    q.baseColorImage = "nowhere.png";
    q.normalImage = "nowhere.png";  // the same file twice: still one warning
    q.factor = {0.2f, 0.4f, 0.6f, 1};
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    ImportReport report;
    const Mesh m = importMesh(dir.path() / "quad.gltf", {}, &report);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("nowhere.png"), std::string::npos) << report.warnings[0];
    EXPECT_NE(report.warnings[0].find("not found"), std::string::npos) << report.warnings[0];
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].baseColorTexture, -1);
    EXPECT_FLOAT_EQ(m.materials[0].baseColor[1], 0.4f);  // the factor stays
    EXPECT_TRUE(m.textures.empty());
}

TEST(ImportAppearance, UnreadableTextureIsAWarningToo) {
    test::TempDir dir;
    dir.write("broken.png", "not a png at all");
    test::GltfQuad q;
    q.baseColorImage = "broken.png";
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    ImportReport report;
    const Mesh m = importMesh(dir.path() / "quad.gltf", {}, &report);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_NE(report.warnings[0].find("broken.png"), std::string::npos) << report.warnings[0];
    EXPECT_TRUE(m.textures.empty());
}

TEST(ImportAppearance, VertexColoursAreKeptPerVertex) {
    test::TempDir dir;
    test::GltfQuad q;
    q.vertexColors = true;
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    const Mesh m = importMesh(dir.path() / "quad.gltf");
    ASSERT_EQ(m.colors.size(), 4 * m.vertexCount());
    // Corner (-1, -1) red, (1, -1) green, (1, 1) blue, (-1, 1) white.
    const std::array<std::array<float, 6>, 4> expect{
        {{-1, -1, 1, 0, 0, 1}, {1, -1, 0, 1, 0, 1}, {1, 1, 0, 0, 1, 1}, {-1, 1, 1, 1, 1, 1}}};
    for (const auto& e : expect) {
        bool found = false;
        for (std::size_t v = 0; v < m.vertexCount(); ++v) {
            if (m.positions[3 * v] == e[0] && m.positions[3 * v + 1] == e[1]) {
                found = true;
                EXPECT_FLOAT_EQ(m.colors[4 * v], e[2]);
                EXPECT_FLOAT_EQ(m.colors[4 * v + 1], e[3]);
                EXPECT_FLOAT_EQ(m.colors[4 * v + 2], e[4]);
            }
        }
        EXPECT_TRUE(found);
    }
}

TEST(ImportAppearance, NormalMapIsLoadedLinear) {
    test::TempDir dir;
    test::writePng(dir.path() / "normal.png", test::halfTiltedNormalMap(8, 40));
    test::GltfQuad q;
    q.normalImage = "normal.png";
    test::writeGltfQuad(dir.path() / "quad.gltf", q);
    const Mesh m = importMesh(dir.path() / "quad.gltf");
    ASSERT_EQ(m.materials.size(), 1u);
    ASSERT_EQ(m.materials[0].normalTexture, 0);
    EXPECT_EQ(m.materials[0].baseColorTexture, -1);
    EXPECT_EQ(texel(m.textures[0], 7, 0), (test::Rgba8{128, 128, 255, 255}));
}

TEST(ImportAppearance, ObjWithTwoMaterialsFromItsMtl) {
    test::TempDir dir;
    test::writePng(dir.path() / "left.png", test::asymmetricChecker(4));
    test::writeTwoMaterialObj(dir.path() / "two.obj", "left.png", {0.3f, 0.3f, 0.3f}, {0.8f, 0.1f, 0.2f});
    ImportReport report;
    const Mesh m = importMesh(dir.path() / "two.obj", {}, &report);
    EXPECT_TRUE(report.warnings.empty());
    ASSERT_EQ(m.materials.size(), 2u);
    std::set<std::string> names{m.materials[0].name, m.materials[1].name};
    EXPECT_EQ(names, (std::set<std::string>{"Left", "Right"}));
    ASSERT_EQ(m.materialIds.size(), m.vertexCount());
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        const MeshMaterial& mat = m.materials[m.materialIds[v]];
        const float x = m.positions[3 * v];
        if (x < -0.5f) {
            EXPECT_EQ(mat.name, "Left");
        } else if (x > 0.5f) {
            EXPECT_EQ(mat.name, "Right");
        }
    }
    for (const MeshMaterial& mat : m.materials) {
        if (mat.name == "Left") {
            // A diffuse texture takes the place of Kd outside glTF (docs/SPEC_NOTES.md).
            EXPECT_GE(mat.baseColorTexture, 0);
            EXPECT_FLOAT_EQ(mat.baseColor[0], 1.0f);
        } else {
            EXPECT_EQ(mat.baseColorTexture, -1);
            EXPECT_NEAR(mat.baseColor[0], 0.8f, 1e-6);
            EXPECT_NEAR(mat.baseColor[1], 0.1f, 1e-6);
        }
    }
    // Every triangle's corners share a material.
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        EXPECT_EQ(m.materialIds[m.indices[3 * t]], m.materialIds[m.indices[3 * t + 1]]);
        EXPECT_EQ(m.materialIds[m.indices[3 * t]], m.materialIds[m.indices[3 * t + 2]]);
    }
}

TEST(ImportAppearance, ObjWithoutMaterialsHasNoAppearance) {
    test::TempDir dir;
    const auto p = dir.write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Mesh m = importMesh(p);
    EXPECT_FALSE(m.hasAppearance());   // Assimp's stand-in material has no colour of the file's
    EXPECT_TRUE(m.materials.empty());  // nor a name
}

TEST(ImportAppearance, AppendMeshKeepsMaterialsApart) {
    test::TempDir dir;
    test::writeTwoMaterialObj(dir.path() / "two.obj", "", {0.3f, 0.3f, 0.3f}, {0.8f, 0.1f, 0.2f});
    Mesh a = makeSphere(1, 8, 4);
    const Mesh b = importMesh(dir.path() / "two.obj");
    const std::size_t na = a.vertexCount();
    appendMesh(a, b);
    ASSERT_EQ(a.materials.size(), 3u);
    EXPECT_EQ(a.materials[0].name, "default");
    ASSERT_EQ(a.materialIds.size(), a.vertexCount());
    EXPECT_EQ(a.materialIds[0], 0u);
    EXPECT_EQ(a.materials[a.materialIds[na]].name, b.materials[b.materialIds[0]].name);
}

TEST(ImportAppearance, BoxTexturedGlbHasItsTexture) {
    const fs::path p = kModels / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
    ASSERT_TRUE(fs::exists(p)) << p << ": install assimp-testmodels (scripts/install-deps.sh)";
    const Mesh m = importMesh(p);
    ASSERT_EQ(m.materials.size(), 1u);
    ASSERT_GE(m.materials[0].baseColorTexture, 0);
    const MeshTexture& t = m.textures[static_cast<std::size_t>(m.materials[0].baseColorTexture)];
    EXPECT_EQ(t.width, 211);  // CesiumLogoFlat.png
    EXPECT_EQ(t.height, 211);
    EXPECT_EQ(m.uvs.size(), 2 * m.vertexCount());
}

TEST(ImportAppearance, ColladaDuckFindsItsTga) {
    const fs::path p = kModels / "Collada/duck.dae";
    ASSERT_TRUE(fs::exists(p)) << p << ": install assimp-testmodels (scripts/install-deps.sh)";
    ImportReport report;
    const Mesh m = importMesh(p, {}, &report);
    EXPECT_TRUE(report.warnings.empty()) << report.warnings.front();
    ASSERT_EQ(m.materials.size(), 1u);
    ASSERT_GE(m.materials[0].baseColorTexture, 0);
    EXPECT_GT(m.textures[0].width, 0);
}

TEST(ImportAppearance, ObjCubeWithVertexColours) {
    const fs::path p = kModels / "OBJ/cube_with_vertexcolors.obj";
    ASSERT_TRUE(fs::exists(p)) << p << ": install assimp-testmodels (scripts/install-deps.sh)";
    const Mesh m = importMesh(p);
    ASSERT_EQ(m.colors.size(), 4 * m.vertexCount());
    std::set<std::array<float, 3>> distinct;
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        distinct.insert({m.colors[4 * v], m.colors[4 * v + 1], m.colors[4 * v + 2]});
    }
    EXPECT_GE(distinct.size(), 3u);
}

}  // namespace
}  // namespace primshade::geometry
