// The undo stack of the editor's document (include/primshade/editor/undo.hpp).
#include "primshade/editor/undo.hpp"

#include "primshade/core/assert.hpp"

namespace primshade::editor {

void UndoStack::record(const Snapshot& before, const std::string& label) {
    redo_.clear();
    undo_.push_back({before, label});
    if (undo_.size() > kLimit) {
        undo_.pop_front();
    }
}

Snapshot UndoStack::undo(const Snapshot& current) {
    PRIMSHADE_EXPECTS(canUndo(), "UndoStack::undo: nothing to undo");
    Entry e = std::move(undo_.back());
    undo_.pop_back();
    redo_.push_back({current, e.label});
    return std::move(e.state);
}

Snapshot UndoStack::redo(const Snapshot& current) {
    PRIMSHADE_EXPECTS(canRedo(), "UndoStack::redo: nothing to redo");
    Entry e = std::move(redo_.back());
    redo_.pop_back();
    undo_.push_back({current, e.label});
    return std::move(e.state);
}

const std::string& UndoStack::undoLabel() const {
    static const std::string none;
    return undo_.empty() ? none : undo_.back().label;
}

const std::string& UndoStack::redoLabel() const {
    static const std::string none;
    return redo_.empty() ? none : redo_.back().label;
}

}  // namespace primshade::editor
