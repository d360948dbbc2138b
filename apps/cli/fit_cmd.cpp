// `primshade fit MATCAP -o style.json`: a MatCap (PNG or EXR lit sphere) fitted with a few
// shading primitives (primshade::fit, docs/fit.md). A progress bar on stderr; SIGINT and
// SIGTERM stop the fit and nothing is written.
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "apps/cli/stop_signals.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/core/text.hpp"
#include "primshade/fit/fit.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/image.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

// A one-line bar on stderr, redrawn in place on a terminal; elsewhere (a log) one line per
// tenth.
class ProgressBar {
public:
    explicit ProgressBar(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;
    ProgressBar(ProgressBar&&) = delete;
    ProgressBar& operator=(ProgressBar&&) = delete;
    void update(double f, const std::string& stage) {
        if (!enabled_) {
            return;
        }
        const int percent = static_cast<int>(std::lround(f * 100));
        if (!tty_) {
            if (percent / 10 != last_ / 10 || percent == 100) {
                std::fprintf(stderr, "fit: %3d%% %s\n", percent, stage.c_str());
                last_ = percent;
            }
            return;
        }
        constexpr int kWidth = 30;
        const int filled = static_cast<int>(std::lround(f * kWidth));
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(kWidth, '.');
        std::fprintf(stderr, "\rfit [%s] %3d%% %-36s", bar.c_str(), percent, stage.c_str());
        std::fflush(stderr);
        drawn_ = true;
    }
    void finish() {
        if (drawn_) {
            std::fprintf(stderr, "\n");
            drawn_ = false;
        }
    }
    ~ProgressBar() { finish(); }

private:
    bool enabled_;
    bool tty_;
    bool drawn_ = false;
    int last_ = -10;
};

}  // namespace

int runFit(const FitArgs& args) {
    const auto started = std::chrono::steady_clock::now();  // the budget counts the reading too
    const fs::path output = args.output;
    if (toLower(output.extension().string()) != ".json") {
        throw UsageError(output.string() + ": fit writes a style file (.json)");
    }
    if (!args.preview.empty() && outputFormat(args.preview) != image::ImageFormat::Png) {
        throw UsageError(args.preview + ": --preview writes a PNG image (.png)");
    }
    if (args.layers < 1 || args.layers > 8) {
        throw UsageError("--layers " + std::to_string(args.layers) + ": 1 to 8");
    }
    if (args.size < 32 || args.size > 1024) {
        throw UsageError("--size " + std::to_string(args.size) + ": 32 to 1024");
    }
    if (!(args.budget >= 0) || !std::isfinite(args.budget)) {
        throw UsageError("--budget: seconds, 0 or more (0: no limit)");
    }
    const image::LoadedImage image = image::readImage(args.matcap);
    const fit::MatcapInput input = fit::prepareMatcap(image, args.size, args.matcap);
    for (const std::string& w : input.warnings) {
        std::cerr << "primshade: warning: " << w << "\n";
    }
    StopSignals signals;
    ProgressBar bar(!args.quiet);
    fit::FitOptions options;
    options.maxLayers = args.layers;
    options.size = args.size;
    options.budgetSeconds = args.budget;
    options.started = started;
    options.cancel = &StopSignals::requested();
    options.progress = [&](double f, const std::string& stage) { bar.update(f, stage); };
    fit::FitResult result;
    try {
        result = fit::fitMatcap(input, options);
    } catch (const fit::Cancelled&) {
        bar.finish();
        std::cerr << "primshade: fit cancelled; nothing written\n";
        return StopSignals::exitCode();
    }
    bar.finish();
    OutputSet outputs;
    if (!args.preview.empty()) {
        const image::ImageF preview = fit::fitPreview(input, result.style);
        outputs.write(args.preview, [&](const fs::path& tmp) { image::writePng(tmp, preview); });
    }
    const std::string text = serializeStyle(result.style);
    outputs.write(output, [&](const fs::path& tmp) { writeFileAtomic(tmp, text); });
    if (StopSignals::stopped()) {
        std::cerr << "primshade: fit cancelled; nothing written\n";
        return StopSignals::exitCode();
    }
    outputs.commit();
    if (!result.budgetNote.empty()) {
        std::cerr << "primshade: warning: " << args.matcap << ": " << result.budgetNote << "\n";
    }
    if (!result.expressible) {
        std::cerr << "primshade: warning: " << args.matcap << ": " << result.summary << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << ": " << result.summary.substr(0, result.summary.find(':')) << "\n";
        for (const auto& layer : result.style.layers) {
            std::cout << "  " << layer.name << ": " << layer.description << "\n";
        }
    }
    return 0;
}

}  // namespace primshade::cli
