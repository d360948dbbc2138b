// The editor's panels (internal to primshade::editor_ui). One file and one free function
// per panel, each with its own small state struct, in the style of the Dear ImGui demo's
// ShowExampleApp*; they share one per-frame EditorContext that Editor::draw builds:
//
//   layer_list.cpp   the "shading layers" window: the layer list and the tabs
//   material_list.cpp the scene's materials and the style each uses (SPEC §4c)
//   profile_tab.cpp  the profile plot and the parameter sliders
//   color_tab.cpp    the ramp editor
//   light_tab.cpp    the light's colour, space, direction and snap
//   style_tab.cpp    the style-wide settings (background, base, blend space, curvature)
//   view_panel.cpp   the 3D view (ViewKey decides when it is drawn again), the status bar
//   tools.cpp        the view tools: BADF window, wireframe, light gizmos, sci mode
//   timeline.cpp     the timeline strip, the key buttons, keyed sliders
//   curves.cpp       the curve editor and the pins of anchored lights
//   menus.cpp        the menu bar, the shortcuts and the help window
//   dialogs.cpp      the modal dialogs (open, save as, export, unsaved changes) and the
//                    file actions behind them
//   import_matcap.cpp  File > Import MatCap: its dialog and the fit's progress bar
//   shape_info.cpp   the shape info window
#pragma once

#include <imgui.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/editor/badf.hpp"
#include "primshade/editor/commands.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/folder.hpp"
#include "primshade/editor/inspect.hpp"
#include "primshade/editor/keys.hpp"
#include "primshade/editor/matcap_import.hpp"
#include "primshade/editor/shape_info.hpp"
#include "primshade/editor_ui/editor_ui.hpp"
#include "primshade/gl/overlay.hpp"
#include "primshade/render/view.hpp"

namespace primshade::editor_ui {

inline constexpr float kPanelWidth = 430.0f;  // the layer panel; the view fills the rest

// ImGui's OpenGL backend takes the GL texture name as its ImTextureID (a void*).
ImTextureID textureId(unsigned texture);

// The status bar's message and the host's frame requests.
struct Status {
    std::string message;
    bool isError = false;
    int framesWanted = 3;  // the UI needs this many more frames (ImGui settles in two)
    bool quit = false;
    bool redrawView = false;  // the GL context was used by something else (an export)

    void wantFrames(int n = 2) { framesWanted = std::max(framesWanted, n); }
    void error(const std::string& text) {
        message = text;
        isError = true;
        wantFrames();
    }
    void info(const std::string& text) {
        message = text;
        isError = false;
        wantFrames();
    }
};

// "modif all": how an edit of the selected layer applies to the other selected layers.
struct ModifyOptions {
    bool all = false;
    editor::ModifyMode mode = editor::ModifyMode::Set;
};

// The light tab's snap button armed: the next click in the view snaps the light.
enum class SnapArm { Off, Once, Auto };

// What the animation panels remember between frames.
struct AnimationUi {
    bool showCurves = false;
    editor::ParamId curveParam = editor::ParamId::Cutoff;  // the curve editor's parameter
    int selectedKey = -1;
    bool dragging = false;
    std::optional<editor::CursorSample> cursor;  // the depth and facing last under the cursor
};

// The floating windows that can be open.
struct Windows {
    bool help = false;
    bool shapeInfo = false;
    bool camera = false;  // View > Camera (camera_window.cpp)
};

// The modal dialog shown (one at a time) and what happens after "Unsaved changes".
struct Dialogs {
    enum class Kind { None, OpenStyle, SaveAs, OpenMesh, Export, Unsaved, ImportMatcap, FitProgress };
    enum class After { Nothing, Quit, OpenStyle, New, Preset, ImportMatcap };
    Kind shown = Kind::None;
    bool opened = false;  // ImGui::OpenPopup was called for it
    After after = After::Nothing;
    std::string afterPath;  // After::OpenStyle's file, After::Preset's preset
    // The folder the file dialogs show (editor/folder.hpp): the style file's, or the one
    // last used while the style is untitled. Names typed are relative to it.
    editor::FileBrowser browser;
    std::filesystem::path lastFolder;
    std::array<char, 1024> path{};
    std::array<char, 1024> exportPath{};
    int exportSize[2] = {1920, 1080};
    std::unique_ptr<render::SceneRenderer> exporter;  // made on the first export
    std::uint64_t exporterMesh = ~0ull;

    void show(Kind kind) {
        shown = kind;
        opened = false;
    }
};

// File > Import MatCap (import_matcap.cpp): the file and settings the dialog shows, and the
// fit running in the background.
struct MatcapImportUi {
    editor::MatcapImport job;
    std::array<char, 1024> path{};
    int layers = 6;
    int size = 256;
};

// What the panels share for one frame, built once per frame by Editor (editor_ui.cpp).
struct EditorContext {
    editor::Document& doc;
    render::ViewRenderer& view;
    gl::Context& gl;
    const editor::Commands& commands;  // the menus, the shortcuts and the help draw from it
    const EditorOptions& options;
    Status& status;
    editor::RecentFiles& recent;
    Dialogs& dialogs;
    Windows& windows;
    AnimationUi& anim;
    ModifyOptions& modify;
    SnapArm& snap;
    MatcapImportUi& matcap;
    // The frame the view shows (its camera, the time, the depth range of its scene): the
    // profile plot, the key buttons, the curve editor and the cursor sample all use it.
    FrameContext frame;
};

// The frame context of the view as last drawn (with the scene's depth range once a mesh is set).
FrameContext viewFrameContext(const editor::Document& doc, const render::ViewRenderer& view);

// The ImGui item just drawn (a slider, a colour edit, a text field, a dragged handle) as one
// document interaction (Document::beginInteraction), the editor's only way to make a drag
// one undo step: activating it begins the interaction named `undoLabel` (none when null),
// apply() runs when `changed` (a live preview, no undo entry), deactivating it commits one
// undo step (none when nothing changed). Escape while it is held cancels: the document goes
// back to where the drag began and the item lets go. Returns `changed` (false once cancelled).
bool trackInteraction(editor::Document& doc, const char* undoLabel, bool changed = false,
                      const std::function<void()>& apply = {});
// A value slider (widgets.hpp) as one interaction: each change calls apply(value).
bool editSlider(editor::Document& doc, const char* undoLabel, const char* label, double* value, double lo, double hi,
                const char* format, ImGuiSliderFlags flags, const std::function<void(double)>& apply);

// --- material_list.cpp -----------------------------------------------------------------
struct MaterialListUi {
    std::uint64_t mesh = ~0ull;                  // the mesh revision the swatches are of
    std::vector<std::array<float, 3>> swatches;  // editor::materialSwatches
};
// The scene's materials (SPEC §4c) at the top of the layer panel: nothing when the mesh has
// no named material, or one plain material and the style no "materials". Selecting one makes the layers below those of
// the style it uses.
void drawMaterialList(EditorContext& ed, MaterialListUi& ui);

// --- layer_list.cpp --------------------------------------------------------------------
struct LayerPanelUi {
    MaterialListUi materials;
    int renaming = -1;  // the layer whose name is being typed
    std::array<char, 256> renameBuf{};
    std::string selectTab;    // a tab to bring to the front on the next frame
    int selectedStop = 0;     // the colour tab's ramp stop
    int selectedLineSet = 0;  // the lines tab's line set
};
// The "shading layers" window: the layer list and the selected layer's tabs.
void drawLayerPanel(EditorContext& ed, LayerPanelUi& ui);

// --- the tabs (profile_tab.cpp, color_tab.cpp, light_tab.cpp, style_tab.cpp) ----------
void drawProfileTab(EditorContext& ed, const Layer& layer);
void drawColorTab(EditorContext& ed, int& selectedStop);
void drawLightTab(EditorContext& ed, const Layer& layer);
// Its cast shadows (SPEC §3b): the "casts shadows" toggle, softness and strength.
void drawShadowControls(EditorContext& ed, const Layer& layer);
void drawStyleTab(EditorContext& ed);
// The lines tab (lines_tab.cpp): the style's ink line sets (SPEC §6b).
void drawLinesTab(EditorContext& ed, int& selectedLineSet);

// The profile plot: I(u) over u in [0°, 180°] on the ramp's colours K(u), with the
// fall-off f and the cut-off c as handles that can be dragged.
void drawProfilePlot(EditorContext& ed, const Layer& layer);

// The colour tab: the ramp editor (stops, colour and alpha, interpolation, domain,
// Offset and Slope). `selectedStop` is the stop being edited. A keyed ramp is edited at
// key `rampKey` (editor::editRampKey keeps the keys' stop counts equal); -1: not editable.
void drawRampEditor(editor::Document& doc, const Layer& layer, int& selectedStop, int rampKey = -1);

// --- tools.cpp ---------------------------------------------------------------------------
// One BADF grid (the whole style, or the selected layer alone) and what it was made from.
struct BadfCache {
    std::unique_ptr<gl::Texture> texture;
    std::uint64_t revision = ~0ull;
    int layer = -2;
    editor::BadfSettings settings;
    editor::BadfGrid grid;
    std::string error;
};

struct ViewToolsUi {
    BadfCache whole, layer;
    int badfComputations = 0;
    std::vector<unsigned char> bytes;

    std::unique_ptr<gl::WireframeOverlay> wire;
    std::uint64_t wireMesh = ~0ull;
    Mat4d wireView{}, wireProjection{};
    int wireW = 0, wireH = 0;

    int dragging = -1;  // the layer whose gizmo is being dragged
    bool dragFront = true;

    std::unique_ptr<gl::Texture> inspectTexture;
    editor::Inspection inspection;
    int inspectFrame = -1;
    editor::InspectChannel inspectChannel = editor::InspectChannel::None;
    int inspectLayer = -2;
};

bool inspecting(const editor::Document& doc);
bool inspectingAovs(const editor::Document& doc);  // sci mode u or I: the view renders AOVs
// A view tool by the name the host's --show uses ("badf", "sci-n", ...): false when unknown.
bool showTool(editor::Document& doc, const std::string& what);
void drawViewToolsMenu(EditorContext& ed);
// Over the view image at (x0, y0), `scale` screen pixels per view pixel; `viewFrame`
// counts the view's renders (the inspection image follows them).
void drawViewTools(EditorContext& ed, ViewToolsUi& t, float x0, float y0, float scale, int viewFrame);
void drawBadfWindow(EditorContext& ed, ViewToolsUi& t);

// --- view_panel.cpp ----------------------------------------------------------------------
// What a view frame shows: the view is rendered again when the key changes.
struct ViewKey {
    std::uint64_t revision = ~0ull;      // Document::revision
    std::uint64_t viewRevision = ~0ull;  // Document::viewRevision: view settings, selection, solo, time
    std::uint64_t mesh = ~0ull;          // Document::meshRevision (a new pose of an animated scene)
    int width = 0, height = 0;
    OrbitParams camera;  // also in viewRevision; kept to tell a camera move (hard edges while moving)
    Vec3d pan{0, 0, 0};
    bool operator==(const ViewKey&) const = default;
};

// The view image's copy into the window (the draw callback's data: it runs after the panels).
struct ViewBlit {
    unsigned texture = 0;
    int width = 0, height = 0;
    int x = 0, y = 0;  // top left, ImGui's screen pixels
};

struct ViewPanelUi {
    ViewKey drawn;  // revision ~0: draw again
    std::uint64_t meshOnGpu = ~0ull;
    // The last frame's silhouettes were drawn hard (the camera moved): the next frame
    // draws their anti-aliased coverage.
    bool edgesPending = false;
    render::ViewFrameInfo lastFrame;
    int frames = 0;
    int panelWidth = 0, panelHeight = 0;  // the view's space in the last frame
    ViewToolsUi tools;
    ViewBlit blit;
};
void drawViewPanel(EditorContext& ed, ViewPanelUi& ui, const EditorOptions& options);

// --- timeline.cpp --------------------------------------------------------------------------
// The driver values the key buttons key at now.
editor::DriverPositions driverPositions(const editor::Document& doc, const AnimationUi& ui);

// The timeline strip (play and pause, the frame slider, the range, fps, the curve editor
// toggle), `width` wide at the cursor. Marks the selected layer's time keys on the slider
// (parameters, light angles, the keyed ramp).
void drawTimeline(editor::Document& doc, AnimationUi& ui, float width);
inline constexpr float kTimelineHeight = 34.0f;

// The key button of parameter `id` of layer `layer`: a diamond, filled when the parameter
// has a key at the current driver value (the time, or the depth or facing under the
// cursor), outlined in yellow when it is keyed elsewhere, grey when constant. A click adds
// a key there or deletes it; a right click opens the curve editor on the parameter.
void drawKeyButton(editor::Document& doc, AnimationUi& ui, int layer, editor::ParamId id, const FrameContext& ctx);

// The colour tab's key button for the layer's ramp (as drawKeyButton), with the keys of a
// keyed ramp as buttons that go to them (time). Returns the key at the current driver
// value (the one the ramp editor edits), or -1.
int drawRampKeyButton(editor::Document& doc, AnimationUi& ui, int layer, const FrameContext& ctx);

// A slider for a keyed parameter: its value at the current driver value; a drag keys it
// there. Greyed out when the driver value is not known (hover the model first).
void drawKeyedSlider(editor::Document& doc, AnimationUi& ui, int layer, editor::ParamId id, const char* label,
                     const FrameContext& ctx, float width);

// --- curves.cpp ----------------------------------------------------------------------------
// The curve editor window of the selected layer's ui.curveParam.
void drawCurveEditor(editor::Document& doc, AnimationUi& ui, const FrameContext& ctx);

// Pins on the anchored lights' points of the enabled layers: the object-space point seen
// through `camera` (objectToWorld, then worldToCamera) on the view image at `origin`
// (`scale` image pixels per view pixel, `width` x `height` view pixels). With `g` (the view's
// G-buffer, rows top first) a point behind the surface is drawn hollow.
void drawAnchorPins(const Style& style, const Camera& camera, const Mat4d& objectToWorld, const image::GBuffer* g,
                    int width, int height, ImVec2 origin, float scale, int selectedLayer);

// --- menus.cpp -----------------------------------------------------------------------------
void drawMenuBar(EditorContext& ed);
// The shortcut handler: the key pressed this frame runs its command (editor/commands.hpp)
// when the command's poll allows it.
void handleShortcuts(EditorContext& ed);
// Runs a command (menu, shortcut, button): its Error goes to the status bar.
void runCommand(EditorContext& ed, const editor::Command& command);
// A menu item for registered command `id`: label, shortcut, check mark, greyed out by poll.
void commandItem(EditorContext& ed, const char* id);
void drawHelp(EditorContext& ed);

// --- dialogs.cpp ---------------------------------------------------------------------------
void drawDialogs(EditorContext& ed);
// The file actions (menus, shortcuts, dialogs, dropped files); errors go to the status bar.
void openStyleFile(EditorContext& ed, const std::string& path);
void openMeshFiles(EditorContext& ed, const std::vector<std::string>& paths);
void dropFiles(EditorContext& ed, const std::vector<std::string>& paths);
void requestQuit(EditorContext& ed);
void save(EditorContext& ed);    // Save (Save as... for an untitled style)
void saveAs(EditorContext& ed);  // the Save as dialog
void exportImage(EditorContext& ed);
// File > New and a preset: an untitled document (asking first when there are unsaved changes).
void newStyle(EditorContext& ed);
void openPreset(EditorContext& ed, const std::string& name);

// --- import_matcap.cpp ---------------------------------------------------------------------
// File > Import MatCap: asks about unsaved changes first (the fit opens as a new document),
// then shows the dialog (a PNG or EXR, the layers and the working size).
void importMatcap(EditorContext& ed);
// The dialog, then the progress bar while the fit runs (the window keeps drawing; Cancel or
// Escape stops it); when it ends the result opens (editor::MatcapImport::apply) and the
// status bar says how well it reproduces. Called by drawDialogs for its two kinds.
void drawMatcapDialogs(EditorContext& ed);

// --- camera_window.cpp -----------------------------------------------------------------------
// View > Camera: the view's camera (editable) and its `primshade render` command line.
void drawCameraWindow(EditorContext& ed);
// The command line at the export dialog's size to the clipboard (status: it, or why it
// would not render the view).
void copyRenderCommand(EditorContext& ed);
// "camera 30.0°, 20.0°, 2.85 R (fit), pan 0, 0, 0": the status line's.
std::string cameraSummary(const EditorContext& ed);

// --- shape_info.cpp ------------------------------------------------------------------------
struct ShapeInfoUi {
    std::optional<editor::ShapeInfo> shape;
    std::uint64_t mesh = ~0ull;
};
void drawShapeInfo(EditorContext& ed, ShapeInfoUi& ui);

}  // namespace primshade::editor_ui
