// How a fitted stack reads (readings.hpp): α readings, the prior, names, the style.
#include "src/fit/readings.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "primshade/core/color.hpp"
#include "primshade/fit/matcap.hpp"

namespace primshade::fit::detail {

namespace {

constexpr double kRadToDeg = 57.29577951308232;
constexpr double kHighlightRadius = 0.45;  // radians in normal space: larger spots are no highlight

}  // namespace

// Whether two layers both show at some sample (their order then matters).
bool overlap(const Samples& s, const LayerModel& a, const LayerModel& b) {
    std::vector<float> aa, ap, ba, bp;
    layerArrays(s, a, 0.0, aa, ap);
    layerArrays(s, b, 0.0, ba, bp);
    for (std::size_t i = 0; i < s.count; ++i) {
        if (aa[i] > 0.01f && ba[i] > 0.01f) {
            return true;
        }
    }
    return false;
}

// The other reading of a layer: α flipped, the centre carried over (a diffuse centre n
// is the highlight whose mirror direction is reflect(-v, n); a highlight's centre is the
// half vector); fitMatcap re-fits it alone.
LayerModel flipped(const LayerModel& L) {
    LayerModel F = L;
    F.specular = !L.specular;
    const auto& l = L.l;
    if (L.specular) {
        const double hz = l[2] + 1;
        const double len = std::sqrt(l[0] * l[0] + l[1] * l[1] + hz * hz);
        const std::array<double, 3> half =
            len > 1e-9 ? std::array<double, 3>{l[0] / len, l[1] / len, hz / len} : std::array<double, 3>{0, 0, 1};
        if (l[2] < kBehind) {
            // A reflection from behind lights a crescent at the silhouette: as diffuse, a rim
            // light from that direction whose cap reaches the crescent's normals.
            // (the half vector is halfway from v to l: also for l = -v, a ring around the silhouette)
            const double toHalf = std::acos(std::clamp(l[2], -1.0, 1.0)) / 2;
            F.c = std::min(3.1, toHalf + L.c / 2);
            F.tau = 0;
        } else {
            F.l = half;
            F.c = std::max(0.03, L.c / 2);
            F.tau = L.tau / 2;
        }
    } else {
        const double z = l[2];
        F.l = {2 * z * l[0], 2 * z * l[1], 2 * z * z - 1};
        F.c = std::min(3.1, L.c * 2);
        F.tau = L.tau * 2;
    }
    return F;
}

namespace {

double lightness(const std::array<double, 3>& c) {
    return oklabFromDisplay(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])).L;
}

std::array<double, 3> midColor(const LayerModel& L) {
    return {L.colourAt(0.5, 0), L.colourAt(0.5, 1), L.colourAt(0.5, 2)};
}

// Whether layer k is lighter than the colour it covers: the stack below it (base and the
// layers under k, composited) where k shows, weighted by k's opacity (the last over layer
// below may lie elsewhere on the sphere: two highlights side by side cover the base).
bool lighterThanBelow(const Samples& s, const Model& m, std::size_t k) {
    const LayerModel& L = m.layers[k];
    if (L.add) {
        return true;
    }
    std::vector<float> ak, pk, a, p;
    layerArrays(s, L, 0.0, ak, pk);
    std::array<std::vector<double>, 3> below;
    for (std::size_t c = 0; c < 3; ++c) {
        below[c].assign(s.count, m.base[c]);
    }
    for (std::size_t j = 0; j < k; ++j) {
        const LayerModel& B = m.layers[j];
        layerArrays(s, B, 0.0, a, p);
        for (std::size_t i = 0; i < s.count; ++i) {
            for (std::size_t c = 0; c < 3; ++c) {
                const double colour = B.colourAt(p[i], c);
                below[c][i] = B.add ? below[c][i] + a[i] * colour : below[c][i] + a[i] * (colour - below[c][i]);
            }
        }
    }
    std::array<double, 3> mean{0, 0, 0};
    double wsum = 0;
    for (std::size_t i = 0; i < s.count; ++i) {
        const double w = ak[i] * s.weight[i];
        wsum += w;
        for (std::size_t c = 0; c < 3; ++c) {
            mean[c] += w * std::clamp(below[c][i], 0.0, 1.0);
        }
    }
    if (!(wsum > 0)) {
        return true;  // shows nowhere: nothing to be darker than
    }
    for (double& v : mean) {
        v /= wsum;
    }
    return lightness(midColor(L)) >= lightness(mean);
}

}  // namespace

// The prior between readings that reproduce alike: a small light spot is a highlight,
// unless it reflects something behind the sphere (a crescent at the silhouette: a rim light).
bool prefersSpecular(const Samples& s, const Model& m, std::size_t k) {
    const LayerModel& L = m.layers[k];
    if (L.specular && L.l[2] < kBehind) {
        return false;
    }
    const double radius = L.specular ? (L.c + std::max(0.0, L.tau)) / 2 : L.c + std::max(0.0, L.tau);
    return radius < kHighlightRadius && lighterThanBelow(s, m, k);
}

// Names by what the layer is: a highlight (α = 1, lighter than what it covers), a rim
// (lit from behind), the key (the first large diffuse layer), shadows and fills.
std::vector<std::string> layerNames(const Samples& s, const Model& m) {
    std::vector<std::string> names;
    bool key = false;
    for (std::size_t k = 0; k < m.layers.size(); ++k) {
        const LayerModel& L = m.layers[k];
        const bool lighter = lighterThanBelow(s, m, k);
        std::string n;
        if (L.specular) {
            n = lighter ? "highlight" : "dark reflection";
        } else if (L.l[2] < -0.2 && std::acos(L.l[2]) > L.c + std::max(0.0, L.tau) + 0.1) {  // not over the centre
            n = lighter ? "rim" : "dark rim";
        } else if (!key && lighter) {
            n = "key";
            key = true;
        } else {
            n = lighter ? "fill" : "shadow";
        }
        int same = 0;
        for (const std::string& e : names) {
            same += e == n || e.rfind(n + " ", 0) == 0 ? 1 : 0;
        }
        names.push_back(same == 0 ? n : n + " " + std::to_string(same + 1));
    }
    return names;
}

namespace {

// v with `digits` decimals, as the double nearest that decimal (the file shows it short).
double roundTo(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return std::strtod(buf, nullptr);
}

// An 8-bit colour (the file writes it "#rrggbb").
Color byteColor(const std::array<double, 3>& c) {
    const auto q = [](double v) { return std::lround(std::clamp(v, 0.0, 1.0) * 255) / 255.0; };
    return Color{q(c[0]), q(c[1]), q(c[2])};
}

}  // namespace

Style toStyle(const Model& m, const MatcapInput& input, const std::vector<std::string>& names,
              const std::vector<std::string>& descriptions) {
    Style st;
    st.name = "fitted MatCap";
    st.description = "fitted by primshade fit from a MatCap: view-space lights";
    st.base = byteColor(m.base);
    st.background.transparent = input.transparentBackground;
    st.background.color = input.background;
    for (std::size_t k = 0; k < m.layers.size(); ++k) {
        const LayerModel& L = m.layers[k];
        Layer layer;
        layer.name = names[k];
        layer.description = descriptions[k];
        layer.blend = L.add ? BlendMode::Add : BlendMode::Over;
        layer.light.space = LightSpace::View;
        layer.light.direction = Vec3d{roundTo(L.l[0], 5), roundTo(L.l[1], 5), roundTo(L.l[2], 5)};
        layer.specularity = Param{L.specular ? 1.0 : 0.0};
        std::vector<Color> colours;
        colours.reserve(static_cast<std::size_t>(L.stops));
        for (int j = 0; j < L.stops; ++j) {
            colours.push_back(byteColor(L.stop(j)));
        }
        const Color k0 = byteColor(L.k0);
        const bool oneStop = std::all_of(colours.begin(), colours.end(), [&](const Color& c) { return c == k0; });
        double tau = L.tau, cut = L.c;
        if (oneStop && L.hard() && tau > 0 && tau + cut < M_PI) {
            cut += tau;  // the same picture: a hard step of one colour ends at τ + c either way
            tau = 0;
        }
        const double c = std::clamp(roundTo(cut * kRadToDeg, 3), 0.01, 180.0);
        layer.cutoff = Param{c};
        layer.extent = Param{std::clamp(roundTo(tau * kRadToDeg, 3), -180.0, 180.0)};
        layer.falloff = Param{L.hard() ? c : std::clamp(roundTo(L.phi * L.c * kRadToDeg, 3), 0.0, c - 0.001)};
        Ramp ramp;
        if (oneStop) {
            ramp.stops = {RampStop{0, k0, 1}};
        } else {
            ramp.stops.clear();
            for (int j = 0; j < L.stops; ++j) {
                ramp.stops.push_back(
                    RampStop{static_cast<double>(j) / (L.stops - 1), colours[static_cast<std::size_t>(j)], 1});
            }
        }
        layer.ramp = ramp;
        st.layers.push_back(std::move(layer));
    }
    return st;
}

}  // namespace primshade::fit::detail
