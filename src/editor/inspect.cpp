// The inspection ("sci") mode (include/primshade/editor/inspect.hpp).
#include "primshade/editor/inspect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "primshade/core/color.hpp"

namespace primshade::editor {

namespace {

using Rgb = std::array<double, 3>;

constexpr std::array<Rgb, 5> kSequential{{{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}}};
constexpr std::array<Rgb, 3> kDiverging{{{59, 76, 192}, {221, 221, 221}, {180, 4, 38}}};

template <std::size_t N>
std::array<unsigned char, 3> along(const std::array<Rgb, N>& points, double t) {
    const double x = t * static_cast<double>(N - 1);
    const auto i = std::min(static_cast<std::size_t>(x), N - 2);
    const double w = x - static_cast<double>(i);
    std::array<unsigned char, 3> out{};
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = static_cast<unsigned char>(std::lround(points[i][c] + (points[i + 1][c] - points[i][c]) * w));
    }
    return out;
}

}  // namespace

std::array<unsigned char, 3> falseColour(Colormap map, double t) {
    t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
    switch (map) {
        case Colormap::Diverging: return along(kDiverging, t);
        case Colormap::Normal: {
            const auto v = static_cast<unsigned char>(std::lround(255.0 * t));
            return {v, v, v};
        }
        case Colormap::Sequential: break;
    }
    return along(kSequential, t);
}

double barPosition(const ColourBar& bar, double v) {
    if (!(bar.hi > bar.lo)) {
        return 0.5;
    }
    return std::clamp((v - bar.lo) / (bar.hi - bar.lo), 0.0, 1.0);
}

const char* inspectChannelName(InspectChannel channel) {
    switch (channel) {
        case InspectChannel::None: return "off (the shaded picture)";
        case InspectChannel::Normal: return "n (normal)";
        case InspectChannel::Curvature: return "κ (curvature)";
        case InspectChannel::Angle: return "u (angle from the centre)";
        case InspectChannel::Intensity: return "I (intensity)";
        case InspectChannel::Albedo: return "a (albedo: textures, vertex colours)";
    }
    return "";
}

Inspection inspect(InspectChannel channel, const image::GBuffer& gbuffer, const cpu::ShadedImage& shaded,
                   const FrameUniforms& frame, int layer) {
    Inspection out;
    out.channel = channel;
    out.width = gbuffer.width;
    out.height = gbuffer.height;
    const std::size_t n = gbuffer.pixelCount();
    out.components = channel == InspectChannel::Normal || channel == InspectChannel::Albedo ? 3 : 1;
    out.values.assign(n * static_cast<std::size_t>(out.components), std::numeric_limits<float>::quiet_NaN());
    out.rgba.assign(n * 4, 255);
    for (std::size_t i = 0; i < n; ++i) {
        std::copy(kUncovered.begin(), kUncovered.end(), out.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    const image::ImageF* aov = nullptr;
    if (channel == InspectChannel::Angle || channel == InspectChannel::Intensity) {
        const auto& planes = channel == InspectChannel::Angle ? shaded.u : shaded.intensity;
        for (std::size_t j = 0; j < frame.layers.size() && j < planes.size(); ++j) {
            if (frame.layers[j].sourceIndex == layer) {
                aov = &planes[j];
            }
        }
        if (aov == nullptr || aov->width != gbuffer.width || aov->height != gbuffer.height) {
            out.note = "the selected layer is not shaded in the view (switched off, or another layer is solo)";
            aov = nullptr;
        }
    }
    switch (channel) {
        case InspectChannel::None: return out;
        case InspectChannel::Normal: out.bar = {Colormap::Normal, -1, 1, "n", ""}; break;
        case InspectChannel::Curvature: out.bar = {Colormap::Diverging, -1, 1, "κ", ""}; break;
        case InspectChannel::Angle: out.bar = {Colormap::Sequential, 0, 180, "u", "°"}; break;
        case InspectChannel::Intensity: out.bar = {Colormap::Sequential, 0, 1, "I", ""}; break;
        case InspectChannel::Albedo:
            out.bar = {Colormap::Normal, 0, 1, "a", ""};
            if (!gbuffer.hasAlbedo()) {
                out.note = "the model has no albedo (no textures, vertex colours or base colours): a = 1";
            }
            break;
    }
    std::vector<float> magnitudes;
    for (std::size_t i = 0; i < n; ++i) {
        if (!image::isCovered(gbuffer, i)) {
            continue;
        }
        if (channel == InspectChannel::Albedo) {
            const bool has = gbuffer.hasAlbedo();
            out.values[3 * i] = has ? gbuffer.cr[i] : 1.0f;
            out.values[3 * i + 1] = has ? gbuffer.cg[i] : 1.0f;
            out.values[3 * i + 2] = has ? gbuffer.cb[i] : 1.0f;
        } else if (channel == InspectChannel::Normal) {
            const double x = gbuffer.nx[i], y = gbuffer.ny[i], z = gbuffer.nz[i];
            const double len = std::sqrt(x * x + y * y + z * z);
            out.values[3 * i] = static_cast<float>(x / len);
            out.values[3 * i + 1] = static_cast<float>(y / len);
            out.values[3 * i + 2] = static_cast<float>(z / len);
        } else if (channel == InspectChannel::Curvature) {
            const float k = (gbuffer.hasCurvature() ? gbuffer.k[i] : 0.0f) * frame.curvatureScale;
            out.values[i] = k;
            magnitudes.push_back(std::abs(k));
        } else if (aov != nullptr) {
            const float v = aov->data[i];
            out.values[i] = channel == InspectChannel::Angle ? static_cast<float>(v * 180.0 / std::numbers::pi) : v;
        }
    }
    if (channel == InspectChannel::Curvature) {
        double m = 0;
        if (!magnitudes.empty()) {
            const auto k = static_cast<std::size_t>(0.98 * static_cast<double>(magnitudes.size() - 1));
            std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<std::ptrdiff_t>(k), magnitudes.end());
            m = magnitudes[k];
        }
        m = std::max(m, 0.01);
        out.bar.lo = -m;
        out.bar.hi = m;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const float v0 = out.values[static_cast<std::size_t>(out.components) * i];
        if (std::isnan(v0)) {
            continue;
        }
        std::array<unsigned char, 3> c{};
        if (channel == InspectChannel::Albedo) {
            for (std::size_t k = 0; k < 3; ++k) {  // linear albedo shown as sRGB, as the picture is
                c[k] = falseColour(Colormap::Normal, linearToSrgb(out.values[3 * i + k]))[0];
            }
        } else if (channel == InspectChannel::Normal) {
            for (std::size_t k = 0; k < 3; ++k) {
                c[k] = falseColour(Colormap::Normal, 0.5 * out.values[3 * i + k] + 0.5)[0];
            }
        } else {
            c = falseColour(out.bar.map, barPosition(out.bar, v0));
        }
        std::copy(c.begin(), c.end(), out.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    return out;
}

std::string valueAt(const Inspection& inspection, int x, int y) {
    if (x < 0 || y < 0 || x >= inspection.width || y >= inspection.height || inspection.values.empty()) {
        return {};
    }
    const std::size_t i =
        static_cast<std::size_t>(y) * static_cast<std::size_t>(inspection.width) + static_cast<std::size_t>(x);
    const auto comps = static_cast<std::size_t>(inspection.components);
    const float v = inspection.values[comps * i];
    if (std::isnan(v)) {
        return {};
    }
    char buf[96];
    if (inspection.channel == InspectChannel::Albedo) {
        std::snprintf(buf, sizeof buf, "a = (%.3f, %.3f, %.3f) linear", static_cast<double>(v),
                      static_cast<double>(inspection.values[comps * i + 1]),
                      static_cast<double>(inspection.values[comps * i + 2]));
    } else if (inspection.channel == InspectChannel::Normal) {
        std::snprintf(buf, sizeof buf, "n = (%.3f, %.3f, %.3f)", static_cast<double>(v),
                      static_cast<double>(inspection.values[comps * i + 1]),
                      static_cast<double>(inspection.values[comps * i + 2]));
    } else {
        std::snprintf(buf, sizeof buf, "%s = %.3g%s", inspection.bar.label.c_str(), static_cast<double>(v),
                      inspection.bar.unit.c_str());
    }
    return buf;
}

}  // namespace primshade::editor
