// primshade::editor: drags as document interactions (the only way several changes become
// one undo step) and the view and timeline setters (the view key moves with every change),
// through the registry and the document, without a window.
#include <gtest/gtest.h>

#include "primshade/editor/camera_control.hpp"
#include "primshade/editor/commands.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/keys.hpp"

using namespace primshade;
using namespace primshade::editor;

namespace {

// Two plain layers "a" (cut-off 30°) and "b" (cut-off 40°), "b" selected.
Document twoLayers() {
    Document doc;
    Style s;
    for (const char* name : {"a", "b"}) {
        Layer l;
        l.name = name;
        l.cutoff = 30.0 + 10.0 * static_cast<double>(s.layers.size());
        s.layers.push_back(l);
    }
    doc.replaceStyle(s, "test");
    doc.select(1);
    return doc;
}

double cutoff(const Document& doc, int i) { return doc.style().layers[static_cast<std::size_t>(i)].cutoff.constant(); }

}  // namespace

TEST(EditorInteraction, ADragIsOneUndoStepAndCtrlZUndoesItWhole) {
    Document doc = twoLayers();
    const Commands commands = documentCommands();
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("set cut-off");  // the slider was grabbed
    for (int i = 1; i <= 20; ++i) {
        doc.setParam(ParamId::Cutoff, 40.0 + i, false, ModifyMode::Set);
    }
    doc.commit();  // and let go
    EXPECT_EQ(doc.history().size(), entries + 1);
    EXPECT_DOUBLE_EQ(cutoff(doc, 1), 60.0);
    ASSERT_TRUE(commands.runShortcut({Key::Z, true}, doc));  // Ctrl+Z: the whole drag
    EXPECT_DOUBLE_EQ(cutoff(doc, 1), 40.0);
    EXPECT_EQ(doc.selected(), 1);
    ASSERT_TRUE(commands.runShortcut({Key::Z, true, true}, doc));  // Ctrl+Shift+Z
    EXPECT_DOUBLE_EQ(cutoff(doc, 1), 60.0);
}

TEST(EditorInteraction, CtrlZDuringADragCommitsItFirst) {
    Document doc = twoLayers();
    const Commands commands = documentCommands();
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("set cut-off");
    doc.setParam(ParamId::Cutoff, 55.0, false, ModifyMode::Set);
    ASSERT_TRUE(commands.runShortcut({Key::Z, true}, doc));
    EXPECT_FALSE(doc.interacting());
    EXPECT_DOUBLE_EQ(cutoff(doc, 1), 40.0);
    EXPECT_EQ(doc.history().size(), entries);
    ASSERT_TRUE(doc.history().canRedo());
    EXPECT_EQ(doc.history().redoLabel(), "set cut-off");
}

TEST(EditorInteraction, ADragBackToWhereItBeganRecordsNothing) {
    Document doc = twoLayers();
    const std::size_t entries = doc.history().size();
    const std::uint64_t revision = doc.revision();
    doc.beginInteraction("set cut-off");
    doc.setParam(ParamId::Cutoff, 70.0, false, ModifyMode::Set);
    doc.setParam(ParamId::Cutoff, 40.0, false, ModifyMode::Set);
    doc.commit();
    EXPECT_EQ(doc.history().size(), entries);
    EXPECT_GT(doc.revision(), revision);  // the previews were drawn
    // A click without a drag: nothing at all.
    doc.beginInteraction("set cut-off");
    doc.commit();
    EXPECT_EQ(doc.history().size(), entries);
}

TEST(EditorInteraction, CancelRestoresTheStyleSelectionAndSoloAndRecordsNothing) {
    Document doc = twoLayers();
    const Style before = doc.style();
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("light direction (gizmo)");
    doc.select(0);
    doc.setSolo(0);
    doc.preview([](Style& s) { s.layers[0].light.color = Color{1, 0, 0}; });
    doc.setParam(ParamId::Cutoff, 90.0, false, ModifyMode::Set);
    ASSERT_NE(doc.style(), before);
    doc.cancel();  // Escape
    EXPECT_EQ(doc.style(), before);
    EXPECT_EQ(doc.selected(), 1);
    EXPECT_EQ(doc.solo(), -1);
    EXPECT_EQ(doc.history().size(), entries);
    EXPECT_FALSE(doc.history().canRedo());
    doc.commit();  // the item's deactivation after a cancel: nothing
    EXPECT_EQ(doc.history().size(), entries);
}

TEST(EditorInteraction, EditsOutsideAnInteractionAreOneStepEach) {
    Document doc = twoLayers();
    const std::size_t entries = doc.history().size();
    doc.setParam(ParamId::Cutoff, 41.0, false, ModifyMode::Set);
    doc.setParam(ParamId::Cutoff, 42.0, false, ModifyMode::Set);
    doc.renameLayer(1, "rim");
    EXPECT_EQ(doc.history().size(), entries + 3);
    // A key's drag in the curve editor and a typed name, each one step.
    addKey(doc, 1, ParamId::Falloff, 0.0);
    setKeyValue(doc, 1, ParamId::Falloff, 2.0, 0.5, 0.01);
    const std::size_t keyed = doc.history().size();
    doc.beginInteraction("move key of fall-off");
    for (const double x : {1.0, 1.2, 1.4}) {
        moveKey(doc, 1, ParamId::Falloff, 1, x, 0.25);
    }
    doc.commit();
    EXPECT_EQ(doc.history().size(), keyed + 1);
    doc.beginInteraction("style name");
    for (const char* typed : {"w", "wa", "war", "warm"}) {
        doc.setStyleName(typed);
    }
    doc.commit();
    EXPECT_EQ(doc.history().size(), keyed + 2);
    EXPECT_EQ(doc.style().name, "warm");
}

TEST(EditorInteraction, OpeningANewStyleCommitsAnOpenDrag) {
    Document doc = twoLayers();
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("set cut-off");
    doc.setParam(ParamId::Cutoff, 66.0, false, ModifyMode::Set);
    doc.newStyle();
    EXPECT_FALSE(doc.interacting());
    EXPECT_EQ(doc.history().size(), entries + 2);  // the drag, then the new style
    ASSERT_TRUE(doc.undo());
    EXPECT_DOUBLE_EQ(cutoff(doc, 1), 66.0);
}

TEST(EditorViewSetters, EveryChangeOfTheViewMovesTheViewKeyAndNoChangeDoesNot) {
    Document doc;
    const Commands commands = documentCommands();
    std::uint64_t key = doc.viewRevision();
    const auto moved = [&] {
        const bool m = doc.viewRevision() != key;
        key = doc.viewRevision();
        return m;
    };
    doc.changeViewport([](ViewportSettings& v) { v.samples = 4; });
    EXPECT_TRUE(moved());
    doc.changeViewport([](ViewportSettings& v) { v.samples = 4; });  // the same: no redraw
    EXPECT_FALSE(moved());
    ViewportSettings v = doc.viewport();
    v.inspect = InspectChannel::Curvature;
    doc.setViewport(v);
    EXPECT_TRUE(moved());
    doc.setViewport(v);
    EXPECT_FALSE(moved());
    orbit(doc, 10, 0);  // camera_control.hpp
    EXPECT_TRUE(moved());
    zoom(doc, 1, 3.0);
    EXPECT_TRUE(moved());
    pan(doc, Camera{}, 4, 0, 100);
    EXPECT_TRUE(moved());
    for (const char* id : {"view.smooth", "scene.z-up", "view.wireframe", "view.gizmos", "view.badf", "view.sci"}) {
        ASSERT_TRUE(commands.run(id, doc)) << id;
        EXPECT_TRUE(moved()) << id;
    }
    EXPECT_FALSE(doc.viewport().smooth);
    EXPECT_TRUE(doc.viewport().upZ);
    EXPECT_TRUE(doc.viewport().wireframe);
    EXPECT_FALSE(doc.viewport().lightGizmos);
    EXPECT_TRUE(doc.viewport().showBadf);
    EXPECT_EQ(doc.viewport().inspect, InspectChannel::Angle);  // the next after Curvature
    doc.select(0);
    EXPECT_TRUE(moved());
}

TEST(EditorViewSetters, ANewTimeMovesTheViewKeyOnlyForAStyleThatChangesWithTime) {
    Document doc = twoLayers();
    const Commands commands = documentCommands();
    std::uint64_t key = doc.viewRevision();
    doc.changeTimeline([](Timeline& t) { t.setTime(1.0); });
    EXPECT_EQ(doc.viewRevision(), key);  // a static style: playback draws nothing
    EXPECT_DOUBLE_EQ(doc.timeline().time(), 1.0);
    ASSERT_TRUE(commands.run("timeline.play", doc));
    EXPECT_TRUE(doc.timeline().playing());
    addKey(doc, 1, ParamId::Cutoff, 0.0);
    setKeyValue(doc, 1, ParamId::Cutoff, 2.0, 80.0, 0.01);  // the cut-off now changes with time
    ASSERT_TRUE(dependsOnTime(doc.style()));
    key = doc.viewRevision();
    doc.changeTimeline([](Timeline& t) { t.advance(0.5); });
    EXPECT_GT(doc.viewRevision(), key);
    key = doc.viewRevision();
    doc.changeTimeline([](Timeline& t) { t.setRange(0, 200); });  // the time stays
    EXPECT_EQ(doc.viewRevision(), key);
}
