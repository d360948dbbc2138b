#include "apps/cli/commands.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kBuiltin = "builtin:";

enum class OutputFormat { Png, Exr, Pfm };

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

OutputFormat outputFormat(const fs::path& path) {
    const std::string ext = lower(path.extension().string());
    if (ext == ".png") {
        return OutputFormat::Png;
    }
    if (ext == ".exr") {
        return OutputFormat::Exr;
    }
    if (ext == ".pfm") {
        return OutputFormat::Pfm;
    }
    throw UsageError(path.string() + ": unknown output extension \"" + path.extension().string() +
                     "\" (use .png, .exr or .pfm)");
}

Style loadStyleArg(const std::string& arg) {
    if (arg.starts_with(kBuiltin)) {
        const std::string name = arg.substr(kBuiltin.size());
        const auto json = presetStyleJson(name);
        if (!json) {
            std::string names;
            for (const auto& n : presetStyleNames()) {
                names += (names.empty() ? "" : ", ") + n;
            }
            throw UsageError("unknown preset \"" + name + "\" (presets: " + names + ")");
        }
        return parseStyle(*json, arg);
    }
    return loadStyle(arg);
}

// "WxH" with both sides in [1, kMaxImageSide] and the product within the pixel limit.
std::pair<int, int> parseSize(const std::string& text) {
    const auto x = text.find('x');
    int w = 0, h = 0;
    const auto parse = [](std::string_view s, int& v) {
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        return ec == std::errc() && p == s.data() + s.size();
    };
    if (x == std::string::npos || !parse(std::string_view(text).substr(0, x), w) ||
        !parse(std::string_view(text).substr(x + 1), h)) {
        throw UsageError("--size \"" + text + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
    }
    if (w < 1 || h < 1 || w > limits::kMaxImageSide || h > limits::kMaxImageSide ||
        static_cast<std::int64_t>(w) * h > limits::kMaxImagePixels) {
        throw UsageError("--size " + text + ": each side must be 1 to " + std::to_string(limits::kMaxImageSide) +
                         " and the image at most " + std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    return {w, h};
}

GBuffer loadGBufferArg(const ShadeArgs& args) {
    if (args.gbuffer.starts_with(kBuiltin)) {
        const std::string name = args.gbuffer.substr(kBuiltin.size());
        if (name != "shapes") {
            throw UsageError("unknown built-in G-buffer \"" + name + "\" (available: shapes)");
        }
        const auto [w, h] = parseSize(args.size);
        return cpu::analyticGBuffer(w, h);
    }
    return readGBuffer(args.gbuffer);
}

void writeImage(const fs::path& path, OutputFormat format, const cpu::ShadedImage& shaded,
                const FrameUniforms& frame) {
    switch (format) {
        case OutputFormat::Png: writePng(path, cpu::encodeDisplay(shaded, frame)); return;
        case OutputFormat::Exr: writeExr(path, cpu::encodeLinear(shaded, frame, 4)); return;
        case OutputFormat::Pfm: writePfm(path, cpu::encodeLinear(shaded, frame, 3)); return;
    }
}

}  // namespace

// Wall-clock stages of one command, printed with --timings.
class StageClock {
public:
    void mark(const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        stages_.emplace_back(stage, std::chrono::duration<double, std::milli>(now - last_).count());
        last_ = now;
    }
    double totalMs() const {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    }
    std::string report() const {
        std::string s;
        char buf[64];
        for (const auto& [name, ms] : stages_) {
            std::snprintf(buf, sizeof buf, "%s%s %.1f ms", s.empty() ? "" : ", ", name, ms);
            s += buf;
        }
        return s;
    }

private:
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_ = start_;
    std::vector<std::pair<const char*, double>> stages_;
};

int runShade(const ShadeArgs& args) {
    StageClock clock;
    const fs::path output = args.output;
    const OutputFormat format = outputFormat(output);
    if (!std::isfinite(args.time)) {
        throw UsageError("--time must be a finite number of seconds");
    }
    const Style style = loadStyleArg(args.style);
    clock.mark("style");
    const GBuffer gbuffer = loadGBufferArg(args);
    clock.mark("read G-buffer");
    const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(gbuffer, args.time));

    cpu::ShadeOptions options;
    options.aovs = !args.aovDir.empty();
    options.threads = args.threads;
    const cpu::ShadedImage shaded =
        args.reference ? cpu::shadeReference(gbuffer, frame, options) : cpu::shade(gbuffer, frame, options);
    clock.mark("shade");

    // Every output under a temporary name; renamed at the end, the main output last.
    OutputSet outputs;
    for (std::size_t i = 0; i < frame.layers.size() && options.aovs; ++i) {
        const std::string stem = "layer" + std::to_string(frame.layers[i].sourceIndex);
        writePfm(outputs.add(fs::path(args.aovDir) / (stem + ".u.pfm"), true), shaded.u[i]);
        writePfm(outputs.add(fs::path(args.aovDir) / (stem + ".I.pfm"), true), shaded.intensity[i]);
    }
    writeImage(outputs.add(output), format, shaded, frame);
    outputs.commit();
    clock.mark("encode+write");

    if (args.timings) {
        std::cerr << "timings: " << clock.report() << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << gbuffer.width << "x" << gbuffer.height << ", "
                  << frame.layers.size() << " layers, " << static_cast<int>(std::lround(clock.totalMs()))
                  << " ms)\n";
    }
    return 0;
}

int runValidate(const ValidateArgs& args) {
    int failed = 0;
    for (const std::string& file : args.styles) {
        try {
            (void)loadStyleArg(file);
        } catch (const StyleError& e) {
            for (const std::string& line : e.errors()) {
                std::cerr << e.file() << ": " << line << "\n";
            }
            ++failed;
        } catch (const Error& e) {
            std::cerr << e.what() << "\n";
            ++failed;
        }
    }
    if (failed > 0) {
        return 1;
    }
    std::cout << "ok\n";
    return 0;
}

int runPresets() {
    for (const std::string& name : presetStyleNames()) {
        std::cout << "builtin:" << name << "\n";
    }
    return 0;
}

}  // namespace primshade::cli
