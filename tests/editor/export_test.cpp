// The editor's PNG export goes through `primshade render`'s code path: the same pixels as
// the CLI for the same camera and style.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/command_line.hpp"
#include "primshade/editor/export.hpp"

namespace fs = std::filesystem;
using namespace primshade;

namespace {

std::string readBytes(const fs::path& p) { return readFileLimited(p, std::size_t{1} << 26); }

}  // namespace

TEST(EditorExport, SamePixelsAsTheCli) {
    const fs::path dir = fs::temp_directory_path() / "primshade_editor_export_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    editor::Document doc;
    doc.replaceStyle(parseStyle(*presetStyleJson("comic"), "builtin:comic"), "comic");
    doc.openMeshes({"builtin:scene"});
    doc.changeViewport([&](auto& v) { v.camera.azimuthDeg = 75; });
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = -10; });
    doc.changeViewport([&](auto& v) { v.camera.distanceRadii = 3.5; });
    doc.save(dir / "comic.json");

    render::SceneRenderer renderer;
    renderer.setMesh(*doc.mesh());
    editor::exportPng(renderer, doc, dir / "editor.png", 160, 90);

    const std::string cmd = std::string(PRIMSHADE_CLI) + " render -s " + (dir / "comic.json").string() +
                            " --size 160x90 --camera 75,-10,3.5 -q -o " + (dir / "cli.png").string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string a = readBytes(dir / "editor.png"), b = readBytes(dir / "cli.png");
    ASSERT_GT(a.size(), 1000u);
    EXPECT_EQ(a, b);
}

// The command line the editor copies (View > Camera) renders what the view's Export writes:
// an odd camera, a zoom, a pan, a field of view and a time, the style a preset as it is.
TEST(EditorExport, TheCopiedRenderCommandWritesTheSamePixels) {
    const fs::path dir = fs::temp_directory_path() / "primshade_editor_command_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    editor::Document doc;
    doc.open("builtin:sunset");
    doc.openMeshes({"builtin:scene"});
    doc.changeViewport([&](auto& v) { v.camera.azimuthDeg = 41.3; });
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = -12.7; });
    doc.changeViewport([&](auto& v) { v.camera.distanceRadii = 2.0 * std::pow(0.9, 3); });
    doc.changeViewport([&](auto& v) { v.camera.fovYDeg = 40; });
    doc.changeViewport([&](auto& v) { v.pan = {0.13, -0.05, 1.0 / 3.0}; });
    doc.changeTimeline([&](auto& t) { t.setTime(0.75); });

    render::SceneRenderer renderer;
    renderer.setMesh(*doc.mesh());
    editor::exportPng(renderer, doc, dir / "editor.png", 160, 90);

    std::string warning;
    std::string cmd =
        editor::renderCommandLine(editor::renderCommandFor(doc, 160, 90, (dir / "cli.png").string(), &warning));
    EXPECT_TRUE(warning.empty()) << warning;
    ASSERT_EQ(cmd.rfind("primshade render -s builtin:sunset --size 160x90 --camera ", 0), 0u) << cmd;
    EXPECT_NE(cmd.find(" --pan 0.13,-0.05,0.3333333333333333 --fov 40 --time 0.75 "), std::string::npos) << cmd;
    cmd = std::string(PRIMSHADE_CLI) + cmd.substr(std::string("primshade").size()) + " -q";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string a = readBytes(dir / "editor.png"), b = readBytes(dir / "cli.png");
    ASSERT_GT(a.size(), 1000u);
    EXPECT_EQ(a, b) << cmd;
}

TEST(EditorExport, RefusesSizesBeyondTheLimits) {
    editor::Document doc;
    doc.openMeshes({"builtin:sphere"});
    render::SceneRenderer renderer;
    renderer.setMesh(*doc.mesh());
    const fs::path out = fs::temp_directory_path() / "primshade_editor_export_none.png";
    fs::remove(out);
    EXPECT_THROW(editor::exportPng(renderer, doc, out, 0, 10), Error);
    EXPECT_THROW(editor::exportPng(renderer, doc, out, 100000, 100000), Error);
    EXPECT_FALSE(fs::exists(out));
}
