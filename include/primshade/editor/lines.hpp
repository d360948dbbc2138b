// The editor's line-set commands (SPEC §6b; the Lines tab, src/editor_ui/lines_tab.cpp):
// each is one undo step of the document. Lines belong to the top-level style (SPEC §6b), so
// they edit it with Document::editWhole whichever material's style the panels edit.
#pragma once

#include <cstddef>

#include "primshade/core/style.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

// Appends a line set (silhouettes, creases and borders, 2 px, black; named "lines N") and
// returns its index.
std::size_t addLineSet(Document& doc);

// Removes line set `index`; false (nothing done) outside the list.
bool removeLineSet(Document& doc, std::size_t index);

// Turns `kind` on or off in line set `index`, keeping the kinds in their enumeration's
// order. The last kind of a set cannot be turned off (the file needs one): false then,
// and outside the list.
bool setLineKind(Document& doc, std::size_t index, LineKind kind, bool on);

}  // namespace primshade::editor
