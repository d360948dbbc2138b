// primshade::editor: the command registry, undo of the selection and interactions
// (slider transactions), through the registry and the document, without a window.
#include <gtest/gtest.h>

#include "primshade/core/error.hpp"
#include "primshade/editor/commands.hpp"
#include "primshade/editor/document.hpp"

using namespace primshade;
using namespace primshade::editor;

namespace {

// A document with three plain layers "a", "b", "c" (cut-off 30°, 40°, 50°).
Document threeLayers() {
    Document doc;
    Style s;
    for (const char* name : {"a", "b", "c"}) {
        Layer l;
        l.name = name;
        l.cutoff = 30.0 + 10.0 * static_cast<double>(s.layers.size());
        s.layers.push_back(l);
    }
    doc.replaceStyle(s, "test");
    return doc;
}

const std::string& nameOf(const Document& doc, int i) { return doc.style().layers[static_cast<std::size_t>(i)].name; }

}  // namespace

TEST(EditorCommands, UndoAfterAMoveKeepsTheMovedLayerSelected) {
    Document doc = threeLayers();
    const Commands commands = documentCommands();
    doc.select(0);
    doc.moveLayer(0, 2);
    ASSERT_EQ(nameOf(doc, doc.selected()), "a");
    ASSERT_TRUE(commands.runShortcut({Key::Z, true}, doc));  // Ctrl+Z
    EXPECT_EQ(nameOf(doc, 0), "a");
    EXPECT_EQ(doc.selected(), 0);
    EXPECT_EQ(doc.selection(), std::vector<int>{0});
    ASSERT_TRUE(commands.runShortcut({Key::Z, true, true}, doc));  // Ctrl+Shift+Z
    EXPECT_EQ(nameOf(doc, 2), "a");
    EXPECT_EQ(nameOf(doc, doc.selected()), "a");
}

TEST(EditorCommands, UndoRestoresTheSelectionAndSoloOfTheEdit) {
    Document doc = threeLayers();
    const Commands commands = documentCommands();
    doc.select(1);
    doc.setSolo(1);
    ASSERT_TRUE(commands.run("layer.delete", doc));
    EXPECT_EQ(doc.style().layers.size(), 2u);
    EXPECT_EQ(doc.solo(), -1);
    ASSERT_TRUE(commands.run("edit.undo", doc));
    EXPECT_EQ(doc.style().layers.size(), 3u);
    EXPECT_EQ(nameOf(doc, doc.selected()), "b");
    EXPECT_EQ(doc.solo(), 1);
}

TEST(EditorCommands, ADisabledCommandsShortcutDoesNothing) {
    Document doc = threeLayers();
    const Commands commands = documentCommands();
    ASSERT_FALSE(doc.hasCopiedRamp());
    const Command* paste = commands.forShortcut({Key::V, true});
    ASSERT_NE(paste, nullptr);
    EXPECT_EQ(paste->id, "edit.paste-ramp");
    EXPECT_FALSE(Commands::enabled(*paste, doc));
    const Style before = doc.style();
    const std::size_t entries = doc.history().size();
    EXPECT_FALSE(commands.runShortcut({Key::V, true}, doc));
    EXPECT_EQ(doc.style(), before);
    EXPECT_EQ(doc.history().size(), entries);
    // Copy enables it.
    EXPECT_TRUE(commands.runShortcut({Key::C, true}, doc));
    EXPECT_TRUE(Commands::enabled(*paste, doc));
    // Nothing to redo: Ctrl+Y is disabled.
    EXPECT_FALSE(commands.runShortcut({Key::Y, true}, doc));
}

TEST(EditorCommands, EachShortcutRunsOneCommandAndFrameAllResetsTheCamera) {
    const Commands commands = documentCommands();
    for (const Command& c : commands.all()) {
        for (const Shortcut& s : c.shortcuts) {
            EXPECT_EQ(commands.forShortcut(s), &c) << shortcutText(s);
        }
    }
    EXPECT_EQ(commands.forShortcut({Key::F}), commands.find("view.frame-all"));
    EXPECT_EQ(commands.forShortcut({Key::F, false, true}), commands.find("view.frame-all"));  // Shift+F
    EXPECT_EQ(commands.forShortcut({Key::F, true}), nullptr);
    Document doc;
    doc.changeViewport([&](auto& v) { v.camera.distanceRadii = 7.0; });
    doc.changeViewport([&](auto& v) { v.pan = {1, 2, 3}; });
    const auto view = doc.viewRevision();
    EXPECT_TRUE(commands.runShortcut({Key::F}, doc));
    EXPECT_FALSE(doc.viewport().camera.distanceRadii.has_value());
    EXPECT_EQ(doc.viewport().pan, (Vec3d{0, 0, 0}));
    EXPECT_GT(doc.viewRevision(), view);
    EXPECT_EQ(shortcutText({Key::Z, true, true}), "Ctrl+Shift+Z");
    EXPECT_EQ(shortcutText({Key::Delete}), "Delete");
}

TEST(EditorCommands, ARegistryRefusesTwoCommandsWithOneId) {
    Commands commands;
    commands.add({.id = "x", .label = "X", .run = [](Document&) {}});
    EXPECT_THROW(commands.add({.id = "x", .label = "X again", .run = [](Document&) {}}), Error);
    EXPECT_THROW(commands.add({.id = "y", .label = "nothing to run"}), Error);
}

TEST(EditorCommands, ASliderTransactionIsOneUndoStep) {
    Document doc = threeLayers();
    doc.select(0);
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("set cut-off");
    for (const double v : {31.0, 35.0, 42.0, 60.0}) {
        doc.setParam(ParamId::Cutoff, v, false, ModifyMode::Set);
        EXPECT_EQ(doc.style().layers[0].cutoff.constant(), v);  // previewed live
    }
    EXPECT_TRUE(doc.interacting());
    EXPECT_EQ(doc.history().size(), entries);
    doc.commit();
    EXPECT_FALSE(doc.interacting());
    EXPECT_EQ(doc.history().size(), entries + 1);
    EXPECT_EQ(doc.history().undoLabel(), "set cut-off");
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style().layers[0].cutoff.constant(), 30.0);
    // A transaction that changed nothing makes no entry.
    doc.beginInteraction("nothing");
    doc.commit();
    EXPECT_EQ(doc.history().size(), entries);
}

TEST(EditorCommands, CancelRestoresTheStateBeforeTheInteraction) {
    Document doc = threeLayers();
    doc.select(2);
    const Style before = doc.style();
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("drag");
    doc.preview([](Style& s) { s.layers[2].opacity = 0.25; });
    doc.setParam(ParamId::Cutoff, 80.0, false, ModifyMode::Set);
    ASSERT_NE(doc.style(), before);
    doc.cancel();
    EXPECT_EQ(doc.style(), before);
    EXPECT_EQ(doc.history().size(), entries);
    EXPECT_EQ(doc.selected(), 2);
    EXPECT_FALSE(doc.interacting());
}

// SPEC §3b: "Casts shadows" toggles the selected layer's light shadows (the defaults when
// switched on), is checked where they are, is one undo step, and needs a selection.
TEST(EditorCommands, CastsShadowsTogglesTheSelectedLayersShadows) {
    Document doc = threeLayers();
    const Commands commands = documentCommands();
    const Command* c = commands.find("layer.casts-shadows");
    ASSERT_NE(c, nullptr);
    doc.select(1);
    EXPECT_FALSE(c->checked(doc));
    ASSERT_TRUE(commands.run("layer.casts-shadows", doc));
    ASSERT_TRUE(doc.style().layers[1].light.shadows.has_value());
    EXPECT_EQ(*doc.style().layers[1].light.shadows, LightShadows{});
    EXPECT_FALSE(doc.style().layers[0].light.shadows.has_value());
    EXPECT_TRUE(c->checked(doc));
    ASSERT_TRUE(commands.run("edit.undo", doc));
    EXPECT_FALSE(doc.style().layers[1].light.shadows.has_value());
    ASSERT_TRUE(commands.run("edit.redo", doc));
    ASSERT_TRUE(commands.run("layer.casts-shadows", doc));  // off again
    EXPECT_FALSE(doc.style().layers[1].light.shadows.has_value());
    Document none;
    none.replaceStyle(Style{}, "no layers");
    EXPECT_FALSE(commands.run("layer.casts-shadows", none));  // no selection: disabled
}
