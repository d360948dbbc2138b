// primshade::editor: the editor's document and its commands, without any window code.
//
// A Document holds what a user edits and sees: the style (with its file, undo history and
// saved state), the scene (mesh files or a built-in shape), the layer selection, the
// camera and the view settings. Every change of the style goes through Document::edit, so
// that it can be undone, is autosaved and redraws the view; the ImGui panels
// (primshade::editor_ui) and the tests drive the same commands.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/style.hpp"
#include "primshade/editor/timeline.hpp"
#include "primshade/editor/undo.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/render/scene_source.hpp"

namespace primshade::editor {

// The numeric parameters of a layer that the profile tab edits: core's description of a
// layer (layer_schema.hpp: key, symbol, label, unit, domain, help).
using ParamId = LayerParamId;
using ParamInfo = LayerParamInfo;

std::span<const ParamInfo> paramInfos();  // kLayerParams
const ParamInfo& paramInfo(ParamId id);
using primshade::layerParam;

// How "modif all" applies an edit made on the selected layer to the other selected layers.
enum class ModifyMode {
    Set,  // every selected layer gets the value the edited one has
    Add,  // every selected layer gets the same change (value + delta), clamped to the domain
};

// What the view shows beside the shaded picture.
// Albedo: the G-buffer's albedo a of SPEC §4c (the textures and vertex colours), as sRGB.
enum class InspectChannel { None, Normal, Curvature, Angle, Intensity, Albedo };

struct ViewportSettings {
    OrbitParams camera;      // azimuth, elevation, distance (absent: fit), fov
    Vec3d pan{0, 0, 0};      // world units
    bool upZ = false;        // the scene's up axis is Z (set by openMeshes from the files, as `render --up auto`)
    int samples = 1;         // viewport supersampling: 1, 4, 9, 16
    bool smooth = true;      // SPEC §4b edge smoothing
    bool normalMaps = true;  // SPEC §4c: the materials' normal maps (off: render --no-normal-maps)
    bool wireframe = false;  // wireframe overlay
    bool lightGizmos = true;
    bool showBadf = false;
    bool badfFullscreen = false;
    InspectChannel inspect = InspectChannel::None;  // the inspection ("sci") mode
    bool operator==(const ViewportSettings&) const = default;
};

// A scene source: mesh files, or a built-in shape ("builtin:scene", "builtin:sphere",
// "builtin:torus", "builtin:knot").
std::vector<std::string> builtinShapeNames();
// Loads mesh files with SceneSource, as `primshade render` does (each file's own up axis,
// one object space, κ over the whole scene, the files' animation), or a built-in shape
// (the first source). Throws Error.
render::SceneSource loadScene(const std::vector<std::string>& sources);

// What addLayer makes, in a sentence (the editor's tooltip and status line).
const char* newLayerDescription();

class Document {
public:
    Document();

    // --- the style ------------------------------------------------------------------------
    const Style& style() const { return style_; }
    // Applies `change` to the style as one undoable edit named `label` (inside an
    // interaction: a preview, see below). No entry is made when the style did not change.
    void edit(const std::string& label, const std::function<void(Style&)>& change);

    // An interaction (a slider or handle drag, a run of typing; Blender's modal confirm and
    // cancel): between beginInteraction and commit, edits (preview, edit and the commands
    // that edit) change the style live but make no undo entry; commit makes one entry named
    // `label` (none when the style did not change), cancel returns to the state at
    // beginInteraction (style, selection and solo). A new beginInteraction, undo, redo,
    // newStyle, open and reload commit an open one first. This is the only way several changes
    // become one undo step.
    void beginInteraction(const std::string& label);
    void preview(const std::function<void(Style&)>& change);
    void commit();
    void cancel();
    bool interacting() const { return interaction_.has_value(); }

    // Undo and redo restore the style, the selection and solo as they were.
    bool undo();
    bool redo();
    const UndoStack& history() const { return undo_; }

    // Replaces the style as one undoable edit; the file name and saved state stay (see
    // newStyle and open("builtin:...") for a new, untitled document).
    void replaceStyle(const Style& style, const std::string& label);

    // File > New: a style of one plain layer, untitled (Save asks for a file name) and
    // clean. Undoable: the style before comes back (with no file name, unsaved).
    void newStyle();

    // The style's own name and description (style.name, style.description): undoable (the
    // style tab types inside an interaction: a run of typing is one step).
    void setStyleName(const std::string& name);
    void setStyleDescription(const std::string& description);

    // SPEC §4c: the style whose layers the layer commands below and the panels edit: the
    // top level, or the material style style().materials[editedMaterial()] (editor/materials.hpp
    // chooses it from the scene's material list). edit() and preview() apply `change` to it
    // (an entry read from a file becomes inline once edited); editWhole() to the whole style.
    const Style& layerStyle() const;
    int editedMaterial() const { return material_; }  // -1: the top level
    void editWhole(const std::string& label, const std::function<void(Style&)>& change);

    // Incremented by every change of the style: the view redraws when it moved.
    std::uint64_t revision() const { return revision_; }

    // --- files ------------------------------------------------------------------------------
    // The file Save writes; empty for an untitled document (a preset, File > New).
    const std::filesystem::path& stylePath() const { return stylePath_; }
    bool untitled() const { return stylePath_.empty(); }
    bool dirty() const { return !savedStyle_ || style_ != *savedStyle_; }
    // What Save would write, as the window title shows it: the file's name, or "untitled".
    std::string displayName() const;
    // Loads a style file (the document's file from then on), or a preset as
    // "builtin:<name>": an untitled document (Save asks for a name, so a preset never
    // overwrites the file that was open), clean until edited. Both are undoable (the
    // style comes back, not the file name). The document is unchanged when it throws Error.
    void open(const std::filesystem::path& path);
    // A style made in the editor (File → Import MatCap's fit) as a new untitled document
    // with unsaved changes (Save asks for a file name; quitting asks first). One undo step,
    // `label`: the style before comes back (with no file name, unsaved).
    void openUnsaved(Style style, const std::string& label);
    // Saves atomically to `path` (or the current file); the document is then clean.
    // An untitled document without `path` throws Error (the editor asks for a name).
    void save(const std::filesystem::path& path = {});
    // The style file changed on disk since it was opened or saved (mtime or size).
    bool changedOnDisk() const;
    // Reloads the style file as an undoable edit (keeps the selection where it can).
    void reload();

    // Autosave: writes the style to recoveryPath() when it changed since the last write.
    // Returns true when it wrote. The recovery file is removed by save() and by a clean exit.
    void setRecoveryPath(std::filesystem::path path) { recoveryPath_ = std::move(path); }
    const std::filesystem::path& recoveryPath() const { return recoveryPath_; }
    bool autosave();
    void removeRecovery();

    // --- layers --------------------------------------------------------------------------
    int selected() const { return selected_; }  // -1: none
    void select(int index, bool addToSelection = false);
    bool isSelected(int index) const;
    std::vector<int> selection() const;  // ascending
    // Layer `index` becomes the active one (the one edited) and joins the selection; the
    // other selected layers stay selected.
    void activate(int index);
    void selectAll();

    // A new layer above the selected one (or on top), selected: a white light from the
    // view's current camera direction (world space). Over layers below it, it is blended
    // with `screen` at opacity 0.5, so they still show through (newLayerDescription()).
    void addLayer();
    void duplicateLayer(int index);  // the copy goes above it and is selected
    void deleteLayer(int index);
    void renameLayer(int index, const std::string& name);
    void moveLayer(int from, int to);  // drag and drop in the list (to: the new index)
    void setLayerEnabled(int index, bool enabled);
    // "Moves with the view": specularity (α) 1, centred on the mirror direction, or 0,
    // centred on the normal (moves with the light): one click, one undo step. What
    // `primshade fit` leaves to the user where one image could not tell (docs/fit.md).
    void setMovesWithView(int index, bool withView);
    // Whether the layer's specularity is a number of at least 0.5 (a curve: false).
    bool movesWithView(int index) const;

    // Solo: the view shows only this layer (a view setting, not saved). -1: off.
    int solo() const { return solo_; }
    void setSolo(int index) {
        solo_ = index == solo_ ? -1 : index;
        ++viewRevision_;
    }
    // The style the view draws: solo applied.
    Style viewStyle() const;

    // Sets parameter `id` of the selected layer to `value` (clamped to the domain). With
    // modifyAll, the other selected layers change too, as `mode` says.
    void setParam(ParamId id, double value, bool modifyAll, ModifyMode mode);

    // copy col / paste: the selected layer's colour profile onto the selected layers.
    void copyRamp();
    bool hasCopiedRamp() const { return copiedRamp_.has_value(); }
    void pasteRamp();

    // fixed light: switches layer `index`'s light between view space and world space,
    // keeping the direction it has on screen (given the camera's worldToCamera).
    void toggleFixedLight(int index, const Mat4d& worldToCamera, const Mat4d& objectToWorld);

    // --- scene ---------------------------------------------------------------------------
    const std::vector<std::string>& meshSources() const { return meshSources_; }
    // The scene's files (loadScene); null before openMeshes.
    const render::SceneSource* scene() const { return scene_.get(); }
    // The scene at timeline.time(): an animated file is posed again when the time moved
    // (only then), as `primshade render --time T` poses it. Null before openMeshes.
    const geometry::Mesh* mesh() const;
    // The framing sphere (object space) over every pose: the view, Export and the camera
    // frame on it, so a pose does not move the camera.
    const BoundingSphere& framing() const { return framing_; }
    // Incremented by every new scene and every new pose (upload it again).
    std::uint64_t meshRevision() const;
    // Loads the scene and sets view.upZ to its up axis; the timeline's range grows to hold
    // the file's animation. On Error the current scene stays and the error is rethrown.
    void openMeshes(const std::vector<std::string>& sources);

    // --- materials (SPEC §4c; editor/materials.hpp) ----------------------------------------
    // The scene material selected in the material list ("": none). Selecting one edits the
    // style it uses (its "materials" entry, or the top level when it uses the default);
    // selectMaterial("") edits the top level.
    const std::string& selectedMaterial() const { return selectedMaterial_; }
    void selectMaterial(const std::string& name);
    bool selectedMaterialUsesDefault() const;  // a material is selected and no entry matches it
    // The layer panel edits entry `entry` of style().materials from now on (-1: the top
    // level); the layer selection and solo start again. Throws Error out of range.
    void editMaterialStyle(int entry);
    // The selected material (using the default) gets its own inline style, a copy of the top
    // level's, matched by its name, and is then edited: one undo step. Throws Error without
    // a selected material or when it has a style already.
    void giveMaterialItsOwnStyle();
    // Removes the entry the selected material uses (every material it matched goes to the
    // next match or the default): one undo step. Throws Error when it uses the default.
    void useDefaultStyle();

    // --- the view and the timeline (not saved with the style) -------------------------------
    const ViewportSettings& viewport() const { return view_; }
    // The only ways to change the view settings: the view revision moves when they changed
    // (the view draws again), so no caller can forget to redraw.
    void setViewport(const ViewportSettings& view);
    void changeViewport(const std::function<void(ViewportSettings&)>& change);
    // Incremented by every change of the view settings, the selection and solo, and by a
    // new time while the style changes with time (dependsOnTime): the view's key.
    std::uint64_t viewRevision() const { return viewRevision_; }

    // The time the view shows, play and pause, the frame range and fps (timeline.hpp);
    // renderSettingsFor renders at timeline().time().
    const Timeline& timeline() const { return timeline_; }
    // The only way to change the timeline: a new time moves the view revision when the
    // style changes with time (a static style is not drawn again while playing; an
    // animated scene is posed again through meshRevision).
    void changeTimeline(const std::function<void(Timeline&)>& change);

private:
    struct Interaction {
        Snapshot before;
        std::string label;
    };
    Snapshot snapshot() const;
    void restore(Snapshot state);
    void changed();
    void clampSelection();
    void becomeUntitled();  // a new document: no file, clean, no selection carried over

    Style style_;
    std::optional<Style> savedStyle_;  // what the file holds; none: never saved (openUnsaved)
    ViewportSettings view_;
    Timeline timeline_;
    UndoStack undo_;
    std::optional<Interaction> interaction_;
    std::uint64_t revision_ = 0;
    std::uint64_t viewRevision_ = 0;
    std::uint64_t autosavedRevision_ = 0;
    std::filesystem::path stylePath_;
    std::optional<std::filesystem::file_time_type> diskTime_;
    std::uintmax_t diskSize_ = 0;
    std::filesystem::path recoveryPath_;
    int selected_ = -1;
    std::vector<bool> selectedSet_;
    int solo_ = -1;
    int material_ = -1;  // editedMaterial()
    std::string selectedMaterial_;
    std::optional<RampParam> copiedRamp_;
    void poseAtTimeline() const;

    std::vector<std::string> meshSources_;
    std::shared_ptr<const render::SceneSource> scene_;
    BoundingSphere framing_;
    // The pose shown: a cache of scene_->meshAt(posedTime_), refreshed by mesh() and meshRevision().
    mutable std::shared_ptr<const geometry::Mesh> mesh_;
    mutable double posedTime_ = 0;
    mutable std::uint64_t meshRevision_ = 0;
};

// Recent files, most recent first, at most `limit`, kept in a text file (one path a line).
class RecentFiles {
public:
    explicit RecentFiles(std::filesystem::path file, std::size_t limit = 10);
    void add(const std::filesystem::path& path);
    const std::vector<std::string>& items() const { return items_; }

private:
    void store() const;
    std::filesystem::path file_;
    std::size_t limit_;
    std::vector<std::string> items_;
};

// The window title: what Save would write, with "* " in front while there are unsaved
// changes ("* untitled - primshade editor", "look.json - primshade editor").
std::string windowTitle(const Document& doc);

// Where the editor keeps its files: $XDG_CONFIG_HOME/primshade (or ~/.config/primshade;
// the current folder when neither exists).
std::filesystem::path configFolder();

}  // namespace primshade::editor
