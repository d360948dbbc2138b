// The editor's Export and `primshade render` on the same scene give the same file: a
// skinned FBX posed at the timeline's time (`render --time`), a two-file scene (pixels and
// κ, the cross-front-end check of issue 18; python/tests/test_scene.py checks Python
// against the CLI the same way), and the same settings checks (render::validate).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/editor/export.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/image/gbuffer.hpp"

namespace fs = std::filesystem;
using namespace primshade;

namespace {

std::string readBytes(const fs::path& p) { return readFileLimited(p, std::size_t{1} << 26); }

fs::path dir() { return fs::path(testing::TempDir()); }

void runCli(const std::string& args) {
    const std::string cmd = std::string(PRIMSHADE_CLI) + " render " + args + " -q";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

std::string sphereObj(const std::string& name, double dx, double r) {
    const geometry::Mesh m = geometry::makeSphere(r, 32, 16);
    const fs::path path = dir() / name;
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

void exportAt(render::SceneRenderer& renderer, const editor::Document& doc, const fs::path& path) {
    renderer.setMesh(*doc.mesh(), doc.framing());
    editor::exportPng(renderer, doc, path, 96, 64);
}

}  // namespace

// Issue 17: the editor's Export showed the rest pose of a skinned FBX.
TEST(EditorExportScene, PosesTheFileAsRenderTimeDoes) {
    const std::string file = "/usr/share/assimp/models/FBX/huesitos.fbx";
    if (!fs::exists(file)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    editor::Document doc;
    doc.openMeshes({file});
    render::SceneRenderer renderer;
    doc.changeTimeline([&](auto& t) { t.setTime(1.5); });
    exportAt(renderer, doc, dir() / "arm_editor.png");
    doc.changeTimeline([&](auto& t) { t.setTime(0); });
    exportAt(renderer, doc, dir() / "arm_rest.png");
    runCli(file + " --size 96x64 --time 1.5 -o " + (dir() / "arm_cli.png").string());
    const std::string editorPng = readBytes(dir() / "arm_editor.png");
    ASSERT_GT(editorPng.size(), 500u);
    EXPECT_EQ(editorPng, readBytes(dir() / "arm_cli.png"));
    EXPECT_NE(editorPng, readBytes(dir() / "arm_rest.png"));  // the arm did move
}

// Issue 18 step 3: one scene loader, so a two-file scene is the same picture and the same κ.
TEST(EditorExportScene, TwoFilesGiveTheCliPixelsAndCurvature) {
    const std::string a = sphereObj("export_a.obj", 0, 1), b = sphereObj("export_b.obj", 3, 0.7);
    editor::Document doc;
    doc.openMeshes({a, b});
    doc.changeViewport([&](auto& v) { v.camera.azimuthDeg = 40; });
    render::SceneRenderer renderer;
    exportAt(renderer, doc, dir() / "two_editor.png");
    const fs::path cliGBuffer = dir() / "two_cli.exr";
    runCli(a + " " + b + " --size 96x64 --camera 40,20,auto -o " + (dir() / "two_cli.png").string() +
           " --gbuffer-out " + cliGBuffer.string());
    EXPECT_EQ(readBytes(dir() / "two_editor.png"), readBytes(dir() / "two_cli.png"));

    render::RenderSettings settings = editor::renderSettingsFor(doc, 96, 64);
    settings.keepGBuffer = true;
    const render::RenderResult result = renderer.render(doc.style(), settings);
    ASSERT_TRUE(result.gbuffer.has_value());
    const image::GBuffer cli = image::readGBuffer(cliGBuffer);
    ASSERT_EQ(cli.k.size(), result.gbuffer->k.size());
    EXPECT_EQ(cli.k, result.gbuffer->k);
    float kMax = 0;
    for (const float k : cli.k) {
        kMax = std::max(kMax, k);
    }
    EXPECT_GT(kMax, 1.5f);  // κ R with the whole scene's R (about 2.4), not each sphere's (1)
}

TEST(EditorExportScene, ChecksTheSettingsAsRenderDoes) {
    editor::Document doc;
    doc.openMeshes({"builtin:sphere"});
    render::SceneRenderer renderer;
    renderer.setMesh(*doc.mesh(), doc.framing());
    doc.changeViewport([&](auto& v) { v.camera.fovYDeg = 175; });
    const fs::path out = dir() / "refused.png";
    try {
        editor::exportPng(renderer, doc, out, 64, 48);
        FAIL() << "fov 175 exported";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "export: fov 175: the field of view must be 1 to 170 degrees");
    }
    doc.changeViewport([&](auto& v) { v.camera.fovYDeg = 30; });
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = 95; });
    EXPECT_THROW(editor::exportPng(renderer, doc, out, 64, 48), Error);
    EXPECT_FALSE(fs::exists(out));
}
