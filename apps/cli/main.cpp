// primshade: the command-line tool. Thin: parses arguments, calls the libraries, maps
// errors to exit codes (0 ok, 1 runtime or input error, 2 usage) and one line on stderr.
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli/commands.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/memory.hpp"

namespace {

constexpr const char* kVersion = PRIMSHADE_VERSION;

}  // namespace

int main(int argc, char** argv) {
    // A sequence frees and allocates the same frame buffers every frame: keep them.
    primshade::retainFreedMemory();
    CLI::App app{"primshade: dynamic stylized shading primitives (NPAR 2011) for 3D models and G-buffers", "primshade"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("primshade ") + kVersion);
    app.footer("Run 'primshade COMMAND --help' for a command's options.");

    bool smoothAlias = false;  // --smooth: a no-op (smoothing is on by default)
    // Options parsed into typed values after CLI11 (args.hpp), as their text first.
    std::string shadeSize, renderSize, renderCamera, renderPan, renderUp, renderShading, renderFrames, plotSize;
    primshade::cli::ShadeArgs shadeArgs;
    CLI::App* shadeCmd = app.add_subcommand("shade", "Shade a G-buffer (OpenEXR file or PFM folder) with a style");
    shadeCmd
        ->add_option("gbuffer", shadeArgs.gbuffer, "G-buffer: a .exr file, a folder of PFM files, or builtin:shapes")
        ->required();
    shadeCmd->add_option("-s,--style", shadeArgs.style,
                         "Style file (.json) or builtin:<preset>; default builtin:default");
    shadeCmd
        ->add_option("-o,--output", shadeArgs.output, "Output image: .png or .jpg (sRGB 8-bit), .exr or .pfm (linear)")
        ->required();
    auto* shadeQuality = shadeCmd->add_option("--quality", shadeArgs.quality, "JPEG quality of a .jpg output, 1-100")
                             ->default_val(90)
                             ->check(CLI::Range(1, 100));
    shadeCmd->add_option("--aov-dir", shadeArgs.aovDir,
                         "Also write the AOVs (u and I per enabled layer) into this folder: layer<i>.u.pfm and "
                         "layer<i>.I.pfm, or with --aov-format exr one aovs.exr");
    shadeCmd
        ->add_option("--aov-format", shadeArgs.aovFormat,
                     "pfm (a file per layer and plane) or exr (one multilayer OpenEXR, channels layer<i>.u and "
                     "layer<i>.I, for compositors)")
        ->default_val("pfm")
        ->check(CLI::IsMember({"pfm", "exr"}));
    shadeCmd->add_option("--time", shadeArgs.time, "Time in seconds for time-driven curves")->default_val(0.0);
    shadeCmd->add_option("--size", shadeSize, "Size WxH of builtin:shapes (a G-buffer file has its own)")
        ->default_val("1280x720");
    shadeCmd->add_option("--threads", shadeArgs.threads, "Worker threads (0: all cores)")
        ->default_val(0)
        ->check(CLI::Range(0, 1024));
    shadeCmd->add_flag("--reference", shadeArgs.reference, "Use the scalar C++ reference instead of the SIMD engine");
    shadeCmd->add_flag("-q,--quiet", shadeArgs.quiet, "Print nothing on success");
    shadeCmd->add_flag("--timings", shadeArgs.timings, "Print the time of each stage on stderr");
    auto* shadeNoSmooth =
        shadeCmd->add_flag("--no-smooth", shadeArgs.noSmooth,
                           "Do not smooth hard steps and constant ramps over a pixel (on by default, as in render)");
    shadeCmd->add_flag("--smooth", smoothAlias, "Accepted for compatibility: smoothing is on by default")
        ->excludes(shadeNoSmooth);
    shadeCmd
        ->add_option("--channel", shadeArgs.channels,
                     "KEY=NAME: which pass of a layered EXR (Blender's) is what; KEY: layer, normal, position, "
                     "tangent, coverage, curvature (docs/blender.md); repeatable")
        ->allow_extra_args(false);
    shadeCmd->add_option("--world-to-camera", shadeArgs.worldToCamera,
                         "m00,...,m33: the camera of a layered EXR without a worldToCamera attribute (OpenEXR's "
                         "convention: row vectors, camera looking down +Z)");

    primshade::cli::RenderArgs renderArgs;
    CLI::App* renderCmd = app.add_subcommand("render", "Render meshes with a style (headless OpenGL)");
    renderCmd->add_option(
        "meshes", renderArgs.meshes,
        "Mesh files (.obj .ply .stl .off .gltf .glb .fbx .dae .3ds .blend); none: the built-in scene");
    renderCmd->add_option("-s,--style", renderArgs.style,
                          "Style file (.json) or builtin:<preset>; default builtin:default");
    renderCmd
        ->add_option("-o,--output", renderArgs.output,
                     "Output image: .png, .jpg, .exr or .pfm; with --frames a name with # (out_####.png) or a video "
                     "(.mp4, .gif)")
        ->required();
    auto* renderQuality =
        renderCmd->add_option("--quality", renderArgs.quality, "JPEG quality of .jpg images and frames, 1-100")
            ->default_val(90)
            ->check(CLI::Range(1, 100));
    renderCmd
        ->add_option("--crf", renderArgs.crf,
                     "H.264 constant rate factor of an .mp4 video: 0 (lossless) to 51 (smallest); default 18")
        ->check(CLI::Range(0, 51));
    renderCmd->add_option("--size", renderSize, "Image size WxH (or WXH)")->default_val("1280x720");
    renderCmd
        ->add_option("--camera", renderCamera,
                     "Orbit camera AZ,EL[,D]: degrees, degrees, distance in bounding-sphere radii or auto (omitted: "
                     "auto, the scene fits); a D of 1 or less puts the camera inside the sphere, for close-ups")
        ->default_val("30,20,auto");
    renderCmd->add_option("--pan", renderPan,
                          "X,Y,Z: world units added to the orbit centre (the editor's pan; the camera moves with it)");
    renderCmd
        ->add_option("--up", renderUp,
                     "The files' up axis: auto (what the file says: FBX metadata, Blender Z, else Y), y or z")
        ->default_val("auto")
        ->check(CLI::IsMember({"auto", "y", "z"}));
    auto* crease = renderCmd
                       ->add_option("--crease-angle", renderArgs.creaseAngle,
                                    "Recompute every normal, with hard edges where faces meet at more than DEG "
                                    "degrees (default: keep the file's normals; 60 where it has none)")
                       ->check(CLI::Range(0.0, 180.0));
    renderCmd->add_flag("--flat", renderArgs.flat, "Flat shading: every face its own normal (--crease-angle 0)")
        ->excludes(crease);
    auto* fov = renderCmd->add_option("--fov", renderArgs.fov, "Vertical field of view in degrees")->default_val(30.0);
    renderCmd->add_flag("--ortho", renderArgs.ortho, "Orthographic: shows the bounding sphere's diameter vertically")
        ->excludes(fov);
    renderCmd->add_option("--shading", renderShading, "gl, cpu or auto (the faster one here)")
        ->default_val("auto")
        ->check(CLI::IsMember({"gl", "cpu", "auto"}));
    renderCmd->add_option("--samples", renderArgs.samples, "Samples per pixel: 1, 4, 9 or 16")->default_val(1);
    renderCmd
        ->add_option("--coverage-samples", renderArgs.coverageSamples,
                     "Anti-aliased silhouettes: coverage samples per pixel for the edge over the background, "
                     "shading stays one sample per pixel: 4 or 8 (where the OpenGL has 8), or 1 for hard edges")
        ->default_val(4)
        ->check(CLI::IsMember({1, 4, 8}));
    auto* renderNoSmooth =
        renderCmd->add_flag("--no-smooth", renderArgs.noSmooth,
                            "Do not smooth hard steps and constant ramps over a pixel (on by default, as in shade)");
    renderCmd->add_flag("--smooth", smoothAlias, "Accepted for compatibility: smoothing is on by default")
        ->excludes(renderNoSmooth);
    renderCmd->add_flag("--no-normal-maps", renderArgs.noNormalMaps,
                        "Ignore the materials' normal maps: shade with the mesh's own normals");
    renderCmd->add_option("--aov-dir", renderArgs.aovDir,
                          "Also write the AOVs (u and I per enabled layer) into this folder: layer<i>.u.pfm and "
                          "layer<i>.I.pfm, or with --aov-format exr one aovs.exr");
    renderCmd
        ->add_option("--aov-format", renderArgs.aovFormat,
                     "pfm (a file per layer and plane) or exr (one multilayer OpenEXR, channels layer<i>.u and "
                     "layer<i>.I, for compositors)")
        ->default_val("pfm")
        ->check(CLI::IsMember({"pfm", "exr"}));
    renderCmd->add_option("--gbuffer-out", renderArgs.gbufferOut,
                          "Also write the G-buffer as OpenEXR, for shade: one sample per pixel at the output size "
                          "(with --samples N, the pixel centres' sample), A the coverage of --coverage-samples");
    auto* renderTime =
        renderCmd->add_option("--time", renderArgs.time, "Time in seconds for time-driven curves and animated files")
            ->default_val(0.0);
    renderCmd->add_option(
        "--frames", renderFrames,
        "Render frames FIRST:LAST (inclusive) at time frame/fps; -o names a sequence with '#' for "
        "the zero-padded frame number (out_####.png, .jpg, .exr, .pfm) or a video (.mp4, .gif, by ffmpeg)");
    renderCmd->add_option("--fps", renderArgs.fps, "Frames per second of --frames")->default_val(24.0);
    renderCmd
        ->add_option("--turntable", renderArgs.turntable,
                     "The camera orbits once about the up axis every SECONDS (from --camera's azimuth at time 0)")
        ->check(CLI::PositiveNumber);
    renderCmd->add_flag("--camera-from-file", renderArgs.cameraFromFile,
                        "Look through the first mesh file's first camera (animated when the file animates it) "
                        "instead of --camera");
    renderCmd
        ->add_option("--light-orbit", renderArgs.lightOrbit,
                     "World-space lights turn once about the up axis every SECONDS")
        ->check(CLI::PositiveNumber);
    renderCmd->add_flag("-q,--quiet", renderArgs.quiet, "Print nothing on success (and no progress of --frames)");
    renderCmd->add_flag("--timings", renderArgs.timings, "Print the time of each stage on stderr");
    // Hidden (tests, measurements): samples per band; 0 renders the frame in one pass.
    renderCmd->add_option("--max-band-pixels", renderArgs.maxBandPixels)->check(CLI::NonNegativeNumber)->group("");

    primshade::cli::ValidateArgs validateArgs;
    CLI::App* validateCmd = app.add_subcommand("validate", "Check style files; prints ok or every error");
    validateCmd->add_option("style", validateArgs.styles, "Style files (.json) or builtin:<preset>")->required();

    primshade::cli::PresetsArgs presetsArgs;
    CLI::App* presetsCmd = app.add_subcommand("presets", "List the built-in preset styles, or print one");
    presetsCmd->add_option("--show", presetsArgs.show,
                           "Print the style file of preset NAME (a starting point for your own style)");

    primshade::cli::PlotArgs plotArgs;
    CLI::App* plotCmd =
        app.add_subcommand("plot", "Draw each layer's intensity profile I(u) on its ramp's colours, f and c marked");
    plotCmd->add_option("style", plotArgs.style, "Style file (.json) or builtin:<preset>")->required();
    plotCmd->add_option("-o,--output", plotArgs.output, "Output image (.png)")->required();
    plotCmd->add_option("--layer", plotArgs.layer, "Plot only layer N (0 = bottom); default every layer, stacked")
        ->check(CLI::NonNegativeNumber);
    plotCmd->add_option("--size", plotSize, "Size WxH of each layer's plot")->default_val("480x200");
    plotCmd->add_option("--time", plotArgs.time, "Time in seconds for time-driven curves")->default_val(0.0);
    plotCmd->add_flag("-q,--quiet", plotArgs.quiet, "Print nothing on success");

    primshade::cli::ExportGlslArgs exportGlslArgs;
    CLI::App* exportCmd = app.add_subcommand(
        "export", "Export for other programs: glsl (a look as shader code), gltf (a scene with κ and tangents)");
    exportCmd->allow_extras();  // an unknown format is named below, after the formats' subcommands
    CLI::App* exportGlslCmd = exportCmd->add_subcommand(
        "glsl", "The style as fragment-shader code: vec4 primshade_shade(position, normal, tangent, curvature, time)");
    exportGlslCmd->add_option("style", exportGlslArgs.style, "Style file (.json) or builtin:<preset>")->required();
    exportGlslCmd->add_option("-o,--output", exportGlslArgs.output, "Output GLSL (.glsl or .frag), no #version")
        ->required();
    exportGlslCmd->add_flag("--es", exportGlslArgs.es, "GLSL ES 3.00 (WebGL2) instead of GLSL 4.50 core");
    auto* exportUniforms = exportGlslCmd->add_flag(
        "--uniforms", exportGlslArgs.uniforms,
        "The generic program: the frame's layers, stops and curves in uniform blocks the host fills, described by a "
        "JSON file beside the output (default: the style's constants inlined)");
    exportGlslCmd
        ->add_option("--json", exportGlslArgs.json,
                     "With --uniforms: the JSON's path (default: the output's name, .json)")
        ->needs(exportUniforms);
    exportGlslCmd->add_flag("--no-smooth", exportGlslArgs.noSmooth, "Without the edge smoothing of hard steps");
    exportGlslCmd->add_flag("-q,--quiet", exportGlslArgs.quiet, "Print nothing on success");
    primshade::cli::ExportGltfArgs gltfArgs;
    std::string gltfUp;
    CLI::App* gltfCmd = exportCmd->add_subcommand(
        "gltf",
        "Write the prepared scene as binary glTF (.glb) with κ and tangents per vertex (the web viewer's input)");
    gltfCmd->add_option("meshes", gltfArgs.meshes, "Mesh files, as render takes them")->required();
    gltfCmd->add_option("-o,--output", gltfArgs.output, "Output file (.glb)")->required();
    gltfCmd->add_option("--up", gltfUp, "The files' up axis: auto, y or z (as render's --up)")
        ->default_val("auto")
        ->check(CLI::IsMember({"auto", "y", "z"}));
    auto* gltfCrease = gltfCmd
                           ->add_option("--crease-angle", gltfArgs.creaseAngle,
                                        "Recompute every normal with hard edges above DEG degrees (as render's)")
                           ->check(CLI::Range(0.0, 180.0));
    gltfCmd->add_flag("--flat", gltfArgs.flat, "Every face its own normal (as render's --flat)")->excludes(gltfCrease);
    gltfCmd->add_option("--time", gltfArgs.time, "Time in seconds: the pose of animated files")->default_val(0.0);
    gltfCmd->add_flag("-q,--quiet", gltfArgs.quiet, "Print nothing on success");

    // "primshade help [COMMAND]" is "primshade [COMMAND] --help".
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] == "help") {
        args.erase(args.begin());
        args.resize(std::min<std::size_t>(args.size(), 1));
        args.emplace_back("--help");
    }
    std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
    try {
        app.parse(args);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {
            return app.exit(e);  // --help, --version
        }
        std::cerr << "primshade: " << e.what() << " (see primshade --help)\n";
        return 2;
    }

    shadeArgs.sizeGiven = shadeCmd->count("--size") > 0;
    shadeArgs.qualityGiven = shadeQuality->count() > 0;
    renderArgs.qualityGiven = renderQuality->count() > 0;
    try {
        namespace cli = primshade::cli;
        if (*shadeCmd) {
            shadeArgs.size = cli::parseSize(shadeSize);
            return cli::runShade(shadeArgs);
        }
        if (*renderCmd) {
            renderArgs.timeGiven = renderTime->count() > 0;
            renderArgs.size = cli::parseSize(renderSize);
            renderArgs.camera = cli::parseCamera(renderCamera);
            if (!renderPan.empty()) {
                renderArgs.pan = cli::parsePan(renderPan);
            }
            renderArgs.up = primshade::parseSceneUp(renderUp, "--up");  // CLI11 checked the value
            renderArgs.shading = renderShading == "gl"    ? primshade::ShadingBackend::Gl
                                 : renderShading == "cpu" ? primshade::ShadingBackend::Cpu
                                                          : primshade::ShadingBackend::Auto;
            if (!renderFrames.empty()) {
                renderArgs.frames = cli::parseFrames(renderFrames);
            }
            return cli::runRender(renderArgs);
        }
        if (*validateCmd) {
            return primshade::cli::runValidate(validateArgs);
        }
        if (*presetsCmd) {
            return primshade::cli::runPresets(presetsArgs);
        }
        if (*exportGlslCmd) {
            return primshade::cli::runExportGlsl(exportGlslArgs);
        }
        if (*gltfCmd) {
            gltfArgs.up = primshade::parseSceneUp(gltfUp, "--up");  // CLI11 checked the value
            return cli::runExportGltf(gltfArgs);
        }
        if (*exportCmd) {
            const std::vector<std::string> rest = exportCmd->remaining();
            throw cli::UsageError(rest.empty()
                                      ? "export: which format? (export glsl, export gltf)"
                                      : "export " + rest.front() + ": unknown format (export glsl, export gltf)");
        }
        if (*plotCmd) {
            plotArgs.size = cli::parseSize(plotSize);
            return primshade::cli::runPlot(plotArgs);
        }
    } catch (const primshade::cli::UsageError& e) {
        std::cerr << "primshade: " << e.what() << "\n";
        return 2;
    } catch (const primshade::Error& e) {
        std::cerr << "primshade: " << e.what() << "\n";
        return 1;
    } catch (const std::bad_alloc&) {
        std::cerr << "primshade: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "primshade: " << e.what() << "\n";
        return 1;
    }
    return 2;
}
