// primshade::editor: the editor's operations as commands (Blender's operators), without
// any window code. A Command is registered once; the menu draws it (label, shortcut,
// greyed out when poll says no, a check mark for a toggle), the shortcut handler runs it
// and the help window lists it. poll blocks the shortcut too. run throws Error for what
// it cannot do (the UI shows the message); it never leaves the document half-changed.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/editor/document.hpp"

namespace primshade::editor {

// The keys of the editor's shortcuts. The host maps them to its own key codes
// (editor_ui::EditorOptions::keyCode), so that no window system's numbers live here.
enum class Key {
    None,
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
    I,
    J,
    K,
    L,
    M,
    N,
    O,
    P,
    Q,
    R,
    S,
    T,
    U,
    V,
    W,
    X,
    Y,
    Z,  // NOLINT(readability-identifier-naming)
    F1,
    Delete,
    Space,
};

struct Shortcut {
    Key key = Key::None;
    bool ctrl = false;
    bool shift = false;
    bool operator==(const Shortcut&) const = default;
};

// "Ctrl+Shift+Z", "F1", "Delete".
std::string shortcutText(const Shortcut& shortcut);

struct Command {
    std::string id;                             // "edit.undo"
    std::string label;                          // the menu's label ("Undo")
    std::vector<Shortcut> shortcuts;            // the first one is shown in the menu
    std::string help;                           // the help window's line ("undo"); empty: not listed
    std::function<bool(const Document&)> poll;  // empty: always available
    std::function<void(Document&)> run;
    std::function<bool(const Document&)> checked;  // a toggle's state; empty: not a toggle
    // The menu's label from the document ("Undo move layer"); empty: `label`.
    std::function<std::string(const Document&)> menuLabel;
};

class Commands {
public:
    // Registers `command`; throws Error for an id already registered or without run.
    void add(Command command);
    const std::vector<Command>& all() const { return commands_; }
    const Command* find(std::string_view id) const;
    // The command a key press runs (modifiers as pressed; a Shift that no shortcut of the
    // key asks for is ignored), or nullptr.
    const Command* forShortcut(const Shortcut& pressed) const;

    static bool enabled(const Command& command, const Document& doc);
    // Runs the command when poll allows it: false when it is disabled (nothing happens).
    // Errors of the command propagate (Error).
    static bool run(const Command& command, Document& doc);
    bool run(std::string_view id, Document& doc) const;
    bool runShortcut(const Shortcut& pressed, Document& doc) const;

private:
    std::vector<Command> commands_;
};

// The commands that need only the document: undo and redo; add, duplicate and delete
// the selected layer; copy and paste the colour profile; select all; frame all; the view
// toggles (smoothing, Z up, wireframe, light gizmos, BADF, sci mode); play and pause.
Commands documentCommands();

}  // namespace primshade::editor
