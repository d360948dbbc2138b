#include "apps/cli/commands.hpp"
#include "apps/cli/render_outputs.hpp"
#include "apps/cli/sequence.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <tuple>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/math.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/profile_plot.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/core/text.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/plot_raster.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/sequence.hpp"
#include "primshade/render/validate.hpp"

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

// -s: a style file or builtin:<preset>; an unknown preset is misuse.
Style loadStyleArg(const std::string& arg) {
    try {
        return loadStyleOrPreset(arg);
    } catch (const UnknownPresetError& e) {
        throw UsageError(e.what());
    }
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

// --channel KEY=NAME and --world-to-camera m00,...,m33 (docs/blender.md).
GBufferReadOptions gbufferReadOptions(const ShadeArgs& args) {
    GBufferReadOptions options;
    for (const std::string& c : args.channels) {
        const auto eq = c.find('=');
        const std::string key = c.substr(0, eq);
        if (eq == std::string::npos || eq + 1 == c.size() ||
            std::find(kGBufferChannelKeys.begin(), kGBufferChannelKeys.end(), key) == kGBufferChannelKeys.end()) {
            throw UsageError("--channel \"" + c +
                             "\": expected KEY=NAME with KEY layer, normal, position, tangent, coverage or curvature");
        }
        if (!options.channels.emplace(key, c.substr(eq + 1)).second) {
            throw UsageError("--channel " + key + " is given twice");
        }
    }
    if (!args.worldToCamera.empty()) {
        Mat4d m{};
        std::size_t count = 0, pos = 0;
        const std::string& t = args.worldToCamera;
        while (pos <= t.size() && count < 17) {
            const std::size_t end = std::min(t.find(',', pos), t.size());
            double v = 0;
            const auto [p, ec] = std::from_chars(t.data() + pos, t.data() + end, v);
            if (ec != std::errc() || p != t.data() + end || !std::isfinite(v)) {
                count = 0;
                break;
            }
            if (count < 16) {
                m[count / 4][count % 4] = v;
            }
            ++count;
            pos = end + 1;
        }
        if (count != 16) {
            throw UsageError("--world-to-camera \"" + t.substr(0, 200) +
                             "\": expected 16 comma-separated numbers, row by row (OpenEXR's worldToCamera)");
        }
        options.worldToCamera = m;
    }
    return options;
}

GBuffer loadGBufferArg(const ShadeArgs& args) {
    const GBufferReadOptions options = gbufferReadOptions(args);
    if (args.gbuffer.starts_with(kBuiltin)) {
        if (!options.empty()) {
            throw UsageError("--channel and --world-to-camera apply to a G-buffer file, not " + args.gbuffer);
        }
        const std::string name = args.gbuffer.substr(kBuiltin.size());
        if (name != "shapes") {
            throw UsageError("unknown built-in G-buffer \"" + name + "\" (available: shapes)");
        }
        const auto [w, h] = parseSize(args.size);
        return cpu::analyticGBuffer(w, h);
    }
    if (args.sizeGiven) {
        throw UsageError("--size " + args.size + ": a G-buffer file has its own size; --size is for builtin:shapes");
    }
    return readGBuffer(args.gbuffer, options);
}

void writeImage(const fs::path& path, OutputFormat format, const cpu::ShadedImage& shaded, const FrameUniforms& frame) {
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

namespace {

// Writes the AOVs (into aovDir, when given), the G-buffer (when given) and the main
// output, each under a temporary name, renamed at the end with the main output last.
void writeOutputs(const fs::path& output, OutputFormat format, const std::string& aovDir,
                  const cpu::ShadedImage& shaded, const FrameUniforms& frame, const GBuffer* gbuffer,
                  const std::string& gbufferOut) {
    if (format == OutputFormat::Pfm && frame.transparent != 0) {
        std::cerr << "primshade: warning: " << output.string()
                  << ": PFM has no alpha channel; the transparent background is written as premultiplied RGB "
                     "(black where uncovered); use .exr or .png to keep alpha\n";
    }
    OutputSet outputs;
    for (std::size_t i = 0; i < frame.layers.size() && !aovDir.empty(); ++i) {
        const std::string stem = "layer" + std::to_string(frame.layers[i].sourceIndex);
        outputs.write(
            fs::path(aovDir) / (stem + ".u.pfm"), [&](const fs::path& tmp) { writePfm(tmp, shaded.u[i]); }, true);
        outputs.write(
            fs::path(aovDir) / (stem + ".I.pfm"), [&](const fs::path& tmp) { writePfm(tmp, shaded.intensity[i]); },
            true);
    }
    if (gbuffer != nullptr && !gbufferOut.empty()) {
        outputs.write(gbufferOut, [&](const fs::path& tmp) { writeGBufferExr(tmp, *gbuffer); });
    }
    outputs.write(output, [&](const fs::path& tmp) { writeImage(tmp, format, shaded, frame); });
    outputs.commit();
}

// The same file named by two outputs (-o, --gbuffer-out, an AOV in --aov-dir) is misuse:
// one would silently replace the other. Paths are compared after following links.
void checkDistinctOutputs(const fs::path& output, const std::string& gbufferOut, const std::string& aovDir) {
    const auto canonical = [](const fs::path& p) {
        std::error_code ec;
        const fs::path c = fs::weakly_canonical(resolveOutputPath(p), ec);
        return ec ? fs::absolute(p) : c;
    };
    const fs::path out = canonical(output);
    if (!gbufferOut.empty() && canonical(gbufferOut) == out) {
        throw UsageError("-o and --gbuffer-out name the same file " + output.string());
    }
    if (aovDir.empty()) {
        return;
    }
    const fs::path dir = canonical(aovDir);
    const auto isAovName = [](const std::string& name) {
        // layer<i>.u.pfm or layer<i>.I.pfm
        if (!name.starts_with("layer") || name.size() < 12) {
            return false;
        }
        std::size_t i = 5;
        while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) {
            ++i;
        }
        const std::string rest = name.substr(i);
        return i > 5 && (rest == ".u.pfm" || rest == ".I.pfm");
    };
    const auto check = [&](const fs::path& p, const char* option) {
        const fs::path c = canonical(p);
        if (c.parent_path() == dir && isAovName(c.filename().string())) {
            throw UsageError(std::string(option) + " " + p.string() + " is also an AOV file of --aov-dir " + aovDir);
        }
    };
    check(output, "-o");
    if (!gbufferOut.empty()) {
        check(gbufferOut, "--gbuffer-out");
    }
}

void checkTime(double time) {
    if (!std::isfinite(time)) {
        throw UsageError("--time must be a finite number of seconds");
    }
}

}  // namespace

int runShade(const ShadeArgs& args) {
    StageClock clock;
    const fs::path output = args.output;
    const OutputFormat format = outputFormat(output);
    checkTime(args.time);
    checkDistinctOutputs(output, "", args.aovDir);
    const Style style = loadStyleArg(args.style.empty() ? "builtin:default" : args.style);
    clock.mark("style");
    const GBuffer gbuffer = loadGBufferArg(args);
    clock.mark("read G-buffer");
    const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(gbuffer, args.time));

    cpu::ShadeOptions options;
    options.aovs = !args.aovDir.empty();
    options.threads = args.threads;
    options.smooth = !args.noSmooth;
    const cpu::ShadedImage shaded =
        args.reference ? cpu::shadeReference(gbuffer, frame, options) : cpu::shade(gbuffer, frame, options);
    clock.mark("shade");
    writeOutputs(output, format, args.aovDir, shaded, frame, nullptr, "");
    clock.mark("encode+write");

    if (args.timings) {
        std::cerr << "timings: " << clock.report() << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << gbuffer.width << "x" << gbuffer.height << ", "
                  << plural(frame.layers.size(), "layer", "layers") << ", "
                  << static_cast<int>(std::lround(clock.totalMs())) << " ms)\n";
    }
    return 0;
}

namespace {

// "AZ,EL,D" (degrees, degrees, bounding-sphere radii or "auto").
void parseCamera(const std::string& text, OrbitParams& params) {
    const auto c1 = text.find(',');
    const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(',', c1 + 1);
    const auto number = [&](const std::string& part, double& out) {
        char* end = nullptr;
        out = std::strtod(part.c_str(), &end);
        return !part.empty() && end == part.c_str() + part.size() && std::isfinite(out);
    };
    double az = 0, el = 0, dist = 0;
    const std::string dPart = c2 == std::string::npos ? "" : text.substr(c2 + 1);
    if (c2 == std::string::npos || !number(text.substr(0, c1), az) || !number(text.substr(c1 + 1, c2 - c1 - 1), el) ||
        (dPart != "auto" && !number(dPart, dist))) {
        throw UsageError("--camera \"" + text + "\": expected AZ,EL,D in degrees, degrees and radii (D may be auto)");
    }
    params.azimuthDeg = az;
    params.elevationDeg = el;  // the domains: render::validate
    if (dPart == "auto") {
        params.distanceRadii.reset();
    } else {
        params.distanceRadii = dist;
    }
}

// validate(RenderSettings)'s error as the command line's misuse, naming the option
// ("fov 175: ..." becomes "--fov 175: ...").
UsageError usageError(const SettingError& e) {
    std::string option = e.setting();
    std::replace(option.begin(), option.end(), '_', '-');
    std::string what = e.what();
    what = "--" + option + what.substr(std::min(what.size(), e.setting().size()));
    if (const auto at = what.find(" with samples "); at != std::string::npos) {
        what.replace(at, 14, " with --samples ");  // the pixel budget names both options
    }
    return UsageError(what);
}

}  // namespace

int runRender(const RenderArgs& args) {
    StageClock clock;
    const fs::path output = args.output;
    checkSequenceArgs(args);
    if (args.frames.empty()) {
        (void)outputFormat(output);  // a usage error for an unknown extension, before any work
    }
    if (!args.gbufferOut.empty() && lower(fs::path(args.gbufferOut).extension().string()) != ".exr") {
        throw UsageError("--gbuffer-out " + args.gbufferOut + ": the G-buffer is written as OpenEXR (.exr)");
    }
    checkDistinctOutputs(output, args.gbufferOut, args.aovDir);
    RenderSettings settings;
    std::tie(settings.width, settings.height) = parseSize(args.size);
    parseCamera(args.camera, settings.camera);
    settings.camera.fovYDeg = args.fov;
    settings.camera.orthographic = args.ortho;
    settings.shading = args.shading == "gl"    ? ShadingBackend::Gl
                       : args.shading == "cpu" ? ShadingBackend::Cpu
                                               : ShadingBackend::Auto;
    settings.samples = args.samples;
    settings.coverageSamples = args.coverageSamples;
    settings.smooth = !args.noSmooth;
    settings.time = args.time;
    if (args.turntable > 0) {
        settings.camera = turntableCamera(settings.camera, args.time, args.turntable);
    }
    settings.lightTurnDeg = lightOrbitDegrees(args.time, args.lightOrbit);
    settings.aovs = !args.aovDir.empty();
    settings.keepGBuffer = !args.gbufferOut.empty();
    if (args.maxBandPixels) {
        settings.maxBandPixels = *args.maxBandPixels;
    }
    try {
        validate(settings);
    } catch (const SettingError& e) {
        throw usageError(e);
    }
    const Style style = args.style.empty() ? loadStyleArg("builtin:default") : loadStyleArg(args.style);
    clock.mark("style");
    ImportOptions importOptions;
    if (args.flat) {
        importOptions.creaseAngleDeg = 0.0;
    } else if (args.creaseAngle) {
        importOptions.creaseAngleDeg = *args.creaseAngle;
    }
    const SceneSource input(args.meshes, importOptions, parseSceneUp(args.up, "--up"),
                            [](const std::string& w) { std::cerr << "primshade: warning: " << w << "\n"; });
    settings.up = input.up();
    if (args.cameraFromFile && !input.hasCamera()) {
        throw Error(input.name() + ": --camera-from-file: the file has no camera");
    }
    if (!args.frames.empty()) {
        return runRenderSequence(args, settings, style, input);
    }
    const Mesh scene = input.meshAt(args.time);
    clock.mark("load+preprocess");
    if (args.cameraFromFile) {
        settings.view = input.cameraAt(args.time, static_cast<double>(settings.width) / settings.height,
                                       upAxisTransform(settings.up));
    }
    SceneRenderer renderer;
    clock.mark("GL context");
    renderer.setMesh(scene, input.framing());
    clock.mark("upload");
    // Band by band into the files (RenderSettings::maxBandPixels): an 8K frame is never held whole.
    double writeMs = 0;
    const RenderResult result = renderToFiles(renderer, style, settings, output, args.aovDir, args.gbufferOut, writeMs);
    clock.mark("render+write");

    if (args.timings) {
        char compile[64] = "";
        if (result.backend == "gl") {
            std::snprintf(compile, sizeof compile, " incl. program compile %.1f ms", result.timings.shadeCompileMs);
        }
        char buf[224];
        std::snprintf(buf, sizeof buf,
                      " (render: G-buffer %.1f ms, shading %.1f ms%s, readback %.1f ms, resolve %.1f ms; "
                      "encode+write %.1f ms)",
                      result.timings.gbufferMs, result.timings.shadeMs, compile, result.timings.readbackMs,
                      result.timings.resolveMs, writeMs);
        std::cerr << "timings: " << clock.report() << buf << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << settings.width << "x" << settings.height << ", "
                  << plural(scene.triangleCount(), "triangle", "triangles") << ", "
                  << plural(result.frame.layers.size(), "layer", "layers") << ", " << result.backend << " shading on "
                  << renderer.rendererName() << ", " << static_cast<int>(std::lround(clock.totalMs())) << " ms)\n";
    }
    return 0;
}

int runValidate(const ValidateArgs& args) {
    int failed = 0;
    for (const std::string& file : args.styles) {
        try {
            (void)loadStyleArg(file);
            std::cout << file << ": ok\n";
        } catch (const StyleError& e) {
            for (const std::string& line : e.errors()) {
                std::cerr << e.file() << ": " << line << "\n";
            }
            ++failed;
        } catch (const UsageError&) {
            throw;
        } catch (const Error& e) {
            std::cerr << e.what() << "\n";
            ++failed;
        }
    }
    return failed > 0 ? 1 : 0;
}

int runPresets(const PresetsArgs& args) {
    if (!args.show.empty()) {
        std::string name = args.show;
        if (name.starts_with(kBuiltin)) {
            name = name.substr(kBuiltin.size());
        }
        const auto json = presetStyleJson(name);
        if (!json) {
            (void)loadStyleArg("builtin:" + name);  // the usage error listing the presets
        }
        std::cout << *json;
        if (!json->ends_with("\n")) {
            std::cout << "\n";
        }
        return 0;
    }
    // One line per preset: its builtin: name, padded, then its description.
    const std::vector<std::string> names = presetStyleNames();
    std::size_t width = 0;
    for (const std::string& name : names) {
        width = std::max(width, name.size());
    }
    for (const std::string& name : names) {
        const Style style = loadStyleArg("builtin:" + name);
        std::cout << "builtin:" << name;
        if (!style.description.empty()) {
            std::cout << std::string(width + 2 - name.size(), ' ') << style.description;
        }
        std::cout << "\n";
    }
    return 0;
}

int runPlot(const PlotArgs& args) {
    const fs::path output = args.output;
    if (outputFormat(output) != OutputFormat::Png) {
        throw UsageError(output.string() + ": plot writes a PNG image (.png)");
    }
    checkTime(args.time);
    const auto [width, height] = parseSize(args.size);
    if (width < 64 || height < 48) {
        throw UsageError("--size " + args.size + ": a plot is at least 64x48 pixels");
    }
    const Style style = loadStyleArg(args.style);
    if (style.layers.empty()) {
        throw Error(args.style + ": the style has no layers to plot");
    }
    if (args.layer >= 0 && static_cast<std::size_t>(args.layer) >= style.layers.size()) {
        const std::size_t n = style.layers.size();
        throw Error(args.style + ": --layer " + std::to_string(args.layer) + " does not exist (the style has " +
                    plural(n, "layer", "layers") + (n == 1 ? ": 0" : ", 0 to " + std::to_string(n - 1)) + ")");
    }
    FrameContext ctx;
    ctx.time = args.time;
    std::vector<ProfilePlot> plots;
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        if (args.layer < 0 || static_cast<std::size_t>(args.layer) == i) {
            plots.push_back(buildProfilePlot(style, i, ctx, width));
        }
    }
    const ImageF image = rasterizeProfilePlots(plots, width, height);
    OutputSet outputs;
    writePng(outputs.add(output), image);
    outputs.commit();
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << plots.size()
                  << (plots.size() == 1 ? " layer, " : " layers, ") << image.width << "x" << image.height << ")\n";
    }
    return 0;
}

}  // namespace primshade::cli
