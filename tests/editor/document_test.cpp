// primshade::editor: the document's commands, undo and files, without a window.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/shape_info.hpp"
#include "primshade/editor/snap.hpp"

namespace fs = std::filesystem;
using namespace primshade;
using namespace primshade::editor;

namespace {

fs::path tempDir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("primshade_editor_test_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

double constant(const Param& p) { return p.constant(); }

// A document with two plain layers "a" (cut-off 30°) and "b" (cut-off 50°).
Document twoLayers() {
    Document doc;
    Style s;
    Layer a, b;
    a.name = "a";
    a.cutoff = 30.0;
    b.name = "b";
    b.cutoff = 50.0;
    s.layers.push_back(a);
    s.layers.push_back(b);
    doc.replaceStyle(s, "test");
    return doc;
}

}  // namespace

TEST(EditorDocument, StartsWithTheDefaultPresetAndClean) {
    Document doc;
    EXPECT_FALSE(doc.style().layers.empty());
    EXPECT_FALSE(doc.dirty());
    EXPECT_FALSE(doc.history().canUndo());
    EXPECT_EQ(doc.selected(), static_cast<int>(doc.style().layers.size()) - 1);
}

TEST(EditorDocument, SliderDragIsOneUndoEntry) {
    Document doc = twoLayers();
    doc.select(0);
    const std::size_t before = doc.history().size();
    doc.beginInteraction("set cut-off");
    for (int i = 1; i <= 10; ++i) {
        doc.setParam(ParamId::Cutoff, 30.0 + i, false, ModifyMode::Set);
        EXPECT_EQ(doc.history().size(), before);  // previews make no entry
    }
    doc.commit();
    EXPECT_EQ(doc.history().size(), before + 1);
    EXPECT_EQ(doc.history().undoLabel(), "set cut-off");
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 40.0);
    doc.setParam(ParamId::Cutoff, 45.0, false, ModifyMode::Set);  // outside a drag: its own step
    EXPECT_EQ(doc.history().size(), before + 2);
    ASSERT_TRUE(doc.undo());
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 40.0);
    ASSERT_TRUE(doc.undo());
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 30.0);
    ASSERT_TRUE(doc.redo());
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 40.0);
}

TEST(EditorDocument, AnEditThatChangesNothingMakesNoEntry) {
    Document doc = twoLayers();
    doc.select(0);
    const std::size_t before = doc.history().size();
    doc.setParam(ParamId::Cutoff, 30.0, false, ModifyMode::Set);
    EXPECT_EQ(doc.history().size(), before);
}

TEST(EditorDocument, ParametersAreClampedToTheirDomain) {
    Document doc = twoLayers();
    doc.select(0);
    doc.setParam(ParamId::Cutoff, 500.0, false, ModifyMode::Set);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 180.0);
    doc.setParam(ParamId::Cutoff, -3.0, false, ModifyMode::Set);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 0.01);
    doc.setParam(ParamId::Anisotropy, 2.0, false, ModifyMode::Set);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].anisotropy), 0.999);
}

TEST(EditorDocument, ModifyAllSetsTheValueOnEverySelectedLayer) {
    Document doc = twoLayers();
    doc.select(1);
    doc.select(0, true);  // the edited layer is a (b stays selected)
    ASSERT_EQ(doc.selection(), (std::vector<int>{0, 1}));
    ASSERT_EQ(doc.selected(), 0);
    doc.setParam(ParamId::Cutoff, 40.0, true, ModifyMode::Set);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 40.0);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[1].cutoff), 40.0);
}

TEST(EditorDocument, ModifyAllAddsTheChangeToEverySelectedLayer) {
    Document doc = twoLayers();
    doc.select(1);
    doc.select(0, true);
    doc.setParam(ParamId::Cutoff, 40.0, true, ModifyMode::Add);  // a: 30 -> 40, so +10
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 40.0);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[1].cutoff), 60.0);
    doc.setParam(ParamId::Cutoff, 170.0, true, ModifyMode::Add);  // +130: b clamps at 180
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[0].cutoff), 170.0);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[1].cutoff), 180.0);
    // One undo entry per edit, covering both layers.
    ASSERT_TRUE(doc.undo());
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[1].cutoff), 60.0);
}

TEST(EditorDocument, WithoutModifyAllOnlyTheSelectedLayerChanges) {
    Document doc = twoLayers();
    doc.select(1);
    doc.select(0, true);
    doc.setParam(ParamId::Cutoff, 40.0, false, ModifyMode::Add);
    EXPECT_DOUBLE_EQ(constant(doc.style().layers[1].cutoff), 50.0);
}

TEST(EditorDocument, LayerCommands) {
    Document doc = twoLayers();
    doc.select(0);
    doc.addLayer();  // above a
    ASSERT_EQ(doc.style().layers.size(), 3u);
    EXPECT_EQ(doc.selected(), 1);
    EXPECT_EQ(doc.style().layers[1].name, "layer 3");
    doc.renameLayer(1, "rim");
    EXPECT_EQ(doc.style().layers[1].name, "rim");
    doc.duplicateLayer(1);
    ASSERT_EQ(doc.style().layers.size(), 4u);
    EXPECT_EQ(doc.style().layers[2].name, "rim copy");
    EXPECT_EQ(doc.selected(), 2);
    doc.moveLayer(3, 0);  // b to the bottom
    EXPECT_EQ(doc.style().layers[0].name, "b");
    EXPECT_EQ(doc.style().layers[1].name, "a");
    EXPECT_EQ(doc.selected(), 3);  // the selection follows its layer
    EXPECT_EQ(doc.style().layers[3].name, "rim copy");
    doc.deleteLayer(3);
    ASSERT_EQ(doc.style().layers.size(), 3u);
    EXPECT_EQ(doc.style().layers[2].name, "rim");
    doc.setLayerEnabled(0, false);
    EXPECT_FALSE(doc.style().layers[0].enabled);
    // Each command is one undo step: back to the two layers.
    for (int i = 0; i < 6; ++i) {
        ASSERT_TRUE(doc.undo());
    }
    ASSERT_EQ(doc.style().layers.size(), 2u);
    EXPECT_EQ(doc.style().layers[0].name, "a");
    EXPECT_EQ(doc.style().layers[1].name, "b");
}

TEST(EditorDocument, MovesWithViewIsOneClickAndOneUndoStep) {
    Document doc = twoLayers();
    EXPECT_FALSE(doc.movesWithView(0));
    doc.setMovesWithView(0, true);
    EXPECT_TRUE(doc.movesWithView(0));
    EXPECT_EQ(doc.style().layers[0].specularity, Param{1.0});
    doc.setMovesWithView(0, false);
    EXPECT_EQ(doc.style().layers[0].specularity, Param{0.0});
    ASSERT_TRUE(doc.undo());
    EXPECT_TRUE(doc.movesWithView(0));
    ASSERT_TRUE(doc.undo());
    EXPECT_FALSE(doc.movesWithView(0));
    EXPECT_FALSE(doc.movesWithView(7));  // out of range: no layer, nothing happens
    doc.setMovesWithView(7, true);
}

TEST(EditorDocument, SoloShowsOneLayerWithoutChangingTheStyle) {
    Document doc = twoLayers();
    doc.setSolo(1);
    const Style v = doc.viewStyle();
    EXPECT_FALSE(v.layers[0].enabled);
    EXPECT_TRUE(v.layers[1].enabled);
    EXPECT_TRUE(doc.style().layers[0].enabled);
    EXPECT_FALSE(doc.dirty() && doc.history().undoLabel() == "solo");
    doc.setSolo(1);  // toggles off
    EXPECT_TRUE(doc.viewStyle().layers[0].enabled);
}

TEST(EditorDocument, CopyAndPasteTheColourProfile) {
    Document doc = twoLayers();
    doc.select(0);
    doc.edit("ramp", [](Style& s) {
        s.layers[0].ramp = Ramp{{RampStop{0, Color{1, 0, 0}, 1}, RampStop{1, Color{0, 0, 1}, 0.5}},
                                Interpolation::Constant,
                                RampDomain::Full,
                                0.25,
                                2};
    });
    doc.copyRamp();
    doc.select(1);
    doc.pasteRamp();
    EXPECT_EQ(doc.style().layers[1].ramp, doc.style().layers[0].ramp);
    ASSERT_TRUE(doc.undo());
    EXPECT_NE(doc.style().layers[1].ramp, doc.style().layers[0].ramp);
}

TEST(EditorDocument, SaveOpenRoundTripAndDirtyState) {
    const fs::path dir = tempDir("save");
    Document doc = twoLayers();
    EXPECT_TRUE(doc.dirty());
    doc.save(dir / "look.json");
    EXPECT_FALSE(doc.dirty());
    // Only the saved file is left (the save is atomic: temporary, then rename).
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    doc.select(0);
    doc.setParam(ParamId::Falloff, 12.0, false, ModifyMode::Set);
    EXPECT_TRUE(doc.dirty());
    Document other;
    other.open(dir / "look.json");
    EXPECT_FALSE(other.dirty());
    ASSERT_EQ(other.style().layers.size(), 2u);
    EXPECT_DOUBLE_EQ(constant(other.style().layers[1].cutoff), 50.0);
    EXPECT_EQ(other.stylePath(), dir / "look.json");
}

TEST(EditorDocument, ABadStyleFileLeavesTheDocumentAsItWas) {
    const fs::path dir = tempDir("bad");
    std::ofstream(dir / "bad.json") << "{\"version\": 1, \"layers\": [{\"cutoff\": 400}]}";
    Document doc = twoLayers();
    const Style before = doc.style();
    EXPECT_THROW(doc.open(dir / "bad.json"), Error);
    EXPECT_EQ(doc.style(), before);
    EXPECT_THROW(doc.open(dir / "missing.json"), Error);
    EXPECT_EQ(doc.style(), before);
}

TEST(EditorDocument, AutosaveWritesTheRecoveryFileAndSaveRemovesIt) {
    const fs::path dir = tempDir("recovery");
    Document doc = twoLayers();
    doc.setRecoveryPath(dir / "state" / "recovery.json");
    ASSERT_TRUE(doc.autosave());
    EXPECT_EQ(loadStyle(dir / "state" / "recovery.json"), doc.style());
    EXPECT_FALSE(doc.autosave());  // nothing changed since
    doc.select(0);
    doc.setParam(ParamId::Extent, 10.0, false, ModifyMode::Set);
    ASSERT_TRUE(doc.autosave());
    EXPECT_EQ(loadStyle(dir / "state" / "recovery.json"), doc.style());
    doc.save(dir / "saved.json");
    EXPECT_FALSE(fs::exists(dir / "state" / "recovery.json"));
}

TEST(EditorDocument, ReloadsAStyleChangedOnDisk) {
    const fs::path dir = tempDir("reload");
    Document doc = twoLayers();
    doc.save(dir / "look.json");
    EXPECT_FALSE(doc.changedOnDisk());
    Style changed = doc.style();
    changed.layers[0].name = "edited elsewhere";
    changed.layers.emplace_back();
    // A different size is seen even within the file system's time resolution.
    saveStyle(changed, dir / "look.json");
    ASSERT_TRUE(doc.changedOnDisk());
    doc.reload();
    EXPECT_EQ(doc.style(), changed);
    EXPECT_FALSE(doc.dirty());
    EXPECT_FALSE(doc.changedOnDisk());
    ASSERT_TRUE(doc.undo());  // the reload is undoable
    EXPECT_EQ(doc.style().layers.size(), 2u);
}

TEST(EditorDocument, FixedLightKeepsTheDirectionOnScreen) {
    Document doc = twoLayers();
    doc.edit("light", [](Style& s) {
        s.layers[0].light.direction = Vec3d{0.3, 0.8, 0.5};
        s.layers[0].light.space = LightSpace::World;
    });
    // A camera turned 40° about Y and tilted.
    Mat4d m = identityMatrix();
    const double a = 40.0 * 3.14159265358979 / 180.0;
    m[0][0] = std::cos(a);
    m[0][2] = -std::sin(a);
    m[2][0] = std::sin(a);
    m[2][2] = std::cos(a);
    FrameContext ctx;
    ctx.worldToCamera = m;
    ctx.objectToWorld = identityMatrix();
    const Vec3d before = resolveLightDirection(doc.style().layers[0].light, ctx);
    doc.toggleFixedLight(0, m, identityMatrix());
    EXPECT_EQ(doc.style().layers[0].light.space, LightSpace::View);
    const Vec3d afterView = resolveLightDirection(doc.style().layers[0].light, ctx);
    doc.toggleFixedLight(0, m, identityMatrix());
    EXPECT_EQ(doc.style().layers[0].light.space, LightSpace::World);
    const Vec3d afterWorld = resolveLightDirection(doc.style().layers[0].light, ctx);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(afterView[i], before[i], 1e-12);
        EXPECT_NEAR(afterWorld[i], before[i], 1e-12);
    }
    // Fixed to the camera, the light no longer follows the scene.
    EXPECT_NE(before, normalized(Vec3d{0.3, 0.8, 0.5}));
}

TEST(EditorDocument, BuiltinShapesLoadAndBadMeshesThrowWithoutChangingTheScene) {
    Document doc;
    doc.openMeshes({"builtin:sphere"});
    ASSERT_NE(doc.mesh(), nullptr);
    const std::size_t triangles = doc.mesh()->triangleCount();
    EXPECT_GT(triangles, 1000u);
    const fs::path dir = tempDir("mesh");
    std::ofstream(dir / "broken.obj") << "v 0 0 0\nf 1 2 3\n";
    EXPECT_THROW(doc.openMeshes({(dir / "broken.obj").string()}), Error);
    EXPECT_EQ(doc.mesh()->triangleCount(), triangles);
    EXPECT_EQ(doc.meshSources(), (std::vector<std::string>{"builtin:sphere"}));
}

TEST(EditorRecentFiles, MostRecentFirstWithoutDuplicatesAndKept) {
    const fs::path dir = tempDir("recent");
    {
        RecentFiles r(dir / "recent.txt", 3);
        r.add(dir / "a.json");
        r.add(dir / "b.json");
        r.add(dir / "a.json");
        r.add(dir / "c.json");
        r.add(dir / "d.json");
        ASSERT_EQ(r.items().size(), 3u);
        EXPECT_EQ(r.items()[0], (dir / "d.json").string());
        EXPECT_EQ(r.items()[2], (dir / "a.json").string());
    }
    RecentFiles again(dir / "recent.txt", 3);
    ASSERT_EQ(again.items().size(), 3u);
    EXPECT_EQ(again.items()[1], (dir / "c.json").string());
}

TEST(EditorShapeInfo, SphereCountsBoundsCurvatureAndTangents) {
    Document doc;
    doc.openMeshes({"builtin:sphere"});
    const ShapeInfo info = shapeInfo(*doc.mesh(), 16);
    EXPECT_EQ(info.triangles, doc.mesh()->triangleCount());
    EXPECT_EQ(info.vertices, doc.mesh()->vertexCount());
    for (std::size_t c = 0; c < 3; ++c) {
        EXPECT_NEAR(info.boundsMin[c], -1.0, 1e-3);
        EXPECT_NEAR(info.boundsMax[c], 1.0, 1e-3);
    }
    EXPECT_NEAR(info.radius, 1.0, 1e-3);
    // A sphere of any size has κ = 1 everywhere (SPEC §5's normalisation).
    EXPECT_NEAR(info.curvatureMin, 1.0, 0.05);
    EXPECT_NEAR(info.curvatureMax, 1.0, 0.05);
    ASSERT_EQ(info.histogram.size(), 16u);
    float total = 0;
    for (const float h : info.histogram) {
        total += h;
    }
    EXPECT_EQ(static_cast<std::size_t>(total), info.vertices);
    EXPECT_EQ(info.tangentSource, "UVs");
}

namespace {

FrameContext cameraTurnedBy(double degrees) {
    Mat4d m = identityMatrix();
    const double a = degrees * 3.14159265358979 / 180.0;
    m[0][0] = std::cos(a);
    m[0][2] = -std::sin(a);
    m[2][0] = std::sin(a);
    m[2][2] = std::cos(a);
    m[3][2] = -5.0;  // the scene 5 units in front of the camera
    FrameContext ctx;
    ctx.worldToCamera = m;
    ctx.objectToWorld = identityMatrix();
    return ctx;
}

}  // namespace

TEST(EditorSnap, SnapPutsADiffuseCentreOnTheNormalAndAutoSnapFollowsTheCamera) {
    Document doc = twoLayers();
    doc.edit("world light", [](Style& s) { s.layers[0].light.space = LightSpace::World; });
    const FrameContext ctx = cameraTurnedBy(20);
    const Vec3d P{0.2, 0.1, -4.1};
    const Vec3d N = normalized(Vec3d{0.3, 0.4, 1.0});
    snapLayer(doc, 0, ctx, P, N, {0, 0, 0}, false);
    EXPECT_FALSE(doc.style().layers[0].light.anchor.has_value());
    // α = 0: the centre direction is n, so the light is n on screen.
    const Vec3d l = resolveLightDirection(doc.style().layers[0].light, ctx);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(l[i], N[i], 1e-5);
    }
    ASSERT_TRUE(doc.undo());

    snapLayer(doc, 0, ctx, P, N, {0, 0, 0}, true);
    ASSERT_TRUE(doc.style().layers[0].light.anchor.has_value());
    // The camera turns: the solved light is the anchor's normal seen from the new camera.
    const FrameContext turned = cameraTurnedBy(65);
    const Style solved = withAnchorsSolved(doc.style(), turned);
    EXPECT_FALSE(solved.layers[0].light.anchor.has_value());
    const Vec3d l2 = resolveLightDirection(solved.layers[0].light, turned);
    const Vec3d n2 = objectNormalToView(*doc.style().layers[0].light.anchor->normal, turned);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(l2[i], n2[i], 1e-5);
    }
    // Auto snap off keeps the direction it has now.
    releaseAnchor(doc, 0, turned);
    EXPECT_FALSE(doc.style().layers[0].light.anchor.has_value());
    const Vec3d l3 = resolveLightDirection(doc.style().layers[0].light, turned);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(l3[i], l2[i], 1e-9);
    }
}
