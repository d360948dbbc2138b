// File → Import MatCap's background fit (editor/matcap_import.hpp).
#include "primshade/editor/matcap_import.hpp"

#include <exception>
#include <utility>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"

namespace primshade::editor {

MatcapImport::~MatcapImport() {
    cancel_.store(true);
    join();
}

void MatcapImport::join() {
    if (worker_.joinable()) {
        worker_.join();
    }
}

std::string MatcapImport::stage() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stage_;
}

void MatcapImport::start(const std::filesystem::path& path, const MatcapImportSettings& settings) {
    if (state() != State::Idle) {
        throw Error(running() ? "import MatCap: a fit is running (cancel it first)"
                              : "import MatCap: the last fit's result has not been applied");
    }
    if (settings.layers < 1 || settings.layers > 8) {
        throw Error("import MatCap: layers " + std::to_string(settings.layers) + " is outside [1, 8]");
    }
    if (path.empty()) {
        throw Error("import MatCap: choose a PNG or EXR file");
    }
    const std::string name = path.filename().string();
    // Read and check here: a bad file is an error before anything runs.
    const image::LoadedImage image = image::readImage(path);
    fit::MatcapInput input = fit::prepareMatcap(image, settings.size, name);
    join();  // the thread of a result already applied
    path_ = path;
    warnings_ = input.warnings;
    cancel_.store(false);
    progress_.store(0.0);
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        stage_ = "starting";
        result_.reset();
        error_.clear();
    }
    state_.store(State::Running);
    worker_ = std::thread([this, input = std::move(input), settings] {
        fit::FitOptions options;
        options.maxLayers = settings.layers;
        options.size = settings.size;
        options.cancel = &cancel_;
        options.progress = [this](double f, const std::string& stage) {
            progress_.store(f);
            const std::lock_guard<std::mutex> lock(mutex_);
            stage_ = stage;
        };
        try {
            fit::FitResult result = fit::fitMatcap(input, options);
            const std::lock_guard<std::mutex> lock(mutex_);
            result_ = std::move(result);
            state_.store(State::Finished);
        } catch (const fit::Cancelled&) {
            state_.store(State::Cancelled);
        } catch (const std::exception& e) {
            const std::lock_guard<std::mutex> lock(mutex_);
            error_ = e.what();
            state_.store(State::Failed);
        }
    });
}

void MatcapImport::cancel() {
    if (running()) {
        cancel_.store(true);
    }
}

void MatcapImport::wait() { join(); }

std::string MatcapImport::apply(Document& doc) {
    const State st = state();
    if (st == State::Running) {
        throw Error("import MatCap: the fit is still running");
    }
    if (st == State::Idle) {
        throw Error("import MatCap: no fit to apply");
    }
    join();
    state_.store(State::Idle);
    const std::string name = path_.filename().string();
    if (st == State::Cancelled) {
        return "import of " + name + " cancelled: nothing changed";
    }
    std::optional<fit::FitResult> result;
    std::string error;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        result = std::move(result_);
        result_.reset();
        error = error_;
    }
    if (st == State::Failed || !result) {
        throw Error("import MatCap: " + name + ": " + (error.empty() ? std::string("the fit failed") : error));
    }
    Style style = std::move(result->style);
    style.name = path_.stem().string() + " (fitted MatCap)";
    doc.openUnsaved(std::move(style), "import MatCap " + name);
    return "imported " + name + ": " + result->summary;
}

}  // namespace primshade::editor
