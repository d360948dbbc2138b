// render::SceneSource: the one multi-file scene loader (per-file up axes, κ over the whole
// scene, posing, framing over every pose, the file's camera).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/geometry/animation.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

const std::string kModels = "/usr/share/assimp/models";

// A mesh as an OBJ file (positions and triangles) under the test's temporary folder.
std::string writeObj(const geometry::Mesh& mesh, const std::string& name, double dx = 0) {
    const fs::path path = fs::path(testing::TempDir()) / name;
    std::ofstream out(path);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        out << "v " << mesh.positions[3 * v] + dx << " " << mesh.positions[3 * v + 1] << " "
            << mesh.positions[3 * v + 2] << "\n";
    }
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        out << "f " << mesh.indices[i] + 1 << " " << mesh.indices[i + 1] + 1 << " " << mesh.indices[i + 2] + 1 << "\n";
    }
    return path.string();
}

double mean(const std::vector<float>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / double(v.size()); }

TEST(SceneSource, EncloseHoldsBothSpheres) {
    const BoundingSphere a{{0, 0, 0}, 1}, b{{3, 0, 0}, 1}, inside{{0.2, 0, 0}, 0.5};
    const BoundingSphere s = enclose(a, b);
    EXPECT_NEAR(s.radius, 2.5, 1e-12);
    EXPECT_NEAR(s.center[0], 1.5, 1e-12);
    const BoundingSphere same = enclose(a, inside);
    EXPECT_EQ(same.radius, a.radius);
    EXPECT_EQ(enclose(inside, a).radius, a.radius);
}

TEST(SceneSource, ParsesTheUpAxisAsTheCliDoes) {
    EXPECT_EQ(render::parseSceneUp("auto"), render::SceneUp::Auto);
    EXPECT_EQ(render::parseSceneUp("y"), render::SceneUp::Y);
    EXPECT_EQ(render::parseSceneUp("z"), render::SceneUp::Z);
    try {
        (void)render::parseSceneUp("x", "up");
        FAIL() << "x is no up axis";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "up: \"x\" is not one of auto, y, z");
    }
}

TEST(SceneSource, WithoutFilesIsTheBuiltInScene) {
    const render::SceneSource source;
    const geometry::Mesh scene = geometry::makeDefaultScene();
    EXPECT_EQ(source.meshAt(0).positions, scene.positions);
    EXPECT_EQ(source.meshAt(0).curvature, scene.curvature);
    EXPECT_FALSE(source.animated());
    EXPECT_FALSE(source.hasCamera());
    EXPECT_EQ(source.up(), render::UpAxis::Y);
    EXPECT_THROW((void)source.cameraAt(0, 1, identityMatrix()), Error);
    EXPECT_EQ(render::SceneSource(std::vector<std::string>{}).meshAt(0).positions, scene.positions);
}

// SPEC §5: κ is normalised by the radius of the whole scene, not of each file.
TEST(SceneSource, TwoFilesNormaliseCurvatureOverTheWholeScene) {
    const geometry::Mesh sphere = geometry::makeSphere(1.0, 48, 24);
    const std::string a = writeObj(sphere, "scene_a.obj"), b = writeObj(sphere, "scene_b.obj", 3.0);
    const geometry::Mesh one = render::SceneSource({a}).meshAt(0);
    const geometry::Mesh two = render::SceneSource({a, b}).meshAt(0);
    ASSERT_EQ(two.vertexCount(), 2 * one.vertexCount());
    ASSERT_EQ(two.curvature.size(), two.vertexCount());
    ASSERT_EQ(two.tangents.size(), two.positions.size());
    const double radius = geometry::boundingSphere(two).radius;
    EXPECT_NEAR(radius, 2.5, 0.02);
    // Each sphere alone has κ R = κ (R = 1); in the scene of radius 2.5 it is 2.5 times that.
    EXPECT_NEAR(mean(two.curvature) / mean(one.curvature), radius, 0.05 * radius);
    // Exactly the CLI's recipe: the parts appended, then κ and the attributes over the whole.
    geometry::Mesh expected = geometry::importMesh(a);
    geometry::appendMesh(expected, geometry::importMesh(b));
    geometry::computeCurvature(expected);
    geometry::prepareMesh(expected);
    EXPECT_EQ(two.curvature, expected.curvature);
    EXPECT_EQ(two.normals, expected.normals);
    const BoundingSphere framing = render::SceneSource({a, b}).framing();
    EXPECT_NEAR(framing.radius, 2.5, 0.02);
}

// --up auto: each file's own axis; later files turned to the first's.
TEST(SceneSource, AutoTurnsEachFileToTheFirstFilesUpAxis) {
    const std::string blend = kModels + "/BLEND/Suzanne_248.blend";
    if (!fs::exists(blend)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    const geometry::Mesh tri = geometry::makeSphere(0.5, 8, 4);
    const std::string obj = writeObj(tri, "scene_up.obj");
    const geometry::Mesh objMesh = geometry::importMesh(obj);
    const render::SceneSource autoUp({blend, obj});
    EXPECT_EQ(autoUp.up(), render::UpAxis::Z);
    const geometry::Mesh mixed = autoUp.meshAt(0);
    geometry::Mesh turned = objMesh;
    geometry::turnZUpToYUp(turned, true);  // the Y-up file into the Z-up scene
    const std::size_t first = mixed.positions.size() - turned.positions.size();
    ASSERT_GT(first, 0u);
    for (std::size_t i = 0; i < turned.positions.size(); ++i) {
        ASSERT_NEAR(mixed.positions[first + i], turned.positions[i], 1e-6) << i;
    }
    // --up y: every file read as Y up, nothing turned.
    const render::SceneSource y({blend, obj}, {}, render::SceneUp::Y);
    EXPECT_EQ(y.up(), render::UpAxis::Y);
    const geometry::Mesh plain = y.meshAt(0);
    for (std::size_t i = 0; i < objMesh.positions.size(); ++i) {
        ASSERT_EQ(plain.positions[first + i], objMesh.positions[i]) << i;
    }
    EXPECT_EQ(render::SceneSource({obj, blend}).up(), render::UpAxis::Y);
}

// A skinned FBX: posed at the time asked, framed over every pose.
TEST(SceneSource, PosesTheFilesAnimationAtTheTime) {
    const std::string file = kModels + "/FBX/huesitos.fbx";
    if (!fs::exists(file)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    std::vector<std::string> warnings;
    const render::SceneSource source({file}, {}, render::SceneUp::Auto,
                                     [&](const std::string& w) { warnings.push_back(w); });
    ASSERT_TRUE(source.animated());
    EXPECT_GT(source.duration(), 1.0);
    const geometry::SceneImport imported = geometry::importScene(file);
    const geometry::Mesh rest = source.meshAt(0), bent = source.meshAt(1.5);
    EXPECT_EQ(bent.positions, geometry::posePrepared(imported.scene, 1.5).positions);
    EXPECT_EQ(bent.curvature, geometry::posePrepared(imported.scene, 1.5).curvature);
    EXPECT_NE(rest.positions, bent.positions);
    const BoundingSphere framing = source.framing(), bounds = geometry::animationBounds(imported.scene);
    EXPECT_EQ(framing.radius, bounds.radius);
    EXPECT_EQ(framing.center, bounds.center);
    EXPECT_EQ(source.name(), file);
}

}  // namespace
}  // namespace primshade
