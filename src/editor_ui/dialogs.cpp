// The modal dialogs (panels.hpp): open a style, save as, open a mesh, export a PNG and
// "unsaved changes", one at a time; and the file actions that menus, shortcuts, dropped
// files and these dialogs share. Errors go to the status bar.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/text.hpp"
#include "primshade/editor/camera_control.hpp"
#include "primshade/editor/export.hpp"
#include "primshade/editor/folder.hpp"
#include "primshade/geometry/import.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace fs = std::filesystem;

namespace {

bool isMeshFile(const std::string& path) {
    const std::string ext = toLower(fs::path(path).extension().string());
    const auto& exts = geometry::supportedMeshExtensions();
    return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

// Saves to the style's file (which it has).
void saveToFile(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    try {
        doc.save();
        ed.recent.add(doc.stylePath());
        ed.status.info("saved " + doc.stylePath().string());
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

// The files a dialog lists.
std::vector<std::string> extensionsFor(Dialogs::Kind kind) {
    switch (kind) {
        case Dialogs::Kind::OpenStyle:
        case Dialogs::Kind::SaveAs: return {".json"};
        case Dialogs::Kind::OpenMesh: return geometry::supportedMeshExtensions();
        case Dialogs::Kind::Export: return {".png"};
        default: return {};
    }
}

void applyPreset(EditorContext& ed, const std::string& name) {
    try {
        ed.doc.open(std::string(kPresetPrefix) + name);
        ed.status.info("preset " + name + ": untitled (Save asks for a file name)");
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void applyNew(EditorContext& ed) {
    ed.doc.newStyle();
    ed.status.info("new style: untitled (Save asks for a file name)");
}

}  // namespace

void newStyle(EditorContext& ed) {
    if (ed.doc.dirty()) {
        ed.dialogs.after = Dialogs::After::New;
        ed.dialogs.show(Dialogs::Kind::Unsaved);
        ed.status.wantFrames();
    } else {
        applyNew(ed);
    }
}

void openPreset(EditorContext& ed, const std::string& name) {
    if (ed.doc.dirty()) {
        ed.dialogs.after = Dialogs::After::Preset;
        ed.dialogs.afterPath = name;
        ed.dialogs.show(Dialogs::Kind::Unsaved);
        ed.status.wantFrames();
    } else {
        applyPreset(ed, name);
    }
}

void openStyleFile(EditorContext& ed, const std::string& path) {
    editor::Document& doc = ed.doc;
    try {
        doc.open(path);
        ed.recent.add(path);
        ed.status.info("opened " + path);
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void openMeshFiles(EditorContext& ed, const std::vector<std::string>& paths) {
    editor::Document& doc = ed.doc;
    try {
        doc.openMeshes(paths);
        editor::frameAll(doc);
        ed.status.info("opened " + (paths.empty() ? std::string("the built-in scene") : paths.front()));
    } catch (const Error& e) {
        ed.status.error(e.what());
    }
}

void dropFiles(EditorContext& ed, const std::vector<std::string>& paths) {
    editor::Document& doc = ed.doc;
    std::vector<std::string> meshes;
    for (const std::string& p : paths) {
        if (toLower(fs::path(p).extension().string()) == ".json") {
            if (doc.dirty()) {
                ed.dialogs.after = Dialogs::After::OpenStyle;
                ed.dialogs.afterPath = p;
                ed.dialogs.show(Dialogs::Kind::Unsaved);
            } else {
                openStyleFile(ed, p);
            }
        } else if (isMeshFile(p)) {
            meshes.push_back(p);
        } else {
            ed.status.error(p + ": not a style (.json) or mesh file");
        }
    }
    if (!meshes.empty()) {
        openMeshFiles(ed, meshes);
    }
}

void requestQuit(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    if (doc.dirty()) {
        ed.dialogs.after = Dialogs::After::Quit;
        ed.dialogs.show(Dialogs::Kind::Unsaved);
        ed.status.wantFrames();
    } else {
        ed.status.quit = true;
    }
}

void save(EditorContext& ed) {
    if (ed.doc.stylePath().empty()) {
        saveAs(ed);
    } else {
        saveToFile(ed);
    }
}

void saveAs(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    // The name in the folder the dialog shows (the style's own).
    const std::string current = doc.untitled() ? std::string("style.json") : doc.stylePath().filename().string();
    std::snprintf(ed.dialogs.path.data(), ed.dialogs.path.size(), "%s", current.c_str());
    ed.dialogs.show(Dialogs::Kind::SaveAs);
}

void exportImage(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    if (ed.dialogs.exportPath[0] == '\0') {
        const std::string stem = doc.stylePath().empty() ? std::string("render") : doc.stylePath().stem().string();
        std::snprintf(ed.dialogs.exportPath.data(), ed.dialogs.exportPath.size(), "%s.png", stem.c_str());
    }
    ed.dialogs.show(Dialogs::Kind::Export);
}

namespace {

// What "Unsaved changes" interrupted goes on (after Save or Discard), once.
void continueAfter(EditorContext& ed, Dialogs& st) {
    const Dialogs::After after = st.after;
    st.after = Dialogs::After::Nothing;
    if (after == Dialogs::After::Quit) {
        ed.status.quit = true;
    } else if (after == Dialogs::After::OpenStyle) {
        openStyleFile(ed, st.afterPath);
    } else if (after == Dialogs::After::New) {
        applyNew(ed);
    } else if (after == Dialogs::After::Preset) {
        applyPreset(ed, st.afterPath);
    } else if (after == Dialogs::After::ImportMatcap) {
        st.show(Dialogs::Kind::ImportMatcap);
    }
}

}  // namespace

void drawDialogs(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    Dialogs& st = ed.dialogs;
    const char* title = nullptr;
    switch (st.shown) {
        case Dialogs::Kind::None: return;
        case Dialogs::Kind::ImportMatcap:
        case Dialogs::Kind::FitProgress: drawMatcapDialogs(ed); return;
        case Dialogs::Kind::OpenStyle: title = "Open style"; break;
        case Dialogs::Kind::SaveAs: title = "Save style as"; break;
        case Dialogs::Kind::OpenMesh: title = "Open mesh"; break;
        case Dialogs::Kind::Export: title = "Export PNG"; break;
        case Dialogs::Kind::Unsaved: title = "Unsaved changes"; break;
    }
    if (!st.opened) {
        ImGui::OpenPopup(title);
        st.opened = true;
        if (st.shown == Dialogs::Kind::OpenStyle || st.shown == Dialogs::Kind::OpenMesh) {
            st.path[0] = '\0';
        }
        if (st.shown != Dialogs::Kind::Unsaved) {
            // The style's folder (untitled: the one last used), not the working directory.
            st.browser =
                editor::FileBrowser(editor::dialogFolder(doc.stylePath(), st.lastFolder), extensionsFor(st.shown));
        }
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x / 2, vp->WorkPos.y + vp->WorkSize.y / 3),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        st.shown = Dialogs::Kind::None;
        return;
    }
    const auto close = [&] {
        st.shown = Dialogs::Kind::None;
        ImGui::CloseCurrentPopup();
    };
    if (st.shown == Dialogs::Kind::Unsaved) {
        ImGui::Text("%s has unsaved changes.",
                    doc.stylePath().empty() ? "The style" : doc.stylePath().filename().string().c_str());
        const auto proceed = [&] {
            close();
            continueAfter(ed, st);
        };
        if (ImGui::Button("Save")) {
            if (doc.stylePath().empty()) {
                close();
                saveAs(ed);
            } else {
                saveToFile(ed);
                if (!doc.dirty()) {
                    proceed();
                }
            }
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard changes")) {
            doc.removeRecovery();
            proceed();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
            st.after = Dialogs::After::Nothing;
            close();
        }
        ImGui::EndPopup();
        return;
    }
    bool picked = false;  // a file double-clicked in the list
    if (st.shown == Dialogs::Kind::Export) {
        if (ImGui::IsWindowAppearing()) {
            ImGui::SetKeyboardFocusHere();  // type a name, Enter
        }
        ImGui::SetNextItemWidth(520);
        ImGui::InputText("file", st.exportPath.data(), st.exportPath.size());
        ImGui::InputInt2("size", st.exportSize);
        ImGui::TextDisabled("the view's camera, through primshade render's code path");
        picked = drawFileList(st.browser, st.exportPath, 140.0f);
    } else {
        if (ImGui::IsWindowAppearing()) {
            ImGui::SetKeyboardFocusHere();
        }
        ImGui::SetNextItemWidth(520);
        ImGui::InputText("path", st.path.data(), st.path.size());
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("A name in the folder shown, a path from it (sub/look.json), or an absolute path.");
        }
        picked = drawFileList(st.browser, st.path);
        if (st.shown == Dialogs::Kind::OpenStyle && !ed.recent.items().empty()) {
            ImGui::TextDisabled("recent:");
            for (const std::string& r : ed.recent.items()) {
                if (ImGui::Selectable(r.c_str())) {
                    std::snprintf(st.path.data(), st.path.size(), "%s", r.c_str());
                }
            }
        }
        if (st.shown == Dialogs::Kind::OpenMesh) {
            ImGui::TextDisabled(
                "OBJ, PLY, STL, OFF, glTF/GLB, FBX, Collada, 3DS, Blender; or drop files on the window");
        }
    }
    const bool enter = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter));
    const bool ok = ImGui::Button("OK");
    if (ok || enter || picked) {
        // What the field names, relative to the folder shown (the style's).
        const std::string typed = st.shown == Dialogs::Kind::Export ? st.exportPath.data() : st.path.data();
        const std::string path = typed.empty() ? std::string() : st.browser.resolve(typed).string();
        if (!typed.empty()) {
            st.lastFolder = fs::path(path).parent_path();
        }
        switch (st.shown) {
            case Dialogs::Kind::OpenStyle:
                close();
                dropFiles(ed, {path});
                break;
            case Dialogs::Kind::OpenMesh:
                close();
                openMeshFiles(ed, {path});
                break;
            case Dialogs::Kind::SaveAs:
                try {
                    doc.save(path);
                    ed.recent.add(path);
                    ed.status.info("saved " + path);
                    close();
                    // Saved from "Unsaved changes": what was asked for goes on.
                    continueAfter(ed, st);
                } catch (const Error& e) {
                    ed.status.error(e.what());
                }
                break;
            case Dialogs::Kind::Export:
                try {
                    if (!st.exporter) {
                        st.exporter = std::make_unique<render::SceneRenderer>(ed.gl);
                    }
                    if (st.exporterMesh != doc.meshRevision()) {
                        st.exporter->setMesh(*doc.mesh(), doc.framing());
                        st.exporterMesh = doc.meshRevision();
                    }
                    if (path.empty()) {
                        throw Error("export: type a file name");
                    }
                    editor::exportPng(*st.exporter, doc, path, st.exportSize[0], st.exportSize[1]);
                    ed.status.info("exported " + path);
                    close();
                } catch (const Error& e) {
                    ed.status.error(e.what());
                }
                ed.status.redrawView = true;  // the export used the context
                break;
            default: close();
        }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        st.after = Dialogs::After::Nothing;
        close();
    }
    ImGui::EndPopup();
}

}  // namespace primshade::editor_ui
