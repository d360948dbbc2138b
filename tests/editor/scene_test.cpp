// The editor's scene is render::SceneSource posed at the timeline's time (no window, no GL):
// each file's own up axis, κ over the whole scene, the file's animation, re-posed only
// when the time moved.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "primshade/editor/document.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/scene_source.hpp"

namespace fs = std::filesystem;
using namespace primshade;
using namespace primshade::editor;

namespace {

const std::string kModels = "/usr/share/assimp/models";

// A sphere of radius r at (dx, 0, 0) as an OBJ file under the test's temporary folder.
std::string sphereObj(const std::string& name, double dx, double r) {
    const geometry::Mesh m = geometry::makeSphere(r, 32, 16);
    const fs::path path = fs::path(testing::TempDir()) / name;
    std::ofstream out(path);
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        out << "v " << m.positions[3 * v] + dx << " " << m.positions[3 * v + 1] << " " << m.positions[3 * v + 2]
            << "\n";
    }
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        out << "f " << m.indices[i] + 1 << " " << m.indices[i + 1] + 1 << " " << m.indices[i + 2] + 1 << "\n";
    }
    return path.string();
}

}  // namespace

// Issue 17: `render --time 1.5` shows the bent arm; the editor showed the rest pose.
TEST(EditorScene, PosesTheFilesAnimationAtTheTimelinesTime) {
    const std::string file = kModels + "/FBX/huesitos.fbx";
    if (!fs::exists(file)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    Document doc;
    doc.openMeshes({file});
    ASSERT_NE(doc.scene(), nullptr);
    ASSERT_TRUE(doc.scene()->animated());
    EXPECT_GE(doc.timeline().endTime() + 1e-9, doc.scene()->duration());  // the timeline holds the animation
    const render::SceneSource reference({file});
    EXPECT_EQ(doc.mesh()->positions, reference.meshAt(0).positions);
    const std::uint64_t rest = doc.meshRevision();
    EXPECT_EQ(doc.meshRevision(), rest);  // nothing moved: no new pose

    doc.changeTimeline([&](auto& t) { t.setTime(1.5); });
    const std::uint64_t bent = doc.meshRevision();
    EXPECT_NE(bent, rest);
    EXPECT_EQ(doc.mesh()->positions, reference.meshAt(1.5).positions);
    EXPECT_EQ(doc.mesh()->curvature, reference.meshAt(1.5).curvature);
    EXPECT_NE(doc.mesh()->positions, reference.meshAt(0).positions);
    EXPECT_EQ(doc.meshRevision(), bent);  // asked again at the same time: the same pose
    // The framing holds every pose, so the camera does not move with the arm.
    EXPECT_EQ(doc.framing().radius, reference.framing().radius);
}

TEST(EditorScene, AStillSceneIsNotPosedAgainWhenTheTimeMoves) {
    Document doc;
    doc.openMeshes({"builtin:torus"});
    const geometry::Mesh* mesh = doc.mesh();
    const std::uint64_t revision = doc.meshRevision();
    doc.changeTimeline([&](auto& t) { t.setTime(2.0); });
    EXPECT_EQ(doc.meshRevision(), revision);
    EXPECT_EQ(doc.mesh(), mesh);
    EXPECT_FALSE(doc.scene()->animated());
}

// --up auto, as `primshade render` reads files: a Blender file is Z up.
TEST(EditorScene, TakesEachFilesUpAxis) {
    const std::string blend = kModels + "/BLEND/Suzanne_248.blend";
    if (!fs::exists(blend)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    const std::string obj = sphereObj("editor_up.obj", 0, 0.5);
    Document doc;
    doc.openMeshes({blend, obj});
    EXPECT_TRUE(doc.viewport().upZ);
    // The OBJ (Y up) is turned into the Blender file's Z-up space, as the CLI does.
    EXPECT_EQ(doc.mesh()->positions, render::SceneSource({blend, obj}).meshAt(0).positions);
    doc.openMeshes({obj});
    EXPECT_FALSE(doc.viewport().upZ);
}

// SPEC §5: κ of a two-file scene is normalised by the whole scene's radius, as in the CLI.
TEST(EditorScene, TwoFilesHaveTheWholeScenesCurvature) {
    const std::string a = sphereObj("editor_a.obj", 0, 1), b = sphereObj("editor_b.obj", 3, 0.7);
    Document doc;
    doc.openMeshes({a, b});
    const render::SceneSource cli({a, b});
    EXPECT_EQ(doc.mesh()->curvature, cli.meshAt(0).curvature);
    EXPECT_EQ(doc.mesh()->normals, cli.meshAt(0).normals);
    EXPECT_EQ(doc.framing().radius, cli.framing().radius);
    EXPECT_EQ(doc.framing().center, cli.framing().center);
}
