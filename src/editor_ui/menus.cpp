// The menu bar, the keyboard shortcuts and the help window (panels.hpp).
#include <imgui.h>

#include <string>

#include "primshade/editor/commands.hpp"

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"

namespace primshade::editor_ui {

namespace {

// The editor's keys, each tried once per frame by the shortcut handler.
constexpr editor::Key kKeys[] = {
    editor::Key::A, editor::Key::B, editor::Key::C,  editor::Key::D,      editor::Key::E,     editor::Key::F,
    editor::Key::G, editor::Key::H, editor::Key::I,  editor::Key::J,      editor::Key::K,     editor::Key::L,
    editor::Key::M, editor::Key::N, editor::Key::O,  editor::Key::P,      editor::Key::Q,     editor::Key::R,
    editor::Key::S, editor::Key::T, editor::Key::U,  editor::Key::V,      editor::Key::W,     editor::Key::X,
    editor::Key::Y, editor::Key::Z, editor::Key::F1, editor::Key::Delete, editor::Key::Space,
};

// The host's code of `key` for ImGui::IsKeyPressed (EditorOptions::keyCode); without one,
// letters are their upper-case ASCII codes and Delete and Space come from ImGui's key map.
int keyCode(const EditorContext& ed, editor::Key key) {
    if (ed.options.keyCode) {
        return ed.options.keyCode(key);
    }
    if (key >= editor::Key::A && key <= editor::Key::Z) {
        return 'A' + (static_cast<int>(key) - static_cast<int>(editor::Key::A));
    }
    switch (key) {
        case editor::Key::Delete: return ImGui::GetKeyIndex(ImGuiKey_Delete);
        case editor::Key::Space: return ImGui::GetKeyIndex(ImGuiKey_Space);
        default: return -1;
    }
}

// The command's first shortcut as the menu shows it ("Ctrl+Z"), or "".
std::string menuShortcut(const editor::Command& c) {
    return c.shortcuts.empty() ? std::string() : editor::shortcutText(c.shortcuts.front());
}

}  // namespace

// A menu item drawn from the registry: its label, shortcut, check mark and poll.
void commandItem(EditorContext& ed, const char* id) {
    const editor::Command* c = ed.commands.find(id);
    if (c == nullptr) {
        return;
    }
    const std::string label = c->menuLabel ? c->menuLabel(ed.doc) : c->label;
    const std::string keys = menuShortcut(*c);
    if (ImGui::MenuItem(label.c_str(), keys.empty() ? nullptr : keys.c_str(), c->checked && c->checked(ed.doc),
                        editor::Commands::enabled(*c, ed.doc))) {
        runCommand(ed, *c);
    }
}

void runCommand(EditorContext& ed, const editor::Command& command) {
    try {
        editor::Commands::run(command, ed.doc);
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void handleShortcuts(EditorContext& ed) {
    const ImGuiIO& io = ImGui::GetIO();
    // Not while typing, nor while a dialog or a menu is open (Delete in the export dialog
    // deleted the selected layer).
    if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
        return;
    }
    for (const editor::Key key : kKeys) {
        const int code = keyCode(ed, key);
        if (code >= 0 && ImGui::IsKeyPressed(code)) {
            // poll blocks a disabled command's shortcut (Commands::run).
            if (const editor::Command* c = ed.commands.forShortcut({key, io.KeyCtrl, io.KeyShift})) {
                runCommand(ed, *c);
            }
            return;  // one shortcut a frame
        }
    }
}

void drawMenuBar(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    if (!ImGui::BeginMainMenuBar()) {
        return;
    }
    if (ImGui::BeginMenu("File")) {
        commandItem(ed, "file.new");
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("A style of one plain layer, untitled (Save asks for a file name).");
        }
        commandItem(ed, "file.open");
        if (ImGui::BeginMenu("Open recent", !ed.recent.items().empty())) {
            for (const std::string& r : ed.recent.items()) {
                if (ImGui::MenuItem(r.c_str())) {
                    dropFiles(ed, {r});
                }
            }
            ImGui::EndMenu();
        }
        commandItem(ed, "file.save");
        commandItem(ed, "file.save-as");
        ImGui::Separator();
        commandItem(ed, "file.open-mesh");
        commandItem(ed, "file.import-matcap");
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Fit a lit-sphere image (PNG, EXR) with shading layers and open them as a new style.");
        }
        commandItem(ed, "file.export");
        ImGui::Separator();
        commandItem(ed, "file.quit");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        commandItem(ed, "edit.undo");
        commandItem(ed, "edit.redo");
        ImGui::Separator();
        commandItem(ed, "edit.copy-ramp");
        commandItem(ed, "edit.paste-ramp");
        commandItem(ed, "edit.select-all");
        ImGui::Separator();
        commandItem(ed, "layer.casts-shadows");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Scene")) {
        const char* const labels[] = {"Default scene (knot, sphere, torus)", "Sphere", "Torus", "Torus knot"};
        const auto names = editor::builtinShapeNames();
        for (std::size_t i = 0; i < names.size(); ++i) {
            if (ImGui::MenuItem(labels[i])) {
                openMeshFiles(ed, {names[i]});
            }
        }
        ImGui::Separator();
        commandItem(ed, "scene.shape-info");
        commandItem(ed, "scene.z-up");
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Presets")) {
        for (const std::string& name : presetStyleNames()) {
            if (ImGui::MenuItem(name.c_str())) {
                openPreset(ed, name);  // an untitled document: Save never writes it over the open file
            }
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        commandItem(ed, "view.frame-all");
        commandItem(ed, "view.smooth");
        commandItem(ed, "view.normal_maps");
        if (ImGui::BeginMenu("Supersampling")) {
            for (const int s : {1, 4, 9, 16}) {
                const std::string label = std::to_string(s) + (s == 1 ? " sample" : " samples") + " per pixel";
                if (ImGui::MenuItem(label.c_str(), nullptr, doc.viewport().samples == s)) {
                    doc.changeViewport([s](editor::ViewportSettings& v) { v.samples = s; });
                }
            }
            ImGui::EndMenu();
        }
        drawViewToolsMenu(ed);
        ImGui::Separator();
        if (ImGui::MenuItem("Camera", nullptr, ed.windows.camera)) {
            ed.windows.camera = !ed.windows.camera;
        }
        if (ImGui::MenuItem("Copy render command")) {
            copyRenderCommand(ed);
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("The primshade render command line of this view, to the clipboard.");
        }
        ImGui::Separator();
        commandItem(ed, "help.shortcuts");
        ImGui::EndMenu();
    }
    ImGui::TextDisabled("|");
    ImGui::TextUnformatted(editor::windowTitle(doc).c_str());
    ImGui::EndMainMenuBar();
}

void drawHelp(EditorContext& ed) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 20, vp->WorkPos.y + 20), ImGuiCond_Always,
                            ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.9f);
    ImGui::Begin("keyboard shortcuts", &ed.windows.help, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
    // The mouse, then every command with a help line and its shortcuts (the registry).
    const char* const mouse[][2] = {
        {"drag in the view", "orbit"},
        {"right drag, Shift+drag", "pan"},
        {"mouse wheel", "zoom"},
        {"Ctrl+click a layer", "select several (edit all selected, paste)"},
        {"Ctrl+click, double-click a slider", "type an exact value"},
        {"double-click a layer", "rename"},
    };
    const auto row = [](const char* keys, const char* what) {
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(keys);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(what);
    };
    if (ImGui::BeginTable("keys", 2)) {
        for (const auto& r : mouse) {
            row(r[0], r[1]);
        }
        for (const editor::Command& c : ed.commands.all()) {
            if (c.help.empty() || c.shortcuts.empty()) {
                continue;
            }
            std::string keys;
            for (const editor::Shortcut& s : c.shortcuts) {
                keys += (keys.empty() ? "" : ", ") + editor::shortcutText(s);
            }
            row(keys.c_str(), c.help.c_str());
        }
        ImGui::EndTable();
    }
    ImGui::TextDisabled("Drop mesh or style files on the window to open them.");
    ImGui::End();
}

}  // namespace primshade::editor_ui
