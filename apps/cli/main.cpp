// primshade: the command-line tool. Thin: parses arguments, calls the libraries, maps
// errors to exit codes (0 ok, 1 runtime or input error, 2 usage) and one line on stderr.
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/cli/commands.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/memory.hpp"

namespace {

constexpr const char* kVersion = PRIMSHADE_VERSION;

// The `render` command's table (and that of the render command line `submit slurm --`
// takes): options as text first, typed by renderArgsOf once parsed.
struct RenderCli {
    primshade::cli::RenderArgs args;
    std::string size, camera, pan, up, shading, frames, shard;
    CLI::Option* quality = nullptr;
    CLI::Option* time = nullptr;
    bool smoothAlias = false;  // --smooth: a no-op (smoothing is on by default)
};

CLI::App* addRenderCommand(CLI::App& app, RenderCli& r) {
    CLI::App* cmd = app.add_subcommand("render", "Render meshes with a style (headless OpenGL)");
    cmd->add_option("meshes", r.args.meshes,
                    "Mesh files (.obj .ply .stl .off .gltf .glb .fbx .dae .3ds .blend); none: the built-in scene");
    cmd->add_option("-s,--style", r.args.style, "Style file (.json) or builtin:<preset>; default builtin:default");
    cmd->add_option("-o,--output", r.args.output,
                    "Output image: .png, .jpg, .exr or .pfm; with --frames a name with # (out_####.png) or a video "
                    "(.mp4, .gif)")
        ->required();
    r.quality = cmd->add_option("--quality", r.args.quality, "JPEG quality of .jpg images and frames, 1-100")
                    ->default_val(90)
                    ->check(CLI::Range(1, 100));
    cmd->add_option("--crf", r.args.crf,
                    "H.264 constant rate factor of an .mp4 video: 0 (lossless) to 51 (smallest); default 18")
        ->check(CLI::Range(0, 51));
    cmd->add_option("--size", r.size, "Image size WxH (or WXH)")->default_val("1280x720");
    cmd->add_option("--camera", r.camera,
                    "Orbit camera AZ,EL[,D]: degrees, degrees, distance in bounding-sphere radii or auto (omitted: "
                    "auto, the scene fits); a D of 1 or less puts the camera inside the sphere, for close-ups")
        ->default_val("30,20,auto");
    cmd->add_option("--pan", r.pan,
                    "X,Y,Z: world units added to the orbit centre (the editor's pan; the camera moves with it)");
    cmd->add_option("--up", r.up,
                    "The files' up axis: auto (what the file says: FBX metadata, Blender Z, else Y), y or z")
        ->default_val("auto")
        ->check(CLI::IsMember({"auto", "y", "z"}));
    auto* crease = cmd->add_option("--crease-angle", r.args.creaseAngle,
                                   "Recompute every normal, with hard edges where faces meet at more than DEG "
                                   "degrees (default: keep the file's normals; 60 where it has none)")
                       ->check(CLI::Range(0.0, 180.0));
    cmd->add_flag("--flat", r.args.flat, "Flat shading: every face its own normal (--crease-angle 0)")
        ->excludes(crease);
    auto* fov = cmd->add_option("--fov", r.args.fov, "Vertical field of view in degrees")->default_val(30.0);
    cmd->add_flag("--ortho", r.args.ortho, "Orthographic: shows the bounding sphere's diameter vertically")
        ->excludes(fov);
    cmd->add_option("--shading", r.shading, "gl, cpu or auto (the faster one here)")
        ->default_val("auto")
        ->check(CLI::IsMember({"gl", "cpu", "auto"}));
    cmd->add_option("--samples", r.args.samples, "Samples per pixel: 1, 4, 9 or 16")->default_val(1);
    cmd->add_option("--coverage-samples", r.args.coverageSamples,
                    "Anti-aliased silhouettes: coverage samples per pixel for the edge over the background, "
                    "shading stays one sample per pixel: 4 or 8 (where the OpenGL has 8), or 1 for hard edges")
        ->default_val(4)
        ->check(CLI::IsMember({1, 4, 8}));
    auto* noSmooth =
        cmd->add_flag("--no-smooth", r.args.noSmooth,
                      "Do not smooth hard steps and constant ramps over a pixel (on by default, as in shade)");
    cmd->add_flag("--smooth", r.smoothAlias, "Accepted for compatibility: smoothing is on by default")
        ->excludes(noSmooth);
    cmd->add_flag("--no-normal-maps", r.args.noNormalMaps,
                  "Ignore the materials' normal maps: shade with the mesh's own normals");
    cmd->add_option("--aov-dir", r.args.aovDir,
                    "Also write the AOVs (u and I per enabled layer) into this folder: layer<i>.u.pfm and "
                    "layer<i>.I.pfm, or with --aov-format exr one aovs.exr");
    cmd->add_option("--aov-format", r.args.aovFormat,
                    "pfm (a file per layer and plane) or exr (one multilayer OpenEXR, channels layer<i>.u and "
                    "layer<i>.I, for compositors)")
        ->default_val("pfm")
        ->check(CLI::IsMember({"pfm", "exr"}));
    cmd->add_option("--gbuffer-out", r.args.gbufferOut,
                    "Also write the G-buffer as OpenEXR, for shade: one sample per pixel at the output size "
                    "(with --samples N, the pixel centres' sample), A the coverage of --coverage-samples");
    cmd->add_option("--lines-svg", r.args.linesSvg,
                    "Also write the style's visible ink lines (its \"lines\") as SVG paths in image coordinates, "
                    "for print and vector work; with --frames a name with '#' for the frame number (lines_####.svg)");
    r.time = cmd->add_option("--time", r.args.time, "Time in seconds for time-driven curves and animated files")
                 ->default_val(0.0);
    cmd->add_option("--frames", r.frames,
                    "Render frames FIRST:LAST (inclusive) at time frame/fps; -o names a sequence with '#' for "
                    "the zero-padded frame number (out_####.png, .jpg, .exr, .pfm) or a video (.mp4, .gif, by ffmpeg)");
    cmd->add_option("--fps", r.args.fps, "Frames per second of --frames")->default_val(24.0);
    cmd->add_option("--shard", r.shard,
                    "I/N: render only the I-th (from 0) of N contiguous chunks of --frames, named as in the whole "
                    "range (a job array's task: --shard $SLURM_ARRAY_TASK_ID/N; docs/farm.md)");
    cmd->add_flag("--skip-existing", r.args.skipExisting,
                  "Do not render frames whose file is already there (frames are written whole, so a file there is "
                  "complete): a rerun resumes");
    cmd->add_option("--turntable", r.args.turntable,
                    "The camera orbits once about the up axis every SECONDS (from --camera's azimuth at time 0)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--camera-from-file", r.args.cameraFromFile,
                  "Look through the first mesh file's first camera (animated when the file animates it) "
                  "instead of --camera");
    cmd->add_option("--light-orbit", r.args.lightOrbit, "World-space lights turn once about the up axis every SECONDS")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("-q,--quiet", r.args.quiet, "Print nothing on success (and no progress of --frames)");
    cmd->add_flag("--timings", r.args.timings, "Print the time of each stage on stderr");
    // Hidden (tests, measurements): samples per band; 0 renders the frame in one pass.
    cmd->add_option("--max-band-pixels", r.args.maxBandPixels)->check(CLI::NonNegativeNumber)->group("");
    return cmd;
}

primshade::cli::RenderArgs renderArgsOf(RenderCli& r) {
    namespace cli = primshade::cli;
    r.args.qualityGiven = r.quality->count() > 0;
    r.args.timeGiven = r.time->count() > 0;
    r.args.size = cli::parseSize(r.size);
    r.args.camera = cli::parseCamera(r.camera);
    if (!r.pan.empty()) {
        r.args.pan = cli::parsePan(r.pan);
    }
    r.args.up = primshade::render::parseSceneUp(r.up, "--up");  // CLI11 checked the value
    r.args.shading = r.shading == "gl"    ? primshade::render::ShadingBackend::Gl
                     : r.shading == "cpu" ? primshade::render::ShadingBackend::Cpu
                                          : primshade::render::ShadingBackend::Auto;
    if (!r.frames.empty()) {
        r.args.frames = cli::parseFrames(r.frames);
    }
    if (!r.shard.empty()) {
        r.args.shard = cli::parseShardArg(r.shard);
    }
    return r.args;
}

// The words of a render command line that `table` parsed, each as the table read it: an
// option's name, its value (split off --name=VALUE and -xVALUE), or a positional.
std::vector<primshade::cli::RenderWord> renderWords(const CLI::App& table, const std::vector<std::string>& words) {
    using Kind = primshade::cli::RenderWord::Kind;
    std::vector<primshade::cli::RenderWord> out;
    bool positionalOnly = false;
    for (std::size_t i = 0; i < words.size(); ++i) {
        const std::string& w = words[i];
        if (positionalOnly || w.size() < 2 || w[0] != '-') {
            out.push_back({w, Kind::Positional, ""});
            continue;
        }
        if (w == "--") {
            positionalOnly = true;
            out.push_back({w, Kind::Name, "--"});
            continue;
        }
        std::string name = w;
        std::optional<std::string> attached;
        if (w.rfind("--", 0) == 0) {
            if (const auto eq = w.find('='); eq != std::string::npos) {
                name = w.substr(0, eq);
                attached = w.substr(eq + 1);
            }
        } else if (w.size() > 2) {
            name = w.substr(0, 2);
            attached = w.substr(2);
        }
        const CLI::Option* opt = table.get_option_no_throw(name);
        if (opt == nullptr) {  // what CLI11 took as a value of no option (a negative number)
            out.push_back({w, Kind::Positional, ""});
            continue;
        }
        const std::string longName = opt->get_lnames().empty() ? name : "--" + opt->get_lnames().front();
        if (opt->get_type_size_max() == 0) {  // a flag (or flags run together, -qx)
            out.push_back({w, Kind::Name, attached && w[1] != '-' ? "" : longName});
            continue;
        }
        out.push_back({name, Kind::Name, longName});
        if (attached) {
            out.push_back({*attached, Kind::Value, longName});
        } else if (i + 1 < words.size()) {
            out.push_back({words[++i], Kind::Value, longName});
        }
    }
    return out;
}

}  // namespace

// Users run `primshade` (launcher.cpp), which starts this tool with glibc's huge pages for
// render and shade; run directly, it runs with the environment it was given.
int main(int argc, char** argv) {
    // A sequence frees and allocates the same frame buffers every frame: keep them.
    primshade::retainFreedMemory();
    CLI::App app{"primshade: dynamic stylized shading primitives (NPAR 2011) for 3D models and G-buffers", "primshade"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("primshade ") + kVersion);
    app.footer("Run 'primshade COMMAND --help' for a command's options.");

    bool smoothAlias = false;  // --smooth: a no-op (smoothing is on by default)
    // Options parsed into typed values after CLI11 (args.hpp), as their text first.
    std::string shadeSize, plotSize;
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
                     "tangent, coverage, curvature, albedo, material (docs/blender.md); repeatable")
        ->allow_extra_args(false);
    shadeCmd->add_option("--world-to-camera", shadeArgs.worldToCamera,
                         "m00,...,m33: the camera of a layered EXR without a worldToCamera attribute (OpenEXR's "
                         "convention: row vectors, camera looking down +Z)");

    RenderCli render;
    CLI::App* renderCmd = addRenderCommand(app, render);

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

    primshade::cli::FitArgs fitArgs;
    CLI::App* fitCmd = app.add_subcommand(
        "fit", "Fit a MatCap (a lit-sphere PNG or EXR) with a few shading primitives: a style to relight and edit");
    fitCmd->add_option("matcap", fitArgs.matcap, "The MatCap: a square .png or .exr, the sphere inscribed")->required();
    fitCmd->add_option("-o,--output", fitArgs.output, "The fitted style (.json)")->required();
    fitCmd->add_option("--layers", fitArgs.layers, "At most N layers (fewer where more do not help), 1-8")
        ->default_val(6);
    fitCmd->add_option("--size", fitArgs.size, "Working resolution S (the MatCap is resampled to SxS), 32-1024")
        ->default_val(256);
    fitCmd
        ->add_option("--budget", fitArgs.budget,
                     "Seconds (wall clock) the fit aims to end within: later layers, restarts and the layer-order "
                     "search start nothing that might not end in time, keeping the best found (a warning says what "
                     "was cut); 0: no limit (the result then does not depend on the machine's load)")
        ->default_val(9.0);
    fitCmd->add_option("--preview", fitArgs.preview,
                       "Also write a PNG: the MatCap, the fit, the difference, the fit relit by ±30° about X and Y");
    fitCmd->add_flag("-q,--quiet", fitArgs.quiet, "No progress bar, print nothing on success");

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

    primshade::cli::BakeXtoonArgs bakeXtoonArgs;
    std::string bakeXtoonSize;
    CLI::App* bakeCmd =
        app.add_subcommand("bake", "Bake a look into a texture for single-texture engines (bake matcap, bake xtoon)");
    bakeCmd->allow_extras();  // an unknown bake is named below
    CLI::App* bakeXtoonCmd =
        bakeCmd->add_subcommand("xtoon", "An X-Toon 2D lookup texture: the style by n.l across and depth or facing up");
    bakeXtoonCmd->add_option("style", bakeXtoonArgs.style, "Style file (.json) or builtin:<preset>")->required();
    bakeXtoonCmd->add_option("-o,--output", bakeXtoonArgs.output, "Output image: .png (sRGB 8-bit) or .exr (linear)")
        ->required();
    bakeXtoonCmd
        ->add_option("--axis", bakeXtoonArgs.axis, "The LUT's vertical axis: depth (SPEC §6 depth) or facing (n.v)")
        ->required()
        ->check(CLI::IsMember({"depth", "facing"}));
    bakeXtoonCmd->add_option("--size", bakeXtoonSize, "Size WxH, at most 4096x4096")->default_val("256x128");
    bakeXtoonCmd->add_option("--time", bakeXtoonArgs.time, "Time in seconds for time-driven curves")->default_val(0.0);
    bakeXtoonCmd->add_flag("-q,--quiet", bakeXtoonArgs.quiet, "Print nothing on success (warnings still)");
    primshade::cli::BakeMatcapArgs bakeMatcapArgs;
    CLI::App* bakeMatcapCmd = bakeCmd->add_subcommand(
        "matcap", "The style on a view-space unit sphere: a MatCap (lit-sphere texture), orthographic, v = +Z");
    bakeMatcapCmd->add_option("style", bakeMatcapArgs.style, "Style file (.json) or builtin:<preset>")->required();
    bakeMatcapCmd->add_option("-o,--output", bakeMatcapArgs.output, "The MatCap: .png (sRGB 8-bit) or .exr (linear)")
        ->required();
    bakeMatcapCmd->add_option("--size", bakeMatcapArgs.size, "Side N of the square texture")->default_val(256);
    bakeMatcapCmd->add_option("--time", bakeMatcapArgs.time, "Time in seconds for time-driven curves")
        ->default_val(0.0);
    bakeMatcapCmd->add_flag("-q,--quiet", bakeMatcapArgs.quiet, "Print nothing on success");

    primshade::cli::SubmitSlurmArgs slurmArgs;
    std::vector<std::string> slurmCommand;
    CLI::App* submitCmd =
        app.add_subcommand("submit", "Render a sequence's frames on a cluster's scheduler (docs/farm.md)");
    submitCmd->require_subcommand(1);
    CLI::App* slurmCmd = submitCmd->add_subcommand(
        "slurm",
        "A Slurm job array, one task per chunk of --frames (--requeue; a log per frame range), and for a video a "
        "job that encodes the frames once every task succeeded; submitted with sbatch");
    slurmCmd
        ->add_option("--chunk", slurmArgs.chunk,
                     "Frames per task; must divide the frames (default: the largest "
                     "divisor of their number up to 10)")
        ->check(CLI::PositiveNumber);
    slurmCmd->add_option("--partition", slurmArgs.partition, "sbatch --partition of every job");
    slurmCmd->add_option("--time", slurmArgs.time, "sbatch --time limit of each task and of the encode job");
    slurmCmd->add_option("--gpus-per-task", slurmArgs.gpusPerTask, "sbatch --gpus-per-task of the render tasks")
        ->check(CLI::PositiveNumber);
    slurmCmd
        ->add_option("--sbatch-arg", slurmArgs.sbatchArgs,
                     "One more sbatch option for every job, as --sbatch-arg=--mem=2G (repeatable; no spaces)")
        ->allow_extra_args(false);
    slurmCmd->add_flag("--dry-run", slurmArgs.dryRun, "Print the job scripts and the sbatch commands; submit nothing");
    slurmCmd->add_option("command", slurmCommand, "-- render ARGS...: the render of --frames, as on one machine")
        ->required();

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
    try {
        namespace cli = primshade::cli;
        if (*shadeCmd) {
            shadeArgs.size = cli::parseSize(shadeSize);
            return cli::runShade(shadeArgs);
        }
        if (*renderCmd) {
            return cli::runRender(renderArgsOf(render));
        }
        if (*slurmCmd) {
            // The render command after "--", parsed by render's own table.
            if (slurmCommand.empty() || slurmCommand.front() != "render") {
                throw cli::UsageError(
                    "submit slurm: give the render command after --: primshade submit slurm [OPTIONS] -- render "
                    "MESH -o OUT_####.png --frames A:B ...");
            }
            CLI::App table{"primshade", "primshade"};
            RenderCli taskRender;
            CLI::App* taskCmd = addRenderCommand(table, taskRender);
            table.require_subcommand(1);
            std::vector<std::string> words(slurmCommand.rbegin(), slurmCommand.rend());
            try {
                table.parse(words);
            } catch (const CLI::ParseError& e) {
                throw cli::UsageError(
                    std::string("submit slurm -- render: ") +
                    (e.get_exit_code() == 0 ? "--help is render's own: primshade render --help" : e.what()));
            }
            slurmArgs.render = renderArgsOf(taskRender);
            slurmArgs.words =
                renderWords(*taskCmd, std::vector<std::string>(slurmCommand.begin() + 1, slurmCommand.end()));
            return cli::runSubmitSlurm(slurmArgs);
        }
        if (*validateCmd) {
            return primshade::cli::runValidate(validateArgs);
        }
        if (*presetsCmd) {
            return primshade::cli::runPresets(presetsArgs);
        }
        if (*fitCmd) {
            return primshade::cli::runFit(fitArgs);
        }
        if (*bakeMatcapCmd) {
            return primshade::cli::runBakeMatcap(bakeMatcapArgs);
        }
        if (*exportGlslCmd) {
            return primshade::cli::runExportGlsl(exportGlslArgs);
        }
        if (*gltfCmd) {
            gltfArgs.up = primshade::render::parseSceneUp(gltfUp, "--up");  // CLI11 checked the value
            return cli::runExportGltf(gltfArgs);
        }
        if (*bakeXtoonCmd) {
            bakeXtoonArgs.size = cli::parseSize(bakeXtoonSize);
            return cli::runBakeXtoon(bakeXtoonArgs);
        }
        if (*bakeCmd) {
            const std::vector<std::string> rest = bakeCmd->remaining();
            throw cli::UsageError(rest.empty() ? "bake: which texture? (bake matcap, bake xtoon)"
                                               : "bake " + rest.front() + ": unknown bake (bake matcap, bake xtoon)");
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
