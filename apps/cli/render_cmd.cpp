// `primshade render`: meshes (or the built-in scene) rendered with a style into an image,
// its AOVs and its G-buffer, band by band (FrameFiles); --frames hands over to
// runRenderSequence (sequence_cmd.hpp).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <system_error>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "apps/cli/gl_startup.hpp"
#include "apps/cli/render_outputs.hpp"
#include "apps/cli/sequence_cmd.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/text.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/image/video.hpp"
#include "primshade/lines/lines.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"
#include "primshade/render/sequence.hpp"
#include "primshade/render/validate.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

render::RenderSettings checkedRenderSettings(const RenderArgs& args) {
    const fs::path output = args.output;
    // An image (a still or a sequence's frames) of a known format, before any work; a
    // video's name is checkSequenceArgs'.
    const std::optional<image::VideoFormat> video = image::videoFormatFor(output);
    std::optional<image::ImageFormat> format;
    if (!video) {
        format = outputFormat(output);
    }
    checkSequenceArgs(args);
    checkQuality(args.qualityGiven, format);
    if (args.crf && video != image::VideoFormat::Mp4) {
        throw UsageError("--crf is the H.264 quality of an MP4 video: give -o NAME.mp4 with --frames");
    }
    if (!args.gbufferOut.empty() && toLower(fs::path(args.gbufferOut).extension().string()) != ".exr") {
        throw UsageError("--gbuffer-out " + args.gbufferOut + ": the G-buffer is written as OpenEXR (.exr)");
    }
    const image::AovFormat aovFormat = aovFormatArg(args.aovDir, args.aovFormat);
    checkDistinctOutputs(output, args.gbufferOut, args.aovDir, aovFormat);
    if (!args.linesSvg.empty()) {
        const fs::path svg = args.linesSvg;
        if (toLower(svg.extension().string()) != ".svg") {
            throw UsageError("--lines-svg " + args.linesSvg + ": the lines are written as SVG (.svg)");
        }
        if (render::FramePattern::isPattern(svg) != args.frames.has_value()) {
            throw UsageError("--lines-svg " + args.linesSvg +
                             (args.frames ? ": a sequence writes one SVG per frame: put '#' for the frame number in "
                                            "the name (lines_####.svg)"
                                          : ": '#' is the frame number of a sequence; give --frames FIRST:LAST"));
        }
        if (image::videoFormatFor(output)) {
            throw UsageError("--lines-svg writes a file per frame: give image frames (out_####.png), not a video");
        }
        std::error_code ec1, ec2;
        if (fs::weakly_canonical(svg, ec1) == fs::weakly_canonical(output, ec2) && !ec1 && !ec2) {
            throw UsageError("-o and --lines-svg name the same file " + args.linesSvg);
        }
    }
    render::RenderSettings settings;
    settings.width = args.size.width;
    settings.height = args.size.height;
    settings.camera = args.camera;
    if (args.pan) {
        if (args.cameraFromFile) {
            throw UsageError("--pan moves the orbit camera's centre: not with --camera-from-file");
        }
        settings.pan = *args.pan;
    }
    settings.camera.fovYDeg = args.fov;
    settings.camera.orthographic = args.ortho;
    settings.shading = args.shading;
    settings.samples = args.samples;
    settings.coverageSamples = args.coverageSamples;
    settings.smooth = !args.noSmooth;
    settings.normalMaps = !args.noNormalMaps;
    settings.time = args.time;
    if (args.turntable > 0) {
        settings.camera = render::turntableCamera(settings.camera, args.time, args.turntable);
    }
    settings.lightTurnDeg = render::lightOrbitDegrees(args.time, args.lightOrbit);
    settings.aovs = !args.aovDir.empty();
    settings.keepGBuffer = !args.gbufferOut.empty();
    if (args.maxBandPixels) {
        settings.maxBandPixels = *args.maxBandPixels;
    }
    try {
        render::validate(settings);
    } catch (const render::SettingError& e) {
        throw usageError(e);
    }
    return settings;
}

int runRender(const RenderArgs& args) {
    StageClock clock;
    const fs::path output = args.output;
    render::RenderSettings settings = checkedRenderSettings(args);  // every usage check first
    std::optional<image::ImageFormat> format;
    if (!image::videoFormatFor(output)) {
        format = outputFormat(output);
    }
    const image::AovFormat aovFormat = aovFormatArg(args.aovDir, args.aovFormat);
    const Style style = args.style.empty() ? loadStyleArg("builtin:default") : loadStyleArg(args.style);
    clock.mark("style");
    if (args.frames) {
        settings.sequence = true;
        if (!args.maxBandPixels) {
            settings.maxBandPixels = render::kSequenceMaxBandPixels;
        }
    }
    // The GL context and the (first) frame's first draws on a thread while the scene loads.
    GlStartup gl(style, settings);
    if (args.meshes.empty()) {
        gl.sceneLoaded();  // the built-in scene: no importer is forked, the thread may start now
    }
    const render::SceneSource input = openScene(args.meshes, args.up, args.creaseAngle, args.flat);
    gl.sceneLoaded();
    settings.up = input.up();
    if (args.cameraFromFile && !input.hasCamera()) {
        throw Error(input.name() + ": --camera-from-file: the file has no camera");
    }
    if (args.frames) {
        return runRenderSequence(args, settings, style, input, gl);
    }
    const geometry::Mesh scene = input.meshAt(args.time);
    clock.mark("load+preprocess");
    if (args.cameraFromFile) {
        settings.view =
            fileCamera(input, args.time, static_cast<double>(settings.width) / settings.height, settings.up);
    }
    const std::unique_ptr<render::SceneRenderer> started = gl.take();
    render::SceneRenderer& renderer = *started;
    clock.mark("GL wait");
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
    spec.lineAov = lines::hasLines(style);
    spec.linesSvg = args.linesSvg;
    for (const std::string& w : renderer.lineWarnings(style)) {
        std::cerr << "primshade: warning: " << w << "\n";
    }
    const render::RenderResult result = renderToFiles(renderer, style, settings, spec, writeMs);
    clock.mark("render+write");

    if (args.timings) {
        char compile[64] = "";
        if (result.backend == "gl") {
            std::snprintf(compile, sizeof compile, " incl. program compile %.1f ms", result.timings.shadeCompileMs);
        }
        char buf[256];
        std::snprintf(
            buf, sizeof buf,
            " (render: G-buffer %.1f ms, shading %.1f ms%s, readback %.1f ms, resolve %.1f ms, lines %.1f ms; "
            "encode+write %.1f ms)",
            result.timings.gbufferMs, result.timings.shadeMs, compile, result.timings.readbackMs,
            result.timings.resolveMs, result.timings.linesMs, writeMs);
        char thread[128];
        std::snprintf(thread, sizeof thread, " (GL thread beside the load: context %.1f ms, first draws %.1f ms)",
                      gl.contextMs(), gl.warmMs());
        std::cerr << "timings: " << clock.report() << thread << buf << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << settings.width << "x" << settings.height << ", "
                  << plural(scene.triangleCount(), "triangle", "triangles") << ", "
                  << plural(result.frame.layers.size(), "layer", "layers") << ", " << result.backend << " shading on "
                  << renderer.rendererName() << ", " << static_cast<int>(std::lround(clock.totalMs())) << " ms)\n";
    }
    return 0;
}

}  // namespace primshade::cli
