// The editor's Dear ImGui panels (include/primshade/editor_ui/editor_ui.hpp).
#include "primshade/editor_ui/editor_ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numbers>

#include "animation_panels.hpp"
#include "panels.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/core/text.hpp"
#include "primshade/editor/shape_info.hpp"
#include "primshade/editor/snap.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/gl/window.hpp"
#include "tools.hpp"

namespace primshade::editor_ui {

namespace fs = std::filesystem;
using editor::Document;
using editor::ModifyMode;
using editor::ParamId;

namespace {

constexpr float kPanelWidth = 430.0f;

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool isMeshFile(const std::string& path) {
    const std::string ext = lower(fs::path(path).extension().string());
    const auto& exts = supportedMeshExtensions();
    return std::find(exts.begin(), exts.end(), ext) != exts.end();
}

// ImGui's OpenGL backend takes the GL texture name as its ImTextureID (a void*).
ImTextureID textureId(unsigned texture) {
    // NOLINTNEXTLINE(performance-no-int-to-ptr): the backend's convention
    return reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture));
}

// The combos' labels, in the enumerators' order (layer_schema.hpp).
constexpr auto kBlendNames = enumLabels<BlendMode>();
constexpr auto kSpaceNames = enumLabels<LightSpace>();
constexpr auto kBlendSpaceNames = enumLabels<BlendSpace>();
constexpr auto kCurvatureNames = enumLabels<CurvatureSource>();

// The frame context of the view as last drawn (the key buttons' and curves' drivers).
FrameContext viewContext(const Document& doc, const ViewRenderer& view) {
    const RenderSettings settings =
        editor::renderSettingsFor(doc, std::max(view.width(), 1), std::max(view.height(), 1));
    return view.hasMesh() ? sceneFrameContext(view.camera(), settings, view.objectSphere())
                          : sceneFrameContext(view.camera(), settings);
}

// Whether a parameter of `layer` is keyed on depth or facing (the cursor's values matter).
bool keyedPerPixel(const Layer& layer) {
    for (const editor::ParamInfo& info : editor::paramInfos()) {
        const Curve* c = editor::layerParam(layer, info.id).curve();
        if (c != nullptr && isPerPixel(c->driver)) {
            return true;
        }
    }
    return false;
}

}  // namespace

struct Editor::State {
    // The camera of the last view frame, and whether that frame's silhouettes still want
    // their anti-aliased coverage (drawn hard while the camera moves).
    OrbitParams drawnCamera;
    Vec3d drawnPan{0, 0, 0};
    bool edgesPending = false;
    bool showHelp = false;
    bool modifyAll = false;
    ModifyMode modifyMode = ModifyMode::Set;
    int renaming = -1;
    std::array<char, 256> renameBuf{};
    std::array<char, 1024> pathBuf{};
    std::array<char, 1024> exportBuf{};
    int exportSize[2] = {1920, 1080};
    enum class Dialog { None, OpenStyle, SaveAs, OpenMesh, Export, Unsaved } dialog = Dialog::None;
    bool dialogOpened = false;
    enum class After { Nothing, Quit, OpenStyle, Preset } after = After::Nothing;
    std::string afterArg;
    int selectedStop = 0;
    std::unique_ptr<editor::RecentFiles> recent;
    bool externalChangePending = false;
    bool showShapeInfo = false;
    std::string selectTab;
    enum class Snap { Off, Once, Auto } snapArmed = Snap::Off;  // a tab to bring to the front on the next frame
    std::optional<editor::ShapeInfo> shape;
    std::uint64_t shapeMesh = ~0ull;
    // The animation panels (timeline.cpp, curves.cpp) and the playback clock.
    AnimationUi anim;
    double drawnTime = 0;
    bool wasPlaying = false;
    std::chrono::steady_clock::time_point lastPlayTick;
};

Editor::Editor(gl::Context& context, Document& document, EditorOptions options)
    : context_(context), doc_(document), options_(std::move(options)), state_(std::make_unique<State>()) {
    view_ = std::make_unique<ViewRenderer>(context_);
    state_->recent = std::make_unique<editor::RecentFiles>(options_.recentFile);
    if (!doc_.mesh()) {
        doc_.openMeshes({});
    }
}

Editor::~Editor() = default;

void Editor::setError(const std::string& text) {
    message_ = text;
    messageIsError_ = true;
    framesWanted_ = std::max(framesWanted_, 2);
}

void Editor::setStatus(const std::string& text) {
    message_ = text;
    messageIsError_ = false;
    framesWanted_ = std::max(framesWanted_, 2);
}

std::string Editor::windowTitle() const {
    std::string name = doc_.stylePath().empty() ? std::string("untitled") : doc_.stylePath().filename().string();
    return (doc_.dirty() ? "* " : "") + name + " - primshade editor";
}

void Editor::openStyle(const std::string& path) {
    try {
        doc_.open(path);
        state_->recent->add(path);
        setStatus("opened " + path);
    } catch (const Error& e) {
        setError(e.what());
    }
}

void Editor::openMeshes(const std::vector<std::string>& paths) {
    try {
        doc_.openMeshes(paths);
        doc_.view.camera.distanceRadii.reset();
        doc_.view.pan = {0, 0, 0};
        doc_.touchView();
        setStatus("opened " + (paths.empty() ? std::string("the built-in scene") : paths.front()));
    } catch (const Error& e) {
        setError(e.what());
    }
}

void Editor::dropFiles(const std::vector<std::string>& paths) {
    std::vector<std::string> meshes;
    for (const std::string& p : paths) {
        if (lower(fs::path(p).extension().string()) == ".json") {
            if (doc_.dirty()) {
                state_->after = State::After::OpenStyle;
                state_->afterArg = p;
                state_->dialog = State::Dialog::Unsaved;
                state_->dialogOpened = false;
            } else {
                openStyle(p);
            }
        } else if (isMeshFile(p)) {
            meshes.push_back(p);
        } else {
            setError(p + ": not a style (.json) or mesh file");
        }
    }
    if (!meshes.empty()) {
        openMeshes(meshes);
    }
}

void Editor::requestQuit() {
    if (doc_.dirty()) {
        state_->after = State::After::Quit;
        state_->dialog = State::Dialog::Unsaved;
        state_->dialogOpened = false;
        framesWanted_ = std::max(framesWanted_, 2);
    } else {
        quit_ = true;
    }
}

bool Editor::tick() {
    bool changed = false;
    try {
        doc_.autosave();
    } catch (const Error& e) {
        setError(std::string("autosave: ") + e.what());
        changed = true;
    }
    if (doc_.changedOnDisk()) {
        if (!doc_.dirty()) {
            try {
                doc_.reload();
                setStatus("reloaded " + doc_.stylePath().string() + " (changed on disk)");
            } catch (const Error& e) {
                setError(std::string("reload: ") + e.what());
            }
            changed = true;
        } else if (!state_->externalChangePending) {
            state_->externalChangePending = true;
            changed = true;
        }
    }
    if (changed) {
        framesWanted_ = std::max(framesWanted_, 2);
    }
    return changed;
}

void Editor::show(const std::string& what) {
    if (what == "help") {
        state_->showHelp = true;
    } else if (what == "shape") {
        state_->showShapeInfo = true;
    } else if (what == "curves") {
        state_->anim.showCurves = true;
        const int sel = doc_.selected();
        if (sel >= 0 && sel < static_cast<int>(doc_.style().layers.size())) {
            for (const editor::ParamInfo& info : editor::paramInfos()) {
                if (!editor::layerParam(doc_.style().layers[static_cast<std::size_t>(sel)], info.id).isConstant()) {
                    state_->anim.curveParam = info.id;
                    break;
                }
            }
        }
    } else if (showTool(what)) {
        doc_.touchView();
    } else {
        state_->selectTab = what;
    }
    framesWanted_ = std::max(framesWanted_, 2);
}

void Editor::orbitBy(double degrees) {
    doc_.view.camera.azimuthDeg = std::fmod(doc_.view.camera.azimuthDeg + degrees, 360.0);
    doc_.touchView();
}

void Editor::draw() {
    if (framesWanted_ > 0) {
        --framesWanted_;
    }
    // Playback: the timeline moves by the wall time since the last draw (or a fixed step).
    if (doc_.timeline.playing()) {
        const auto now = std::chrono::steady_clock::now();
        if (!state_->wasPlaying) {
            state_->lastPlayTick = now;
        }
        const double dt =
            options_.playbackStep.value_or(std::chrono::duration<double>(now - state_->lastPlayTick).count());
        state_->lastPlayTick = now;
        doc_.timeline.advance(std::min(dt, 0.5));
    }
    state_->wasPlaying = doc_.timeline.playing();
    handleShortcuts();
    drawMenuBar();
    drawLayerPanel();
    drawView();
    if (state_->anim.showCurves) {
        drawCurveEditor(doc_, state_->anim, viewContext(doc_, *view_));  // curves.cpp
    }
    drawBadfWindow();
    drawDialogs();
    if (state_->showHelp) {
        drawHelp();
    }
    if (state_->showShapeInfo) {
        drawShapeInfo();
    }
    // Input this frame may change what the next one draws (ImGui settles in two frames).
    const ImGuiIO& io = ImGui::GetIO();
    if (io.MouseDown[0] || io.MouseDown[1] || io.MouseDown[2] || io.MouseWheel != 0.0f ||
        io.InputQueueCharacters.Size > 0 || ImGui::IsAnyItemActive()) {
        framesWanted_ = std::max(framesWanted_, 2);
    }
}

void Editor::handleShortcuts() {
    ImGuiIO& io = ImGui::GetIO();
    // Not while typing, nor while a dialog or a menu is open (Delete in the export dialog
    // deleted the selected layer).
    if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) {
        return;
    }
    const bool ctrl = io.KeyCtrl;
    if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Z))) {
        if (io.KeyShift) {
            doc_.redo();
        } else {
            doc_.undo();
        }
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Y))) {
        doc_.redo();
    } else if (ctrl && ImGui::IsKeyPressed('S')) {
        if (io.KeyShift || doc_.stylePath().empty()) {
            saveAs();
        } else {
            doSave();
        }
    } else if (ctrl && ImGui::IsKeyPressed('O')) {
        state_->dialog = State::Dialog::OpenStyle;
        state_->dialogOpened = false;
    } else if (ctrl && ImGui::IsKeyPressed('E')) {
        exportImage();
    } else if (ctrl && ImGui::IsKeyPressed('D')) {
        try {
            doc_.duplicateLayer(doc_.selected());
        } catch (const Error& e) {
            setError(e.what());
        }
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_C))) {
        doc_.copyRamp();
    } else if (ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_V))) {
        doc_.pasteRamp();
    } else if (ctrl && ImGui::IsKeyPressed('Q')) {
        requestQuit();
    } else if (!ctrl && ImGui::IsKeyPressed('F')) {
        doc_.view.camera.distanceRadii.reset();
        doc_.view.pan = {0, 0, 0};
        doc_.touchView();
    } else if (!ctrl && (ImGui::IsKeyPressed('H') || ImGui::IsKeyPressed(290 /* GLFW_KEY_F1 */))) {
        state_->showHelp = !state_->showHelp;
    } else if (!ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete))) {
        doc_.deleteLayer(doc_.selected());
    } else if (!ctrl && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space))) {
        doc_.timeline.toggle();
    } else if (!ctrl) {
        handleToolShortcuts();
    }
}

void Editor::doSave() {
    try {
        doc_.save();
        state_->recent->add(doc_.stylePath());
        setStatus("saved " + doc_.stylePath().string());
    } catch (const Error& e) {
        setError(e.what());
    }
}

void Editor::saveAs() {
    const std::string current = doc_.stylePath().empty() ? std::string("style.json") : doc_.stylePath().string();
    std::snprintf(state_->pathBuf.data(), state_->pathBuf.size(), "%s", current.c_str());
    state_->dialog = State::Dialog::SaveAs;
    state_->dialogOpened = false;
}

void Editor::exportImage() {
    if (state_->exportBuf[0] == '\0') {
        const std::string stem = doc_.stylePath().empty() ? std::string("render") : doc_.stylePath().stem().string();
        std::snprintf(state_->exportBuf.data(), state_->exportBuf.size(), "%s.png", stem.c_str());
    }
    state_->dialog = State::Dialog::Export;
    state_->dialogOpened = false;
}

void Editor::drawMenuBar() {
    if (!ImGui::BeginMainMenuBar()) {
        return;
    }
    if (ImGui::BeginMenu("File")) {
        if (ImGui::MenuItem("Open style...", "Ctrl+O")) {
            state_->dialog = State::Dialog::OpenStyle;
            state_->dialogOpened = false;
        }
        if (ImGui::BeginMenu("Open recent", !state_->recent->items().empty())) {
            for (const std::string& r : state_->recent->items()) {
                if (ImGui::MenuItem(r.c_str())) {
                    dropFiles({r});
                }
            }
            ImGui::EndMenu();
        }
        if (ImGui::MenuItem("Save", "Ctrl+S")) {
            if (doc_.stylePath().empty()) {
                saveAs();
            } else {
                doSave();
            }
        }
        if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) {
            saveAs();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Open mesh...")) {
            state_->dialog = State::Dialog::OpenMesh;
            state_->dialogOpened = false;
        }
        if (ImGui::MenuItem("Export PNG...", "Ctrl+E")) {
            exportImage();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
            requestQuit();
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Edit")) {
        const std::string undoLabel = "Undo " + doc_.history().undoLabel();
        const std::string redoLabel = "Redo " + doc_.history().redoLabel();
        if (ImGui::MenuItem(undoLabel.c_str(), "Ctrl+Z", false, doc_.history().canUndo())) {
            doc_.undo();
        }
        if (ImGui::MenuItem(redoLabel.c_str(), "Ctrl+Shift+Z", false, doc_.history().canRedo())) {
            doc_.redo();
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Copy colour profile", "Ctrl+C", false, doc_.selected() >= 0)) {
            doc_.copyRamp();
        }
        if (ImGui::MenuItem("Paste colour profile", "Ctrl+V", false, doc_.hasCopiedRamp())) {
            doc_.pasteRamp();
        }
        if (ImGui::MenuItem("Select all layers")) {
            doc_.selectAll();
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Scene")) {
        const char* const labels[] = {"Default scene (knot, sphere, torus)", "Sphere", "Torus", "Torus knot"};
        const auto names = editor::builtinShapeNames();
        for (std::size_t i = 0; i < names.size(); ++i) {
            if (ImGui::MenuItem(labels[i])) {
                openMeshes({names[i]});
            }
        }
        ImGui::Separator();
        if (ImGui::MenuItem("Shape info", nullptr, state_->showShapeInfo)) {
            state_->showShapeInfo = !state_->showShapeInfo;
        }
        if (ImGui::MenuItem("Z is up", nullptr, doc_.view.upZ)) {
            doc_.view.upZ = !doc_.view.upZ;
            doc_.touchView();
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("Presets")) {
        for (const std::string& name : presetStyleNames()) {
            if (ImGui::MenuItem(name.c_str())) {
                try {
                    doc_.replaceStyle(parseStyle(*presetStyleJson(name), "builtin:" + name), "preset " + name);
                    setStatus("preset " + name + " (Save as... to keep it)");
                } catch (const Error& e) {
                    setError(e.what());
                }
            }
        }
        ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
        if (ImGui::MenuItem("Frame all", "F")) {
            doc_.view.camera.distanceRadii.reset();
            doc_.view.pan = {0, 0, 0};
            doc_.touchView();
        }
        if (ImGui::MenuItem("Smoothing", nullptr, doc_.view.smooth)) {
            doc_.view.smooth = !doc_.view.smooth;
            doc_.touchView();
        }
        if (ImGui::BeginMenu("Supersampling")) {
            for (const int s : {1, 4, 9, 16}) {
                const std::string label = std::to_string(s) + (s == 1 ? " sample" : " samples") + " per pixel";
                if (ImGui::MenuItem(label.c_str(), nullptr, doc_.view.samples == s)) {
                    doc_.view.samples = s;
                    doc_.touchView();
                }
            }
            ImGui::EndMenu();
        }
        drawViewToolsMenu();
        ImGui::Separator();
        if (ImGui::MenuItem("Keyboard shortcuts", "H")) {
            state_->showHelp = !state_->showHelp;
        }
        ImGui::EndMenu();
    }
    ImGui::TextDisabled("|");
    ImGui::TextUnformatted(windowTitle().c_str());
    ImGui::EndMainMenuBar();
}

void Editor::drawLayerPanel() {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(vp->WorkPos);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, vp->WorkSize.y));
    ImGui::Begin("shading layers", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    drawLayerList();
    ImGui::Separator();
    const int sel = doc_.selected();
    if (sel >= 0 && sel < static_cast<int>(doc_.style().layers.size())) {
        Layer layer = doc_.style().layers[static_cast<std::size_t>(sel)];
        if (ImGui::BeginTabBar("layer tabs")) {
            const auto tab = [&](const char* name) {
                const bool select = state_->selectTab == name;
                return ImGui::BeginTabItem(name, nullptr, select ? ImGuiTabItemFlags_SetSelected : 0);
            };
            if (tab("profile")) {
                drawProfileTab(layer);
                ImGui::EndTabItem();
            }
            if (tab("color")) {
                drawColorTab(layer);
                ImGui::EndTabItem();
            }
            if (tab("light")) {
                drawLightTab(layer);
                ImGui::EndTabItem();
            }
            if (tab("style")) {
                drawStyleSettings();
                ImGui::EndTabItem();
            }
            state_->selectTab.clear();
            ImGui::EndTabBar();
        }
    } else {
        ImGui::TextWrapped("No layer: press \"add\" to make one.");
        drawStyleSettings();
    }
    ImGui::End();
}

void Editor::drawLayerList() {
    const auto& layers = doc_.style().layers;
    if (ImGui::Button("add")) {
        try {
            doc_.addLayer();
        } catch (const Error& e) {
            setError(e.what());
        }
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("A new layer above the selected one.");
    }
    ImGui::SameLine();
    if (ImGui::Button("duplicate") && doc_.selected() >= 0) {
        try {
            doc_.duplicateLayer(doc_.selected());
        } catch (const Error& e) {
            setError(e.what());
        }
    }
    ImGui::SameLine();
    if (ImGui::Button("delete") && doc_.selected() >= 0) {
        doc_.deleteLayer(doc_.selected());
    }
    ImGui::SameLine();
    if (ImGui::Button("copy col") && doc_.selected() >= 0) {
        doc_.copyRamp();
        setStatus("copied the colour profile of " +
                  doc_.style().layers[static_cast<std::size_t>(doc_.selected())].name);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Copy the selected layer's colour profile (ramp, offset, slope).");
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(!doc_.hasCopiedRamp());
    if (ImGui::Button("paste")) {
        doc_.pasteRamp();
    }
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
        ImGui::SetTooltip("Paste the copied colour profile onto every selected layer (Ctrl+click to select several).");
    }
    ImGui::Checkbox("modif all", &state_->modifyAll);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(state_->modifyMode == ModifyMode::Set
                              ? "While on, a parameter edited on the selected layer is SET to the same value on\n"
                                "every selected layer (Ctrl+click layers to select several)."
                              : "While on, a parameter edited on the selected layer changes every selected layer\n"
                                "by the same amount: the change is ADDED to each layer's own value.");
    }
    ImGui::SameLine();
    int mode = state_->modifyMode == ModifyMode::Set ? 0 : 1;
    ImGui::SetNextItemWidth(120);
    if (ImGui::Combo("##modifymode", &mode, "set value\0add change\0")) {
        state_->modifyMode = mode == 0 ? ModifyMode::Set : ModifyMode::Add;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "set value: the other selected layers get the same value.\n"
            "add change: they get the same change, added to their own value.");
    }

    ImGui::BeginChild("layer list", ImVec2(0, std::min(34.0f * static_cast<float>(layers.size()) + 8.0f, 250.0f)),
                      true);
    // Top of the list = top of the stack (the last layer).
    for (int row = 0; row < static_cast<int>(layers.size()); ++row) {
        const int i = static_cast<int>(layers.size()) - 1 - row;
        const Layer& L = layers[static_cast<std::size_t>(i)];
        ImGui::PushID(i);
        bool enabled = L.enabled;
        if (ImGui::Checkbox("##enabled", &enabled)) {
            doc_.setLayerEnabled(i, enabled);
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Show or hide this layer.");
        }
        ImGui::SameLine();
        const bool solo = doc_.solo() == i;
        if (solo) {
            ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.8f, 0.55f, 0.1f, 1.0f));
        }
        if (ImGui::SmallButton("S")) {
            doc_.setSolo(i);
        }
        if (solo) {
            ImGui::PopStyleColor();
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Solo: show only this layer in the view (not saved).");
        }
        ImGui::SameLine();
        if (state_->renaming == i) {
            ImGui::SetNextItemWidth(150);
            ImGui::SetKeyboardFocusHere();
            if (ImGui::InputText("##rename", state_->renameBuf.data(), state_->renameBuf.size(),
                                 ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll)) {
                doc_.renameLayer(i, state_->renameBuf.data());
                doc_.endEdit();
                state_->renaming = -1;
            } else if (ImGui::IsItemDeactivated()) {
                state_->renaming = -1;
            }
        } else {
            const std::string label = (L.name.empty() ? std::string("(unnamed)") : L.name) + "##name";
            if (ImGui::Selectable(label.c_str(), doc_.isSelected(i), ImGuiSelectableFlags_AllowDoubleClick,
                                  ImVec2(150, 0))) {
                doc_.select(i, ImGui::GetIO().KeyCtrl);
                if (ImGui::IsMouseDoubleClicked(0)) {
                    state_->renaming = i;
                    std::snprintf(state_->renameBuf.data(), state_->renameBuf.size(), "%s", L.name.c_str());
                }
            }
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip(
                    "Click to select, Ctrl+click to add to the selection, double-click to rename,\n"
                    "drag to reorder (top of the list = drawn last).");
            }
            if (ImGui::BeginDragDropSource()) {
                ImGui::SetDragDropPayload("PRIMSHADE_LAYER", &i, sizeof i);
                ImGui::Text("move %s", L.name.c_str());
                ImGui::EndDragDropSource();
            }
            if (ImGui::BeginDragDropTarget()) {
                if (const ImGuiPayload* p = ImGui::AcceptDragDropPayload("PRIMSHADE_LAYER")) {
                    int from = 0;
                    std::memcpy(&from, p->Data, sizeof from);
                    doc_.moveLayer(from, i);
                }
                ImGui::EndDragDropTarget();
            }
        }
        ImGui::SameLine();
        int blend = static_cast<int>(L.blend);
        ImGui::SetNextItemWidth(82);
        if (ImGui::Combo("##blend", &blend, kBlendNames.data(), static_cast<int>(kBlendNames.size()))) {
            doc_.edit("blend mode",
                      [&](Style& s) { s.layers[static_cast<std::size_t>(i)].blend = static_cast<BlendMode>(blend); });
            doc_.endEdit();
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("How this layer's colour combines with the layers below.");
        }
        ImGui::SameLine();
        if (L.opacity.isConstant()) {
            float op = static_cast<float>(L.opacity.constant());
            ImGui::SetNextItemWidth(-1);
            if (ImGui::SliderFloat("##opacity", &op, 0.0f, 1.0f, "%.2f")) {
                doc_.select(i, doc_.isSelected(i) && state_->modifyAll);
                doc_.setParam(ParamId::Opacity, op, state_->modifyAll, state_->modifyMode,
                              "opacity:" + std::to_string(i));
            }
            if (ImGui::IsItemDeactivatedAfterEdit()) {
                doc_.endEdit();
            }
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip("%s", editor::paramInfo(ParamId::Opacity).help);
            }
        } else {
            ImGui::TextDisabled("opacity: curve");
        }
        ImGui::PopID();
    }
    ImGui::EndChild();
}

void Editor::drawProfileTab(Layer& layer) {
    const RenderSettings settings =
        editor::renderSettingsFor(doc_, std::max(view_->width(), 1), std::max(view_->height(), 1));
    drawProfilePlot(doc_, layer, sceneFrameContext(view_->camera(), settings), state_->modifyAll, state_->modifyMode);
    const FrameContext ctx = viewContext(doc_, *view_);
    for (const editor::ParamInfo& info : editor::paramInfos()) {
        ImGui::PushID(info.key);
        const Param& p = editor::layerParam(layer, info.id);
        const std::string label = std::string(info.symbol) + (info.symbol[0] != '\0' ? "  " : "") + info.label;
        drawKeyButton(doc_, state_->anim, doc_.selected(), info.id, ctx);  // timeline.cpp
        ImGui::SameLine();
        if (p.isConstant()) {
            double v = p.constant();
            const double lo = info.min, hi = info.max;
            const std::string format = std::string(info.id == ParamId::Transition ? "%.2f" : "%.3f") + info.unit;
            ImGui::SetNextItemWidth(230);
            const ImGuiSliderFlags flags = info.id == ParamId::Transition ? ImGuiSliderFlags_Logarithmic : 0;
            if (ImGui::SliderScalar(label.c_str(), ImGuiDataType_Double, &v, &lo, &hi, format.c_str(), flags)) {
                doc_.setParam(info.id, v, state_->modifyAll, state_->modifyMode,
                              std::string("param:") + info.key + ":" + std::to_string(doc_.selected()));
            }
            if (ImGui::IsItemDeactivatedAfterEdit()) {
                doc_.endEdit();
            }
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip("%s (%s, from %g%s to %g%s)\n%s", info.label, info.key, info.min, info.unit, info.max,
                                  info.unit, info.help);
            }
        } else {
            drawKeyedSlider(doc_, state_->anim, doc_.selected(), info.id, label.c_str(), ctx, 230);  // timeline.cpp
        }
        ImGui::PopID();
    }
}

void Editor::drawColorTab(Layer& layer) {
    // The key button of the ramp (timeline.cpp); a keyed ramp is edited at the key there.
    const int key = drawRampKeyButton(doc_, state_->anim, doc_.selected(), viewContext(doc_, *view_));
    layer = doc_.style().layers[static_cast<std::size_t>(doc_.selected())];
    drawRampEditor(doc_, layer, state_->selectedStop, key);
}

void Editor::drawLightTab(Layer& layer) {
    const int sel = doc_.selected();
    float col[3] = {static_cast<float>(layer.light.color.r), static_cast<float>(layer.light.color.g),
                    static_cast<float>(layer.light.color.b)};
    if (ImGui::ColorEdit3("light col", col)) {
        doc_.edit(
            "light colour",
            [&](Style& s) {
                s.layers[static_cast<std::size_t>(sel)].light.color = pickedColor(col[0], col[1], col[2]);
            },
            "lightcol:" + std::to_string(sel));
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc_.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour of this layer's light: it tints the whole colour profile.");
    }
    int space = static_cast<int>(layer.light.space);
    ImGui::TextUnformatted("light space:");
    ImGui::SameLine();
    ImGui::TextUnformatted(kSpaceNames[space]);
    const bool fixed = layer.light.space == LightSpace::View;
    if (ImGui::Button(fixed ? "fixed light: on (follows the camera)" : "fixed light: off (stays in the scene)")) {
        doc_.toggleFixedLight(sel, view_->camera().worldToCamera, view_->objectToWorld());
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "On: the light turns with the camera, so the lit side stays the same on screen.\n"
            "Off: the light stays put in the scene while you orbit.\n"
            "Switching keeps the direction the light has on screen now.");
    }
    if (ImGui::Combo("space", &space, kSpaceNames.data(), static_cast<int>(kSpaceNames.size()))) {
        doc_.edit("light space", [&](Style& s) {
            s.layers[static_cast<std::size_t>(sel)].light.space = static_cast<LightSpace>(space);
        });
        doc_.endEdit();
    }
    // Direction as azimuth and elevation (the file keeps them as angles once edited here).
    double az = 0, el = 0;
    bool constant = true;
    if (const auto* v = std::get_if<Vec3d>(&layer.light.direction)) {
        const Vec3d d = normalized(*v);
        el = std::asin(std::clamp(d[1], -1.0, 1.0)) * 180.0 / std::numbers::pi;
        az = std::atan2(d[0], d[2]) * 180.0 / std::numbers::pi;
    } else {
        const auto& ae = std::get<AzimuthElevation>(layer.light.direction);
        constant = ae.azimuth.isConstant() && ae.elevation.isConstant();
        if (constant) {
            az = ae.azimuth.constant();
            el = ae.elevation.constant();
        }
    }
    if (constant) {
        const double azLo = -180, azHi = 180, elLo = -90, elHi = 90;
        bool changed = ImGui::SliderScalar("azimuth", ImGuiDataType_Double, &az, &azLo, &azHi, "%.1f°");
        const bool endA = ImGui::IsItemDeactivatedAfterEdit();
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Turns the light around the up axis (0°: from the front, 90°: from the right).");
        }
        changed |= ImGui::SliderScalar("elevation", ImGuiDataType_Double, &el, &elLo, &elHi, "%.1f°");
        const bool endE = ImGui::IsItemDeactivatedAfterEdit();
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Raises the light above (positive) or below (negative) the horizon.");
        }
        if (changed) {
            doc_.edit(
                "light direction",
                [&](Style& s) {
                    Light& l = s.layers[static_cast<std::size_t>(sel)].light;
                    l.direction = directionFromAngles(az, el);
                    l.anchor.reset();
                },
                "lightdir:" + std::to_string(sel));
        }
        if (endA || endE) {
            doc_.endEdit();
        }
    } else {
        ImGui::TextDisabled("direction: driven by curves (edit them in the style file)");
    }
    ImGui::Separator();
    if (ImGui::Button(state_->snapArmed == State::Snap::Once ? "snap: click on the model..." : "snap")) {
        state_->snapArmed = state_->snapArmed == State::Snap::Once ? State::Snap::Off : State::Snap::Once;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "Then click on the model: the light turns so that this primitive's centre\n"
            "(its highlight, or the middle of its lit area) sits on the point you clicked.");
    }
    ImGui::SameLine();
    bool autoSnap = layer.light.anchor.has_value() || state_->snapArmed == State::Snap::Auto;
    if (ImGui::Checkbox("auto snap", &autoSnap)) {
        if (autoSnap) {
            state_->snapArmed = State::Snap::Auto;
        } else {
            state_->snapArmed = State::Snap::Off;
            try {
                const RenderSettings settings = editor::renderSettingsFor(doc_, view_->width(), view_->height());
                editor::releaseAnchor(doc_, sel, sceneFrameContext(view_->camera(), settings));
            } catch (const Error& e) {
                setError(e.what());
            }
        }
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "Click on the model: the primitive stays on that surface point while the camera\n"
            "or the object moves (the style file keeps light.anchor).");
    }
    if (layer.light.anchor) {
        ImGui::Text("anchored at (%.3f, %.3f, %.3f)", layer.light.anchor->point[0], layer.light.anchor->point[1],
                    layer.light.anchor->point[2]);
    }
}

void Editor::drawStyleSettings() {
    const Style& s = doc_.style();
    float bg[3] = {static_cast<float>(s.background.color.r), static_cast<float>(s.background.color.g),
                   static_cast<float>(s.background.color.b)};
    if (ImGui::ColorEdit3("bg col", bg)) {
        doc_.edit(
            "background colour", [&](Style& st) { st.background.color = pickedColor(bg[0], bg[1], bg[2]); }, "bgcol");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc_.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour behind the model.");
    }
    bool trans = s.background.transparent;
    if (ImGui::Checkbox("trans bg", &trans)) {
        doc_.edit("transparent background", [&](Style& st) { st.background.transparent = trans; });
        doc_.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("A transparent background: checkers in the view, an RGBA PNG when exported.");
    }
    float base[3] = {static_cast<float>(s.base.r), static_cast<float>(s.base.g), static_cast<float>(s.base.b)};
    if (ImGui::ColorEdit3("base col", base)) {
        doc_.edit(
            "base colour", [&](Style& st) { st.base = pickedColor(base[0], base[1], base[2]); }, "basecol");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc_.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour under the first layer.");
    }
    int space = static_cast<int>(s.blendSpace);
    if (ImGui::Combo("blend space", &space, kBlendSpaceNames.data(), static_cast<int>(kBlendSpaceNames.size()))) {
        doc_.edit("blend space", [&](Style& st) { st.blendSpace = static_cast<BlendSpace>(space); });
        doc_.endEdit();
    }
    int source = static_cast<int>(s.curvature.source);
    if (ImGui::Combo("curvature", &source, kCurvatureNames.data(), static_cast<int>(kCurvatureNames.size()))) {
        doc_.edit("curvature source", [&](Style& st) { st.curvature.source = static_cast<CurvatureSource>(source); });
        doc_.endEdit();
    }
    double scale = s.curvature.scale;
    const double lo = 0, hi = 10;
    if (ImGui::SliderScalar("curvature scale", ImGuiDataType_Double, &scale, &lo, &hi, "%.2f")) {
        doc_.edit(
            "curvature scale", [&](Style& st) { st.curvature.scale = scale; }, "curvscale");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc_.endEdit();
    }
}

void Editor::renderViewIfNeeded(int w, int h) {
    if (options_.fixedViewSize) {
        w = options_.fixedViewSize->first;
        h = options_.fixedViewSize->second;
    }
    w = std::max(w, 16);
    h = std::max(h, 16);
    if (doc_.mesh() == nullptr) {
        return;
    }
    if (drawnMesh_ != doc_.meshRevision()) {
        try {
            view_->setMesh(*doc_.mesh(), doc_.framing());
        } catch (const Error& e) {
            setError(e.what());
        }
        drawnMesh_ = doc_.meshRevision();
        drawnRevision_ = ~0ull;
    }
    // A new time redraws only a style that changes with time (playback of a static style draws nothing).
    const bool timeMoved = state_->drawnTime != doc_.timeline.time() && editor::dependsOnTime(doc_.style());
    const OrbitParams& cam = doc_.view.camera;
    const OrbitParams& was = state_->drawnCamera;
    const bool cameraMoved = cam.azimuthDeg != was.azimuthDeg || cam.elevationDeg != was.elevationDeg ||
                             cam.distanceRadii != was.distanceRadii || cam.fovYDeg != was.fovYDeg ||
                             doc_.view.pan != state_->drawnPan;
    if (drawnRevision_ == doc_.revision() && drawnView_ == doc_.viewRevision() && drawnW_ == w && drawnH_ == h &&
        !timeMoved && !state_->edgesPending) {
        return;
    }
    state_->drawnCamera = cam;
    state_->drawnPan = doc_.view.pan;
    state_->drawnTime = doc_.timeline.time();
    drawnRevision_ = doc_.revision();
    drawnView_ = doc_.viewRevision();
    drawnW_ = w;
    drawnH_ = h;
    try {
        RenderSettings settings = editor::renderSettingsFor(doc_, w, h);
        // While the camera moves (a drag, a wheel turn, the orbit benchmark) the G-buffer is
        // rasterised with one coverage sample: the coverage pass costs as much again as the
        // G-buffer on a software rasteriser. The first frame after it stops draws the
        // anti-aliased silhouettes of `render` (the same pixels as an export).
        state_->edgesPending = cameraMoved && settings.coverageSamples > 1;
        if (state_->edgesPending) {
            settings.coverageSamples = 1;
            framesWanted_ = std::max(framesWanted_, 2);
        }
        ViewOptions options;
        if (inspectingAovs()) {  // sci mode u and I: the engine's AOVs at the view's size
            options.aovs = true;
            settings.samples = 1;
        }
        // Anchored lights (auto snap) solved for this camera (core/anchor.hpp).
        const FrameContext ctx = sceneFrameContext(sceneCamera(view_->objectSphere(), settings), settings);
        lastFrame_ = view_->render(editor::withAnchorsSolved(doc_.viewStyle(), ctx), settings, options);
        ++viewFrames_;
    } catch (const Error& e) {
        setError(e.what());
    }
}

void Editor::drawView() {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + kPanelWidth, vp->WorkPos.y));
    ImGui::SetNextWindowSize(ImVec2(vp->WorkSize.x - kPanelWidth, vp->WorkSize.y));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin("view", nullptr,
                 ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
    ImGui::PopStyleVar();
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const float statusHeight = ImGui::GetTextLineHeightWithSpacing() + 4;
    const int w = static_cast<int>(avail.x), h = static_cast<int>(avail.y - statusHeight - kTimelineHeight);
    renderViewIfNeeded(w, h);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const ImVec2 size(static_cast<float>(std::max(w, 1)), static_cast<float>(std::max(h, 1)));
    if (view_->texture() != 0) {
        // Shown at the size rendered (the benchmarks' fixed size may differ from the panel).
        const float sx =
            std::min(size.x / static_cast<float>(view_->width()), size.y / static_cast<float>(view_->height()));
        const float scale = options_.fixedViewSize ? std::min(sx, 1.0f) : 1.0f;
        // The view is opaque (the checkerboard of a transparent background is in its pixels):
        // drawn without blending, on a window without a background of its own, so that a
        // software rasteriser fills those pixels once and reads none back.
        ImDrawList* draw = ImGui::GetWindowDrawList();
        draw->AddCallback([](const ImDrawList*, const ImDrawCmd*) { gl::setBlending(false); }, nullptr);
        ImGui::Image(textureId(view_->texture()),
                     ImVec2(static_cast<float>(view_->width()) * scale, static_cast<float>(view_->height()) * scale),
                     ImVec2(0, 1), ImVec2(1, 0));
        draw->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
        ImGui::SetCursorScreenPos(origin);
        // Anchored lights as pins (curves.cpp); hidden ones hollow where the G-buffer is at hand.
        const Style& style = doc_.style();
        if (std::any_of(style.layers.begin(), style.layers.end(),
                        [](const Layer& L) { return L.enabled && L.light.anchor; })) {
            drawAnchorPins(style, view_->camera(), view_->objectToWorld(),
                           doc_.view.samples == 1 ? view_->gbuffer() : nullptr, view_->width(), view_->height(), origin,
                           scale, doc_.selected());
        }
        drawViewTools(origin.x, origin.y, scale);
    }
    ImGui::InvisibleButton(
        "view area", size,
        ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
    const ImGuiIO& io = ImGui::GetIO();
    // The depth and facing under the cursor, for keys on those drivers (animation.hpp).
    const int sel = doc_.selected();
    const bool perPixel =
        sel >= 0 && sel < static_cast<int>(doc_.style().layers.size()) &&
        (keyedPerPixel(doc_.style().layers[static_cast<std::size_t>(sel)]) || state_->anim.showCurves);
    if (perPixel && ImGui::IsItemHovered() && !ImGui::IsItemActive() &&
        (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
        const float s = options_.fixedViewSize ? std::min(std::min(size.x / static_cast<float>(view_->width()),
                                                                   size.y / static_cast<float>(view_->height())),
                                                          1.0f)
                                               : 1.0f;
        if (const GBuffer* g = view_->gbuffer()) {
            if (auto sample = editor::sampleCursor(*g, static_cast<int>((io.MousePos.x - origin.x) / s),
                                                   static_cast<int>((io.MousePos.y - origin.y) / s), doc_.style(),
                                                   viewContext(doc_, *view_))) {
                state_->anim.cursor = sample;
            }
        }
    }
    if (state_->snapArmed != State::Snap::Off && ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const float scale = options_.fixedViewSize ? std::min(std::min(size.x / static_cast<float>(view_->width()),
                                                                       size.y / static_cast<float>(view_->height())),
                                                              1.0f)
                                                   : 1.0f;
        snapAt(static_cast<int>((io.MousePos.x - origin.x) / scale),
               static_cast<int>((io.MousePos.y - origin.y) / scale));
    } else if (ImGui::IsItemActive() && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) {
        if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !io.KeyShift) {
            doc_.view.camera.azimuthDeg = std::fmod(doc_.view.camera.azimuthDeg - 0.4 * io.MouseDelta.x, 360.0);
            doc_.view.camera.elevationDeg =
                std::clamp(doc_.view.camera.elevationDeg + 0.4 * io.MouseDelta.y, -89.0, 89.0);
        } else {
            // Pan in the view plane: one pixel moves the orbit centre by one pixel's size there.
            const Camera& cam = view_->camera();
            const double pixel = 2.0 * cam.distance * std::tan(cam.fovY / 2) / std::max(size.y, 1.0f);
            const Mat4d& m = cam.worldToCamera;
            for (std::size_t i = 0; i < 3; ++i) {
                doc_.view.pan[i] += -io.MouseDelta.x * pixel * m[i][0] + io.MouseDelta.y * pixel * m[i][1];
            }
        }
        doc_.touchView();
    }
    if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) {
        const double radius = std::max(view_->objectSphere().radius, 1e-9);
        const double d = doc_.view.camera.distanceRadii.value_or(view_->camera().distance / radius);
        doc_.view.camera.distanceRadii = std::clamp(d * std::pow(0.9, io.MouseWheel), 1.05, 1000.0);
        doc_.touchView();
    }
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        doc_.view.camera.distanceRadii.reset();
        doc_.view.pan = {0, 0, 0};
        doc_.touchView();
    }
    // Status bar.
    ImGui::SetCursorScreenPos(ImVec2(origin.x + 6, origin.y + size.y + 2));
    if (!message_.empty()) {
        ImGui::TextColored(messageIsError_ ? ImVec4(1.0f, 0.35f, 0.3f, 1.0f) : ImVec4(0.7f, 0.9f, 0.7f, 1.0f), "%s",
                           message_.c_str());
        ImGui::SameLine();
    }
    if (perPixel && state_->anim.cursor) {
        ImGui::TextDisabled("depth %.3f, facing %.3f  |", state_->anim.cursor->depth, state_->anim.cursor->facing);
        ImGui::SameLine();
    }
    ImGui::TextDisabled("drag: orbit, right drag: pan, wheel: zoom, F: frame all, H: help  |  %s, %dx%d, %s",
                        lastFrame_.path.c_str(), view_->width(), view_->height(), view_->rendererName().c_str());
    // The timeline strip under the status line (timeline.cpp).
    ImGui::SetCursorScreenPos(ImVec2(origin.x + 6, origin.y + size.y + statusHeight + 2));
    drawTimeline(doc_, state_->anim, size.x - 12);
    ImGui::End();
}

void Editor::snapAt(int px, int py) {
    const bool keep = state_->snapArmed == State::Snap::Auto;
    state_->snapArmed = State::Snap::Off;
    const GBuffer* g = view_->gbuffer();
    if (g == nullptr || px < 0 || py < 0 || px >= g->width || py >= g->height) {
        setError("snap: click on the model");
        return;
    }
    const std::size_t i =
        static_cast<std::size_t>(py) * static_cast<std::size_t>(g->width) + static_cast<std::size_t>(px);
    if (!(g->a[i] > 0.0f) || !g->hasPosition()) {
        setError("snap: there is no surface under the cursor");
        return;
    }
    try {
        const RenderSettings settings = editor::renderSettingsFor(doc_, view_->width(), view_->height());
        const FrameContext ctx = sceneFrameContext(view_->camera(), settings);
        const Vec3d T = g->hasTangent() ? Vec3d{g->tx[i], g->ty[i], g->tz[i]} : Vec3d{0, 0, 0};
        const SnapResult r = editor::snapLayer(doc_, doc_.selected(), ctx, {g->px[i], g->py[i], g->pz[i]},
                                               {g->nx[i], g->ny[i], g->nz[i]}, T, keep);
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s at (%.3f, %.3f, %.3f)%s", keep ? "auto snap" : "snapped", r.anchor.point[0],
                      r.anchor.point[1], r.anchor.point[2], r.solution.converged ? "" : " (closest direction found)");
        setStatus(buf);
    } catch (const Error& e) {
        setError(e.what());
    }
}

void Editor::drawDialogs() {
    State& st = *state_;
    const char* title = nullptr;
    switch (st.dialog) {
        case State::Dialog::None: return;
        case State::Dialog::OpenStyle: title = "Open style"; break;
        case State::Dialog::SaveAs: title = "Save style as"; break;
        case State::Dialog::OpenMesh: title = "Open mesh"; break;
        case State::Dialog::Export: title = "Export PNG"; break;
        case State::Dialog::Unsaved: title = "Unsaved changes"; break;
    }
    if (!st.dialogOpened) {
        ImGui::OpenPopup(title);
        st.dialogOpened = true;
        if (st.dialog == State::Dialog::OpenStyle || st.dialog == State::Dialog::OpenMesh) {
            st.pathBuf[0] = '\0';
        }
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x / 2, vp->WorkPos.y + vp->WorkSize.y / 3),
                            ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
        st.dialog = State::Dialog::None;
        return;
    }
    const auto close = [&] {
        st.dialog = State::Dialog::None;
        ImGui::CloseCurrentPopup();
    };
    if (st.dialog == State::Dialog::Unsaved) {
        ImGui::Text("%s has unsaved changes.",
                    doc_.stylePath().empty() ? "The style" : doc_.stylePath().filename().string().c_str());
        const auto proceed = [&] {
            close();
            if (st.after == State::After::Quit) {
                quit_ = true;
            } else if (st.after == State::After::OpenStyle) {
                openStyle(st.afterArg);
            }
            st.after = State::After::Nothing;
        };
        if (ImGui::Button("Save")) {
            if (doc_.stylePath().empty()) {
                close();
                saveAs();
            } else {
                doSave();
                if (!doc_.dirty()) {
                    proceed();
                }
            }
        }
        ImGui::SameLine();
        if (ImGui::Button("Discard changes")) {
            doc_.removeRecovery();
            proceed();
        }
        ImGui::SameLine();
        if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
            st.after = State::After::Nothing;
            close();
        }
        ImGui::EndPopup();
        return;
    }
    if (st.dialog == State::Dialog::Export) {
        ImGui::InputText("file", st.exportBuf.data(), st.exportBuf.size());
        ImGui::InputInt2("size", st.exportSize);
        ImGui::TextDisabled("the view's camera, through primshade render's code path");
    } else {
        if (ImGui::IsWindowAppearing()) {
            ImGui::SetKeyboardFocusHere();
        }
        ImGui::SetNextItemWidth(520);
        ImGui::InputText("path", st.pathBuf.data(), st.pathBuf.size());
        if (st.dialog == State::Dialog::OpenStyle && !st.recent->items().empty()) {
            ImGui::TextDisabled("recent:");
            for (const std::string& r : st.recent->items()) {
                if (ImGui::Selectable(r.c_str())) {
                    std::snprintf(st.pathBuf.data(), st.pathBuf.size(), "%s", r.c_str());
                }
            }
        }
        if (st.dialog == State::Dialog::OpenMesh) {
            ImGui::TextDisabled(
                "OBJ, PLY, STL, OFF, glTF/GLB, FBX, Collada, 3DS, Blender; or drop files on the window");
        }
    }
    const bool enter = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter));
    if (ImGui::Button("OK") || enter) {
        const std::string path = st.pathBuf.data();
        switch (st.dialog) {
            case State::Dialog::OpenStyle:
                close();
                dropFiles({path});
                break;
            case State::Dialog::OpenMesh:
                close();
                openMeshes({path});
                break;
            case State::Dialog::SaveAs:
                try {
                    doc_.save(path);
                    st.recent->add(path);
                    setStatus("saved " + path);
                    close();
                    if (st.after == State::After::Quit) {
                        quit_ = true;
                    }
                } catch (const Error& e) {
                    setError(e.what());
                }
                break;
            case State::Dialog::Export:
                try {
                    if (!exporter_) {
                        exporter_ = std::make_unique<SceneRenderer>(context_);
                    }
                    if (exporterMesh_ != doc_.meshRevision()) {
                        exporter_->setMesh(*doc_.mesh(), doc_.framing());
                        exporterMesh_ = doc_.meshRevision();
                    }
                    editor::exportPng(*exporter_, doc_, st.exportBuf.data(), st.exportSize[0], st.exportSize[1]);
                    setStatus(std::string("exported ") + st.exportBuf.data());
                    close();
                } catch (const Error& e) {
                    setError(e.what());
                }
                drawnRevision_ = ~0ull;  // the export used the context
                break;
            default: close();
        }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) {
        st.after = State::After::Nothing;
        close();
    }
    ImGui::EndPopup();
}

void Editor::drawShapeInfo() {
    State& st = *state_;
    if (doc_.mesh() == nullptr) {
        return;
    }
    if (st.shapeMesh != doc_.meshRevision()) {
        st.shape = editor::shapeInfo(*doc_.mesh(), 40);
        st.shapeMesh = doc_.meshRevision();
    }
    const editor::ShapeInfo& info = *st.shape;
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + kPanelWidth + 20, vp->WorkPos.y + 20), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(420, 0), ImGuiCond_Appearing);
    ImGui::Begin("shape info", &st.showShapeInfo);
    const std::string source = doc_.meshSources().empty() ? std::string("builtin:scene") : doc_.meshSources().front();
    ImGui::TextWrapped("%s", source.c_str());
    ImGui::TextUnformatted(
        (plural(info.vertices, "vertex", "vertices") + ", " + plural(info.triangles, "triangle", "triangles")).c_str());
    ImGui::Text("bounds (%.3g, %.3g, %.3g) to (%.3g, %.3g, %.3g)", info.boundsMin[0], info.boundsMin[1],
                info.boundsMin[2], info.boundsMax[0], info.boundsMax[1], info.boundsMax[2]);
    ImGui::Text("bounding radius R = %.4g", info.radius);
    ImGui::Text("curvature κ (× R): %.3g to %.3g", info.curvatureMin, info.curvatureMax);
    drawCurvatureHistogram(info);  // tools.cpp (with its tooltip)
    ImGui::Text("tangents: from %s", info.tangentSource.c_str());
    ImGui::End();
}

void Editor::drawHelp() {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x - 20, vp->WorkPos.y + 20), ImGuiCond_Always,
                            ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowBgAlpha(0.9f);
    ImGui::Begin("keyboard shortcuts", &state_->showHelp, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
    const char* const rows[][2] = {
        {"drag in the view", "orbit"},
        {"right drag, Shift+drag", "pan"},
        {"mouse wheel", "zoom"},
        {"F, double-click", "frame all"},
        {"Ctrl+Z", "undo"},
        {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
        {"Ctrl+O", "open a style"},
        {"Ctrl+S, Ctrl+Shift+S", "save, save as"},
        {"Ctrl+E", "export PNG"},
        {"Ctrl+D", "duplicate the layer"},
        {"Delete", "delete the layer"},
        {"Ctrl+C, Ctrl+V", "copy, paste the colour profile"},
        {"Ctrl+click a layer", "select several (modif all, paste)"},
        {"double-click a layer", "rename"},
        {"W, G", "wireframe, light gizmos"},
        {"B", "show the BADF grids"},
        {"I", "sci mode: n, κ, u, I, off"},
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
