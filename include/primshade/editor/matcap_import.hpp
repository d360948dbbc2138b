// primshade::editor: File → Import MatCap without a window. The MatCap is read and checked
// at once (a file that is no lit sphere is an Error and nothing starts), then fitted with
// shading primitives (primshade::fit, docs/fit.md) on a thread of its own while the editor
// keeps drawing; the fit can be cancelled, and its result opens as a new untitled document
// (one undo step). editor_ui/import_matcap.cpp is the dialog and the progress bar.
#pragma once

#include <atomic>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "primshade/editor/document.hpp"
#include "primshade/fit/fit.hpp"

namespace primshade::editor {

struct MatcapImportSettings {
    int layers = 6;  // at most this many layers (1..8; fewer when more do not help)
    int size = 256;  // the working resolution (32..1024), as `primshade fit --size`
};

class MatcapImport {
public:
    enum class State {
        Idle,       // nothing started, or the last result was applied
        Running,    // fitting on the worker thread
        Finished,   // a result waits for apply()
        Failed,     // the fit threw; apply() throws its message
        Cancelled,  // cancel() stopped it; apply() changes nothing
    };

    MatcapImport() = default;
    ~MatcapImport();  // cancels a running fit and waits for its thread
    MatcapImport(const MatcapImport&) = delete;
    MatcapImport& operator=(const MatcapImport&) = delete;

    // Reads and checks `path` (a PNG or EXR lit sphere) on the calling thread and starts the
    // fit on a worker thread. Throws Error, and starts nothing, for bad settings, a file that
    // cannot be read or is no MatCap (fit::prepareMatcap's one-line messages), or while a
    // fit runs or a result waits for apply().
    void start(const std::filesystem::path& path, const MatcapImportSettings& settings = {});

    State state() const { return state_.load(); }
    bool running() const { return state() == State::Running; }
    // The fit's progress in [0, 1] and what it does now ("layer 2: refining").
    double progress() const { return progress_.load(); }
    std::string stage() const;
    const std::filesystem::path& path() const { return path_; }
    // The input checks' warnings (NaN pixels, HDR values clamped, busy corners).
    const std::vector<std::string>& warnings() const { return warnings_; }

    // Asks a running fit to stop; it does within milliseconds and the state becomes
    // Cancelled. Nothing otherwise.
    void cancel();
    // Blocks until the fit is no longer running (tests; the editor polls state()).
    void wait();

    // After the fit (the state is Idle again):
    //  - Finished: the fitted style opens in `doc` as a new untitled document with unsaved
    //    changes, named after the file (Document::openUnsaved, undoable); returns the status
    //    line: "imported toon.exr: 5 layers, reproduction ΔE_OK mean 0.30, p95 0.57",
    //    with the fit's verdict where a few primitives cannot express the MatCap;
    //  - Cancelled: `doc` is unchanged; returns "import of toon.exr cancelled: nothing changed";
    //  - Failed: `doc` is unchanged; throws Error with the fit's message.
    // Throws Error while it runs or when nothing was started.
    std::string apply(Document& doc);

private:
    void join();

    std::filesystem::path path_;
    std::vector<std::string> warnings_;
    std::thread worker_;
    std::atomic<State> state_{State::Idle};
    std::atomic<bool> cancel_{false};
    std::atomic<double> progress_{0.0};
    mutable std::mutex mutex_;  // stage_, result_, error_
    std::string stage_;
    std::optional<fit::FitResult> result_;
    std::string error_;
};

}  // namespace primshade::editor
