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
#include "primshade/image/format.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/plot_raster.hpp"
#include "primshade/image/video.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/sequence.hpp"
#include "primshade/render/validate.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kBuiltin = "builtin:";

// The image format of an output name: a usage error for a folder or an unknown extension.
ImageFormat outputFormat(const fs::path& path) {
    try {
        return formatFor(path);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

AovFormat aovFormatArg(const std::string& aovDir, const std::string& aovFormat) {
    if (aovFormat != "pfm" && aovDir.empty()) {
        throw UsageError("--aov-format " + aovFormat + " is the format of --aov-dir's files: give --aov-dir DIR");
    }
    return aovFormat == "exr" ? AovFormat::Exr : AovFormat::Pfm;
}

// --quality applies to JPEG: anything else is misuse (it would be ignored).
void checkQuality(bool given, std::optional<ImageFormat> format) {
    if (given && format != ImageFormat::Jpeg) {
        throw UsageError("--quality is the JPEG quality: give an output name ending in .jpg");
    }
}

// -s: a style file or builtin:<preset>; an unknown preset is misuse.
Style loadStyleArg(const std::string& arg) {
    try {
        return loadStyleOrPreset(arg);
    } catch (const UnknownPresetError& e) {
        throw UsageError(e.what());
    }
}

// "WxH" (or "WXH") with both sides in [1, kMaxImageSide] and the product within the pixel limit.
std::pair<int, int> parseSize(const std::string& text) {
    const auto x = text.find_first_of("xX");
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

// The same file named by two outputs (-o, --gbuffer-out, an AOV in --aov-dir) is misuse:
// one would silently replace the other. Paths are compared after following links.
void checkDistinctOutputs(const fs::path& output, const std::string& gbufferOut, const std::string& aovDir,
                          AovFormat aovFormat) {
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
    const auto check = [&](const fs::path& p, const char* option) {
        const fs::path c = canonical(p);
        if (c.parent_path() == dir && isAovFileName(c.filename().string(), aovFormat)) {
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
    FrameFileSpec spec;
    spec.output = output;
    spec.format = outputFormat(output);
    checkQuality(args.qualityGiven, spec.format);
    spec.options.jpegQuality = args.quality;
    spec.aovDir = args.aovDir;
    spec.aovFormat = aovFormatArg(args.aovDir, args.aovFormat);
    checkTime(args.time);
    checkDistinctOutputs(output, "", args.aovDir, spec.aovFormat);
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
    // The whole image as one band (render writes many).
    RenderBand band;
    band.rows = gbuffer.height;
    band.frame = &frame;
    band.color = &shaded.color;
    band.u = &shaded.u;
    band.intensity = &shaded.intensity;
    FrameFiles files(spec, gbuffer.width, gbuffer.height);
    files.band(band);
    files.commit();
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

// Comma-separated finite numbers ("1,2.5,-3"); nothing when a part is not one.
std::optional<std::vector<double>> parseNumbers(const std::string& text) {
    std::vector<double> out;
    std::size_t pos = 0;
    while (true) {
        const std::size_t end = std::min(text.find(',', pos), text.size());
        const std::string part = text.substr(pos, end - pos);
        char* stop = nullptr;
        const double v = std::strtod(part.c_str(), &stop);
        if (part.empty() || stop != part.c_str() + part.size() || !std::isfinite(v)) {
            return std::nullopt;
        }
        out.push_back(v);
        if (end == text.size()) {
            return out;
        }
        pos = end + 1;
    }
}

// "AZ,EL" or "AZ,EL,D" (degrees, degrees, bounding-sphere radii or "auto"; omitted: auto).
void parseCamera(const std::string& text, OrbitParams& params) {
    const auto c1 = text.find(',');
    const auto c2 = c1 == std::string::npos ? std::string::npos : text.find(',', c1 + 1);
    const std::string dPart = c2 == std::string::npos ? "auto" : text.substr(c2 + 1);
    const auto angles = parseNumbers(text.substr(0, c2));
    const auto dist = dPart == "auto" ? std::optional<std::vector<double>>() : parseNumbers(dPart);
    if (!angles || angles->size() != 2 || (dPart != "auto" && (!dist || dist->size() != 1))) {
        throw UsageError("--camera \"" + text +
                         "\": expected AZ,EL or AZ,EL,D in degrees, degrees and radii (D may be auto)");
    }
    params.azimuthDeg = (*angles)[0];
    params.elevationDeg = (*angles)[1];  // the domains (and close-ups inside the sphere): render::validate
    if (dist) {
        params.distanceRadii = dist->front();
    } else {
        params.distanceRadii.reset();
    }
}

// "X,Y,Z" in world units.
Vec3d parsePan(const std::string& text) {
    const auto v = parseNumbers(text);
    if (!v || v->size() != 3) {
        throw UsageError("--pan \"" + text + "\": expected X,Y,Z in world units (added to the orbit centre)");
    }
    return {(*v)[0], (*v)[1], (*v)[2]};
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
    // An image (a still or a sequence's frames) of a known format, before any work; a
    // video's name is checkSequenceArgs'.
    const std::optional<VideoFormat> video = videoFormatFor(output);
    std::optional<ImageFormat> format;
    if (!video) {
        format = outputFormat(output);
    }
    checkSequenceArgs(args);
    checkQuality(args.qualityGiven, format);
    if (args.crf && video != VideoFormat::Mp4) {
        throw UsageError("--crf is the H.264 quality of an MP4 video: give -o NAME.mp4 with --frames");
    }
    if (!args.gbufferOut.empty() && toLower(fs::path(args.gbufferOut).extension().string()) != ".exr") {
        throw UsageError("--gbuffer-out " + args.gbufferOut + ": the G-buffer is written as OpenEXR (.exr)");
    }
    const AovFormat aovFormat = aovFormatArg(args.aovDir, args.aovFormat);
    checkDistinctOutputs(output, args.gbufferOut, args.aovDir, aovFormat);
    RenderSettings settings;
    std::tie(settings.width, settings.height) = parseSize(args.size);
    parseCamera(args.camera, settings.camera);
    if (!args.pan.empty()) {
        if (args.cameraFromFile) {
            throw UsageError("--pan moves the orbit camera's centre: not with --camera-from-file");
        }
        settings.pan = parsePan(args.pan);
    }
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
        settings.view =
            fileCamera(input, args.time, static_cast<double>(settings.width) / settings.height, settings.up);
    }
    SceneRenderer renderer;
    clock.mark("GL context");
    renderer.setMesh(scene, input.framing());
    clock.mark("upload");
    // Band by band into the files (RenderSettings::maxBandPixels): an 8K frame is never held whole.
    double writeMs = 0;
    FrameFileSpec spec;
    spec.output = output;
    spec.format = *format;
    spec.options.jpegQuality = args.quality;
    spec.aovDir = args.aovDir;
    spec.aovFormat = aovFormat;
    spec.gbufferOut = args.gbufferOut;
    const RenderResult result = renderToFiles(renderer, style, settings, spec, writeMs);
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
    if (outputFormat(output) != ImageFormat::Png) {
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
