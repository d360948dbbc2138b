// The command line as typed values: what main.cpp's CLI11 table parses into, once, before
// any command runs. A leaf of the CLI (no other apps/cli header): the command files
// (shade_cmd.cpp, render_cmd.cpp, sequence_cmd.cpp, plot_cmd.cpp, presets_cmd.cpp) take
// these and call the libraries.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/scene_source.hpp"
#include "primshade/render/sequence.hpp"

namespace primshade::cli {

// Command-line misuse (exit code 2).
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ImageSize {
    int width = 0;
    int height = 0;
    std::string text() const { return std::to_string(width) + "x" + std::to_string(height); }
};

// "WxH" (or "WXH") with both sides in [1, kMaxImageSide] and the product within the pixel
// limit; UsageError naming --size otherwise.
ImageSize parseSize(const std::string& text);
// "AZ,EL" or "AZ,EL,D" (degrees, degrees, bounding-sphere radii or "auto"; omitted: auto)
// into the orbit part of `params`; the domains are render::validate's.
OrbitParams parseCamera(const std::string& text);
// "X,Y,Z" in world units (RenderSettings::pan).
Vec3d parsePan(const std::string& text);
// "A:B" or "N" (render's parseFrameRange) as misuse.
render::FrameRange parseFrames(const std::string& text);
// "I/N" (render's parseShard) as misuse.
render::Shard parseShardArg(const std::string& text);

struct ShadeArgs {
    std::string gbuffer;
    std::string style;
    std::string output;
    std::string aovDir;
    std::string aovFormat = "pfm";  // --aov-format: pfm (a file per layer and plane) or exr (one multilayer file)
    int quality = 90;               // --quality: JPEG output, 1-100
    bool qualityGiven = false;
    ImageSize size{1280, 720};  // of builtin:shapes
    bool sizeGiven = false;     // --size was on the command line
    double time = 0;
    int threads = 0;
    bool reference = false;
    bool quiet = false;
    bool timings = false;
    bool noSmooth = false;              // SPEC §4b smoothing is on unless --no-smooth
    std::vector<std::string> channels;  // --channel KEY=NAME (layered EXR: Blender's passes)
    std::string worldToCamera;          // --world-to-camera m00,...,m33
};

struct RenderArgs {
    std::vector<std::string> meshes;
    std::string style;
    std::string output;
    ImageSize size{1280, 720};
    OrbitParams camera;        // --camera AZ,EL[,D] (fov and ortho: below)
    std::optional<Vec3d> pan;  // --pan X,Y,Z: world units added to the orbit centre (RenderSettings::pan)
    render::SceneUp up = render::SceneUp::Auto;  // --up auto|y|z
    std::optional<double> creaseAngle;           // --crease-angle DEG
    bool flat = false;                           // --flat
    double fov = 30;
    bool ortho = false;
    render::ShadingBackend shading = render::ShadingBackend::Auto;
    int samples = 1;
    int coverageSamples = 4;  // --coverage-samples: 1 (hard edges), 4 or 8
    bool noSmooth = false;
    bool noNormalMaps = false;  // SPEC §4c: the materials' normal maps unless --no-normal-maps
    std::string aovDir;
    std::string aovFormat = "pfm";  // --aov-format
    std::string gbufferOut;
    std::string linesSvg;  // --lines-svg: the visible strokes as SVG (a '#' name per frame with --frames)
    int quality = 90;      // --quality: JPEG stills and frames, 1-100
    bool qualityGiven = false;
    std::optional<int> crf;  // --crf: MP4 videos (libx264), 0-51
    double time = 0;
    bool timeGiven = false;
    bool quiet = false;
    bool timings = false;
    // Sequences (sequence_cmd.hpp): --frames A:B at fps; one camera turn / light turn per period (0: none).
    std::optional<render::FrameRange> frames;
    double fps = 24;
    double turntable = 0;
    double lightOrbit = 0;
    bool cameraFromFile = false;                // the first file's (animated) camera instead of --camera
    std::optional<render::Shard> shard;         // --shard I/N: only the I-th of N chunks of --frames
    bool skipExisting = false;                  // --skip-existing: frames whose file is there are not rendered
    std::optional<std::int64_t> maxBandPixels;  // --max-band-pixels (hidden): RenderSettings::maxBandPixels
};

// One word of the render command line after `submit slurm --`, as the CLI table reads it
// (main.cpp): an option's name, the value of an option, or a positional (a mesh). A value
// written as --output=X or -oX comes as two words, the name and the value.
struct RenderWord {
    enum class Kind { Name, Value, Positional };
    std::string text;
    Kind kind = Kind::Positional;
    std::string option;  // Name and Value: the option's first long name ("--output")
};

struct SubmitSlurmArgs {
    std::optional<int> chunk;  // --chunk K: frames per array task; default: the largest divisor of the count <= 10
    std::string partition;
    std::string time;                     // --time: sbatch's time limit of each task (and of the encode job)
    std::optional<int> gpusPerTask;       // --gpus-per-task G
    std::vector<std::string> sbatchArgs;  // --sbatch-arg ARG: one more #SBATCH line each
    bool dryRun = false;
    RenderArgs render;              // the render command, parsed
    std::vector<RenderWord> words;  // ... and as typed, without the word "render"
};

struct ValidateArgs {
    std::vector<std::string> styles;
};

struct PresetsArgs {
    std::string show;  // --show NAME: print the preset's style file
};

// `primshade export gltf`: the prepared scene as a GLB with κ and tangents (export_gltf_cmd.cpp).
struct ExportGltfArgs {
    std::vector<std::string> meshes;
    std::string output;
    render::SceneUp up = render::SceneUp::Auto;  // --up auto|y|z, as render's
    std::optional<double> creaseAngle;           // --crease-angle DEG, as render's
    bool flat = false;                           // --flat, as render's
    double time = 0;                             // --time: the pose of animated files
    bool quiet = false;
};

struct PlotArgs {
    std::string style;
    std::string output;
    int layer = -1;  // -1: every layer
    ImageSize size{480, 200};
    double time = 0;
    bool quiet = false;
};

struct FitArgs {
    std::string matcap;   // .png or .exr lit sphere
    std::string output;   // style .json
    std::string preview;  // --preview out.png (empty: none)
    int layers = 6;       // --layers N: at most N
    int size = 256;       // --size S: the working resolution
    double budget = 9;    // --budget SECONDS: wall time the optional searches keep the fit within (0: none)
    bool quiet = false;
};

struct BakeMatcapArgs {
    std::string style;
    std::string output;  // .png or .exr
    int size = 256;
    double time = 0;
    bool quiet = false;
};

// `export glsl STYLE -o look.glsl [--es] [--uniforms] [--json PATH] [--no-smooth]`.
struct ExportGlslArgs {
    std::string style;
    std::string output;     // .glsl or .frag
    std::string json;       // --uniforms: the JSON's path (default: output with .json)
    bool es = false;        // GLSL ES 3.00
    bool uniforms = false;  // the generic program and its JSON
    bool noSmooth = false;
    bool quiet = false;
};

// `bake xtoon STYLE -o lut.png --axis depth|facing [--size WxH] [--time T]`.
struct BakeXtoonArgs {
    std::string style;
    std::string output;  // .png (display values) or .exr (linear)
    std::string axis;    // "depth" or "facing" (CLI11 checked)
    ImageSize size{256, 128};
    double time = 0;
    bool quiet = false;
};

}  // namespace primshade::cli
