// The menu bar, the keyboard shortcuts and the help window (panels.hpp).
#include <imgui.h>

#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"

namespace primshade::editor_ui {

void handleShortcuts(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    ImGuiIO& io = ImGui::GetIO();
    // Not while typing, nor while a dialog or a menu is open (Delete in the export dialog
    // deleted the selected layer).
    if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
        return;
    }
    const bool ctrl = io.KeyCtrl;
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z))) {
        if (io.KeyShift) {
            doc.redo();
        } else {
            doc.undo();
        }
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y))) {
        doc.redo();
    } else if (ctrl && ImGui::IsKeyPressed('S')) {
        if (io.KeyShift || doc.stylePath().empty()) {
            saveAs(ed);
        } else {
            save(ed);
        }
    } else if (ctrl && ImGui::IsKeyPressed('N')) {
        newStyle(ed);
    } else if (ctrl && ImGui::IsKeyPressed('O')) {
        ed.dialogs.show(Dialogs::Kind::OpenStyle);
    } else if (ctrl && ImGui::IsKeyPressed('E')) {
        exportImage(ed);
    } else if (ctrl && ImGui::IsKeyPressed('D')) {
        try {
            doc.duplicateLayer(doc.selected());
        } catch (const Error& e) {
            ed.status.error(e.what());
        }
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_C))) {
        doc.copyRamp();
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_V))) {
        doc.pasteRamp();
    } else if (ctrl && ImGui::IsKeyPressed('Q')) {
        requestQuit(ed);
    } else if (!ctrl && ImGui::IsKeyPressed('F')) {
        doc.view.camera.distanceRadii.reset();
        doc.view.pan = {0, 0, 0};
        doc.touchView();
    } else if (!ctrl && (ImGui::IsKeyPressed('H') || ImGui::IsKeyPressed(290 /* GLFW_KEY_F1 */))) {
        ed.windows.help = !ed.windows.help;
    } else if (!ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete))) {
        doc.deleteLayer(doc.selected());
    } else if (!ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space))) {
        doc.timeline.toggle();
    } else if (!ctrl) {
        handleToolShortcuts(ed);
    }
}

void drawMenuBar(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    if (!ImGui::BeginMainMenuBar()) {
        return;
    }
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("New", "Ctrl+N")) {
            newStyle(ed);
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("A style of one plain layer, untitled (Save asks for a file name).");
        }
        if (ImGui::MenuItem("Open style...", "Ctrl+O")) {
            ed.dialogs.show(Dialogs::Kind::OpenStyle);
        }
        if (ImGui::BeginMenu("Open recent", !ed.recent.items().empty())) {
            for (const std::string& r : ed.recent.items()) {
                if (ImGui::MenuItem(r.c_str())) {
                    dropFiles(ed, {r});
                }
            }
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Save", "Ctrl+S")) {
            if (doc.stylePath().empty()) {
                saveAs(ed);
            } else {
                save(ed);
            }
        }
        if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) {
            saveAs(ed);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Open mesh...")) {
            ed.dialogs.show(Dialogs::Kind::OpenMesh);
        }
        if (ImGui::MenuItem("Export PNG...", "Ctrl+E")) {
            exportImage(ed);
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
            requestQuit(ed);
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::string undoLabel = "Undo " + doc.history().undoLabel();
        const std::string redoLabel = "Redo " + doc.history().redoLabel();
        if (ImGui::MenuItem(undoLabel.c_str(), "Ctrl+Z", false, doc.history().canUndo())) {
            doc.undo();
        }
        if (ImGui::MenuItem(redoLabel.c_str(), "Ctrl+Shift+Z", false, doc.history().canRedo())) {
            doc.redo();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy colour profile", "Ctrl+C", false, doc.selected() >= 0)) {
            doc.copyRamp();
        }
        if (ImGui::MenuItem("Paste colour profile", "Ctrl+V", false, doc.hasCopiedRamp())) {
            doc.pasteRamp();
        }
        if (ImGui::MenuItem("Select all layers")) {
            doc.selectAll();
        }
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
        if (ImGui::MenuItem("Shape info", nullptr, ed.windows.shapeInfo)) {
            ed.windows.shapeInfo = !ed.windows.shapeInfo;
        }
        if (ImGui::MenuItem("Z is up", nullptr, doc.view.upZ)) {
            doc.view.upZ = !doc.view.upZ;
            doc.touchView();
        }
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
        if (ImGui::MenuItem("Frame all", "F")) {
            doc.view.camera.distanceRadii.reset();
            doc.view.pan = {0, 0, 0};
            doc.touchView();
        }
        if (ImGui::MenuItem("Smoothing", nullptr, doc.view.smooth)) {
            doc.view.smooth = !doc.view.smooth;
            doc.touchView();
        }
        if (ImGui::BeginMenu("Supersampling")) {
            for (const int s : {1, 4, 9, 16}) {
                const std::string label = std::to_string(s) + (s == 1 ? " sample" : " samples") + " per pixel";
                if (ImGui::MenuItem(label.c_str(), nullptr, doc.view.samples == s)) {
                    doc.view.samples = s;
                    doc.touchView();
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
        if (ImGui::MenuItem("Keyboard shortcuts", "H")) {
            ed.windows.help = !ed.windows.help;
        }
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
    const char* const rows[][2] = {
        {"drag in the view", "orbit"},
        {"right drag, Shift+drag", "pan"},
        {"mouse wheel", "zoom"},
        {"F, double-click", "frame all"},
        {"Ctrl+Z", "undo"},
        {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
        {"Ctrl+N", "new style (untitled)"},
        {"Ctrl+O", "open a style"},
        {"Ctrl+S, Ctrl+Shift+S", "save, save as"},
        {"Ctrl+E", "export PNG"},
        {"Ctrl+D", "duplicate the layer"},
        {"Delete", "delete the layer"},
        {"Ctrl+C, Ctrl+V", "copy, paste the colour profile"},
        {"Ctrl+click a layer", "select several (edit all selected, paste)"},
        {"Ctrl+click, double-click a slider", "type an exact value"},
        {"double-click a layer", "rename"},
        {"W, G", "wireframe, light gizmos"},
        {"B", "sphere grid (show badf)"},
        {"I", "inspect (sci mode): n, κ, u, I, off"},
        {"Space", "play, pause the timeline"},
        {"H, F1", "this help"},
        {"Ctrl+Q", "quit"},
    };
    if (ImGui::BeginTable("keys", 2)) {
        for (const auto& r : rows) {
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r[0]);
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(r[1]);
        }
        ImGui::EndTable();
    }
    ImGui::TextDisabled("Drop mesh or style files on the window to open them.");
    ImGui::End();
}

}  // namespace primshade::editor_ui
