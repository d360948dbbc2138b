// File > Import MatCap (panels.hpp): the dialog that picks a MatCap (a PNG or EXR lit
// sphere) and the fit's settings, then the progress bar while editor::MatcapImport fits it
// on its own thread. The window keeps drawing (the view, the bar); Cancel or Escape stops
// the fit and nothing changes; when it ends the fitted style opens as a new untitled
// document and the status bar gives its reproduction error.
#include <imgui.h>
#include <cmath>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/editor/folder.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDialogTitle = "Import MatCap";
constexpr const char* kProgressTitle = "Fitting MatCap";

void closeDialog(Dialogs& st) {
    st.shown = Dialogs::Kind::None;
    ImGui::CloseCurrentPopup();
}

// Opens the popup of the dialog shown once, centred like the other dialogs.
bool beginPopup(Dialogs& st, const char* title) {
    if (!st.opened) {
        ImGui::OpenPopup(title);
        st.opened = true;
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x / 2, vp->WorkPos.y + vp->WorkSize.y / 3),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        st.shown = Dialogs::Kind::None;
        return false;
    }
    return true;
}

// Starts the fit of the file the field names (relative to the folder shown): an error
// (not a MatCap, unreadable) stays in the dialog's status line.
void startFit(EditorContext& ed) {
    MatcapImportUi& ui = ed.matcap;
    Dialogs& st = ed.dialogs;
    const std::string typed = ui.path.data();
    try {
        if (typed.empty()) {
            throw Error("import MatCap: type or pick a PNG or EXR file");
        }
        const fs::path path = st.browser.resolve(typed);
        st.lastFolder = path.parent_path();
        ui.job.start(path, {ui.layers, ui.size});
        std::string warnings;
        for (const std::string& w : ui.job.warnings()) {
            warnings += (warnings.empty() ? "warning: " : "; ") + w;
        }
        if (!warnings.empty()) {
            ed.status.info(warnings);
        }
        closeDialog(st);
        st.show(Dialogs::Kind::FitProgress);
        ed.status.wantFrames();
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void drawPickDialog(EditorContext& ed) {
    MatcapImportUi& ui = ed.matcap;
    Dialogs& st = ed.dialogs;
    if (!st.opened) {
        st.browser = editor::FileBrowser(editor::dialogFolder(ed.doc.stylePath(), st.lastFolder), {".png", ".exr"});
    }
    if (!beginPopup(st, kDialogTitle)) {
        return;
    }
    if (ImGui::IsWindowAppearing()) {
        ImGui::SetKeyboardFocusHere();  // type a name, Enter
    }
    ImGui::SetNextItemWidth(520);
    ImGui::InputText("MatCap", ui.path.data(), ui.path.size());
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("A lit sphere: a square PNG (display values) or EXR (linear) with the sphere inscribed.");
    }
    const bool picked = drawFileList(st.browser, ui.path, 160.0f);
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("layers at most", &ui.layers);
    ui.layers = std::clamp(ui.layers, 1, 8);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120);
    ImGui::InputInt("working size", &ui.size, 32, 128);
    ui.size = std::clamp(ui.size, 32, 1024);
    ImGui::TextDisabled("The fit runs in the background (about 5 s at 256); the result opens as a new untitled style.");
    const bool enter = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter));
    if (ImGui::Button("Fit") || enter || picked) {
        startFit(ed);
    }
    ImGui::SameLine();
    if (st.shown == Dialogs::Kind::ImportMatcap &&
        (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape)))) {
        closeDialog(st);
    }
    ImGui::EndPopup();
}

// The fit ended (finished, cancelled, failed): the result opens, the status bar says so.
void finishFit(EditorContext& ed) {
    try {
        const std::string message = ed.matcap.job.apply(ed.doc);
        if (message.find("cannot express") != std::string::npos) {
            ed.status.error(message);  // the closest style found, and the error that says why
        } else {
            ed.status.info(message);
        }
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void drawProgress(EditorContext& ed) {
    editor::MatcapImport& job = ed.matcap.job;
    Dialogs& st = ed.dialogs;
    if (!beginPopup(st, kProgressTitle)) {
        job.cancel();  // the popup went away (it should not): the fit goes with it
        return;
    }
    if (!job.running()) {
        closeDialog(st);
        ImGui::EndPopup();
        finishFit(ed);
        return;
    }
    ImGui::Text("%s: finding shading primitives that reproduce it", job.path().filename().string().c_str());
    char overlay[96];
    const double f = job.progress();
    std::snprintf(overlay, sizeof overlay, "%d%%  %s", static_cast<int>(std::lround(f * 100.0)), job.stage().c_str());
    ImGui::ProgressBar(static_cast<float>(f), ImVec2(460, 0), overlay);
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        job.cancel();  // it stops within milliseconds; the next frames apply "cancelled"
    }
    ImGui::SameLine();
    ImGui::TextDisabled("Escape cancels; nothing changes until it is done");
    ImGui::EndPopup();
}

}  // namespace

void importMatcap(EditorContext& ed) {
    if (ed.matcap.job.running()) {
        ed.status.error("import MatCap: a fit is running");
        return;
    }
    if (ed.doc.dirty()) {
        ed.dialogs.after = Dialogs::After::ImportMatcap;
        ed.dialogs.show(Dialogs::Kind::Unsaved);
    } else {
        ed.dialogs.show(Dialogs::Kind::ImportMatcap);
    }
    ed.status.wantFrames();
}

void drawMatcapDialogs(EditorContext& ed) {
    if (ed.dialogs.shown == Dialogs::Kind::ImportMatcap) {
        drawPickDialog(ed);
    } else if (ed.dialogs.shown == Dialogs::Kind::FitProgress) {
        drawProgress(ed);
    }
}

}  // namespace primshade::editor_ui
