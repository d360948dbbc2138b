// A double-precision oracle of SPEC §2–§4, written straight from the SPEC text and
// independent of primshade's frame setup and shading code: it reads the Style directly
// (degrees, sRGB-encoded colours) and computes the naive formulas in double.
// Test-only; supports constant parameters, curves over time, depth and facing (SPEC §6,
// evaluated per pixel from the driver values given) and plain or keyed ramps.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "primshade/core/style.hpp"

namespace primshade::oracle {

using D3 = std::array<double, 3>;

inline D3 add(D3 a, D3 b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline D3 sub(D3 a, D3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline D3 mul(double s, D3 a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(D3 a, D3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double len(D3 a) { return std::sqrt(dot(a, a)); }
inline D3 norm(D3 a) { return mul(1.0 / len(a), a); }
inline D3 cross(D3 a, D3 b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline D3 reflect(D3 i, D3 m) { return sub(i, mul(2 * dot(m, i), m)); }

inline double rad(double deg) { return deg * std::numbers::pi / 180.0; }

// The sRGB transfer functions of IEC 61966-2-1.
inline double decode(double x) { return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4); }
inline double encode(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055; }

struct Sample {
    double u = std::numbers::pi;
    double I = 0;
};

// SPEC §6 driver values at a pixel.
struct Drivers {
    double time = 0;
    double depth = 0;   // clamp((-P.z - near) / (far - near), 0, 1)
    double facing = 0;  // n.v
};

// A curve at x: constant beyond the first and last key; linear, smooth (smoothstep) or
// constant (the last key with x_k <= x) between.
inline double curveAt(const Curve& c, double x) {
    const auto& k = c.keys;
    if (x <= k.front().x) {
        return k.front().y;
    }
    if (x >= k.back().x) {
        return k.back().y;
    }
    std::size_t i = 0;
    while (k[i + 1].x <= x) {
        ++i;
    }
    if (c.interpolation == Interpolation::Constant) {
        return k[i].y;
    }
    double w = (x - k[i].x) / (k[i + 1].x - k[i].x);
    if (c.interpolation == Interpolation::Smooth) {
        w = w * w * (3 - 2 * w);
    }
    return k[i].y + (k[i + 1].y - k[i].y) * w;
}

inline double driverOf(Driver d, const Drivers& px) {
    return d == Driver::Depth ? px.depth : (d == Driver::Facing ? px.facing : px.time);
}

inline double value(const Param& p, const Drivers& px) {
    const Curve* c = p.curve();
    return c == nullptr ? p.constant() : curveAt(*c, driverOf(c->driver, px));
}

// The ramp at the pixel with its colours in the blend space (decoded when `linear`): a
// plain ramp, or a keyed one interpolated stop by stop there (docs/SPEC_NOTES.md #9).
inline Ramp rampAt(const RampParam& r, const Drivers& px, bool linear) {
    const auto toBlend = [linear](Ramp ramp) {
        for (RampStop& st : ramp.stops) {
            if (linear) {
                st.color = {decode(st.color.r), decode(st.color.g), decode(st.color.b)};
            }
        }
        return ramp;
    };
    if (const auto* plain = std::get_if<Ramp>(&r)) {
        return toBlend(*plain);
    }
    RampCurve rc = std::get<RampCurve>(r);
    for (RampKey& key : rc.keys) {
        key.ramp = toBlend(key.ramp);
    }
    const double x = driverOf(rc.driver, px);
    Ramp out = rc.keys.front().ramp;
    std::size_t a = 0, b = 0;
    double w = 0;
    if (x >= rc.keys.back().x) {
        a = b = rc.keys.size() - 1;
    } else if (x > rc.keys.front().x) {
        while (rc.keys[a + 1].x <= x) {
            ++a;
        }
        b = a + 1;
        w = (x - rc.keys[a].x) / (rc.keys[b].x - rc.keys[a].x);
        if (rc.interpolation == Interpolation::Constant) {
            w = 0;
        } else if (rc.interpolation == Interpolation::Smooth) {
            w = w * w * (3 - 2 * w);
        }
    }
    const auto lerp = [w](double p, double q) { return p + (q - p) * w; };
    for (std::size_t i = 0; i < out.stops.size(); ++i) {
        const RampStop& sa = rc.keys[a].ramp.stops[i];
        const RampStop& sb = rc.keys[b].ramp.stops[i];
        out.stops[i] = {lerp(sa.pos, sb.pos),
                        Color{lerp(sa.color.r, sb.color.r), lerp(sa.color.g, sb.color.g), lerp(sa.color.b, sb.color.b)},
                        lerp(sa.alpha, sb.alpha)};
    }
    return out;
}

// u and I of one primitive (SPEC §2), v and t as given (t any direction).
inline Sample primitive(const Layer& L, D3 n, D3 v, D3 t, double kappa, D3 l, const Drivers& px = {}) {
    const double specularity = value(L.specularity, px);
    const double anisotropy = value(L.anisotropy, px);
    n = norm(n);
    // §1 tangent
    if (len(t) > 0) {
        t = norm(t);
    }
    D3 tp = sub(t, mul(dot(t, n), n));
    if (len(tp) < 1e-4) {
        const D3 axis = std::abs(n[1]) > 0.9999 ? D3{1, 0, 0} : D3{0, 1, 0};
        tp = sub(axis, mul(dot(axis, n), n));
    }
    t = norm(tp);
    const D3 b = cross(n, t);
    D3 vp = v;
    const D3 lv = add(l, v);
    if (len(lv) >= 1e-6) {
        const D3 h = norm(lv);
        const double eta = 0.5 + 0.5 * dot(l, v);
        const double S =
            anisotropy >= 0 ? eta / (1 - anisotropy) + (1 - eta) : 1 / (eta / (1 + anisotropy) + (1 - eta));
        const D3 hp = norm(add(add(mul(S * dot(h, t), t), mul(dot(h, b) / S, b)), mul(dot(h, n), n)));
        vp = reflect(mul(-1, l), hp);
    }
    const D3 r = reflect(mul(-1, vp), n);
    const D3 dd = add(mul(1 - specularity, n), mul(specularity, r));
    const D3 d = len(dd) < 1e-6 ? n : norm(dd);
    const double tk =
        rad(value(L.extent, px)) + rad(value(L.enhancement, px)) * std::tanh(kappa * value(L.transition, px));
    Sample s;
    s.u = std::clamp(std::acos(std::clamp(dot(d, l), -1.0, 1.0)) - tk, 0.0, std::numbers::pi);
    const double c = rad(value(L.cutoff, px));
    const double f = std::max(rad(value(L.falloff, px)), rad(0.01));
    const double q = (std::cos(s.u) - std::cos(c)) / (1 - std::cos(c));
    if (s.u >= c) {
        s.I = 0;
    } else if (f >= c) {
        s.I = 1;
    } else {
        const double qf = (std::cos(f) - std::cos(c)) / (1 - std::cos(c));
        const double gamma = std::log(0.5) / std::log(qf);
        s.I = std::pow(std::max(q, 0.0), gamma);
    }
    return s;
}

// K(p) = (rgb, a) in the blend space.
inline std::array<double, 4> ramp(const Ramp& R, double p, bool linear) {
    const auto stop = [&](std::size_t i) {
        const auto& s = R.stops[i];
        return std::array<double, 4>{linear ? decode(s.color.r) : s.color.r, linear ? decode(s.color.g) : s.color.g,
                                     linear ? decode(s.color.b) : s.color.b, s.alpha};
    };
    const std::size_t n = R.stops.size();
    if (p < R.stops[0].pos) {
        return stop(0);
    }
    if (p >= R.stops[n - 1].pos) {
        return stop(n - 1);
    }
    std::size_t i = 0;
    while (i + 1 < n && R.stops[i + 1].pos <= p) {
        ++i;
    }
    if (R.interpolation == Interpolation::Constant) {
        return stop(i);
    }
    double w = (p - R.stops[i].pos) / (R.stops[i + 1].pos - R.stops[i].pos);
    if (R.interpolation == Interpolation::Smooth) {
        w = w * w * (3 - 2 * w);
    }
    const auto a = stop(i), b = stop(i + 1);
    return {a[0] + (b[0] - a[0]) * w, a[1] + (b[1] - a[1]) * w, a[2] + (b[2] - a[2]) * w, a[3] + (b[3] - a[3]) * w};
}

// Layer blending from the W3C "Compositing and Blending Level 1" recommendation, not from
// primshade's code. Its separable blend modes define B(Cb, Cs) for backdrop Cb and source
// Cs:
//   normal   B = Cs                 multiply B = Cb x Cs
//   screen   B = Cb + Cs - Cb x Cs  lighten  B = max(Cb, Cs)    darken B = min(Cb, Cs)
// Its blending step is Cs' = (1 - αb) x Cs + αb x B(Cb, Cs), composited with simple alpha
// compositing (Porter-Duff source-over): co = Cs' x αs + Cb x αb x (1 - αs) (premultiplied),
// αo = αs + αb x (1 - αs), straight colour co / αo. primshade's C is an opaque backdrop
// (αb = 1, so αo = 1) and the layer is the source (Cs = K, αs = a).
// "add" is the Porter-Duff `lighter` (plus) operator, co = cs + cb = K x a + C x 1, without
// the clamp of `plus-lighter` (SPEC §4 clamps nothing).
inline double w3cBlendFunction(BlendMode m, double Cb, double Cs) {
    switch (m) {
        case BlendMode::Over: return Cs;
        case BlendMode::Multiply: return Cb * Cs;
        case BlendMode::Screen: return Cb + Cs - Cb * Cs;
        case BlendMode::Lighten: return std::max(Cb, Cs);
        case BlendMode::Darken: return std::min(Cb, Cs);
        case BlendMode::Add: break;
    }
    return Cs;
}

// C (the backdrop, opaque) with layer colour K at opacity a.
inline double blend(BlendMode m, double C, double K, double a) {
    const double alphaB = 1.0;
    if (m == BlendMode::Add) {
        return K * a + C * alphaB;  // Porter-Duff lighter
    }
    const double blended = (1 - alphaB) * K + alphaB * w3cBlendFunction(m, C, K);  // Cs'
    const double alphaO = a + alphaB * (1 - a);                                    // = 1
    return (blended * a + C * alphaB * (1 - a)) / alphaO;
}

inline D3 lightDirection(const Layer& L) { return norm(std::get<Vec3d>(L.light.direction)); }

struct Pixel {
    std::array<double, 4> linearRgba{};  // linear light; premultiplied when transparent
    std::vector<Sample> layers;          // per enabled layer
};

// One pixel of SPEC §4 (view lights; world = view when no camera is known). `depth` is
// the SPEC §6 depth driver value of the pixel; facing is n.v.
inline Pixel shadePixel(const Style& s, D3 N, D3 v, D3 T, double kappa, double A, double depth = 0, double time = 0) {
    const bool linear = s.blendSpace == BlendSpace::Linear;
    const auto col = [&](const Color& c) {
        return D3{linear ? decode(c.r) : c.r, linear ? decode(c.g) : c.g, linear ? decode(c.b) : c.b};
    };
    Pixel out;
    const bool shaded = A > 0 && len(N) > 1e-6;
    D3 C = col(s.base);
    for (const Layer& L : s.layers) {
        if (!L.enabled) {
            continue;
        }
        Sample smp;
        if (shaded) {
            const D3 l = lightDirection(L);
            const Drivers px{time, depth, dot(norm(N), v)};
            smp = primitive(L, N, v, T, kappa * s.curvature.scale, l, px);
            const Ramp R = rampAt(L.ramp, px, linear);
            const double c = rad(value(L.cutoff, px));
            const double x = R.domain == RampDomain::Cutoff ? smp.u / c : smp.u / std::numbers::pi;
            const double p = std::clamp(R.offset + R.slope * x, 0.0, 1.0);
            const auto K = ramp(R, p, false);  // R is in the blend space already
            const D3 lc = col(L.light.color);
            const double a = smp.I * K[3] * value(L.opacity, px);
            for (int ch = 0; ch < 3; ++ch) {
                C[static_cast<std::size_t>(ch)] =
                    blend(L.blend, C[static_cast<std::size_t>(ch)],
                          K[static_cast<std::size_t>(ch)] * lc[static_cast<std::size_t>(ch)], a);
            }
        }
        out.layers.push_back(smp);
    }
    const auto toLinear = [&](double x) { return linear ? x : decode(x); };
    if (s.background.transparent) {
        for (int ch = 0; ch < 3; ++ch) {
            out.linearRgba[static_cast<std::size_t>(ch)] = shaded ? toLinear(C[static_cast<std::size_t>(ch)]) * A : 0;
        }
        out.linearRgba[3] = shaded ? A : 0;
    } else {
        const D3 bg = col(s.background.color);
        const double cov = shaded ? A : 0;
        for (int ch = 0; ch < 3; ++ch) {
            const auto c = static_cast<std::size_t>(ch);
            out.linearRgba[c] = toLinear(bg[c] * (1 - cov) + C[c] * cov);
        }
        out.linearRgba[3] = 1;
    }
    return out;
}

}  // namespace primshade::oracle
