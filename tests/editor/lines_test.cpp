// The editor's line-set commands (editor/lines.hpp) without a window: add, kinds, remove,
// each one undo step, and the last kind of a set kept.
#include <gtest/gtest.h>

#include "primshade/editor/document.hpp"
#include "primshade/editor/lines.hpp"

namespace primshade::editor {
namespace {

TEST(EditorLines, AddKindsRemoveAreUndoSteps) {
    Document doc;
    EXPECT_EQ(addLineSet(doc), 0u);
    ASSERT_EQ(doc.style().lines.size(), 1u);
    EXPECT_EQ(doc.style().lines[0].name, "lines 1");
    EXPECT_EQ(doc.style().lines[0].kinds,
              (std::vector<LineKind>{LineKind::Silhouette, LineKind::Crease, LineKind::Border}));
    EXPECT_TRUE(setLineKind(doc, 0, LineKind::Crease, false));
    EXPECT_TRUE(setLineKind(doc, 0, LineKind::Material, true));
    EXPECT_EQ(doc.style().lines[0].kinds,
              (std::vector<LineKind>{LineKind::Silhouette, LineKind::Border, LineKind::Material}));
    ASSERT_TRUE(doc.undo());
    EXPECT_FALSE(doc.style().lines[0].has(LineKind::Material));
    ASSERT_TRUE(doc.undo());
    EXPECT_TRUE(doc.style().lines[0].has(LineKind::Crease));
    EXPECT_EQ(addLineSet(doc), 1u);
    EXPECT_TRUE(removeLineSet(doc, 0));
    ASSERT_EQ(doc.style().lines.size(), 1u);
    EXPECT_EQ(doc.style().lines[0].name, "lines 2");
    EXPECT_FALSE(removeLineSet(doc, 5));
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style().lines.size(), 2u);
}

TEST(EditorLines, TheLastKindStays) {
    Document doc;
    addLineSet(doc);
    EXPECT_TRUE(setLineKind(doc, 0, LineKind::Crease, false));
    EXPECT_TRUE(setLineKind(doc, 0, LineKind::Border, false));
    EXPECT_FALSE(setLineKind(doc, 0, LineKind::Silhouette, false));
    EXPECT_EQ(doc.style().lines[0].kinds, std::vector<LineKind>{LineKind::Silhouette});
    EXPECT_FALSE(setLineKind(doc, 3, LineKind::Crease, true));
}

}  // namespace
}  // namespace primshade::editor
