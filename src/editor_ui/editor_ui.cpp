// The editor's shell (include/primshade/editor_ui/editor_ui.hpp): it owns the panels'
// state, builds their shared EditorContext once per frame and draws them in order. The
// panels themselves are free functions, one file each (panels.hpp lists them).
#include "primshade/editor_ui/editor_ui.hpp"

#include <imgui.h>
#include <imgui_internal.h>  // ImGui::ClearActiveID: Escape lets go of a drag

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/gl/context.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

using editor::Document;

ImTextureID textureId(unsigned texture) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): the backend's convention
    return reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture));
}

bool trackInteraction(Document& doc, const char* undoLabel, bool changed, const std::function<void()>& apply) {
    if (ImGui::IsItemActivated() && undoLabel != nullptr) {
        doc.beginInteraction(undoLabel);
    }
    if (ImGui::IsItemActive() && doc.interacting() && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        doc.cancel();            // back to where the drag began
        ImGui::ClearActiveID();  // the item lets go (its deactivation next frame commits nothing)
        return false;
    }
    if (changed && apply) {
        apply();
    }
    if (ImGui::IsItemDeactivated()) {
        doc.commit();
    }
    return changed;
}

bool editSlider(Document& doc, const char* undoLabel, const char* label, double* value, double lo, double hi,
                const char* format, ImGuiSliderFlags flags, const std::function<void(double)>& apply) {
    const bool changed = valueSlider(label, value, lo, hi, format, flags);
    return trackInteraction(doc, undoLabel, changed, [&] { apply(*value); });
}

FrameContext viewFrameContext(const Document& doc, const render::ViewRenderer& view) {
    const render::RenderSettings settings =
        editor::renderSettingsFor(doc, std::max(view.width(), 1), std::max(view.height(), 1));
    return view.hasMesh() ? render::sceneFrameContext(view.camera(), settings, view.objectSphere())
                          : render::sceneFrameContext(view.camera(), settings);
}

struct Editor::Panels {
    Status status;
    std::unique_ptr<editor::RecentFiles> recent;
    Dialogs dialogs;
    Windows windows;
    AnimationUi anim;
    ModifyOptions modify;
    SnapArm snap = SnapArm::Off;
    LayerPanelUi layers;
    ViewPanelUi view;
    ShapeInfoUi shape;
    MatcapImportUi matcap;
    bool externalChangePending = false;
    // The playback clock.
    bool wasPlaying = false;
    std::chrono::steady_clock::time_point lastPlayTick;
};

Editor::Editor(gl::Context& context, Document& document, EditorOptions options)
    : context_(context),
      doc_(document),
      options_(std::move(options)),
      ui_(std::make_unique<Panels>()),
      commands_(editor::documentCommands()) {
    addCommands();
    view_ = std::make_unique<render::ViewRenderer>(context_);
    ui_->recent = std::make_unique<editor::RecentFiles>(options_.recentFile);
    if (!doc_.mesh()) {
        doc_.openMeshes({});
    }
}

Editor::~Editor() = default;

EditorContext Editor::context() {
    Panels& p = *ui_;
    return EditorContext{doc_,      *view_,    context_, commands_, options_, p.status, *p.recent,
                         p.dialogs, p.windows, p.anim,   p.modify,  p.snap,   p.matcap, viewFrameContext(doc_, *view_)};
}

void Editor::addCommands() {
    using editor::Key;
    // Each runs on the editor's panels (the Editor outlives its registry).
    const auto ui = [this](void (*action)(EditorContext&)) {
        return [this, action](Document&) {
            EditorContext ed = context();
            action(ed);
        };
    };
    commands_.add({.id = "file.new",
                   .label = "New",
                   .shortcuts = {{Key::N, true}},
                   .help = "new style (untitled)",
                   .run = ui(newStyle)});
    commands_.add({.id = "file.open",
                   .label = "Open style...",
                   .shortcuts = {{Key::O, true}},
                   .help = "open a style",
                   .run = ui([](EditorContext& ed) { ed.dialogs.show(Dialogs::Kind::OpenStyle); })});
    commands_.add({.id = "file.save", .label = "Save", .shortcuts = {{Key::S, true}}, .help = "save", .run = ui(save)});
    commands_.add({.id = "file.save-as",
                   .label = "Save as...",
                   .shortcuts = {{Key::S, true, true}},
                   .help = "save as",
                   .run = ui(saveAs)});
    commands_.add({.id = "file.open-mesh", .label = "Open mesh...", .run = ui([](EditorContext& ed) {
                                                                        ed.dialogs.show(Dialogs::Kind::OpenMesh);
                                                                    })});
    commands_.add({.id = "file.import-matcap",
                   .label = "Import MatCap...",
                   .shortcuts = {{Key::M, true}},
                   .help = "import a MatCap (fitted as shading layers)",
                   .poll = [this](const Document&) { return !ui_->matcap.job.running(); },
                   .run = ui(importMatcap)});
    commands_.add({.id = "file.export",
                   .label = "Export PNG...",
                   .shortcuts = {{Key::E, true}},
                   .help = "export PNG",
                   .run = ui(exportImage)});
    commands_.add({.id = "file.quit",
                   .label = "Quit",
                   .shortcuts = {{Key::Q, true}},
                   .help = "quit",
                   .run = ui(editor_ui::requestQuit)});
    commands_.add({.id = "help.shortcuts",
                   .label = "Keyboard shortcuts",
                   .shortcuts = {{Key::H}, {Key::F1}},
                   .help = "this help",
                   .run = ui([](EditorContext& ed) { ed.windows.help = !ed.windows.help; })});
    commands_.add({.id = "scene.shape-info",
                   .label = "Shape info",
                   .run = ui([](EditorContext& ed) { ed.windows.shapeInfo = !ed.windows.shapeInfo; }),
                   .checked = [this](const Document&) { return ui_->windows.shapeInfo; }});
}

bool Editor::shouldQuit() const { return ui_->status.quit; }
bool Editor::wantsFrames() const { return ui_->status.framesWanted > 0; }
bool Editor::busy() const { return ui_->matcap.job.state() != editor::MatcapImport::State::Idle; }
const render::ViewFrameInfo& Editor::lastViewFrame() const { return ui_->view.lastFrame; }
int Editor::viewFramesRendered() const { return ui_->view.frames; }
std::pair<int, int> Editor::viewPanelSize() const { return {ui_->view.panelWidth, ui_->view.panelHeight}; }

std::optional<std::array<float, 4>> Editor::viewPictureBox() const {
    const ViewBlit& b = ui_->view.blit;
    if (b.texture == 0 || b.width <= 0 || b.height <= 0) {
        return std::nullopt;
    }
    return std::array<float, 4>{static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.x + b.width),
                                static_cast<float>(b.y + b.height)};
}
const std::string& Editor::message() const { return ui_->status.message; }
int Editor::badfComputations() const { return ui_->view.tools.badfComputations; }

std::string Editor::windowTitle() const { return editor::windowTitle(doc_); }

void Editor::openStyle(const std::string& path) {
    EditorContext ed = context();
    openStyleFile(ed, path);
}

void Editor::openMeshes(const std::vector<std::string>& paths) {
    EditorContext ed = context();
    openMeshFiles(ed, paths);
}

void Editor::dropFiles(const std::vector<std::string>& paths) {
    EditorContext ed = context();
    editor_ui::dropFiles(ed, paths);
}

void Editor::requestQuit() {
    EditorContext ed = context();
    editor_ui::requestQuit(ed);
}

bool Editor::tick() {
    Status& status = ui_->status;
    bool changed = false;
    try {
        doc_.autosave();
    } catch (const Error& e) {
        status.error(std::string("autosave: ") + e.what());
        changed = true;
    }
    if (doc_.changedOnDisk()) {
        if (!doc_.dirty()) {
            try {
                doc_.reload();
                status.info("reloaded " + doc_.stylePath().string() + " (changed on disk)");
            } catch (const Error& e) {
                status.error(std::string("reload: ") + e.what());
            }
            changed = true;
        } else if (!ui_->externalChangePending) {
            ui_->externalChangePending = true;
            changed = true;
        }
    }
    if (changed) {
        status.wantFrames();
    }
    return changed;
}

void Editor::show(const std::string& what) {
    if (what == "help") {
        ui_->windows.help = true;
    } else if (what == "camera") {
        ui_->windows.camera = true;
    } else if (what == "shape") {
        ui_->windows.shapeInfo = true;
    } else if (what == "curves") {
        ui_->anim.showCurves = true;
        const int sel = doc_.selected();
        if (sel >= 0 && sel < static_cast<int>(doc_.layerStyle().layers.size())) {
            for (const editor::ParamInfo& info : editor::paramInfos()) {
                if (!editor::layerParam(doc_.layerStyle().layers[static_cast<std::size_t>(sel)], info.id)
                         .isConstant()) {
                    ui_->anim.curveParam = info.id;
                    break;
                }
            }
        }
    } else if (!showTool(doc_, what)) {
        ui_->layers.selectTab = what;
    }
    ui_->status.wantFrames();
}

void Editor::orbitBy(double degrees) {
    doc_.changeViewport([degrees](editor::ViewportSettings& v) {
        v.camera.azimuthDeg = std::fmod(v.camera.azimuthDeg + degrees, 360.0);
    });
}

void Editor::draw() {
    Panels& p = *ui_;
    if (p.status.framesWanted > 0) {
        --p.status.framesWanted;
    }
    // Playback: the timeline moves by the wall time since the last draw (or a fixed step).
    if (doc_.timeline().playing()) {
        const auto now = std::chrono::steady_clock::now();
        if (!p.wasPlaying) {
            p.lastPlayTick = now;
        }
        const double dt = options_.playbackStep.value_or(std::chrono::duration<double>(now - p.lastPlayTick).count());
        p.lastPlayTick = now;
        doc_.changeTimeline([&](editor::Timeline& t) { t.advance(std::min(dt, 0.5)); });
    }
    p.wasPlaying = doc_.timeline().playing();
    EditorContext ed = context();
    handleShortcuts(ed);
    drawMenuBar(ed);
    drawLayerPanel(ed, p.layers);
    drawViewPanel(ed, p.view, options_);
    if (p.anim.showCurves) {
        drawCurveEditor(doc_, p.anim, ed.frame);
    }
    drawBadfWindow(ed, p.view.tools);
    drawDialogs(ed);
    if (p.windows.help) {
        drawHelp(ed);
    }
    if (p.windows.shapeInfo) {
        drawShapeInfo(ed, p.shape);
    }
    if (p.windows.camera) {
        drawCameraWindow(ed);
    }
    // Input this frame may change what the next one draws (ImGui settles in two frames).
    const ImGuiIO& io = ImGui::GetIO();
    if (io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2] || io.MouseWheel != 0.0f ||
        io.InputQueueCharacters.Size > 0 || ImGui::IsAnyItemActive()) {
        p.status.wantFrames();
    }
}

}  // namespace primshade::editor_ui
