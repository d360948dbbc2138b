// The intensity profile plot of one layer (profile_plot.hpp), evaluated with the shading
// model's own functions.
#include "primshade/core/profile_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/core/text.hpp"

namespace primshade {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// A per-pixel driven parameter replaced by its value at the plot's driver values.
Param atPixelDrivers(const Param& p, const PlotDriverValues& values) {
    const Curve* curve = p.curve();
    if (curve == nullptr || !isPerPixel(curve->driver)) {
        return p;
    }
    return Param(curve->evaluate(curve->driver == Driver::Depth ? values.depth : values.facing));
}

Color mapColor(const Color& c, double (*f)(double)) { return {f(c.r), f(c.g), f(c.b)}; }

// A keyed ramp on a per-pixel driver replaced by the ramp at the plot's driver value,
// interpolated in the style's blend space as resolveFrame interpolates keyed ramps.
RampParam atPixelDrivers(const RampParam& ramp, const PlotDriverValues& values, BlendSpace space) {
    const auto* keyed = std::get_if<RampCurve>(&ramp);
    if (keyed == nullptr || !isPerPixel(keyed->driver)) {
        return ramp;
    }
    RampCurve inSpace = *keyed;
    const bool linear = space == BlendSpace::Linear;
    for (RampKey& key : inSpace.keys) {
        for (RampStop& stop : key.ramp.stops) {
            stop.color = linear ? mapColor(stop.color, srgbToLinear) : stop.color;
        }
    }
    Ramp out = evaluateRamp(inSpace, keyed->driver == Driver::Depth ? values.depth : values.facing);
    for (RampStop& stop : out.stops) {
        stop.color = linear ? mapColor(stop.color, linearToSrgb) : stop.color;
    }
    return out;
}

// The value of a frame-constant parameter (per-pixel drivers already replaced).
double frameValue(const Param& p, const FrameContext& ctx, double lightFacing) {
    const Curve* curve = p.curve();
    if (curve == nullptr) {
        return p.constant();
    }
    switch (curve->driver) {
        case Driver::Time: return curve->evaluate(ctx.time);
        case Driver::LightFacing: return curve->evaluate(lightFacing);
        case Driver::Distance: return curve->evaluate(ctx.distance.value_or(0));
        case Driver::Depth:
        case Driver::Facing: break;
    }
    return curve->evaluate(0);
}

std::string degreesLabel(const char* symbol, double degrees) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%s %.3g\u00b0", symbol, degrees);
    return buf;
}

}  // namespace

ProfilePlot buildProfilePlot(const Style& style, std::size_t layerIndex, const FrameContext& ctx, int samples,
                             const PlotDriverValues& pixelDrivers) {
    if (layerIndex >= style.layers.size()) {
        throw Error("layer " + std::to_string(layerIndex) + " does not exist (the style has " +
                    plural(style.layers.size(), "layer", "layers") + ")");
    }
    const int n = std::clamp(samples, 2, 4096);

    // The one layer, enabled, resolved by the frame setup the shading uses. Its light's
    // anchor does not change the profile (u is measured from the centre, wherever it is).
    Layer layer = style.layers[layerIndex];
    layer.enabled = true;
    layer.light.anchor.reset();
    for (Param* p : {&layer.opacity, &layer.specularity, &layer.extent, &layer.cutoff, &layer.falloff,
                     &layer.anisotropy, &layer.enhancement, &layer.transition}) {
        *p = atPixelDrivers(*p, pixelDrivers);
    }
    layer.ramp = atPixelDrivers(layer.ramp, pixelDrivers, style.blendSpace);
    Style single = style;
    single.layers = {layer};
    const FrameUniforms F = resolveFrame(single, ctx);
    const LayerUniforms& L = F.layers.front();
    const float pi = shading::kPi;

    ProfilePlot plot;
    plot.title = "layer " + std::to_string(layerIndex) + (layer.name.empty() ? "" : ": " + layer.name);

    // Colour bands: K at cell centres, runs of one colour merged; for a constant ramp the
    // jump between two runs is found by bisection, so band edges sit on the stops.
    const bool linear = style.blendSpace == BlendSpace::Linear;
    const auto colorAt = [&](float x) {
        const shading::Rgba k = shading::rampColor(F, L, shading::rampPosition(L, x * pi));
        return linear ? PlotColor{linearToSrgb(k.r), linearToSrgb(k.g), linearToSrgb(k.b), k.a}
                      : PlotColor{k.r, k.g, k.b, k.a};
    };
    const auto same = [](const PlotColor& a, const PlotColor& b) {
        return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
    };
    const bool constantRamp = static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant;
    const auto cellCentre = [n](int k) { return (static_cast<float>(k) + 0.5f) / static_cast<float>(n); };
    PlotRect run{0, 0, 0, 1, colorAt(cellCentre(0))};
    for (int k = 1; k < n; ++k) {
        const PlotColor c = colorAt(cellCentre(k));
        if (same(c, run.color)) {
            continue;
        }
        float edge = static_cast<float>(k) / static_cast<float>(n);
        if (constantRamp) {
            float lo = cellCentre(k - 1), hi = cellCentre(k);
            for (int it = 0; it < 24; ++it) {
                const float mid = 0.5f * (lo + hi);
                (same(colorAt(mid), run.color) ? lo : hi) = mid;
            }
            edge = hi;
        }
        run.x1 = edge;
        plot.bands.push_back(run);
        run = PlotRect{edge, 0, 0, 1, c};
    }
    run.x1 = 1;
    plot.bands.push_back(run);

    // I(u) at n points over [0, π], with c and the point just before it added so that a
    // hard step drops vertically at c.
    const float c = L.cutoff;
    const float beforeC = std::nextafter(c, 0.0f);
    std::vector<float> us;
    us.reserve(static_cast<std::size_t>(n) + 2);
    for (int k = 0; k < n; ++k) {
        us.push_back(pi * static_cast<float>(k) / static_cast<float>(n - 1));
    }
    us.push_back(c);
    us.push_back(beforeC);
    std::sort(us.begin(), us.end());
    us.erase(std::unique(us.begin(), us.end()), us.end());
    for (const float u : us) {
        if (u >= 0 && u <= pi) {
            plot.curve.push_back({u / pi, shading::intensity(L, u)});
        }
    }

    // f and c.
    const double lightFacing = L.light[2];
    const double cDeg = frameValue(layer.cutoff, ctx, lightFacing);
    const double fDeg = frameValue(layer.falloff, ctx, lightFacing);
    plot.hardStep = L.gamma == 0.0f;
    const float fEff = std::max(static_cast<float>(fDeg * kDegToRad), static_cast<float>(0.01 * kDegToRad));
    const float fAt = plot.hardStep ? c : fEff;
    plot.falloff = {fAt / pi, shading::intensity(L, plot.hardStep ? beforeC : fAt), fDeg, degreesLabel("f", fDeg)};
    plot.cutoff = {c / pi, shading::intensity(L, c), cDeg, degreesLabel("c", cDeg)};

    for (int deg = 0; deg <= 180; deg += 45) {
        plot.uTicks.push_back({static_cast<float>(deg) / 180.0f, std::to_string(deg) + "\u00b0"});
    }
    plot.iTicks = {{0.0f, "0"}, {0.5f, "0.5"}, {1.0f, "1"}};
    return plot;
}

}  // namespace primshade
