// primshade::editor_ui: the editor's Dear ImGui panels, for any Dear ImGui host.
//
// The host owns the window, the GL context (a gl::Context) and the ImGui context and
// backends; each frame it calls Editor::draw between ImGui::NewFrame and ImGui::Render.
// The panels drive a editor::Document (commands, undo) and draw the 3D view through
// render::ViewRenderer on the host's context. No window-system code lives here.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "primshade/editor/commands.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/export.hpp"
#include "primshade/render/view.hpp"

namespace primshade::gl {
class Context;
}

namespace primshade::editor_ui {

struct EditorContext;

struct EditorOptions {
    // The 3D view's size in pixels whatever the window's (the benchmarks); absent: the
    // space the view panel has.
    std::optional<std::pair<int, int>> fixedViewSize;
    std::filesystem::path recentFile;  // recent style files (empty: not kept)
    // While playing, each draw advances the timeline by this many seconds instead of the
    // wall time (deterministic screenshots of an animation); absent: real time.
    std::optional<double> playbackStep;
    // The host's key code (what ImGui::IsKeyPressed takes) of each shortcut key, e.g. the
    // GLFW_KEY_* of a GLFW host; -1: the host has no such key. Empty: letters as their
    // upper-case ASCII codes, Delete and Space from ImGui's key map, no F1.
    std::function<int(editor::Key)> keyCode;
};

class Editor {
public:
    Editor(gl::Context& context, editor::Document& document, EditorOptions options = {});
    ~Editor();
    Editor(const Editor&) = delete;
    Editor& operator=(const Editor&) = delete;

    // Draws the menu bar, the panels and the 3D view (rendering it when something it
    // shows changed). Call inside an ImGui frame.
    void draw();

    // Files dropped on the window: style files (.json) open, mesh files load.
    void dropFiles(const std::vector<std::string>& paths);
    // Opens a style file or mesh files, showing an error in the window instead of throwing.
    void openStyle(const std::string& path);
    void openMeshes(const std::vector<std::string>& paths);

    // The window's close button: quits, or asks first when there are unsaved changes.
    void requestQuit();
    bool shouldQuit() const;

    // Periodic work (autosave, the style file changed on disk). Returns true when it
    // changed something to draw.
    bool tick();

    // True while the UI needs more frames (an animation, a frame after an input).
    bool wantsFrames() const;
    // True while a background job runs (File > Import MatCap's fit): the host draws again
    // within kBusyFrameSeconds (its progress bar) even without input.
    bool busy() const;
    static constexpr double kBusyFrameSeconds = 0.1;
    // The timeline is playing: the host draws again after secondsToNextFrame() (a wait
    // with that timeout), and sleeps without a timeout's need otherwise.
    bool playing() const { return doc_.timeline().playing(); }
    double secondsToNextFrame() const { return doc_.timeline().secondsToNextFrame(); }

    // The last view frame's timing and path (benchmarks, the status bar).
    const render::ViewFrameInfo& lastViewFrame() const;
    int viewFramesRendered() const;
    // The pixels the view panel had for the view in the last frame (the view's size where
    // EditorOptions::fixedViewSize is absent): the benchmarks lay their window out by it.
    std::pair<int, int> viewPanelSize() const;
    // The box (x0, y0, x1, y1, ImGui's screen pixels) that this frame's view picture covers
    // opaquely, copied texel for pixel into the window (WindowPainter::paint's `opaque`);
    // empty where it is drawn otherwise (scaled) or not at all.
    std::optional<std::array<float, 4>> viewPictureBox() const;

    std::string windowTitle() const;
    editor::Document& document() { return doc_; }
    render::ViewRenderer& viewport() { return *view_; }
    const std::string& message() const;

    // Shows a panel: "profile", "color", "light", "style" (the layer tabs), "help", "shape",
    // "curves" (the curve editor, on the selected layer's first keyed parameter).
    // or a view tool: "badf", "badf-fs", "wireframe", "no-gizmos", "sci-n", "sci-k",
    // "sci-u", "sci-i" (screenshots).
    void show(const std::string& what);

    // Turns the camera by `degrees` of azimuth (the orbit benchmark).
    void orbitBy(double degrees);

    // How many BADF grids were computed (each is cached until the style or the selection
    // changes): tests and the idle check.
    int badfComputations() const;

private:
    // The panels' state (src/editor_ui/panels.hpp), and the context they share this frame.
    struct Panels;
    EditorContext context();
    void addCommands();  // the window's commands (files, help) beside the document's

    gl::Context& context_;
    editor::Document& doc_;
    EditorOptions options_;
    std::unique_ptr<render::ViewRenderer> view_;
    std::unique_ptr<Panels> ui_;
    editor::Commands commands_;
};

}  // namespace primshade::editor_ui
