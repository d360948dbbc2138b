// The editor's document and commands (include/primshade/editor/document.hpp).
#include "primshade/editor/document.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"

namespace primshade::editor {

namespace fs = std::filesystem;

std::span<const ParamInfo> paramInfos() { return kLayerParams; }

const ParamInfo& paramInfo(ParamId id) { return layerParamInfo(id); }

const char* newLayerDescription() {
    return "a white light from the current view direction (fixed in the scene), blended with screen at "
           "opacity 0.5 over the layers below, so they still show";
}

Document::Document() : style_(parseStyle(*presetStyleJson("default"), "builtin:default")), savedStyle_(style_) {
    clampSelection();
}

const Style& Document::layerStyle() const {
    return material_ >= 0 && material_ < static_cast<int>(style_.materials.size())
               ? style_.materials[static_cast<std::size_t>(material_)].style
               : style_;
}

void Document::changed() {
    ++revision_;
    clampSelection();
}

void Document::clampSelection() {
    if (material_ >= static_cast<int>(style_.materials.size())) {
        material_ = -1;
    }
    const int n = static_cast<int>(layerStyle().layers.size());
    selectedSet_.resize(static_cast<std::size_t>(n), false);
    if (selected_ >= n) {
        selected_ = n - 1;
    }
    if (selected_ < 0 && n > 0) {
        selected_ = n - 1;
    }
    if (selected_ >= 0) {
        selectedSet_[static_cast<std::size_t>(selected_)] = true;
    }
    if (solo_ >= n) {
        solo_ = -1;
    }
}

Snapshot Document::snapshot() const { return Snapshot{style_, selected_, selectedSet_, solo_, material_}; }

void Document::restore(Snapshot state) {
    const bool soloChanged = state.solo != solo_;
    style_ = std::move(state.style);
    selected_ = state.selected;
    selectedSet_ = std::move(state.selectedSet);
    solo_ = state.solo;
    material_ = state.material;
    if (soloChanged) {
        ++viewRevision_;
    }
    changed();
}

void Document::edit(const std::string& label, const std::function<void(Style&)>& change) {
    if (material_ < 0) {
        editWhole(label, change);
        return;
    }
    // SPEC §4c: the edited material's style. An entry read from a file becomes inline once
    // edited (Save writes it into this style; the file stays as it was).
    editWhole(label, [&](Style& s) {
        MaterialStyle& entry = s.materials[static_cast<std::size_t>(material_)];
        const Style before = entry.style;
        change(entry.style);
        entry.style.materials.clear();  // a material style has no materials of its own
        if (entry.style != before) {
            entry.path.clear();
        }
    });
}

void Document::editWhole(const std::string& label, const std::function<void(Style&)>& change) {
    Style next = style_;
    change(next);
    if (next == style_) {
        return;
    }
    if (!interaction_) {  // inside an interaction the edit is a preview: commit() records it
        undo_.record(snapshot(), label);
    }
    style_ = std::move(next);
    changed();
}

void Document::beginInteraction(const std::string& label) {
    commit();
    interaction_ = Interaction{snapshot(), label};
}

void Document::preview(const std::function<void(Style&)>& change) {
    edit(interaction_ ? interaction_->label : std::string("edit"), change);
}

void Document::commit() {
    if (!interaction_) {
        return;
    }
    Interaction done = std::move(*interaction_);
    interaction_.reset();
    if (done.before.style != style_) {
        undo_.record(done.before, done.label);
    }
}

void Document::cancel() {
    if (!interaction_) {
        return;
    }
    Snapshot before = std::move(interaction_->before);
    interaction_.reset();
    restore(std::move(before));
}

bool Document::undo() {
    commit();
    if (!undo_.canUndo()) {
        return false;
    }
    restore(undo_.undo(snapshot()));
    return true;
}

bool Document::redo() {
    commit();
    if (!undo_.canRedo()) {
        return false;
    }
    restore(undo_.redo(snapshot()));
    return true;
}

void Document::replaceStyle(const Style& style, const std::string& label) {
    editWhole(label, [&](Style& s) { s = style; });
}

std::string Document::displayName() const {
    return stylePath_.empty() ? std::string("untitled") : stylePath_.filename().string();
}

void Document::becomeUntitled() {
    material_ = -1;
    savedStyle_ = style_;
    stylePath_.clear();
    diskTime_.reset();
    diskSize_ = 0;
    selectedSet_.assign(layerStyle().layers.size(), false);
    selected_ = -1;
    solo_ = -1;
    clampSelection();
}

void Document::newStyle() {
    commit();
    Style fresh;
    fresh.name = "untitled";
    Layer layer;
    layer.name = "layer 1";
    layer.ramp = Ramp{{RampStop{0, kWhite, 1}}, Interpolation::Linear, RampDomain::Cutoff, 0, 1};
    layer.light.direction = directionFromAngles(view_.camera.azimuthDeg, view_.camera.elevationDeg);
    fresh.layers.push_back(layer);
    undo_.record(snapshot(), "new style");
    style_ = std::move(fresh);
    becomeUntitled();
    changed();
}

void Document::setStyleName(const std::string& name) {
    editWhole("style name", [&](Style& s) { s.name = name; });
}

void Document::setStyleDescription(const std::string& description) {
    editWhole("style description", [&](Style& s) { s.description = description; });
}

void Document::open(const fs::path& path) {
    commit();
    const std::string text = path.string();
    if (text.starts_with(kPresetPrefix)) {
        Style preset = loadStyleOrPreset(text);  // throws: nothing changed
        // Never the open file's name: Ctrl+S would write the preset over the user's style.
        undo_.record(snapshot(), "preset " + text.substr(kPresetPrefix.size()));
        style_ = std::move(preset);
        becomeUntitled();
        changed();
        return;
    }
    Style loaded = loadStyleOrPreset(text);  // throws: nothing changed
    std::error_code ec;
    const auto time = fs::last_write_time(path, ec);
    const auto size = fs::file_size(path, ec);
    undo_.record(snapshot(), "open " + path.filename().string());
    style_ = std::move(loaded);
    savedStyle_ = style_;
    stylePath_ = path;
    diskTime_ = time;
    diskSize_ = ec ? 0 : size;
    material_ = -1;
    selectedSet_.assign(layerStyle().layers.size(), false);
    selected_ = -1;
    solo_ = -1;
    changed();
}

void Document::openUnsaved(Style style, const std::string& label) {
    commit();
    undo_.record(snapshot(), label);
    style_ = std::move(style);
    becomeUntitled();
    savedStyle_.reset();
    changed();
}

void Document::save(const fs::path& path) {
    const fs::path target = path.empty() ? stylePath_ : path;
    if (target.empty()) {
        throw Error("save: the style is untitled: choose a file name (Save as)");
    }
    saveStyle(style_, target);
    savedStyle_ = style_;
    stylePath_ = target;
    std::error_code ec;
    diskTime_ = fs::last_write_time(target, ec);
    diskSize_ = fs::file_size(target, ec);
    removeRecovery();
}

bool Document::changedOnDisk() const {
    if (stylePath_.empty() || !diskTime_) {
        return false;
    }
    std::error_code ec;
    const auto time = fs::last_write_time(stylePath_, ec);
    if (ec) {
        return false;  // removed or being replaced: wait for it to come back
    }
    const auto size = fs::file_size(stylePath_, ec);
    return time != *diskTime_ || (!ec && size != diskSize_);
}

void Document::reload() {
    commit();  // a grabbed slider's interaction is not the reload's
    const fs::path path = stylePath_;
    std::error_code ec;
    // The new time is taken first, so that a failed parse is not retried until the file changes again.
    diskTime_ = fs::last_write_time(path, ec);
    diskSize_ = fs::file_size(path, ec);
    Style loaded = loadStyle(path);
    const int keep = selected_;
    editWhole("reload " + path.filename().string(), [&](Style& s) { s = loaded; });
    savedStyle_ = style_;
    selected_ = keep;
    clampSelection();
}

bool Document::autosave() {
    if (recoveryPath_.empty() || autosavedRevision_ == revision_ || !dirty()) {
        return false;
    }
    std::error_code ec;
    fs::create_directories(recoveryPath_.parent_path(), ec);
    writeFileAtomic(recoveryPath_, serializeStyle(style_));
    autosavedRevision_ = revision_;
    return true;
}

void Document::removeRecovery() {
    if (!recoveryPath_.empty()) {
        std::error_code ec;
        fs::remove(recoveryPath_, ec);
    }
    autosavedRevision_ = revision_;
}

void Document::select(int index, bool addToSelection) {
    const int n = static_cast<int>(layerStyle().layers.size());
    if (index < 0 || index >= n) {
        return;
    }
    if (!addToSelection) {
        selectedSet_.assign(static_cast<std::size_t>(n), false);
        selectedSet_[static_cast<std::size_t>(index)] = true;
        selected_ = index;
    } else if (selectedSet_[static_cast<std::size_t>(index)] && index != selected_) {
        selectedSet_[static_cast<std::size_t>(index)] = false;
    } else {
        selectedSet_[static_cast<std::size_t>(index)] = true;
        selected_ = index;
    }
    ++viewRevision_;
}

bool Document::isSelected(int index) const {
    return index >= 0 && index < static_cast<int>(selectedSet_.size()) && selectedSet_[static_cast<std::size_t>(index)];
}

std::vector<int> Document::selection() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < selectedSet_.size(); ++i) {
        if (selectedSet_[i]) {
            out.push_back(static_cast<int>(i));
        }
    }
    return out;
}

void Document::activate(int index) {
    if (index >= 0 && index < static_cast<int>(layerStyle().layers.size()) && index != selected_) {
        selectedSet_[static_cast<std::size_t>(index)] = true;
        selected_ = index;
        ++viewRevision_;
    }
}

void Document::selectAll() {
    selectedSet_.assign(layerStyle().layers.size(), true);
    ++viewRevision_;
}

void Document::addLayer() {
    if (layerStyle().layers.size() >= limits::kMaxLayers) {
        throw Error("a style has at most " + std::to_string(limits::kMaxLayers) + " layers");
    }
    const int at = selected_ < 0 ? static_cast<int>(layerStyle().layers.size()) : selected_ + 1;
    edit("add layer", [&](Style& s) {
        Layer layer;
        layer.name = "layer " + std::to_string(s.layers.size() + 1);
        layer.ramp = Ramp{{RampStop{0, kWhite, 1}}, Interpolation::Linear, RampDomain::Cutoff, 0, 1};
        // Lit from where the camera looks now, and kept in the scene (world space).
        layer.light.space = LightSpace::World;
        layer.light.direction = directionFromAngles(view_.camera.azimuthDeg, view_.camera.elevationDeg);
        if (at > 0) {
            // Over other layers: a brightening that lets them show (an opaque white `over`
            // layer hid everything below it where it was lit).
            layer.blend = BlendMode::Screen;
            layer.opacity = 0.5;
        }
        s.layers.insert(s.layers.begin() + at, layer);
    });
    selectedSet_.insert(
        selectedSet_.begin() + std::min<std::ptrdiff_t>(at, static_cast<std::ptrdiff_t>(selectedSet_.size())), false);
    select(at);
}

void Document::duplicateLayer(int index) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    if (layerStyle().layers.size() >= limits::kMaxLayers) {
        throw Error("a style has at most " + std::to_string(limits::kMaxLayers) + " layers");
    }
    edit("duplicate layer", [&](Style& s) {
        Layer copy = s.layers[static_cast<std::size_t>(index)];
        copy.name += " copy";
        s.layers.insert(s.layers.begin() + index + 1, copy);
    });
    selectedSet_.insert(selectedSet_.begin() + index + 1, false);
    select(index + 1);
}

void Document::deleteLayer(int index) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    edit("delete layer", [&](Style& s) { s.layers.erase(s.layers.begin() + index); });
    selectedSet_.erase(selectedSet_.begin() + index);
    if (solo_ == index) {
        solo_ = -1;
    } else if (solo_ > index) {
        --solo_;
    }
    selected_ = std::min(index, static_cast<int>(layerStyle().layers.size()) - 1);
    if (selected_ >= 0) {
        select(selected_);
    }
    clampSelection();
}

void Document::renameLayer(int index, const std::string& name) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    edit("rename layer", [&](Style& s) { s.layers[static_cast<std::size_t>(index)].name = name; });
}

void Document::moveLayer(int from, int to) {
    const int n = static_cast<int>(layerStyle().layers.size());
    if (from < 0 || from >= n || to < 0 || to >= n || from == to) {
        return;
    }
    edit("move layer", [&](Style& s) {
        Layer moved = s.layers[static_cast<std::size_t>(from)];
        s.layers.erase(s.layers.begin() + from);
        s.layers.insert(s.layers.begin() + to, std::move(moved));
    });
    const bool sel = selectedSet_[static_cast<std::size_t>(from)];
    selectedSet_.erase(selectedSet_.begin() + from);
    selectedSet_.insert(selectedSet_.begin() + to, sel);
    if (selected_ == from) {
        selected_ = to;
    } else if (from < selected_ && to >= selected_) {
        --selected_;
    } else if (from > selected_ && to <= selected_) {
        ++selected_;
    }
    if (solo_ == from) {
        solo_ = to;
    }
}

void Document::setLayerEnabled(int index, bool enabled) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    edit(enabled ? "enable layer" : "disable layer",
         [&](Style& s) { s.layers[static_cast<std::size_t>(index)].enabled = enabled; });
}

void Document::setMovesWithView(int index, bool withView) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    edit(withView ? "layer moves with the view" : "layer moves with the light",
         [&](Style& s) { s.layers[static_cast<std::size_t>(index)].specularity = Param{withView ? 1.0 : 0.0}; });
}

bool Document::movesWithView(int index) const {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return false;
    }
    const Param& a = layerStyle().layers[static_cast<std::size_t>(index)].specularity;
    return a.isConstant() && a.constant() >= 0.5;
}

void Document::setViewport(const ViewportSettings& view) {
    if (view != view_) {
        view_ = view;
        ++viewRevision_;
    }
}

void Document::changeViewport(const std::function<void(ViewportSettings&)>& change) {
    ViewportSettings next = view_;
    change(next);
    setViewport(next);
}

void Document::changeTimeline(const std::function<void(Timeline&)>& change) {
    const double before = timeline_.time();
    change(timeline_);
    if (timeline_.time() != before && dependsOnTime(style_)) {
        ++viewRevision_;
    }
}

Style Document::viewStyle() const {
    Style s = style_;
    std::vector<Layer>& layers =
        material_ < 0 ? s.layers : s.materials[static_cast<std::size_t>(material_)].style.layers;
    if (solo_ >= 0 && solo_ < static_cast<int>(layers.size())) {
        for (std::size_t i = 0; i < layers.size(); ++i) {
            layers[i].enabled = static_cast<int>(i) == solo_;
        }
    }
    return s;
}

void Document::setParam(ParamId id, double value, bool modifyAll, ModifyMode mode) {
    if (selected_ < 0 || selected_ >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    const ParamInfo& info = paramInfo(id);
    value = std::clamp(value, info.min, info.max);
    const Param& current = layerParam(layerStyle().layers[static_cast<std::size_t>(selected_)], id);
    const double delta = current.isConstant() ? value - current.constant() : 0.0;
    const std::vector<int> targets = modifyAll ? selection() : std::vector<int>{selected_};
    edit(std::string("set ") + info.label, [&](Style& s) {
        for (const int i : targets) {
            Param& p = layerParam(s.layers[static_cast<std::size_t>(i)], id);
            if (i == selected_ || mode == ModifyMode::Set) {
                p = value;
            } else if (p.isConstant()) {
                p = std::clamp(p.constant() + delta, info.min, info.max);
            }
        }
    });
}

void Document::copyRamp() {
    if (selected_ >= 0 && selected_ < static_cast<int>(layerStyle().layers.size())) {
        copiedRamp_ = layerStyle().layers[static_cast<std::size_t>(selected_)].ramp;
    }
}

void Document::pasteRamp() {
    if (!copiedRamp_) {
        return;
    }
    const std::vector<int> targets = selection();
    edit("paste colour profile", [&](Style& s) {
        for (const int i : targets) {
            s.layers[static_cast<std::size_t>(i)].ramp = *copiedRamp_;
        }
    });
}

void Document::toggleFixedLight(int index, const Mat4d& worldToCamera, const Mat4d& objectToWorld) {
    if (index < 0 || index >= static_cast<int>(layerStyle().layers.size())) {
        return;
    }
    const Light& light = layerStyle().layers[static_cast<std::size_t>(index)].light;
    FrameContext ctx;
    ctx.worldToCamera = worldToCamera;
    ctx.objectToWorld = objectToWorld;
    const Vec3d onScreen = resolveLightDirection(light, ctx);  // what the screen shows now
    const bool toView = light.space != LightSpace::View;
    const Vec3d dir = toView ? onScreen : normalized(transformDirection(onScreen, affineInverse(worldToCamera)));
    edit(toView ? "fix light to the camera" : "fix light in the scene", [&](Style& s) {
        Light& l = s.layers[static_cast<std::size_t>(index)].light;
        l.space = toView ? LightSpace::View : LightSpace::World;
        l.direction = dir;
        l.anchor.reset();
    });
}

RecentFiles::RecentFiles(fs::path file, std::size_t limit) : file_(std::move(file)), limit_(limit) {
    std::ifstream in(file_);
    std::string line;
    while (std::getline(in, line) && items_.size() < limit_) {
        if (!line.empty()) {
            items_.push_back(line);
        }
    }
}

void RecentFiles::add(const fs::path& path) {
    std::error_code ec;
    fs::path abs = fs::absolute(path, ec);
    const std::string s = (ec ? path : abs.lexically_normal()).string();
    items_.erase(std::remove(items_.begin(), items_.end(), s), items_.end());
    items_.insert(items_.begin(), s);
    if (items_.size() > limit_) {
        items_.resize(limit_);
    }
    store();
}

void RecentFiles::store() const {
    if (file_.empty()) {
        return;
    }
    std::string text;
    for (const std::string& s : items_) {
        text += s + "\n";
    }
    try {
        std::error_code ec;
        fs::create_directories(file_.parent_path(), ec);
        writeFileAtomic(file_, text);
    } catch (const Error&) {
        // Recent files are a convenience: a read-only home keeps them for this session only.
    }
}

std::string windowTitle(const Document& doc) {
    return (doc.dirty() ? "* " : "") + doc.displayName() + " - primshade editor";
}

fs::path configFolder() {
    if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg != '\0') {
        return fs::path(xdg) / "primshade";
    }
    if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        return fs::path(home) / ".config" / "primshade";
    }
    return fs::current_path() / ".primshade";
}

}  // namespace primshade::editor
