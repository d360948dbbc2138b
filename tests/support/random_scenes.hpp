// Random G-buffers and styles for agreement tests (deterministic for a seed).
#pragma once

#include <cmath>
#include <random>

#include "primshade/core/style.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::test {

inline image::GBuffer randomGBuffer(int w, int h, std::uint32_t seed, bool perspective = true, bool tangents = true) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> uni(0, 1);
    image::GBuffer gb;
    gb.width = w;
    gb.height = h;
    const std::size_t n = gb.pixelCount();
    gb.nx.resize(n), gb.ny.resize(n), gb.nz.resize(n), gb.k.resize(n), gb.a.resize(n);
    if (perspective) {
        gb.px.resize(n), gb.py.resize(n), gb.pz.resize(n);
    }
    if (tangents) {
        gb.tx.resize(n), gb.ty.resize(n), gb.tz.resize(n);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const float len = 0.2f + 3 * uni(rng);  // any length > 0
        float x = g(rng), y = g(rng), z = std::abs(g(rng)) + 0.05f;
        const float inv = len / std::sqrt(x * x + y * y + z * z);
        gb.nx[i] = x * inv, gb.ny[i] = y * inv, gb.nz[i] = z * inv;
        const float r = uni(rng);
        gb.a[i] = r < 0.1f ? 0.0f : (r < 0.2f ? uni(rng) : 1.0f);
        gb.k[i] = 2 * g(rng);
        if (perspective) {
            gb.px[i] = 3 * g(rng), gb.py[i] = 3 * g(rng), gb.pz[i] = -1 - 10 * uni(rng);
        }
        if (tangents) {
            const float tr = uni(rng);
            if (tr < 0.05f) {
                gb.tx[i] = gb.ty[i] = gb.tz[i] = 0;  // unknown
            } else {
                gb.tx[i] = g(rng), gb.ty[i] = g(rng), gb.tz[i] = g(rng);
            }
        }
    }
    if (perspective) {
        gb.projection = Projection::Perspective;
    }
    return gb;
}

inline Color randomColor(std::mt19937& rng) {
    std::uniform_real_distribution<double> uni(0, 1);
    return {uni(rng), uni(rng), uni(rng)};
}

// Constant parameters, plain ramps, view lights (what the oracle supports).
inline Style randomStyle(std::uint32_t seed, int layerCount) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(0, 1);
    std::normal_distribution<double> g;
    Style s;
    s.base = randomColor(rng);
    s.blendSpace = uni(rng) < 0.5 ? BlendSpace::Srgb : BlendSpace::Linear;
    s.background.transparent = uni(rng) < 0.3;
    s.background.color = randomColor(rng);
    s.curvature.scale = 0.5 + uni(rng);
    for (int i = 0; i < layerCount; ++i) {
        Layer L;
        L.enabled = uni(rng) > 0.1;
        L.blend = static_cast<BlendMode>(static_cast<int>(uni(rng) * 6) % 6);
        L.opacity = uni(rng);
        L.light.space = LightSpace::View;
        L.light.direction = Vec3d{g(rng), g(rng), std::abs(g(rng)) + 0.1};
        L.light.color = randomColor(rng);
        const double c = 1 + 179 * uni(rng);  // cut-off 1°–180°
        L.cutoff = c;
        L.falloff = uni(rng) < 0.15 ? c + 10 * uni(rng) : 0.1 + (c - 0.1) * uni(rng);  // 0.1° up to c, some hard steps
        const double kind = uni(rng);
        L.specularity = kind < 0.4 ? 0.0 : (kind < 0.7 ? 1.0 : uni(rng));
        L.anisotropy = uni(rng) < 0.5 ? 0.0 : 1.8 * uni(rng) - 0.9;
        L.extent = uni(rng) < 0.5 ? 0.0 : 60 * uni(rng) - 30;
        L.enhancement = uni(rng) < 0.5 ? 0.0 : 60 * uni(rng) - 30;
        L.transition = 4 * g(rng);
        Ramp r;
        r.interpolation = static_cast<Interpolation>(static_cast<int>(uni(rng) * 3) % 3);
        r.domain = uni(rng) < 0.7 ? RampDomain::Cutoff : RampDomain::Full;
        r.offset = uni(rng) < 0.7 ? 0.0 : 0.4 * uni(rng) - 0.2;
        r.slope = uni(rng) < 0.7 ? 1.0 : 0.5 + uni(rng);
        const int stops = 1 + static_cast<int>(uni(rng) * 5);
        r.stops.clear();
        double pos = 0;
        for (int k = 0; k < stops; ++k) {
            r.stops.push_back({pos, randomColor(rng), uni(rng) < 0.7 ? 1.0 : uni(rng)});
            pos = std::min(1.0, pos + 0.4 * uni(rng));
        }
        L.ramp = r;
        s.layers.push_back(L);
    }
    return s;
}

// randomStyle with per-pixel drivers (SPEC §6): each layer gets depth or facing curves on
// some of its parameters (values inside their domains) and sometimes a keyed ramp; the
// style has a depth_range matching randomGBuffer's view depths (1 to 11).
inline Style drivenStyle(std::uint32_t seed, int layerCount) {
    Style s = randomStyle(seed, layerCount);
    std::mt19937 rng(seed * 7919u + 1u);
    std::uniform_real_distribution<double> uni(0, 1);
    s.depthRange = DepthRange{2, 10};
    const auto curve = [&](double lo, double hi) {
        Curve c;
        c.driver = uni(rng) < 0.5 ? Driver::Depth : Driver::Facing;
        c.interpolation = static_cast<Interpolation>(static_cast<int>(uni(rng) * 3) % 3);
        const int keys = 1 + static_cast<int>(uni(rng) * 4);
        double x = c.driver == Driver::Facing ? -0.2 : -0.1;
        for (int k = 0; k < keys; ++k) {
            x += 0.05 + 0.4 * uni(rng);
            c.keys.push_back({x, lo + (hi - lo) * uni(rng)});
        }
        return Param(c);
    };
    for (Layer& L : s.layers) {
        const double c = L.cutoff.constant();
        if (uni(rng) < 0.5) {
            L.cutoff = curve(std::max(1.0, c - 40), std::min(180.0, c + 40));
        }
        if (uni(rng) < 0.4) {
            L.falloff = curve(0.1, 120);
        }
        if (uni(rng) < 0.4) {
            L.opacity = curve(0, 1);
        }
        if (uni(rng) < 0.3) {
            L.specularity = curve(0, 1);
        }
        if (uni(rng) < 0.3) {
            L.anisotropy = curve(-0.9, 0.9);
        }
        if (uni(rng) < 0.3) {
            L.extent = curve(-30, 30);
        }
        if (uni(rng) < 0.3) {
            L.enhancement = curve(-30, 30);
        }
        if (uni(rng) < 0.3) {
            L.transition = curve(-4, 4);
        }
        if (uni(rng) < 0.35) {
            const Ramp first = std::get<Ramp>(L.ramp);
            RampCurve rc;
            rc.driver = uni(rng) < 0.5 ? Driver::Depth : Driver::Facing;
            rc.interpolation = static_cast<Interpolation>(static_cast<int>(uni(rng) * 3) % 3);
            double x = 0.1 * uni(rng);
            const int keys = 2 + static_cast<int>(uni(rng) * 2);
            for (int k = 0; k < keys; ++k) {
                Ramp r = first;
                if (k > 0) {
                    double pos = 0;
                    for (RampStop& stop : r.stops) {
                        stop.pos = pos;
                        stop.color = randomColor(rng);
                        stop.alpha = uni(rng) < 0.7 ? 1.0 : uni(rng);
                        pos = std::min(1.0, pos + 0.4 * uni(rng));
                    }
                }
                rc.keys.push_back({x, r});
                x += 0.1 + 0.4 * uni(rng);
            }
            L.ramp = rc;
        }
    }
    return s;
}

}  // namespace primshade::test
