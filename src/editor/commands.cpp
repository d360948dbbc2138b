// The editor's command registry (include/primshade/editor/commands.hpp).
#include "primshade/editor/commands.hpp"

#include <algorithm>
#include <optional>

#include "primshade/core/error.hpp"
#include "primshade/editor/camera_control.hpp"
#include "primshade/editor/materials.hpp"

namespace primshade::editor {

std::string shortcutText(const Shortcut& s) {
    std::string key;
    if (s.key >= Key::A && s.key <= Key::Z) {
        key = std::string(1, static_cast<char>('A' + (static_cast<int>(s.key) - static_cast<int>(Key::A))));
    } else if (s.key == Key::F1) {
        key = "F1";
    } else if (s.key == Key::Delete) {
        key = "Delete";
    } else if (s.key == Key::Space) {
        key = "Space";
    }
    return std::string(s.ctrl ? "Ctrl+" : "") + (s.shift ? "Shift+" : "") + key;
}

void Commands::add(Command command) {
    if (!command.run || find(command.id) != nullptr) {
        throw Error("command \"" + command.id + "\": " + (command.run ? "registered twice" : "has nothing to run"));
    }
    commands_.push_back(std::move(command));
}

const Command* Commands::find(std::string_view id) const {
    const auto it = std::find_if(commands_.begin(), commands_.end(), [&](const Command& c) { return c.id == id; });
    return it == commands_.end() ? nullptr : &*it;
}

const Command* Commands::forShortcut(const Shortcut& pressed) const {
    const auto match = [&](const Shortcut& s) -> const Command* {
        for (const Command& c : commands_) {
            if (std::find(c.shortcuts.begin(), c.shortcuts.end(), s) != c.shortcuts.end()) {
                return &c;
            }
        }
        return nullptr;
    };
    if (const Command* c = match(pressed)) {
        return c;
    }
    // Shift held with a key that has no Shift+ shortcut of its own: the key's command.
    return pressed.shift ? match({pressed.key, pressed.ctrl, false}) : nullptr;
}

bool Commands::enabled(const Command& command, const Document& doc) { return !command.poll || command.poll(doc); }

bool Commands::run(const Command& command, Document& doc) {
    if (!enabled(command, doc)) {
        return false;
    }
    command.run(doc);
    return true;
}

bool Commands::run(std::string_view id, Document& doc) const {
    const Command* c = find(id);
    return c != nullptr && run(*c, doc);
}

bool Commands::runShortcut(const Shortcut& pressed, Document& doc) const {
    const Command* c = forShortcut(pressed);
    return c != nullptr && run(*c, doc);
}

namespace {

bool hasSelection(const Document& doc) {
    return doc.selected() >= 0 && doc.selected() < static_cast<int>(doc.layerStyle().layers.size());
}

// A view setting toggled by a command (the view draws again).
Command toggle(std::string id, std::string label, Key key, std::string help, bool ViewportSettings::*flag) {
    Command c;
    c.id = std::move(id);
    c.label = std::move(label);
    if (key != Key::None) {
        c.shortcuts = {{key}};
    }
    c.help = std::move(help);
    c.checked = [flag](const Document& doc) { return doc.viewport().*flag; };
    c.run = [flag](Document& doc) { doc.changeViewport([flag](ViewportSettings& v) { v.*flag = !(v.*flag); }); };
    return c;
}

}  // namespace

Commands documentCommands() {
    Commands r;
    r.add({.id = "edit.undo",
           .label = "Undo",
           .shortcuts = {{Key::Z, true}},
           .help = "undo",
           .poll = [](const Document& doc) { return doc.history().canUndo(); },
           .run = [](Document& doc) { doc.undo(); },
           .menuLabel = [](const Document& doc) { return "Undo " + doc.history().undoLabel(); }});
    r.add({.id = "edit.redo",
           .label = "Redo",
           .shortcuts = {{Key::Z, true, true}, {Key::Y, true}},
           .help = "redo",
           .poll = [](const Document& doc) { return doc.history().canRedo(); },
           .run = [](Document& doc) { doc.redo(); },
           .menuLabel = [](const Document& doc) { return "Redo " + doc.history().redoLabel(); }});
    r.add({.id = "layer.add", .label = "Add layer", .run = [](Document& doc) { doc.addLayer(); }});
    r.add({.id = "layer.duplicate",
           .label = "Duplicate layer",
           .shortcuts = {{Key::D, true}},
           .help = "duplicate the layer",
           .poll = hasSelection,
           .run = [](Document& doc) { doc.duplicateLayer(doc.selected()); }});
    r.add({.id = "layer.delete",
           .label = "Delete layer",
           .shortcuts = {{Key::Delete}},
           .help = "delete the layer",
           .poll = hasSelection,
           .run = [](Document& doc) { doc.deleteLayer(doc.selected()); }});
    // SPEC §3b: the selected layer's light casts shadows (softness 0, strength 1 when
    // switched on; off drops the light's "shadows").
    r.add({.id = "layer.casts-shadows",
           .label = "Casts shadows",
           .help = "",
           .poll = hasSelection,
           .run =
               [](Document& doc) {
                   const auto i = static_cast<std::size_t>(doc.selected());
                   doc.edit("casts shadows", [i](Style& s) {
                       std::optional<LightShadows>& shadows = s.layers[i].light.shadows;
                       shadows = shadows ? std::nullopt : std::optional<LightShadows>(LightShadows{});
                   });
               },
           .checked =
               [](const Document& doc) {
                   return doc.selected() >= 0 &&
                          doc.style().layers[static_cast<std::size_t>(doc.selected())].light.shadows.has_value();
               }});
    r.add({.id = "edit.copy-ramp",
           .label = "Copy colour profile",
           .shortcuts = {{Key::C, true}},
           .help = "copy the colour profile",
           .poll = hasSelection,
           .run = [](Document& doc) { doc.copyRamp(); }});
    r.add({.id = "edit.paste-ramp",
           .label = "Paste colour profile",
           .shortcuts = {{Key::V, true}},
           .help = "paste the colour profile",
           .poll = [](const Document& doc) { return doc.hasCopiedRamp(); },
           .run = [](Document& doc) { doc.pasteRamp(); }});
    r.add({.id = "edit.select-all", .label = "Select all layers", .run = [](Document& doc) { doc.selectAll(); }});
    r.add({.id = "view.frame-all",
           .label = "Frame all",
           .shortcuts = {{Key::F}},
           .help = "frame all (or double-click the view)",
           .run = frameAll});
    r.add(toggle("view.smooth", "Smoothing", Key::None, "", &ViewportSettings::smooth));
    r.add(toggle("view.normal_maps", "Normal maps", Key::None, "the materials' normal maps perturb the normals",
                 &ViewportSettings::normalMaps));
    r.add(toggle("scene.z-up", "Z is up", Key::None, "", &ViewportSettings::upZ));
    r.add(toggle("view.wireframe", "Wireframe", Key::W, "wireframe", &ViewportSettings::wireframe));
    r.add(toggle("view.gizmos", "Light gizmos", Key::G, "light gizmos", &ViewportSettings::lightGizmos));
    r.add(
        toggle("view.badf", "Sphere grid (show badf)", Key::B, "sphere grid (show badf)", &ViewportSettings::showBadf));
    r.add({.id = "view.sci",
           .label = "Next sci mode",
           .shortcuts = {{Key::I}},
           .help = "inspect (sci mode): n, κ, u, I, off",
           .run = [](Document& doc) {
               doc.changeViewport([](ViewportSettings& v) {
                   v.inspect = static_cast<InspectChannel>((static_cast<int>(v.inspect) + 1) % 6);
               });
           }});
    r.add({.id = "timeline.play",
           .label = "Play / pause",
           .shortcuts = {{Key::Space}},
           .help = "play, pause the timeline",
           .run = [](Document& doc) { doc.changeTimeline([](Timeline& t) { t.toggle(); }); }});
    addMaterialCommands(r);
    return r;
}

}  // namespace primshade::editor
