// The CLI's commands. Each returns the exit code or throws (Error: 1, UsageError: 2).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace primshade::cli {

// Command-line misuse found after parsing (exit code 2).
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ShadeArgs {
    std::string gbuffer;
    std::string style;
    std::string output;
    std::string aovDir;
    std::string aovFormat = "pfm";  // --aov-format: pfm (a file per layer and plane) or exr (one multilayer file)
    int quality = 90;               // --quality: JPEG output, 1-100
    bool qualityGiven = false;
    std::string size;
    double time = 0;
    int threads = 0;
    bool reference = false;
    bool quiet = false;
    bool timings = false;
    bool noSmooth = false;              // SPEC §4b smoothing is on unless --no-smooth
    bool sizeGiven = false;             // --size was on the command line
    std::vector<std::string> channels;  // --channel KEY=NAME (layered EXR: Blender's passes)
    std::string worldToCamera;          // --world-to-camera m00,...,m33
};

struct RenderArgs {
    std::vector<std::string> meshes;
    std::string style;
    std::string output;
    std::string size;
    std::string camera;
    std::string pan;                    // --pan X,Y,Z: world units added to the orbit centre (RenderSettings::pan)
    std::string up = "auto";            // "auto" (the file's own), "y" or "z"
    std::optional<double> creaseAngle;  // --crease-angle DEG
    bool flat = false;                  // --flat
    double fov = 30;
    bool ortho = false;
    std::string shading;
    int samples = 1;
    int coverageSamples = 4;  // --coverage-samples: 1 (hard edges), 4 or 8
    bool noSmooth = false;
    std::string aovDir;
    std::string aovFormat = "pfm";  // --aov-format
    std::string gbufferOut;
    int quality = 90;  // --quality: JPEG stills and frames, 1-100
    bool qualityGiven = false;
    std::optional<int> crf;  // --crf: MP4 videos (libx264), 0-51
    double time = 0;
    bool quiet = false;
    bool timings = false;
    // Sequences (sequence.hpp): frames "A:B" at fps; one camera turn / light turn per period (0: none).
    std::string frames;
    double fps = 24;
    double turntable = 0;
    double lightOrbit = 0;
    bool timeGiven = false;
    bool cameraFromFile = false;                // the first file's (animated) camera instead of --camera
    std::optional<std::int64_t> maxBandPixels;  // --max-band-pixels (hidden): RenderSettings::maxBandPixels
};

struct ValidateArgs {
    std::vector<std::string> styles;
};

struct PlotArgs {
    std::string style;
    std::string output;
    int layer = -1;  // -1: every layer
    std::string size;
    double time = 0;
    bool quiet = false;
};

int runShade(const ShadeArgs& args);
int runRender(const RenderArgs& args);
int runValidate(const ValidateArgs& args);
struct PresetsArgs {
    std::string show;  // --show NAME: print the preset's style file
};

int runPresets(const PresetsArgs& args);
int runPlot(const PlotArgs& args);

}  // namespace primshade::cli
