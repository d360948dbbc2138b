// primshade::fit: a painted lit sphere (a MatCap) turned into a small stack of shading
// primitives (NPAR 2011 "Dynamic Stylized Shading Primitives", Vanderhaeghe et al.) that
// reproduces it, so the look can be relit, animated and edited per layer (docs/fit.md).
//
// Method: a perceptual loss (ΔE_OK, OKLab) over the disc; greedy layer addition, each new
// layer tried from several initialisations (band boundaries fitted as planes in normal
// space, diffuse, and in mirror space, specular; residual extrema; rim rings; luminance
// levels between colour clusters), refined by a bounded Levenberg–Marquardt (Eigen) on a
// smoothed model first and the exact one last, the ramp colours solved by linear least
// squares inside every evaluation (over and add are linear in the colours). α is held at
// 0 or 1 (one image hardly tells them apart; relighting does): each layer's description
// says which reading won and by how much.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/style.hpp"
#include "primshade/image/image.hpp"

namespace primshade::fit {

// Thrown when FitOptions::cancel is set (Ctrl+C): nothing is returned.
class Cancelled : public Error {
public:
    Cancelled() : Error("cancelled") {}
};

struct FitOptions {
    int maxLayers = 6;  // 1..8: at most this many layers (fewer when more do not help)
    int size = 256;     // the working resolution: the MatCap is resampled to size x size (32..1024)
    // Progress in [0, 1] with what runs now; called from the calling thread.
    std::function<void(double fraction, const std::string& stage)> progress;
    const std::atomic<bool>* cancel = nullptr;  // checked often; set: throws Cancelled
    // Wall-clock seconds the fit aims to end within: nothing optional starts that, with what
    // must still follow it, might not end by then (costs estimated from the greedy steps'
    // measured times): the greedy steps after the first stop adding layers (or the last one
    // screens its starts), the restarts and the layer-order swaps are skipped, keeping the
    // best stack found. The first layer's search, the final refinement, the pruning and the
    // α readings always run, so the style is complete and described; FitResult::budgetNote
    // says what was cut. 0: no limit (the result then does not depend on the machine's load).
    double budgetSeconds = 0;
    // When the budget's clock started (the CLI: when the command began, reading included);
    // unset: when fitMatcap is called.
    std::optional<std::chrono::steady_clock::time_point> started;
};

// A MatCap prepared for the fit: display (sRGB-encoded) RGB at the working size and what
// the input checks found.
struct MatcapInput {
    image::ImageF display;              // size x size x 3, sRGB-encoded, NaN where unusable
    std::vector<std::string> warnings;  // one line each
    Color background = kWhite;          // outside the disc (the corners' median)
    bool transparentBackground = false;
};

// Checks and resamples an image read by readImage: errors (Error, one line naming `name`)
// for a non-square image (more than 1% off), one under 16 pixels a side, a disc without
// usable pixels (every value NaN or Inf), and a constant disc (all black, or one colour:
// nothing lit to fit); warnings for some non-finite pixels (ignored), values outside
// [0, 1] in an EXR (clamped), and an image that does not look like a lit sphere (the
// corners busy, or the disc's rim unlike its neighbours inside).
MatcapInput prepareMatcap(const image::LoadedImage& image, int size, const std::string& name);

struct LayerFit {
    std::string name;
    bool specular = false;       // α = 1: moves with the view; α = 0: moves with the light
    double removalCost = 0;      // mean ΔE_OK added when the layer is removed (colours re-solved)
    double alternativeCost = 0;  // mean ΔE_OK added by the other α reading (re-fitted)
};

struct FitResult {
    Style style;                   // view-space lights; each layer named and described
    std::vector<LayerFit> layers;  // per style layer
    double meanError = 0;          // ΔE_OK of the style's bake against the input, over the disc
    double p95Error = 0;
    bool expressible = true;  // false: a few primitives cannot express this MatCap (see summary)
    std::string summary;      // one line: layers, error, and the verdict
    std::string budgetNote;   // one line when the budget cut the search short (what it cut), else empty
};

FitResult fitMatcap(const MatcapInput& input, const FitOptions& options = {});

// One picture, tiles of the working size side by side: the MatCap, the fit, the ΔE_OK
// difference (black 0, white 10 and more), and the fit relit by +30° and -30° about the
// view's X axis and Y axis. Display values, RGB.
image::ImageF fitPreview(const MatcapInput& input, const Style& fitted);

}  // namespace primshade::fit
