// MatCap bakes (matcap.hpp): the view-space unit sphere's G-buffer, shaded by cpu::shade.
#include "primshade/fit/matcap.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <variant>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::fit {

namespace {

bool isNonZero(const Param& p) {
    return !p.isConstant() || p.constant() != 0.0;  // a curve: assume it leaves 0 somewhere
}

std::string layerLabel(const Style& style, std::size_t i) {
    return "layers[" + std::to_string(i) + "] '" + style.layers[i].name + "'";
}

Vec3d lightDirection(const Light& light) {
    if (const Vec3d* d = std::get_if<Vec3d>(&light.direction)) {
        return normalized(*d);
    }
    const auto& ae = std::get<AzimuthElevation>(light.direction);
    // A driven angle is taken at time 0.
    const auto at = [](const Param& p) { return p.evaluate(0.0); };
    return directionFromAngles(at(ae.azimuth), at(ae.elevation));
}

}  // namespace

image::GBuffer matcapGBuffer(int size) {
    if (size < 8 || size > limits::kMaxImageSide) {
        throw Error("MatCap size " + std::to_string(size) + " is outside [8, " + std::to_string(limits::kMaxImageSide) +
                    "]");
    }
    image::GBuffer g;
    g.allocate(size, size);
    g.tx.clear();
    g.ty.clear();
    g.tz.clear();
    g.projection = Projection::Orthographic;
    g.depthRange = std::array<double, 2>{1.0, 3.0};
    const double h = 2.0 / size;
    for (int j = 0; j < size; ++j) {
        for (int i = 0; i < size; ++i) {
            const std::size_t idx = static_cast<std::size_t>(j) * size + i;
            const double x = -1.0 + (i + 0.5) * h;
            const double y = 1.0 - (j + 0.5) * h;
            int inside = 0;
            for (int sy = 0; sy < 4; ++sy) {
                for (int sx = 0; sx < 4; ++sx) {
                    const double xs = x + (sx - 1.5) * h / 4, ys = y + (sy - 1.5) * h / 4;
                    inside += xs * xs + ys * ys < 1.0 ? 1 : 0;
                }
            }
            g.a[idx] = static_cast<float>(inside / 16.0);
            double r2 = x * x + y * y;
            double nx = x, ny = y;
            if (r2 >= 1.0) {  // the nearest disc point, on the silhouette
                const double r = std::sqrt(r2);
                nx = x / r * 0.99999;
                ny = y / r * 0.99999;
                r2 = nx * nx + ny * ny;
            }
            const double nz = std::sqrt(std::max(0.0, 1.0 - r2));
            g.nx[idx] = static_cast<float>(nx);
            g.ny[idx] = static_cast<float>(ny);
            g.nz[idx] = static_cast<float>(nz);
            g.px[idx] = static_cast<float>(nx);
            g.py[idx] = static_cast<float>(ny);
            g.pz[idx] = static_cast<float>(nz - 2.0);
            g.k[idx] = 1.0f;
        }
    }
    return g;
}

std::vector<std::string> bakeWarnings(const Style& style) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        const Layer& L = style.layers[i];
        if (!L.enabled) {
            continue;
        }
        const std::string who = layerLabel(style, i);
        if (L.light.anchor) {
            out.push_back(who +
                          ": the anchored light is baked at its own direction (a MatCap has no surface to snap to)");
        }
        if (L.light.space != LightSpace::View) {
            out.push_back(who + ": the " + std::string(L.light.space == LightSpace::World ? "world" : "object") +
                          "-space light is baked fixed to the view (a MatCap turns with the camera)");
        }
        if (isNonZero(L.anisotropy)) {
            out.push_back(who + ": anisotropy needs tangents, which a MatCap has not; baked as 0");
        }
        if (isNonZero(L.enhancement)) {
            out.push_back(who +
                          ": curvature (κ) enhancement varies on a mesh; baked with the sphere's κ = 1 everywhere");
        }
    }
    return out;
}

Style bakeableStyle(const Style& style) {
    Style s = style;
    for (Layer& L : s.layers) {
        L.light.space = LightSpace::View;
        L.light.anchor.reset();
        L.anisotropy = Param{0.0};
    }
    return s;
}

image::ImageF MatcapBake::display() const { return cpu::encodeDisplay(shaded, frame); }
image::ImageF MatcapBake::linear() const { return cpu::encodeLinear(shaded, frame, 4); }

MatcapBake bakeMatcap(const Style& style, int size, double time) {
    const image::GBuffer g = matcapGBuffer(size);
    FrameContext ctx = cpu::frameContextFor(g, time);
    MatcapBake out;
    out.frame = resolveFrame(bakeableStyle(style), ctx);
    cpu::ShadeOptions options;
    options.smooth = true;
    out.shaded = cpu::shade(g, out.frame, options);
    return out;
}

Style relight(const Style& style, char axis, double degrees) {
    const double t = degrees * M_PI / 180.0;
    const double c = std::cos(t), s = std::sin(t);
    Style out = style;
    for (Layer& L : out.layers) {
        const Vec3d d = lightDirection(L.light);
        Vec3d r = d;
        if (axis == 'x') {  // right-handed turns: +Y toward +Z about X, +Z toward +X about Y
            r = {d[0], c * d[1] - s * d[2], s * d[1] + c * d[2]};
        } else {
            r = {c * d[0] + s * d[2], d[1], -s * d[0] + c * d[2]};
        }
        L.light.direction = r;
        L.light.anchor.reset();
    }
    return out;
}

Oklab oklabFromLinear(float r, float g, float b) {
    const float l = 0.4122214708f * r + 0.5363325363f * g + 0.0514459929f * b;
    const float m = 0.2119034982f * r + 0.6806995451f * g + 0.1073969566f * b;
    const float s = 0.0883024619f * r + 0.2817188376f * g + 0.6299787005f * b;
    const float l_ = std::cbrt(l), m_ = std::cbrt(m), s_ = std::cbrt(s);
    return {0.2104542553f * l_ + 0.7936177850f * m_ - 0.0040720468f * s_,
            1.9779984951f * l_ - 2.4285922050f * m_ + 0.4505937099f * s_,
            0.0259040371f * l_ + 0.7827717662f * m_ - 0.8086757660f * s_};
}

Oklab oklabFromDisplay(float r, float g, float b) {
    const auto lin = [](float x) { return srgbToLinear(std::clamp(x, 0.0f, 1.0f)); };
    return oklabFromLinear(lin(r), lin(g), lin(b));
}

DiscError discError(const image::ImageF& a, const image::ImageF& b, image::ImageF* map) {
    if (a.width != b.width || a.height != b.height || a.width != a.height || a.channels < 3 || b.channels < 3) {
        throw Error("discError: the images differ in size or are not square RGB");
    }
    const int n = a.width;
    std::vector<float> e;
    e.reserve(static_cast<std::size_t>(n) * n);
    if (map != nullptr) {
        *map = image::ImageF(n, n, 1);
    }
    const double limit = 1.0 - 1.5 * 2.0 / n;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const double x = -1.0 + (i + 0.5) * 2.0 / n, y = 1.0 - (j + 0.5) * 2.0 / n;
            if (std::sqrt(x * x + y * y) > limit) {
                continue;
            }
            const float* pa = a.row(j) + static_cast<std::size_t>(i) * a.channels;
            const float* pb = b.row(j) + static_cast<std::size_t>(i) * b.channels;
            if (!std::isfinite(pa[0] + pa[1] + pa[2]) || !std::isfinite(pb[0] + pb[1] + pb[2])) {
                continue;
            }
            const float d = deltaE(oklabFromDisplay(pa[0], pa[1], pa[2]), oklabFromDisplay(pb[0], pb[1], pb[2]));
            e.push_back(d);
            if (map != nullptr) {
                map->data[static_cast<std::size_t>(j) * n + i] = d;
            }
        }
    }
    DiscError out;
    out.pixels = e.size();
    if (e.empty()) {
        return out;
    }
    double sum = 0;
    for (float v : e) {
        sum += v;
    }
    out.mean = sum / static_cast<double>(e.size());
    std::sort(e.begin(), e.end());
    out.p95 = e[std::min(e.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(e.size())))];
    out.max = e.back();
    return out;
}

}  // namespace primshade::fit
