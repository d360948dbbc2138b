// Snapshot undo of the document: each entry keeps the style, the layer selection and solo
// as they were before an edit, so that undo and the selection cannot disagree.
#pragma once

#include <deque>
#include <string>
#include <vector>

#include "primshade/core/style.hpp"

namespace primshade::editor {

// What one undo step restores.
struct Snapshot {
    Style style;
    int selected = -1;              // the active layer (-1: none)
    std::vector<bool> selectedSet;  // the selected layers, one flag per layer
    int solo = -1;                  // the soloed layer (-1: off)
    int material = -1;              // the material style the layers are of (Document::editedMaterial)
};

class UndoStack {
public:
    // Records `before` as the state to return to (one undo step named `label`); the redo
    // stack is cleared. A drag is one step: Document's interactions record once, at commit.
    void record(const Snapshot& before, const std::string& label);

    bool canUndo() const { return !undo_.empty(); }
    bool canRedo() const { return !redo_.empty(); }
    // The state to return to (current goes on the other stack). Precondition: canUndo/canRedo.
    Snapshot undo(const Snapshot& current);
    Snapshot redo(const Snapshot& current);
    const std::string& undoLabel() const;
    const std::string& redoLabel() const;
    std::size_t size() const { return undo_.size(); }

    static constexpr std::size_t kLimit = 500;

private:
    struct Entry {
        Snapshot state;
        std::string label;
    };
    std::deque<Entry> undo_;  // oldest first: the oldest is dropped past kLimit
    std::vector<Entry> redo_;
};

}  // namespace primshade::editor
