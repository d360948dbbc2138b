// primshade::editor's file handling without a window: presets and File > New give an
// untitled document, the style's name and description, a new layer that lets the layers
// below show, the file dialogs' folder model and the `primshade render` command line.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/badf.hpp"
#include "primshade/editor/command_line.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/folder.hpp"
#include "primshade/render/render.hpp"

namespace fs = std::filesystem;
using namespace primshade;
using namespace primshade::editor;

namespace {

fs::path tempDir(const std::string& name) {
    const fs::path d = fs::path(testing::TempDir()) / ("primshade_editor_files_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string readText(const fs::path& p) {
    std::ifstream in(p);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

Style twoLayerStyle() {
    Style s;
    s.name = "mine";
    Layer a, b;
    a.name = "a";
    a.cutoff = 30.0;
    b.name = "b";
    s.layers = {a, b};
    return s;
}

}  // namespace

// open -s mine.json, Presets > sunset, Ctrl+S: mine.json held sunset.
TEST(EditorFiles, APresetGivesAnUntitledDocumentSoSaveCannotOverwriteTheOpenFile) {
    const fs::path dir = tempDir("preset");
    saveStyle(twoLayerStyle(), dir / "mine.json");
    const std::string mine = readText(dir / "mine.json");
    Document doc;
    doc.open(dir / "mine.json");
    EXPECT_EQ(windowTitle(doc), "mine.json - primshade editor");
    doc.open("builtin:sunset");
    EXPECT_TRUE(doc.untitled());
    EXPECT_TRUE(doc.stylePath().empty());
    EXPECT_EQ(doc.displayName(), "untitled");
    EXPECT_EQ(windowTitle(doc), "untitled - primshade editor");  // a preset as it is: nothing to lose
    EXPECT_FALSE(doc.changedOnDisk());                           // mine.json is no longer watched
    EXPECT_THROW(doc.save(), Error);                             // Save asks for a name (the editor opens Save as)
    EXPECT_EQ(readText(dir / "mine.json"), mine);
    doc.select(0);
    doc.setParam(ParamId::Cutoff, 33.0, false, ModifyMode::Set);
    EXPECT_EQ(windowTitle(doc), "* untitled - primshade editor");
    EXPECT_THROW(doc.save(), Error);
    EXPECT_EQ(readText(dir / "mine.json"), mine);
    doc.save(dir / "sunset2.json");
    EXPECT_EQ(windowTitle(doc), "sunset2.json - primshade editor");
    EXPECT_EQ(loadStyle(dir / "sunset2.json").name, doc.style().name);
    EXPECT_EQ(readText(dir / "mine.json"), mine);
    // The preset can be undone: mine.json's style comes back, still untitled (so unsaved).
    Document undone;
    undone.open(dir / "mine.json");
    undone.open("builtin:comic");
    ASSERT_TRUE(undone.undo());
    EXPECT_EQ(undone.style(), loadStyle(dir / "mine.json"));
    EXPECT_TRUE(undone.untitled());
    EXPECT_TRUE(undone.dirty());
}

TEST(EditorFiles, NewIsOneLayerUntitledCleanAndUndoable) {
    const fs::path dir = tempDir("new");
    saveStyle(twoLayerStyle(), dir / "mine.json");
    Document doc;
    doc.open(dir / "mine.json");
    doc.newStyle();
    ASSERT_EQ(doc.style().layers.size(), 1u);
    EXPECT_TRUE(doc.style().layers[0].enabled);
    EXPECT_EQ(doc.style().layers[0].blend, BlendMode::Over);
    EXPECT_EQ(doc.selected(), 0);
    EXPECT_TRUE(doc.untitled());
    EXPECT_FALSE(doc.dirty());
    EXPECT_EQ(windowTitle(doc), "untitled - primshade editor");
    EXPECT_THROW(doc.save(), Error);
    // It is a valid style as written and read back.
    EXPECT_EQ(parseStyle(serializeStyle(doc.style()), "new"), doc.style());
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style(), twoLayerStyle());
    EXPECT_TRUE(doc.dirty());  // back, but no longer tied to mine.json
}

TEST(EditorFiles, StyleNameAndDescriptionAreUndoableEditsTypedAsOneStep) {
    Document doc;
    const std::string before = doc.style().name;
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("style name");  // the style tab's field, focused
    doc.setStyleName("m");
    doc.setStyleName("my");
    doc.setStyleName("my look");
    doc.commit();  // it lost focus
    EXPECT_EQ(doc.style().name, "my look");
    EXPECT_EQ(doc.history().size(), entries + 1);
    doc.setStyleDescription("A warm key and a cool rim.");
    EXPECT_EQ(doc.style().description, "A warm key and a cool rim.");
    EXPECT_TRUE(doc.dirty());
    ASSERT_TRUE(doc.undo());
    EXPECT_NE(doc.style().description, "A warm key and a cool rim.");
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style().name, before);
    EXPECT_FALSE(doc.dirty());
}

// An added layer was an opaque white `over` layer: where it was lit, nothing below showed.
TEST(EditorFiles, ANewLayerLetsTheLayersBelowShowAndIsLitFromTheView) {
    Style s;
    Layer below;
    below.name = "below";
    below.cutoff = 180.0;
    below.falloff = 170.0;
    below.ramp = Ramp{{RampStop{0, Color{0.8, 0.1, 0.1}, 1}}, Interpolation::Linear, RampDomain::Cutoff, 0, 1};
    s.layers = {below};
    Document doc;
    doc.replaceStyle(s, "test");
    doc.changeViewport(
        [&](auto& v) { v.camera.azimuthDeg = 0; });  // BADF's reference camera: the new light points at it
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = 0; });
    doc.select(0);
    doc.addLayer();
    ASSERT_EQ(doc.style().layers.size(), 2u);
    ASSERT_EQ(doc.selected(), 1);
    const Layer& added = doc.style().layers[1];
    EXPECT_LT(added.opacity.constant(), 1.0);
    EXPECT_NE(added.blend, BlendMode::Over);
    // The centre of the BADF's middle sphere, where the new layer is brightest: it still
    // shows the colour of the layer below.
    BadfSettings settings;
    settings.cell = 49;
    const auto centre = [&](const Style& style) {
        const BadfGrid g = computeBadf(style, settings);
        const std::size_t i = (static_cast<std::size_t>(2 * 49 + 24) * g.color.width + 3 * 49 + 24) * 4;
        return std::array<float, 3>{g.color.data[i], g.color.data[i + 1], g.color.data[i + 2]};
    };
    const auto red = centre(doc.style());
    Style blue = doc.style();
    blue.layers[0].ramp = Ramp{{RampStop{0, Color{0.1, 0.1, 0.8}, 1}}, Interpolation::Linear, RampDomain::Cutoff, 0, 1};
    const auto onBlue = centre(blue);
    EXPECT_GT(red[0] - red[2], 0.2f);
    EXPECT_GT(onBlue[2] - onBlue[0], 0.2f);
    EXPECT_GT(red[0], 0.8f);  // and it brightens: screen over 0.8 red
    // Lit from the view's camera: the direction toward the camera, in the scene (world).
    Document turned;
    turned.changeViewport([&](auto& v) { v.camera.azimuthDeg = 70; });
    turned.changeViewport([&](auto& v) { v.camera.elevationDeg = 35; });
    turned.addLayer();
    const Layer& lit = turned.style().layers[static_cast<std::size_t>(turned.selected())];
    EXPECT_EQ(lit.light.space, LightSpace::World);
    render::RenderSettings rs;
    rs.camera = turned.viewport().camera;
    const Camera cam = render::sceneCamera(BoundingSphere{}, rs);
    const Vec3d toCamera = transformDirection(Vec3d{0, 0, 1}, affineInverse(cam.worldToCamera));
    const Vec3d d = std::get<Vec3d>(lit.light.direction);
    EXPECT_NEAR(dot(normalized(d), normalized(toCamera)), 1.0, 1e-9);
    // The first layer of an empty style is a plain opaque one (nothing below to hide).
    Document empty;
    empty.replaceStyle(Style{}, "empty");
    empty.addLayer();
    EXPECT_EQ(empty.style().layers[0].blend, BlendMode::Over);
    EXPECT_DOUBLE_EQ(empty.style().layers[0].opacity.constant(), 1.0);
}

TEST(EditorFolder, ListsSubFoldersThenMatchingFilesByNameWithoutHiddenOnes) {
    const fs::path dir = tempDir("list");
    fs::create_directories(dir / "zeta");
    fs::create_directories(dir / "Alpha");
    fs::create_directories(dir / ".hidden");
    for (const char* name : {"b.json", "A.JSON", "c.txt", ".secret.json", "mesh.obj"}) {
        std::ofstream(dir / name) << "{}";
    }
    const FolderListing styles = listFolder(dir, {".json"});
    EXPECT_TRUE(styles.error.empty());
    const std::vector<FolderEntry> expected = {{"Alpha", true}, {"zeta", true}, {"A.JSON", false}, {"b.json", false}};
    EXPECT_EQ(styles.entries, expected);
    EXPECT_EQ(listFolder(dir, {}).entries.size(), 6u);  // every file, still no hidden ones
    const FolderListing missing = listFolder(dir / "nope", {".json"});
    EXPECT_TRUE(missing.entries.empty());
    EXPECT_NE(missing.error.find("nope"), std::string::npos);
}

TEST(EditorFolder, TypedPathsAreRelativeToTheFolderShownNotTheWorkingDirectory) {
    const fs::path dir = tempDir("browse");
    fs::create_directories(dir / "looks");
    std::ofstream(dir / "looks" / "warm.json") << "{}";
    const fs::path abs = fs::absolute(dir).lexically_normal();
    EXPECT_EQ(resolveTyped(abs, "x.json"), abs / "x.json");
    EXPECT_EQ(resolveTyped(abs, "looks/../y.json"), abs / "y.json");
    EXPECT_EQ(resolveTyped(abs, "/tmp/z.json"), fs::path("/tmp/z.json"));
    EXPECT_EQ(pathForField(abs / "looks" / "warm.json", abs), "looks/warm.json");
    EXPECT_EQ(pathForField("/usr/share/x.json", abs), "/usr/share/x.json");

    FileBrowser browser(abs, {".json"});
    EXPECT_EQ(browser.folder(), abs);
    ASSERT_EQ(browser.entries().size(), 1u);
    EXPECT_TRUE(browser.entries()[0].folder);
    browser.enter("looks");
    EXPECT_EQ(browser.folder(), abs / "looks");
    ASSERT_EQ(browser.entries().size(), 1u);
    EXPECT_EQ(browser.entries()[0].name, "warm.json");
    EXPECT_EQ(browser.resolve("warm.json"), abs / "looks" / "warm.json");
    browser.up();
    EXPECT_EQ(browser.folder(), abs);
    browser.setFolder("missing");
    EXPECT_EQ(browser.folder(), abs);  // kept, with the error
    EXPECT_FALSE(browser.error().empty());
    // A document's own folder is where its dialogs start, whatever the working directory.
    EXPECT_EQ(dialogFolder(abs / "looks" / "warm.json"), abs / "looks");
    EXPECT_EQ(dialogFolder({}, abs / "looks"), abs / "looks");  // untitled: the last folder used
    EXPECT_EQ(dialogFolder({}), fs::current_path().lexically_normal());
    const FileBrowser fromDocument(dialogFolder(abs / "looks" / "warm.json"), {".json"});
    EXPECT_EQ(fromDocument.resolve("cool.json"), abs / "looks" / "cool.json");
}

TEST(EditorCommandLine, WritesTheRenderCommandOfTheView) {
    RenderCommand c;
    c.meshes = {"/data/duck.dae", "/data/my scene/floor.obj"};
    c.style = "/home/me/look.json";
    c.width = 1920;
    c.height = 1080;
    c.camera.azimuthDeg = 42.5;
    c.camera.elevationDeg = -10;
    c.camera.distanceRadii = 3.25;
    c.pan = {0.1, -2, 0};
    c.up = "z";
    c.time = 1.5;
    c.output = "out.png";
    EXPECT_EQ(renderCommandLine(c),
              "primshade render /data/duck.dae '/data/my scene/floor.obj' -s /home/me/look.json --size 1920x1080 "
              "--camera 42.5,-10,3.25 --pan 0.1,-2,0 --up z --time 1.5 -o out.png");
    c.meshes.clear();
    c.camera.distanceRadii.reset();
    c.camera.fovYDeg = 45;
    c.up.clear();
    c.time = 0;
    c.samples = 4;
    c.smooth = false;
    c.style = "builtin:comic";
    EXPECT_EQ(renderCommandLine(c),
              "primshade render -s builtin:comic --size 1920x1080 --camera 42.5,-10,auto --pan 0.1,-2,0 --fov 45 "
              "--samples 4 --no-smooth -o out.png");
    c.camera.orthographic = true;
    EXPECT_NE(renderCommandLine(c).find(" --ortho "), std::string::npos);
    EXPECT_EQ(renderCommandLine(c).find("--fov"), std::string::npos);
    EXPECT_EQ(shellQuote("it's"), "'it'\\''s'");
    EXPECT_EQ(shellQuote(""), "''");
    EXPECT_EQ(shellQuote("$HOME"), "'$HOME'");
    // The fewest digits that read back as the same double (the view's exact camera).
    for (const double v : {0.1, 1.0 / 3.0, 2.7182818284590452, -1e-7, 123456.789, 30.0}) {
        const std::string s = shortestNumber(v);
        double back = 0;
        std::from_chars(s.data(), s.data() + s.size(), back);
        EXPECT_EQ(back, v) << s;
    }
    EXPECT_EQ(shortestNumber(30.0), "30");
    EXPECT_EQ(shortestNumber(-0.0), "0");
}

TEST(EditorCommandLine, TheDocumentsCameraPanUpTimeAndFiles) {
    const fs::path dir = tempDir("command");
    Document doc;
    doc.changeViewport([&](auto& v) { v.camera.azimuthDeg = -35; });
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = 12.5; });
    doc.changeViewport([&](auto& v) { v.camera.distanceRadii = 2.0; });
    doc.changeViewport([&](auto& v) { v.pan = {0.25, 0, -0.5}; });
    doc.changeViewport([&](auto& v) { v.upZ = true; });
    doc.changeViewport([&](auto& v) { v.samples = 4; });
    doc.changeTimeline([&](auto& t) { t.setTime(0.5); });
    std::string warning;
    // The default style untouched is the default preset.
    RenderCommand c = renderCommandFor(doc, 800, 600, "shot.png", &warning);
    EXPECT_EQ(c.style, "builtin:default");
    EXPECT_TRUE(warning.empty()) << warning;
    EXPECT_EQ(renderCommandLine(c),
              "primshade render -s builtin:default --size 800x600 --camera -35,12.5,2 --pan 0.25,0,-0.5 --up z "
              "--samples 4 --time 0.5 -o shot.png");
    doc.select(0);
    doc.setParam(ParamId::Cutoff, 12.0, false, ModifyMode::Set);
    c = renderCommandFor(doc, 800, 600, "shot.png", &warning);
    EXPECT_NE(warning.find("untitled"), std::string::npos);
    doc.save(dir / "look.json");
    c = renderCommandFor(doc, 800, 600, "shot.png", &warning);
    EXPECT_EQ(c.style, fs::absolute(dir / "look.json").lexically_normal().string());
    EXPECT_TRUE(warning.empty()) << warning;
    doc.setParam(ParamId::Cutoff, 13.0, false, ModifyMode::Set);
    c = renderCommandFor(doc, 800, 600, "shot.png", &warning);
    EXPECT_NE(warning.find("unsaved"), std::string::npos);
    doc.openMeshes({"builtin:torus"});
    c = renderCommandFor(doc, 800, 600, "shot.png", &warning);
    EXPECT_TRUE(c.meshes.empty());
    EXPECT_NE(warning.find("torus"), std::string::npos);
}
