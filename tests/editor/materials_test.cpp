// SPEC §4c in the editor: the material list (names, swatches, the style each uses), editing
// a material's style through the ordinary layer commands, the material commands and undo,
// and the sci mode's albedo channel.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "../support/test_assets.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/commands.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/inspect.hpp"
#include "primshade/editor/materials.hpp"

namespace fs = std::filesystem;
using namespace primshade;
using namespace primshade::editor;

namespace {

fs::path tempDir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("primshade_editor_materials_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// Two quads, materials "Left" (a 2 x 1 texture, red and blue) and
// "Right" (Kd 0.25 0.5 1), and a style whose "materials" gives "Ri*" its own look.
struct Scene {
    fs::path dir;
    Document doc;
};

void openScene(Scene& s, const std::string& name) {
    s.dir = tempDir(name);
    test::Image8 tex{2, 1, {255, 0, 0, 255, 0, 0, 255, 255}};
    test::writePng(s.dir / "lr.png", tex);
    test::writeTwoMaterialObj(s.dir / "two.obj", "lr.png", {0.5f, 0.5f, 0.5f}, {0.25f, 0.5f, 1.0f});
    s.doc.openMeshes({(s.dir / "two.obj").string()});
    test::writeText(s.dir / "look.json", R"({"primshade_style": 1, "base": "#000000", "layers": [
        {"name": "top", "light": {"direction": [0, 0, 1]}, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}],
      "materials": {"Ri*": {"base": "#0000ff", "layers": [
        {"name": "mat", "light": {"direction": [0, 0, 1]}, "ramp": {"stops": [{"pos": 0, "color": "#ff0000"}]}}]}}})");
    s.doc.open(s.dir / "look.json");
}

TEST(EditorMaterials, ListShowsNamesSwatchesAndTheStyleEachUses) {
    Scene s;
    openScene(s, "list");
    ASSERT_NE(s.doc.mesh(), nullptr);
    const geometry::Mesh& mesh = *s.doc.mesh();
    const auto swatches = materialSwatches(mesh);
    const auto rows = materialRows(s.doc.style(), mesh, swatches);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].name, "Left");
    EXPECT_EQ(rows[1].name, "Right");
    // Left's texture: sRGB red and blue, so its mean is (0.5, 0, 0.5) linear (an OBJ's map_Kd
    // takes the place of its Kd: docs/SPEC_NOTES.md 34).
    EXPECT_TRUE(rows[0].textured);
    EXPECT_NEAR(rows[0].albedo[0], 0.5f, 1e-6);
    EXPECT_NEAR(rows[0].albedo[1], 0.0f, 1e-6);
    EXPECT_NEAR(rows[0].albedo[2], 0.5f, 1e-6);
    EXPECT_FALSE(rows[1].textured);
    EXPECT_NEAR(rows[1].albedo[0], 0.25f, 1e-6);
    EXPECT_NEAR(rows[1].albedo[1], 0.5f, 1e-6);
    EXPECT_NEAR(rows[1].albedo[2], 1.0f, 1e-6);
    EXPECT_EQ(rows[0].entry, -1);
    EXPECT_EQ(rows[1].entry, 0);
    EXPECT_EQ(materialStyleLabel(s.doc.style(), rows[0].entry), "uses the default");
    EXPECT_EQ(materialStyleLabel(s.doc.style(), rows[1].entry), "Ri* (in this style)");
    // A name the file repeats is one row (styles match names).
    geometry::Mesh repeated = mesh;
    repeated.materials.push_back(repeated.materials[0]);
    EXPECT_EQ(materialRows(s.doc.style(), repeated, materialSwatches(repeated)).size(), 2u);
}

TEST(EditorMaterials, SelectingAMaterialEditsTheLayersOfItsStyle) {
    Scene s;
    openScene(s, "select");
    EXPECT_EQ(s.doc.editedMaterial(), -1);
    EXPECT_EQ(s.doc.layerStyle().layers[0].name, "top");
    s.doc.selectMaterial("Right");
    EXPECT_EQ(s.doc.editedMaterial(), 0);
    ASSERT_EQ(s.doc.layerStyle().layers.size(), 1u);
    EXPECT_EQ(s.doc.layerStyle().layers[0].name, "mat");
    EXPECT_EQ(s.doc.selected(), 0);
    // The layer commands act on the material's style; the top level stays.
    s.doc.setParam(ParamId::Cutoff, 42.0, false, ModifyMode::Set);
    s.doc.addLayer();
    EXPECT_EQ(s.doc.style().materials[0].style.layers.size(), 2u);
    EXPECT_DOUBLE_EQ(s.doc.style().materials[0].style.layers[0].cutoff.constant(), 42.0);
    EXPECT_EQ(s.doc.style().layers.size(), 1u);
    EXPECT_DOUBLE_EQ(s.doc.style().layers[0].cutoff.constant(), 90.0);
    // Solo hides the material style's other layers in the view, not the top level's.
    s.doc.setSolo(1);
    const Style view = s.doc.viewStyle();
    EXPECT_FALSE(view.materials[0].style.layers[0].enabled);
    EXPECT_TRUE(view.materials[0].style.layers[1].enabled);
    EXPECT_TRUE(view.layers[0].enabled);
    // Undo goes back through both edits; the material stays the one edited.
    ASSERT_TRUE(s.doc.undo());
    ASSERT_TRUE(s.doc.undo());
    EXPECT_EQ(s.doc.editedMaterial(), 0);
    EXPECT_EQ(s.doc.style(), loadStyle(s.dir / "look.json"));
    // A material that uses the default edits the top level.
    s.doc.selectMaterial("Left");
    EXPECT_EQ(s.doc.editedMaterial(), -1);
    EXPECT_EQ(s.doc.layerStyle().layers[0].name, "top");
}

TEST(EditorMaterials, OwnStyleAndUseTheDefaultAreOneUndoStepEach) {
    Scene s;
    openScene(s, "own");
    const Commands commands = documentCommands();
    const Command* own = commands.find("material.own_style");
    const Command* useDefault = commands.find("material.use_default");
    const Command* editDefault = commands.find("material.edit_default");
    ASSERT_TRUE(own && useDefault && editDefault);
    EXPECT_FALSE(Commands::enabled(*own, s.doc));  // no material selected
    s.doc.selectMaterial("Left");
    EXPECT_TRUE(Commands::enabled(*own, s.doc));
    EXPECT_FALSE(Commands::enabled(*useDefault, s.doc));
    ASSERT_TRUE(Commands::run(*own, s.doc));
    ASSERT_EQ(s.doc.style().materials.size(), 2u);
    EXPECT_EQ(s.doc.style().materials[1].pattern, "Left");
    EXPECT_EQ(s.doc.editedMaterial(), 1);
    EXPECT_EQ(s.doc.style().materials[1].style.layers, s.doc.style().layers);  // a copy of the default's
    EXPECT_TRUE(s.doc.style().materials[1].style.materials.empty());
    EXPECT_FALSE(Commands::enabled(*own, s.doc));
    EXPECT_THROW(s.doc.giveMaterialItsOwnStyle(), Error);
    s.doc.renameLayer(0, "left layer");
    EXPECT_EQ(s.doc.style().layers[0].name, "top");
    // Saved and read back: the new entry is in the file.
    s.doc.save(s.dir / "saved.json");
    const Style saved = loadStyle(s.dir / "saved.json");
    ASSERT_EQ(saved.materials.size(), 2u);
    EXPECT_EQ(saved.materials[1].style.layers[0].name, "left layer");
    // Back to the default: the entry goes, the top level is edited.
    ASSERT_TRUE(Commands::enabled(*useDefault, s.doc));
    ASSERT_TRUE(Commands::run(*useDefault, s.doc));
    EXPECT_EQ(s.doc.style().materials.size(), 1u);
    EXPECT_EQ(s.doc.editedMaterial(), -1);
    ASSERT_TRUE(s.doc.undo());
    EXPECT_EQ(s.doc.style().materials.size(), 2u);
    ASSERT_TRUE(s.doc.undo());  // the rename
    ASSERT_TRUE(s.doc.undo());  // own style
    EXPECT_EQ(s.doc.style(), loadStyle(s.dir / "look.json"));
    EXPECT_EQ(s.doc.editedMaterial(), -1);
    // Edit the default from a material's style.
    s.doc.selectMaterial("Right");
    ASSERT_TRUE(Commands::run(*editDefault, s.doc));
    EXPECT_EQ(s.doc.editedMaterial(), -1);
    EXPECT_TRUE(s.doc.selectedMaterial().empty());
    EXPECT_THROW(s.doc.editMaterialStyle(5), Error);
}

TEST(EditorMaterials, EditingAStyleFromAFileMakesItInline) {
    Scene s;
    openScene(s, "file");
    test::writeText(s.dir / "right.json", R"({"primshade_style": 1, "base": "#00ff00", "layers": [
        {"name": "from file", "light": {"direction": [0, 0, 1]}, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}]})");
    test::writeText(s.dir / "refs.json", R"({"primshade_style": 1, "layers": [
        {"name": "top", "light": {"direction": [0, 0, 1]}, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}}],
      "materials": {"Right": "right.json"}})");
    s.doc.open(s.dir / "refs.json");
    s.doc.selectMaterial("Right");
    ASSERT_EQ(s.doc.editedMaterial(), 0);
    EXPECT_EQ(s.doc.style().materials[0].path, "right.json");
    EXPECT_EQ(materialStyleLabel(s.doc.style(), 0), "Right (right.json)");
    s.doc.selectMaterial("Right");  // selecting again changes nothing
    EXPECT_EQ(s.doc.style().materials[0].path, "right.json");
    s.doc.renameLayer(0, "edited");
    EXPECT_TRUE(s.doc.style().materials[0].path.empty());
    EXPECT_EQ(s.doc.style().materials[0].style.layers[0].name, "edited");
    EXPECT_EQ(loadStyle(s.dir / "right.json").layers[0].name, "from file");  // the file stays
}

TEST(EditorMaterials, InspectShowsTheAlbedoAsSrgb) {
    image::GBuffer g;
    g.allocate(2, 1);
    g.nz = {1.0f, 0.0f};
    g.a = {1.0f, 0.0f};  // the second pixel is uncovered
    g.cr = {0.5f, 0.0f};
    g.cg = {0.0f, 0.0f};
    g.cb = {1.0f, 0.0f};
    const Inspection a = inspect(InspectChannel::Albedo, g, {}, FrameUniforms{}, 0);
    EXPECT_TRUE(a.note.empty());
    EXPECT_EQ(a.components, 3);
    EXPECT_FLOAT_EQ(a.values[0], 0.5f);
    EXPECT_FLOAT_EQ(a.values[2], 1.0f);
    EXPECT_EQ(a.rgba[0], static_cast<unsigned char>(std::lround(255.0 * linearToSrgb(0.5))));
    EXPECT_EQ(a.rgba[1], 0);
    EXPECT_EQ(a.rgba[2], 255);
    EXPECT_TRUE(std::isnan(a.values[3]));  // uncovered
    EXPECT_EQ(a.rgba[4], kUncovered[0]);
    EXPECT_EQ(valueAt(a, 0, 0), "a = (0.500, 0.000, 1.000) linear");
    // Without albedo planes: white, and a note saying why.
    image::GBuffer plain;
    plain.allocate(1, 1);
    plain.nz = {1.0f};
    plain.a = {1.0f};
    const Inspection w = inspect(InspectChannel::Albedo, plain, {}, FrameUniforms{}, 0);
    EXPECT_FALSE(w.note.empty());
    EXPECT_EQ(w.rgba[0], 255);
}

}  // namespace
