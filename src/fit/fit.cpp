// The MatCap fit (fit.hpp): input checks, the greedy search, the style it writes.
#include "primshade/fit/fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <utility>

#include <tbb/parallel_for.h>

#include "primshade/core/color.hpp"
#include "primshade/fit/matcap.hpp"
#include "src/fit/candidates.hpp"
#include "src/fit/model.hpp"
#include "src/fit/readings.hpp"

namespace primshade::fit {

using namespace detail;

namespace {

constexpr double kExpressibleMean = 2.5;  // ΔE_OK: above it, a few primitives do not express the MatCap
constexpr double kPruneBelow = 0.05;      // ΔE_OK: a layer whose removal (the rest re-fitted) costs less goes
constexpr double kAddAbove = 0.05;        // ΔE_OK: a greedy step that gains less adds no layer
constexpr double kAmbiguous = 0.15;       // ΔE_OK: readings closer than this are decided by the prior
constexpr std::size_t kScreened = 6;      // a restart's starting layers refined past the first smoothed stage
constexpr double kRestartAbove = 0.25;    // ΔE_OK: a stack reproducing worse is searched again, layer by layer
constexpr double kStopsGain = 0.01;       // ΔE_OK: a ramp gets more stops where that gains this much
constexpr double kStopsAbove = 0.5;       // ΔE_OK: only a stack reproducing worse tries more ramp stops
constexpr std::size_t kStopsRetried = 2;  // a later round of ramp stops tries the last winner and this many more
constexpr double kLobesAbove = 0.75;      // ΔE_OK: a stack reproducing worse tries broad starts at its residual's lobe
constexpr double kLobeReplaceBelow = 3.0;  // a lobe is tried in place of a layer costing less than this x the error
constexpr std::size_t kLobeRefined = 2;    // a lobe round's starts refined with the rest of the stack
constexpr int kLobeRounds = 3;             // rounds of lobes (each adds one or replaces one layer)
constexpr double kSplitAbove = 0.15;       // ΔE_OK: a stack reproducing worse gets its rims tried as two each
constexpr std::size_t kSplitDepth = 2;     // the halves are tried in the rim's place and up to this many layers lower
// A rim split in two: its halves' turns about the view axis (radians; the first below):
// apart symmetrically, or one half kept where it is (the rim found lies nearer one of two).
constexpr std::pair<double, double> kSplitTurns[] = {{0.3, -0.3}, {-0.3, 0.3}, {0.5, -0.5}, {-0.5, 0.5},
                                                     {0, 0.6},    {0.6, 0},    {0, -0.6},   {-0.6, 0},
                                                     {0, 1.0},    {1.0, 0},    {0, -1.0},   {-1.0, 0}};
constexpr double kScreenedShare = 0.7;  // a step with screened starts costs about this share of a full one
// The budget's estimates, in units of the last greedy step's measured time, per layer of
// the stack: the clean-up, the α readings and the bake after the greedy steps (measured:
// 0.5 steps per layer at 1 layer, 0.4-0.5 at 5), and the α readings and the bake alone.
constexpr double kTailPerLayer = 0.6;
constexpr double kAlphaPerLayer = 0.4;

std::string fixed(double v, int digits = 1) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// What the budget cut (FitOptions::budgetSeconds), for the note that says so.
struct BudgetCuts {
    bool layers = false;    // greedy steps not run
    bool starts = false;    // a greedy step's starts screened
    bool restarts = false;  // restarts not run
    bool order = false;     // layer-order swaps not tried
    bool stops = false;     // more ramp stops not tried
    bool lobes = false;     // glow lobes not tried
    bool any() const { return layers || starts || restarts || order || stops || lobes; }
};

std::string budgetNote(const BudgetCuts& cuts, double budget, std::size_t layers, int maxLayers) {
    std::vector<std::string> what;
    if (cuts.layers) {
        what.push_back("stopped at " + std::to_string(layers) + " of up to " + std::to_string(maxLayers) + " layers");
    }
    if (cuts.starts) {
        what.emplace_back("searched fewer starting layers");
    }
    if (cuts.restarts) {
        what.emplace_back("skipped restarts");
    }
    if (cuts.order) {
        what.emplace_back("skipped layer-order swaps");
    }
    if (cuts.stops) {
        what.emplace_back("skipped more ramp stops");
    }
    if (cuts.lobes) {
        what.emplace_back("skipped glow lobes");
    }
    std::string out = "the time budget (" + fixed(budget, budget < 1 ? 3 : 1) + " s) cut the fit short: ";
    for (std::size_t i = 0; i < what.size(); ++i) {
        out += (i > 0 ? ", " : "") + what[i];
    }
    return out + " (--budget 0: no limit)";
}

struct Progress {
    const FitOptions& o;
    void operator()(double f, const std::string& stage) const {
        throwIfCancelled(o.cancel);
        if (o.progress) {
            o.progress(std::clamp(f, 0.0, 1.0), stage);
        }
    }
};

// Optimises one new layer on top of `m` (the others fixed) through stages [first, last) of
// the smoothing schedule.
double fitNewLayer(const Samples& s, Model& m, const std::atomic<bool>* cancel, int first, int last) {
    constexpr double kSchedule[] = {0.12, 0.04, 0.0};
    RefineOptions o;
    o.free = {static_cast<int>(m.layers.size()) - 1};
    o.cancel = cancel;
    double loss = 0;
    for (int stage = first; stage < last; ++stage) {
        o.smooth = kSchedule[stage];
        o.iterations = 5;
        loss = refine(s, m, o);
    }
    return loss;
}

double refineAll(const Samples& s, Model& m, int iterations, const std::atomic<bool>* cancel) {
    RefineOptions o;
    o.free = std::vector<int>(m.layers.size());
    std::iota(o.free.begin(), o.free.end(), 0);
    o.cancel = cancel;
    o.iterations = iterations;
    o.smooth = 0.02;
    refine(s, m, o);
    o.smooth = 0;
    return refine(s, m, o);
}

double meanOf(const Samples& s, Model& m) {
    Workspace ws;
    evaluate(s, m, ws, 0.0);
    return meanError(s, ws);
}

// One greedy step: every starting layer (candidates.hpp) refined alone on top of `model` at
// the coarse samples, the two best refined jointly with the rest at the mid ones; the
// better of those (none without a starting layer). `refining` is called between the two.
std::optional<Model> greedyStep(const Samples& rough, const Samples& coarse, const Samples& mid, const Model& model,
                                const std::vector<float>& levels, const std::atomic<bool>* cancel,
                                const std::function<void()>& refining, std::size_t screened) {
    Workspace ws;
    evaluate(coarse, const_cast<Model&>(model), ws, 0.0);
    const std::vector<LayerModel> starts = candidateLayers(coarse, ws.residual(), levels);
    if (starts.empty()) {
        return std::nullopt;
    }
    // Every start through the first, most smoothed stage (at the rough samples: the model is
    // smoothed by more than their pixel); the best `screened` on through the rest.
    std::vector<Model> tried(starts.size(), model);
    std::vector<double> loss(starts.size(), 0);
    tbb::parallel_for(std::size_t{0}, starts.size(), [&](std::size_t c) {
        tried[c].layers.push_back(starts[c]);
        loss[c] = fitNewLayer(rough, tried[c], cancel, 0, 1);
    });
    std::vector<std::size_t> order(starts.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return loss[a] < loss[b]; });
    order.resize(std::min(order.size(), screened));
    tbb::parallel_for(std::size_t{0}, order.size(), [&](std::size_t q) {
        const std::size_t c = order[q];
        fitNewLayer(coarse, tried[c], cancel, 1, 3);
        loss[c] = meanOf(coarse, tried[c]);
    });
    if (refining) {
        refining();
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return loss[a] < loss[b]; });
    const std::size_t keep = std::min<std::size_t>(2, order.size());
    std::vector<Model> joint(keep);
    std::vector<double> jointLoss(keep);
    tbb::parallel_for(std::size_t{0}, keep, [&](std::size_t q) {
        joint[q] = tried[order[q]];
        refineAll(mid, joint[q], 5, cancel);
        jointLoss[q] = meanOf(mid, joint[q]);
    });
    const auto best = std::min_element(jointLoss.begin(), jointLoss.end()) - jointLoss.begin();
    return std::move(joint[static_cast<std::size_t>(best)]);
}

}  // namespace

MatcapInput prepareMatcap(const image::LoadedImage& image, int size, const std::string& name) {
    const image::ImageF& img = image.image;
    if (size < 32 || size > 1024) {
        throw Error("--size " + std::to_string(size) + " is outside [32, 1024]");
    }
    if (img.width < 16 || img.height < 16) {
        throw Error(name + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                    " is too small for a MatCap (16x16 at least)");
    }
    if (std::abs(img.width - img.height) > std::max(1, std::max(img.width, img.height) / 100)) {
        throw Error(name + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                    " is not square; a MatCap is a square with the lit sphere inscribed");
    }
    MatcapInput out;
    // Display values, NaN where a value is not finite.
    image::ImageF disp(img.width, img.height, 4);
    std::size_t bad = 0, outside = 0;
    for (std::size_t i = 0; i < img.data.size(); i += 4) {
        bool finite = true;
        for (int c = 0; c < 4; ++c) {
            finite = finite && std::isfinite(img.data[i + c]);
        }
        if (!finite) {
            ++bad;
        }
        for (int c = 0; c < 3; ++c) {
            float v = img.data[i + c];
            if (image.linear && std::isfinite(v)) {
                outside += (v < 0.0f || v > 1.0f) ? 1 : 0;
                v = linearToSrgb(std::clamp(v, 0.0f, 1.0f));
            }
            disp.data[i + c] = finite ? v : std::numeric_limits<float>::quiet_NaN();
        }
        disp.data[i + 3] = finite ? img.data[i + 3] : std::numeric_limits<float>::quiet_NaN();
    }
    const std::size_t total = img.data.size() / 4;
    if (bad == total) {
        throw Error(name + ": no usable pixel (every value is NaN or infinite)");
    }
    if (bad > 0) {
        out.warnings.push_back(name + ": " + std::to_string(bad) +
                               " pixels hold NaN or infinite values; they are ignored");
    }
    if (outside > 0) {
        out.warnings.push_back(name + ": " + std::to_string(outside) +
                               " values outside [0, 1] (HDR) are clamped; a MatCap shader shows display values");
    }
    const image::ImageF work = resampleSquare(disp, size);
    out.display = image::ImageF(size, size, 3);
    for (std::size_t i = 0; i < static_cast<std::size_t>(size) * size; ++i) {
        for (int c = 0; c < 3; ++c) {
            out.display.data[i * 3 + c] = work.data[i * 4 + c];
        }
    }
    // The background: the corners' median; transparent where their alpha is.
    std::vector<float> cr, cg, cb, ca, ring[3];
    for (int j = 0; j < size; ++j) {
        for (int i = 0; i < size; ++i) {
            const double x = -1.0 + (i + 0.5) * 2.0 / size, y = 1.0 - (j + 0.5) * 2.0 / size;
            const double r = std::sqrt(x * x + y * y);
            const float* px = work.row(j) + static_cast<std::size_t>(i) * 4;
            if (!std::isfinite(px[0] + px[1] + px[2] + px[3])) {
                continue;
            }
            if (r > 1.08) {
                cr.push_back(px[0]);
                cg.push_back(px[1]);
                cb.push_back(px[2]);
                ca.push_back(px[3]);
            }
        }
    }
    const auto median = [](std::vector<float> v) {
        if (v.empty()) {
            return 1.0;
        }
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return static_cast<double>(v[v.size() / 2]);
    };
    out.background = Color{median(cr), median(cg), median(cb)};
    out.transparentBackground = median(ca) < 0.5;
    // The disc: constant, black, or not a lit sphere?
    const Samples s = makeSamples(out.display, std::min(size, 64));
    if (s.count < 16) {
        throw Error(name + ": too few usable pixels inside the disc");
    }
    double mean[3] = {0, 0, 0};
    for (std::size_t i = 0; i < s.count; ++i) {
        for (int c = 0; c < 3; ++c) {
            mean[c] += s.lab[static_cast<std::size_t>(c)][i];
        }
    }
    for (double& v : mean) {
        v /= static_cast<double>(s.count);
    }
    double spread = 0;
    for (std::size_t i = 0; i < s.count; ++i) {
        const double d = std::hypot(s.lab[0][i] - mean[0], s.lab[1][i] - mean[1], s.lab[2][i] - mean[2]);
        spread = std::max(spread, d);
    }
    if (spread < 1.0) {
        throw Error(name + ": the disc is " + (mean[0] < 1.0 ? std::string("all black") : "one flat colour") +
                    " (ΔE_OK spread " + fixed(spread, 2) + "): no lighting to fit");
    }
    if (!out.transparentBackground && cr.size() > 8) {
        double cornerSpread = 0;
        const Oklab bg = oklabFromDisplay(static_cast<float>(out.background.r), static_cast<float>(out.background.g),
                                          static_cast<float>(out.background.b));
        for (std::size_t i = 0; i < cr.size(); ++i) {
            cornerSpread += deltaE(oklabFromDisplay(cr[i], cg[i], cb[i]), bg);
        }
        cornerSpread /= static_cast<double>(cr.size());
        if (cornerSpread > 6.0) {
            out.warnings.push_back(name +
                                   ": does not look like a lit sphere: the corners outside the disc vary (mean ΔE_OK " +
                                   fixed(cornerSpread) + " from their median); only the inscribed disc is fitted");
        }
    }
    return out;
}

FitResult fitMatcap(const MatcapInput& input, const FitOptions& options) {
    const Progress progress{options};
    const auto started = options.started.value_or(std::chrono::steady_clock::now());
    const auto elapsed = [&] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    };
    // The budget (FitOptions::budgetSeconds): nothing optional starts that, with what must
    // still follow it, might not end within it. The first greedy step, the final
    // refinement, the pruning and the α readings always run (a valid, described style);
    // the later greedy steps, their starts, the restarts and the layer-order swaps are
    // cut. Every cost is estimated from the last greedy step's measured time, so the
    // estimates follow the machine's load.
    const bool budgeted = options.budgetSeconds > 0;
    double lastStep = 0;  // seconds: the last greedy step
    const auto fits = [&](double work) { return !budgeted || elapsed() + work <= options.budgetSeconds; };
    const auto overBudget = [&](double next, std::size_t layers) {
        return !fits(next + kAlphaPerLayer * static_cast<double>(layers) * lastStep);
    };
    BudgetCuts cuts;
    const int maxLayers = std::clamp(options.maxLayers, 1, 8);
    const std::atomic<bool>* cancel = options.cancel;
    const int S = input.display.width;
    progress(0.0, "sampling");
    const Samples rough = makeSamples(input.display, std::min(S, 32), 64);
    const Samples coarse = makeSamples(input.display, std::min(S, 48), 96);
    const Samples mid = makeSamples(input.display, std::min(S, 64), 128);
    const Samples fine = makeSamples(input.display, std::min(S, 128), S);
    const std::vector<float> levels = clusterLevels(coarse, 5);

    Model model;
    const double steps = maxLayers + 1.5;
    for (int k = 0; k < maxLayers; ++k) {
        std::size_t screened = std::numeric_limits<std::size_t>::max();
        if (k > 0) {
            // The next step costs about (k + 1) / k of the last (one more layer to evaluate;
            // measured: 1.2-1.5 times the first); after it, the clean-up and the α readings
            // about kTailPerLayer steps per layer.
            const double full = lastStep * std::min(1.5, (k + 1.0) / k);
            const double tail = kTailPerLayer * (k + 1) * full;
            if (!fits(full + tail)) {
                if (!fits(kScreenedShare * full + tail)) {
                    cuts.layers = true;
                    break;
                }
                screened = kScreened;  // a step with its starts screened after the first stage
                cuts.starts = true;
            }
        }
        progress((k + 0.05) / steps, "layer " + std::to_string(k + 1) + ": starting points");
        const double stepStart = elapsed();
        std::optional<Model> next = greedyStep(
            rough, coarse, mid, model, levels, cancel,
            [&] { progress((k + 0.6) / steps, "layer " + std::to_string(k + 1) + ": refining"); }, screened);
        if (screened == std::numeric_limits<std::size_t>::max()) {
            lastStep = elapsed() - stepStart;  // (a screened step's time is no full step's)
        }
        if (!next) {
            break;
        }
        const double nextLoss = meanOf(mid, *next);
        const double before = meanOf(mid, model);
        const double gain = before - nextLoss;
        if (gain < std::max(kAddAbove, 0.04 * before)) {
            break;
        }
        model = std::move(*next);
        if (nextLoss < 0.3) {
            break;
        }
    }
    progress((maxLayers + 0.1) / steps, "final refinement");
    if (!model.layers.empty()) {
        refineAll(fine, model, 6, cancel);
        // Nearly hard steps become hard ones (smoothed over the pixel as render does).
        for (LayerModel& L : model.layers) {
            if (!L.hard() && L.phi > 0.96) {
                const double was = meanOf(fine, model);
                const double phi = L.phi;
                L.phi = 1.0;
                if (meanOf(fine, model) > was * 1.02 + 0.01) {
                    L.phi = phi;
                }
            }
        }
    }
    // Layers that hardly help go (the greedy steps kept them for a gain the others took over).
    progress((maxLayers + 0.4) / steps, "checking each layer");
    const auto removalCosts = [&](const Model& m) {
        const double base = meanOf(fine, const_cast<Model&>(m));
        std::vector<double> cost(m.layers.size());
        tbb::parallel_for(std::size_t{0}, m.layers.size(), [&](std::size_t k) {
            Model without = m;
            without.layers.erase(without.layers.begin() + static_cast<std::ptrdiff_t>(k));
            cost[k] = meanOf(fine, without) - base;
        });
        return cost;
    };
    // A layer goes when the others, re-fitted without it, reproduce about as well.
    const auto prune = [&] {
        while (model.layers.size() > 1) {
            const double base = meanOf(fine, model);
            std::vector<Model> without(model.layers.size(), model);
            std::vector<double> cost(model.layers.size());
            tbb::parallel_for(std::size_t{0}, model.layers.size(), [&](std::size_t k) {
                without[k].layers.erase(without[k].layers.begin() + static_cast<std::ptrdiff_t>(k));
                refineAll(mid, without[k], 3, cancel);
                cost[k] = meanOf(fine, without[k]) - base;
            });
            const auto weakest = std::min_element(cost.begin(), cost.end());
            if (*weakest >= kPruneBelow) {
                break;
            }
            model = without[static_cast<std::size_t>(weakest - cost.begin())];
        }
    };
    prune();
    // Restarts: each layer in turn taken out and the best starting layer put in its place
    // (an early greedy step may have spent a layer on what later ones cover), while the
    // stack reproduces worse than kRestartAbove.
    // With a budget (FitOptions::budgetSeconds) they stop once it is spent, keeping the best.
    double restartCost = kScreenedShare * lastStep;  // a restart's search is screened
    double splitCost = 0.15 * lastStep;              // per start of a split (measured: 0.09-0.14 greedy steps)
    for (std::size_t k = 0; k < model.layers.size() && model.layers.size() > 1; ++k) {
        const double current = meanOf(fine, model);
        if (current < kRestartAbove) {
            break;
        }
        if (overBudget(restartCost, model.layers.size())) {
            cuts.restarts = true;
            break;
        }
        const double restartStart = elapsed();
        progress((maxLayers + 0.5 + 0.3 * static_cast<double>(k) / static_cast<double>(model.layers.size())) / steps,
                 "restarts: layer " + std::to_string(k + 1));
        Model without = model;
        without.layers.erase(without.layers.begin() + static_cast<std::ptrdiff_t>(k));
        refineAll(mid, without, 3, cancel);
        std::optional<Model> again = greedyStep(rough, coarse, mid, without, levels, cancel, {}, kScreened);
        restartCost = elapsed() - restartStart;
        if (!again) {
            continue;
        }
        const double midNow = meanOf(mid, model);
        if (meanOf(mid, *again) < midNow - std::max(0.03, 0.05 * midNow)) {
            refineAll(fine, *again, 2, cancel);
            if (meanOf(fine, *again) >= current) {
                continue;
            }
            model = std::move(*again);
            // (the next layer is the one that took its place: k goes on)
        }
    }
    // Splits: two rim lights whose slivers at the silhouette meet look, to the greedy
    // steps, like one rim between them (its colour half of each); while there is room for a
    // layer, each rim is tried as two, turned apart about the view axis, kept where that
    // reproduces better (as a restart is).
    for (std::size_t k = 0; k < model.layers.size() && static_cast<int>(model.layers.size()) < maxLayers; ++k) {
        if (!isRimLight(model.layers[k])) {
            continue;
        }
        const double current = meanOf(fine, model);
        if (current < kSplitAbove) {
            break;
        }
        const std::size_t lowest = k >= kSplitDepth ? k - kSplitDepth : 0;
        const std::size_t starts = std::size(kSplitTurns) * (k - lowest + 1);
        if (overBudget(splitCost * static_cast<double>(starts), model.layers.size() + 1)) {
            cuts.restarts = true;
            break;
        }
        const double splitStart = elapsed();
        progress((maxLayers + 0.78) / steps, "splitting rim " + std::to_string(k + 1));
        // Each turn, the halves in place or lower in the stack (under what the greedy steps
        // put on the single rim since: a rim may belong under a later band).
        std::vector<Model> tried;
        for (const auto& [first, second] : kSplitTurns) {
            for (std::size_t q = lowest; q <= k; ++q) {
                Model m = model;
                const LayerModel L = m.layers[k];
                m.layers.erase(m.layers.begin() + static_cast<std::ptrdiff_t>(k));
                const auto at = m.layers.begin() + static_cast<std::ptrdiff_t>(q);
                m.layers.insert(at, {turnedAboutView(L, first), turnedAboutView(L, second)});
                tried.push_back(std::move(m));
            }
        }
        std::vector<double> loss(tried.size());
        tbb::parallel_for(std::size_t{0}, tried.size(), [&](std::size_t t) {
            refineAll(mid, tried[t], 5, cancel);
            loss[t] = meanOf(mid, tried[t]);
        });
        splitCost = (elapsed() - splitStart) / static_cast<double>(starts);
        const std::size_t best = static_cast<std::size_t>(std::min_element(loss.begin(), loss.end()) - loss.begin());
        const double midNow = meanOf(mid, model);
        if (loss[best] < midNow - std::max(0.03, 0.05 * midNow)) {
            refineAll(fine, tried[best], 2, cancel);
            if (meanOf(fine, tried[best]) < current) {
                model = std::move(tried[best]);
                ++k;  // (both halves are done; the halves moved lower leave k on a layer already seen or one after)
            }
        }
    }
    // The greedy steps add on top; a layer may belong below its neighbour (a highlight
    // under a later shadow band): swap neighbours where that reproduces better.
    progress((maxLayers + 0.8) / steps, "layer order");
    double swapCost = 0.25 * lastStep;
    for (std::size_t k = 0; k + 1 < model.layers.size(); ++k) {
        if (!overlap(mid, model.layers[k], model.layers[k + 1])) {
            continue;  // neither covers the other: the order changes nothing
        }
        if (overBudget(swapCost, model.layers.size())) {
            cuts.order = true;
            break;
        }
        const double swapStart = elapsed();
        Model swapped = model;
        std::swap(swapped.layers[k], swapped.layers[k + 1]);
        const double was = meanOf(mid, model);
        refineAll(mid, swapped, 3, cancel);
        if (meanOf(mid, swapped) < was - 0.02) {
            model = std::move(swapped);
        }
        swapCost = elapsed() - swapStart;
    }
    // Ramp stops: a layer's ramp given 3 evenly spaced stops, then 5, 9 (a profile that one
    // primitive's fall-off does not follow, such as a glow), one layer at a time, the one
    // that gains most, while it gains at least kStopsGain and the stack reproduces worse than
    // kStopsAbove (below, what is left is seldom a profile). The first round tries every
    // layer; each later one only the last round's winner and the kStopsRetried layers that
    // gained most after it (measured on Blender's MatCaps with --budget 0: the same fits as
    // trying every layer in every round, all but metal_carpaint's, for half the rounds' CPU).
    double stopsCost = 0.17 * lastStep;  // per layer tried (measured: 0.15-0.2 greedy steps)
    const auto moreStops = [&] {
        std::vector<double> lastLoss(model.layers.size(), 0.0);  // 0: not tried yet
        std::optional<std::size_t> winner;
        while (true) {
            std::vector<std::size_t> open;
            for (std::size_t k = 0; k < model.layers.size(); ++k) {
                if (model.layers[k].stops < LayerModel::kMaxStops) {
                    open.push_back(k);
                }
            }
            if (winner) {
                std::stable_sort(open.begin(), open.end(), [&](std::size_t a, std::size_t b) {
                    return (a == *winner ? -1.0 : lastLoss[a]) < (b == *winner ? -1.0 : lastLoss[b]);
                });
                const bool winnerOpen = model.layers[*winner].stops < LayerModel::kMaxStops;
                open.resize(std::min(open.size(), kStopsRetried + (winnerOpen ? 1 : 0)));
            }
            if (open.empty()) {
                break;
            }
            const double current = meanOf(fine, model);
            if (current < kStopsAbove) {
                break;
            }
            if (overBudget(stopsCost * static_cast<double>(open.size()), model.layers.size())) {
                cuts.stops = true;
                break;
            }
            const double stopsStart = elapsed();
            progress((maxLayers + 0.85) / steps, "ramp stops");
            std::vector<Model> tried(open.size(), model);
            std::vector<double> loss(open.size());
            tbb::parallel_for(std::size_t{0}, open.size(), [&](std::size_t q) {
                LayerModel& layer = tried[q].layers[open[q]];
                layer.stops = 2 * layer.stops - 1;  // 3 stops, then 5, 9 (the old ones kept; the colours are solved)
                refineAll(fine, tried[q], 2, cancel);
                loss[q] = meanOf(fine, tried[q]);
            });
            stopsCost = (elapsed() - stopsStart) / static_cast<double>(open.size());
            for (std::size_t q = 0; q < open.size(); ++q) {
                lastLoss[open[q]] = loss[q];
            }
            const auto best = static_cast<std::size_t>(std::min_element(loss.begin(), loss.end()) - loss.begin());
            if (loss[best] > current - kStopsGain) {
                break;
            }
            model = std::move(tried[best]);
            winner = open[best];
        }
    };
    moreStops();
    // Lobes: what the ramp stops leave is not radial (a glow brighter on one side, a line
    // that varies around the rim). While the stack reproduces worse than kLobesAbove, a broad
    // add-blended start aimed at the residual's brightest lobe (candidates.hpp: lobeLayer) is
    // tried on top (while there is room for a layer) and in place of each layer whose removal
    // costs less than kLobeReplaceBelow times the stack's error (what matters more, one broad
    // glow does not take over): each refined alone, the kLobeRefined best then with the rest;
    // kept where that gains kStopsGain; then the next round, up to kLobeRounds.
    double lobeCost = 0.2 * lastStep;  // per start (measured: 0.2 greedy steps)
    bool lobesAdded = false;
    for (int round = 0; round < kLobeRounds && !model.layers.empty(); ++round) {
        const double current = meanOf(fine, model);
        if (current < kLobesAbove) {
            break;
        }
        std::vector<Model> bases;
        if (static_cast<int>(model.layers.size()) < maxLayers) {
            bases.push_back(model);
        }
        const std::vector<double> cost = removalCosts(model);
        for (std::size_t k = 0; k < cost.size() && model.layers.size() > 1; ++k) {
            if (cost[k] < kLobeReplaceBelow * current) {
                Model without = model;
                without.layers.erase(without.layers.begin() + static_cast<std::ptrdiff_t>(k));
                bases.push_back(std::move(without));
            }
        }
        std::vector<Model> tried;
        for (Model& b : bases) {
            Workspace ws;
            evaluate(fine, b, ws, 0.0);
            if (const std::optional<LayerModel> start = lobeLayer(fine, ws.residual())) {
                tried.push_back(std::move(b));
                tried.back().layers.push_back(*start);
            }
        }
        if (tried.empty()) {
            break;
        }
        if (overBudget(lobeCost * static_cast<double>(tried.size()), model.layers.size())) {
            cuts.lobes = true;
            break;
        }
        progress((maxLayers + 0.87) / steps, "glow lobes");
        const double lobeStart = elapsed();
        std::vector<double> loss(tried.size());
        tbb::parallel_for(std::size_t{0}, tried.size(),
                          [&](std::size_t t) { loss[t] = fitNewLayer(fine, tried[t], cancel, 1, 3); });
        std::vector<std::size_t> order(tried.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return loss[a] < loss[b]; });
        order.resize(std::min(order.size(), kLobeRefined));
        std::vector<double> joint(order.size());
        tbb::parallel_for(std::size_t{0}, order.size(), [&](std::size_t q) {
            refineAll(fine, tried[order[q]], 3, cancel);
            joint[q] = meanOf(fine, tried[order[q]]);
        });
        lobeCost = (elapsed() - lobeStart) / static_cast<double>(tried.size());
        const auto best = static_cast<std::size_t>(std::min_element(joint.begin(), joint.end()) - joint.begin());
        if (joint[best] > current - kStopsGain) {
            break;
        }
        model = std::move(tried[order[best]]);
        lobesAdded = true;
    }
    if (lobesAdded) {
        moreStops();  // (a lobe's ramp has two stops)
    }
    // Each layer's other reading (α flipped, re-fitted alone). Where both reproduce alike,
    // the prior decides: a small spot lighter than what it covers is a highlight (specular),
    // everything else diffuse.
    std::vector<double> alternative;
    std::vector<LayerModel> other;
    const auto alternatives = [&] {
        const std::size_t n = model.layers.size();
        const double base = meanOf(fine, model);
        alternative.assign(n, 0.0);
        other.assign(n, LayerModel{});
        tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
            Model m = model;
            m.layers[k] = flipped(model.layers[k]);
            RefineOptions o;
            o.free = {static_cast<int>(k)};
            o.cancel = cancel;
            o.iterations = 6;
            for (double smooth : {0.06, 0.0}) {
                o.smooth = smooth;
                refine(mid, m, o);
            }
            other[k] = m.layers[k];
            alternative[k] = meanOf(fine, m) - base;
        });
    };
    progress((maxLayers + 0.9) / steps, "diffuse or specular");
    alternatives();
    bool changed = false;
    for (std::size_t k = 0; k < model.layers.size(); ++k) {
        if (alternative[k] < kAmbiguous && prefersSpecular(fine, model, k) != model.layers[k].specular) {
            model.layers[k] = other[k];
            changed = true;
        }
    }
    if (changed) {
        refineAll(fine, model, 4, cancel);
        prune();  // a flipped layer may leave another with nothing to do
        alternatives();
    }
    const std::size_t L = model.layers.size();
    std::vector<bool> byPrior(L);
    for (std::size_t k = 0; k < L; ++k) {
        byPrior[k] = alternative[k] < kAmbiguous;
    }
    const std::vector<double> removal = removalCosts(model);
    const std::vector<std::string> names = layerNames(fine, model);
    std::vector<std::string> descriptions(L);
    FitResult result;
    for (std::size_t k = 0; k < L; ++k) {
        const LayerModel& M = model.layers[k];
        std::string d = M.specular ? "specular: moves with the view (α = 1)" : "diffuse: moves with the light (α = 0)";
        const double alt = alternative[k];
        if (byPrior[k]) {
            d += "; unsure: the " + std::string(M.specular ? "diffuse" : "specular") + " reading reproduces as well (" +
                 (alt >= 0 ? "+" : "") + fixed(alt, 2) + " ΔE_OK), so the prior chose (" +
                 (M.specular ? "a small light spot is a highlight" : "a band or a large area is diffuse") +
                 "): relight it and flip 'moves with the view' if it moves the wrong way";
        } else if (alt > 1.0) {
            d += "; sure: the " + std::string(M.specular ? "diffuse" : "specular") + " reading reproduces " +
                 fixed(alt) + " ΔE_OK worse";
        } else {
            d += "; fairly sure: the " + std::string(M.specular ? "diffuse" : "specular") + " reading is " +
                 fixed(alt, 2) + " ΔE_OK worse";
        }
        d += "; without it the error grows by " + fixed(removal[k], 2) + " ΔE_OK";
        descriptions[k] = d;
        result.layers.push_back({names[k], M.specular, removal[k], alt});
    }
    result.style = toStyle(model, input, names, descriptions);
    progress((maxLayers + 1.2) / steps, "baking the fit");
    const MatcapBake bake = bakeMatcap(result.style, S);
    const DiscError err = discError(input.display, bake.display());
    result.meanError = err.mean;
    result.p95Error = err.p95;
    result.expressible = err.mean <= kExpressibleMean;
    result.summary = std::to_string(L) + (L == 1 ? " layer" : " layers") + ", reproduction ΔE_OK mean " +
                     fixed(err.mean, 2) + ", p95 " + fixed(err.p95, 2);
    if (!result.expressible) {
        result.summary +=
            ": a few shading primitives cannot express this MatCap (an environment reflection or a "
            "texture?); the style is the closest found";
    }
    result.style.description = "fitted by primshade fit from a MatCap (view-space lights): " + result.summary;
    if (cuts.any()) {
        result.budgetNote = budgetNote(cuts, options.budgetSeconds, L, maxLayers);
        result.style.description += "; " + result.budgetNote;
    }
    progress(1.0, "done");
    return result;
}

image::ImageF fitPreview(const MatcapInput& input, const Style& fitted) {
    const int S = input.display.width;
    const int gap = 4;
    const int tiles = 7;
    image::ImageF out(tiles * S + (tiles - 1) * gap, S, 3);
    std::fill(out.data.begin(), out.data.end(), 1.0f);
    const auto put = [&](int t, const image::ImageF& img) {
        for (int j = 0; j < S; ++j) {
            for (int i = 0; i < S; ++i) {
                const float* src = img.row(j) + static_cast<std::size_t>(i) * img.channels;
                float* dst = out.row(j) + static_cast<std::size_t>(t * (S + gap) + i) * 3;
                for (int c = 0; c < 3; ++c) {
                    const float v = img.channels == 1 ? src[0] : src[c];
                    dst[c] = std::isfinite(v) ? v : 0.0f;
                }
            }
        }
    };
    put(0, input.display);
    const image::ImageF fit = bakeMatcap(fitted, S).display();
    put(1, fit);
    image::ImageF map;
    discError(input.display, fit, &map);
    for (float& v : map.data) {
        v = std::min(1.0f, v / 10.0f);
    }
    put(2, map);
    int t = 3;
    for (char axis : {'x', 'y'}) {
        for (double deg : {30.0, -30.0}) {
            put(t++, bakeMatcap(relight(fitted, axis, deg), S).display());
        }
    }
    return out;
}

}  // namespace primshade::fit
