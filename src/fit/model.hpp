// Internal to primshade::fit: the fitted model on a sample grid of the MatCap's disc, its
// evaluation with the ramp colours solved by linear least squares, and the bounded
// Levenberg–Marquardt refinement. The model is SPEC §2 and §4 restricted to what the fit
// writes: view-space lights, α in {0, 1}, λ = μ = 0, a linear ramp of evenly spaced stops over the
// cut-off domain, over or add, the sRGB blend space; with `smooth` = 0 it is what
// cpu::shade computes (hard steps smoothed over the pixel footprint, SPEC §4b).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "primshade/image/image.hpp"

namespace primshade::fit::detail {

// The disc's pixels at one resolution R: view-space normal n, mirror direction r =
// reflect(-v, n), their change over one pixel along x and y, the target, and the weight
// of each in the loss (its area in R's pixels: the rim ring comes from a finer resolution).
struct Samples {
    int resolution = 0;
    std::size_t count = 0;
    std::array<std::vector<float>, 3> n, r;
    std::array<std::vector<float>, 3> dnx, dny, drx, dry;
    std::array<std::vector<float>, 3> rgb;  // display values
    std::array<std::vector<float>, 3> lab;  // OKLab x 100
    std::vector<float> weight;
    std::vector<double> sqrtWeight;
    double totalWeight = 0;
    Eigen::MatrixXd target;  // rgb x sqrt(weight), N x 3 (the colour solve's right-hand side)
};

// `display` is square RGB (>= 3 channels), NaN where unusable; it is box-filtered to R x R.
// R's pixels within 1.5 pixels of the silhouette are left out (the MatCap anti-aliases its
// rim); with ringResolution above R the ring they leave is sampled at that resolution (at
// most the display's), each sample weighted by its area, so that a thin rim light counts.
Samples makeSamples(const image::ImageF& display, int resolution, int ringResolution = 0);
// The square image resampled to R x R (box filter of the footprint going down, bilinear
// going up), NaN-aware: a pixel is NaN only where no finite input contributes.
image::ImageF resampleSquare(const image::ImageF& image, int resolution);

struct LayerModel {
    std::array<double, 3> l{0, 0, 1};                // unit, view space
    double tau = 0;                                  // τ, radians
    double c = 1.0;                                  // cut-off, radians
    double phi = 1.0;                                // f / c in (0, 1]; from kHardPhi on: a hard step (f = c)
    bool specular = false;                           // α = 1
    bool add = false;                                // blend add (else over)
    std::array<double, 3> k0{1, 1, 1}, k1{1, 1, 1};  // ramp stops at p = 0 and 1 (solved)
    static constexpr int kMaxStops = 9;
    int stops = 2;  // 2 to kMaxStops, evenly spaced at p = j / (stops - 1): k0, inner..., k1
    std::array<std::array<double, 3>, kMaxStops - 2> inner{};  // the stops between (solved)
    const std::array<double, 3>& stop(int j) const {
        return j == 0 ? k0 : (j == stops - 1 ? k1 : inner[static_cast<std::size_t>(j - 1)]);
    }
    // The ramp's colour channel ch at p (piecewise linear between the stops).
    double colourAt(double p, std::size_t ch) const {
        const double seg = std::clamp(p, 0.0, 1.0) * (stops - 1);
        const int j = std::min(static_cast<int>(seg), stops - 2);
        const double t = seg - j;
        return stop(j)[ch] * (1 - t) + stop(j + 1)[ch] * t;
    }
    static constexpr double kHardPhi = 0.995;  // above, γ is so small that the file would round it to a step
    bool hard() const { return phi >= kHardPhi; }
};

constexpr double kBehind = -0.3;  // a specular layer's mirror direction below this z reflects what is behind

// A diffuse layer lit from behind that does not reach the centre, or a specular one that
// reflects what is behind (step 5 reads it as a rim light): a rim.
inline bool isRimLight(const LayerModel& L) {
    if (L.specular) {
        return L.l[2] < kBehind;
    }
    return L.l[2] < -0.2 && std::acos(L.l[2]) > L.c + std::max(0.0, L.tau) + 0.1;
}

// The layer with its light turned by `angle` radians about the view axis.
inline LayerModel turnedAboutView(const LayerModel& L, double angle) {
    LayerModel T = L;
    const double c = std::cos(angle), s = std::sin(angle);
    T.l = {c * L.l[0] - s * L.l[1], s * L.l[0] + c * L.l[1], L.l[2]};
    return T;
}

struct Model {
    std::array<double, 3> base{0, 0, 0};
    std::vector<LayerModel> layers;  // bottom first
};

// What one colour solve writes: the design matrix (base, then each layer's ramp stops; a
// sample's row non-zero only at the base and the two stops around each layer's ramp
// position, so held as those 1 + 2L entries), the colours it predicts in linear light, and the residual model - target
// in OKLab x 100, planar: N lightness values, then N a, then N b.
struct SolveScratch {
    std::vector<int> index;     // per sample, 1 + 2L columns of the design matrix (ascending)
    std::vector<double> value;  // and their values (the row's other entries are 0)
    std::vector<float> residual;
    std::array<std::vector<float>, 3> linear;  // the prediction in linear light
};

// Scratch of one evaluation chain (not shared between threads).
struct Workspace {
    std::vector<std::vector<float>> a, p;  // per layer: opacity and ramp position per sample
    SolveScratch solve;
    std::vector<float>& residual() { return solve.residual; }
    const std::vector<float>& residual() const { return solve.residual; }
};

// Opacity and ramp position of one layer at every sample; `smooth` widens every edge by
// that many radians (the smoothed model of the early iterations).
void layerArrays(const Samples& s, const LayerModel& L, double smooth, std::vector<float>& a, std::vector<float>& p);

// Solves base and ramp colours (least squares in display values, clamped to [0, 1]) given
// every layer's arrays `a`, `p` (layer `replace`, when >= 0, from `ra`, `rp` instead),
// writes out.residual and returns the sum of squared residuals.
double solveColors(const Samples& s, Model& m, const std::vector<std::vector<float>>& a,
                   const std::vector<std::vector<float>>& p, SolveScratch& out, int replace = -1,
                   const std::vector<float>* ra = nullptr, const std::vector<float>* rp = nullptr);

// Fills ws for every layer and solves: the loss of `m` (sum of squared ΔE_OK).
double evaluate(const Samples& s, Model& m, Workspace& ws, double smooth);
// Mean ΔE_OK over the samples of the last residual in ws.
double meanError(const Samples& s, const Workspace& ws);

struct RefineOptions {
    int iterations = 8;
    double smooth = 0;
    std::vector<int> free;  // layers whose parameters move (others stay)
    const std::atomic<bool>* cancel = nullptr;
};
// Bounded Levenberg–Marquardt on the free layers' light (two tangent offsets, re-based
// every step), c and f/c (τ stays as it is), the colours re-solved in every evaluation;
// numeric forward differences. Returns the loss (sum of squared ΔE_OK).
double refine(const Samples& s, Model& m, const RefineOptions& options);

void throwIfCancelled(const std::atomic<bool>* cancel);

}  // namespace primshade::fit::detail
