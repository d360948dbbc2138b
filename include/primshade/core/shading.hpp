// The C++ reference of the shading model: SPEC §2 (one primitive) and §4 (compositing),
// in float, one function per step. The SIMD engine of primshade::cpu (one template per step
// for static and driven layers, src/cpu/kernel_steps-inl.h) and the GLSL shading pass
// (src/shaders/shading.glsl, the one hand-written mirror) follow it step by step; tests
// compare all three with each other and with a double-precision oracle of the SPEC text
// (tests/cpu/engine_test.cpp, tests/gl/shading_test.cpp).
//
// step                  here                  kernel (…V)                      GLSL
// tangent frame         orthonormalTangent,   prepareChunk                     orthonormalTangent,
//                       makeSurface           (kernel_geometry.cpp)            makeSurface
// centre direction d    centreDirection       centreDirectionV,                centreDirection
//                                             anisotropicViewV
// u                     angleFromCentre       angleFromCentreV                 angleFromCentre (1)
// §3b u' in shadow      shadowedAngle         shadowedAngleV (kernel_math-inl) shadowedAngle
// I(u)                  intensity             intensityV (2)(3)                intensity (2)(4)
// p                     rampPosition          rampPositionV                    rampPosition
// K(p)                  rampColor             rampColorV (5)                   rampColor (5)
// §4b hard step         smoothedStep          smoothedStepV                    smoothedStep
// §4b I(u)              intensitySmoothed     intensitySmoothedV               intensitySmoothed
// §4b constant ramp     rampColorSmoothed     rampColorSmoothedV               rampColorSmoothed
// §6 curve              curveSegment,         segmentWeightV, curveValueV (6)  curveSegment,
//                       curveValue                                             curveValue
// §6 layer at a pixel   layerAtPixel          Lanes::evaluate                  layerAtPixel
// §6 γ per pixel        intensityExponent     intensityExponentV (7)           intensityExponent (7)
//                       (frame.hpp, double)
// blend                 blendChannel          blendChannelV, blendLayerV       blendChannel
// one layer             shadeLayer            shadeLayerV<Pass, Uniform|Lanes> shadeLayer,
//                                                                              shadeLayerSmoothed
// composite, output     compositeLayers,      ShadeSpan, shadeOneBand,         compositeLayers,
//                       overBackground        storeOutputV (kernel_bands.cpp)  overBackground
// §4c albedo a          albedoInBlendSpace    prepareAlbedo (linearToSrgbV)    the GLSL mirror of each
// §4c base, tint        compositeStart,       startCompositeV, blendLayerV     (same formulas, same
//                       tintColor             (TintedUniform)                  order)
//
// Where they may differ (the tests bound each difference):
// (1) GLSL evaluates μ tanh(κχ) always; here and in the kernel μ = 0 skips it (it adds 0).
// (2) sin(u/2): std::sin here, a Taylor polynomial on [0, π/2] in the kernel (sinHalf), GLSL's
//     sin; the kernel multiplies by 1 / sin(c/2) where this divides, and where τκ = 0 (no
//     extent, no enhancement: u = θ) takes s² = (1 - cos θ) / (2 sin²(c/2)), the half-angle
//     identity, without the acos-then-sine round trip.
// (3) log1p(-s²) and exp: std::log1p and std::exp here, the kernel's own division-free ones
//     (log1pNegV, expNegV); where γ is within 1e-6 of 1, 2, 3 or 4 the kernel takes q^γ as
//     products of q = 1 - s² (a Lambert or wrapped profile: γ = 1).
// (4) GLSL has no log1p: SPEC §2's form, log1pNeg in shading.glsl.
// (5) The ramp is found by a search here, by a selection over every segment (kernel) or stop
//     (GLSL), so that every pixel of a vector or shader invocation reads the same stops.
// (6) The kernel sums every segment's weighted step (the curve in closed form), no search.
// (7) γ of a driven c or f is computed per pixel in float (kernel, GLSL), once per frame in
//     double for a static layer (and here); tests/cpu/kernel_test.cpp bounds the float one.
// Acos, tanh, exp and log are each implementation's own (libm; the kernel's polynomials and
// rational functions in src/cpu/kernel_math-inl.h, whose error bounds are tests; the GLSL
// driver's). The kernel also skips a vector of pixels for a layer where no pixel is inside
// the cut-off (I = 0 adds nothing in any blend mode), before the acos where a bound on
// cos θ shows it.
//
// Paper: Vanderhaeghe, Vergne, Barla, Baxter, "Dynamic Stylized Shading Primitives",
// NPAR 2011. Symbols: α specularity, τ extent, c cut-off, f fall-off, λ anisotropy,
// μ enhancement, χ transition, κ curvature, γ the intensity exponent.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::shading {

inline constexpr float kPi = std::numbers::pi_v<float>;

struct Vec3f {
    float x = 0, y = 0, z = 0;
};

inline Vec3f operator+(Vec3f a, Vec3f b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3f operator-(Vec3f a, Vec3f b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3f operator-(Vec3f a) { return {-a.x, -a.y, -a.z}; }
inline Vec3f operator*(float s, Vec3f a) { return {s * a.x, s * a.y, s * a.z}; }
inline float dot(Vec3f a, Vec3f b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float length(Vec3f a) { return std::sqrt(dot(a, a)); }
inline Vec3f normalize(Vec3f a) { return (1.0f / length(a)) * a; }
inline Vec3f cross(Vec3f a, Vec3f b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
// GLSL's reflect: i - 2 (m.i) m.
inline Vec3f reflect(Vec3f i, Vec3f m) { return i - (2.0f * dot(m, i)) * m; }

// SPEC §1: the tangent made orthogonal to the unit normal n. A tangent of any length is
// normalised first; where the projected vector is shorter than 1e-4 (no tangent, or one
// parallel to n) the fallback projects +Y (or +X where |n_y| > 0.9999).
inline Vec3f orthonormalTangent(Vec3f n, Vec3f t) {
    const float tLen = length(t);
    if (tLen > 0.0f) {
        t = (1.0f / tLen) * t;
    }
    const Vec3f tp = t - dot(t, n) * n;
    const float len = length(tp);
    if (len >= 1e-4f) {
        return (1.0f / len) * tp;
    }
    const Vec3f axis = std::abs(n.y) > 0.9999f ? Vec3f{1, 0, 0} : Vec3f{0, 1, 0};
    return normalize(axis - dot(axis, n) * n);
}

// The per-pixel geometry every layer shares: unit n, v, t, b = n x t, and κ.
struct Surface {
    Vec3f n;
    Vec3f v;
    Vec3f t;
    Vec3f b;
    float kappa = 0;
    float depth = 0;                 // SPEC §6 depth driver value in [0, 1] (set where FrameUniforms::needsDepth)
    Vec3f albedo{1.0f, 1.0f, 1.0f};  // SPEC §4c a, in the blend space (albedoInBlendSpace)
    // SPEC §3b: the shadow amount s per shadow slot (LayerUniforms::shadowSlot) at this point,
    // owned by the caller; null: s = 0 for every layer (fully lit).
    const float* shadow = nullptr;
};

// SPEC §4c: the albedo a (linear RGB, as the G-buffer holds it) in the frame's blend space:
// sRGB-encoded in the sRGB blend space (like every colour), as it is in the linear one.
inline Vec3f albedoInBlendSpace(const FrameUniforms& F, Vec3f linear) {
    if (static_cast<BlendSpace>(F.blendSpace) == BlendSpace::Linear) {
        return linear;
    }
    return {linearToSrgb(linear.x), linearToSrgb(linear.y), linearToSrgb(linear.z)};
}

// SPEC §4c: the tint weight of one channel, (1 - t) + t a.
inline float tintWeight(float t, float a) { return (1.0f - t) + t * a; }

inline Surface makeSurface(Vec3f n, Vec3f v, Vec3f t, float kappa) {
    Surface s;
    s.n = normalize(n);
    s.v = v;
    s.t = orthonormalTangent(s.n, t);
    s.b = cross(s.n, s.t);
    s.kappa = kappa;
    return s;
}

// The centre direction d of SPEC §2 (normal-centred for α = 0, mirror-centred for α = 1),
// with anisotropy acting through the mirror direction.
inline Vec3f centreDirection(const LayerUniforms& L, const Surface& s, Vec3f l) {
    const float specularity = L.specularity;
    if (specularity <= 0.0f) {
        return s.n;  // d = normalize(n) exactly
    }
    Vec3f vp = s.v;  // v'
    const float anisotropy = L.anisotropy;
    const Vec3f lv = l + s.v;
    const float lvLen = length(lv);
    if (anisotropy != 0.0f && lvLen >= 1e-6f) {  // λ = 0 leaves h, hence v' = v, unchanged
        const Vec3f h = (1.0f / lvLen) * lv;
        const float eta = 0.5f + 0.5f * dot(l, s.v);
        const float S = anisotropy >= 0.0f ? eta / (1.0f - anisotropy) + (1.0f - eta)
                                           : 1.0f / (eta / (1.0f + anisotropy) + (1.0f - eta));
        const Vec3f hp = normalize((S * dot(h, s.t)) * s.t + ((1.0f / S) * dot(h, s.b)) * s.b + dot(h, s.n) * s.n);
        vp = reflect(-l, hp);
    }
    const Vec3f r = reflect(-vp, s.n);
    const Vec3f dd = (1.0f - specularity) * s.n + specularity * r;
    const float ddLen = length(dd);
    return ddLen < 1e-6f ? s.n : (1.0f / ddLen) * dd;
}

// u of SPEC §2: the angle from the centre, minus the curvature-enhanced extent τκ.
inline float angleFromCentre(const LayerUniforms& L, const Surface& s, Vec3f l) {
    const Vec3f d = centreDirection(L, s, l);
    float tauKappa = L.extent;  // τκ = τ + μ tanh(κ χ); μ = 0 skips the tanh
    if (L.enhancement != 0.0f) {
        tauKappa += L.enhancement * std::tanh(s.kappa * L.transition);
    }
    const float theta = std::acos(std::clamp(dot(d, l), -1.0f, 1.0f));
    return std::clamp(theta - tauKappa, 0.0f, kPi);
}

// SPEC §3b: u moved toward π (the unlit end) by the shadow amount s ∈ [0, 1]:
// u' = u + strength s (π - u). Layers whose light casts no shadow (strength 0) keep u
// exactly, and so does s = 0 (u + 0): a fully lit point equals the layer without shadows.
inline float shadowedAngle(const LayerUniforms& L, float u, float s) {
    if (L.shadowStrength == 0.0f) {
        return u;
    }
    return u + L.shadowStrength * s * (kPi - u);
}

// s of the layer at a surface point (0 where the layer casts none or the point has no shadows).
inline float shadowAmount(const LayerUniforms& L, const Surface& s) {
    return s.shadow != nullptr && L.shadowSlot >= 0 ? s.shadow[L.shadowSlot] : 0.0f;
}

// I(u) of SPEC §2: q(u)^γ with q = 1 - s(u)^2, s(x) = sin(x/2) / sin(c/2); exactly 0 at
// and beyond c (u >= c is tested too, so that rounding in s cannot leave a sliver);
// 1 on [0, c) for γ = 0 (hard step).
inline float intensity(const LayerUniforms& L, float u) {
    const float s = std::sin(0.5f * u) / L.sinHalfCutoff;
    if (s >= 1.0f || u >= L.cutoff) {
        return 0.0f;
    }
    if (L.gamma == 0.0f) {
        return 1.0f;  // exp(0 log q): the hard step
    }
    return std::exp(L.gamma * std::log1p(-s * s));
}

// p of SPEC §2: the ramp position.
inline float rampPosition(const LayerUniforms& L, float u) {
    return std::clamp(L.rampOffset + L.rampSlope * (u * L.rampScale), 0.0f, 1.0f);
}

struct Rgba {
    float r = 0, g = 0, b = 0, a = 0;
};

// K(p) of SPEC §2: constant before the first and after the last stop; between stops
// linear, constant (the stop at or below p) or smooth (smoothstep).
inline Rgba rampColor(const RampStopUniform* stops, const LayerUniforms& L, float p) {
    const int count = L.stopCount;
    const auto rgba = [](const RampStopUniform& s) { return Rgba{s.color[0], s.color[1], s.color[2], s.color[3]}; };
    if (p < stops[0].pos) {  // at pos_0 itself: the last stop there (docs/SPEC_NOTES.md #3)
        return rgba(stops[0]);
    }
    if (p >= stops[count - 1].pos) {
        return rgba(stops[count - 1]);
    }
    int i = 0;  // largest i with pos_i <= p (then pos_i <= p < pos_{i+1})
    while (i + 1 < count && stops[i + 1].pos <= p) {
        ++i;
    }
    const RampStopUniform& s0 = stops[i];
    const RampStopUniform& s1 = stops[i + 1];
    const auto interp = static_cast<Interpolation>(L.rampInterpolation);
    if (interp == Interpolation::Constant) {
        return rgba(s0);
    }
    float t = (p - s0.pos) / (s1.pos - s0.pos);
    if (interp == Interpolation::Smooth) {
        t = t * t * (3.0f - 2.0f * t);
    }
    return {s0.color[0] + (s1.color[0] - s0.color[0]) * t, s0.color[1] + (s1.color[1] - s0.color[1]) * t,
            s0.color[2] + (s1.color[2] - s0.color[2]) * t, s0.color[3] + (s1.color[3] - s0.color[3]) * t};
}

// K(p) of the layer's own stops (a static layer).
inline Rgba rampColor(const FrameUniforms& F, const LayerUniforms& L, float p) {
    return rampColor(F.stops.data() + L.stopOffset, L, p);
}

// SPEC §4b edge smoothing (final images only). w_u and w_p are |d/dx| + |d/dy| of u and
// p in pixels (forward differences inside each 2x2 pixel quad, as GLSL's coarse
// derivatives).

// A hard step (γ = 0) spread over the pixel footprint of u.
inline float smoothedStep(const LayerUniforms& L, float u, float wu) {
    return std::clamp((L.cutoff - u) / std::max(wu, 1e-6f) + 0.5f, 0.0f, 1.0f);
}

// I(u), smoothed where γ = 0.
inline float intensitySmoothed(const LayerUniforms& L, float u, float wu) {
    return L.gamma == 0.0f ? smoothedStep(L, u, wu) : intensity(L, u);
}

// K(p) of a constant ramp with the jump at each stop i > 0 spread linearly over
// |p - pos_i| < w_p / 2; other interpolations (and w_p = 0) are K(p) unchanged.
inline Rgba rampColorSmoothed(const RampStopUniform* stops, const LayerUniforms& L, float p, float wp) {
    if (static_cast<Interpolation>(L.rampInterpolation) != Interpolation::Constant || !(wp > 1e-6f)) {
        return rampColor(stops, L, p);
    }
    Rgba K{stops[0].color[0], stops[0].color[1], stops[0].color[2], stops[0].color[3]};
    for (int i = 1; i < L.stopCount; ++i) {
        const float t = std::clamp((p - stops[i].pos) / wp + 0.5f, 0.0f, 1.0f);
        K.r += (stops[i].color[0] - stops[i - 1].color[0]) * t;
        K.g += (stops[i].color[1] - stops[i - 1].color[1]) * t;
        K.b += (stops[i].color[2] - stops[i - 1].color[2]) * t;
        K.a += (stops[i].color[3] - stops[i - 1].color[3]) * t;
    }
    return K;
}

inline Rgba rampColorSmoothed(const FrameUniforms& F, const LayerUniforms& L, float p, float wp) {
    return rampColorSmoothed(F.stops.data() + L.stopOffset, L, p, wp);
}

// SPEC §6 per-pixel drivers. A curve over keys (x_k, y_k), constant beyond the first and
// last key, at driver value x: the segment k (largest k with x_k <= x) and the weight t
// toward key k + 1 (0 for constant interpolation, smoothstep for smooth), so that the value
// is y_k + (y_{k+1} - y_k) t (Curve::evaluate of param.hpp on the uniform keys).
struct CurveSegment {
    int key = 0;
    float t = 0;
};

inline CurveSegment curveSegment(const CurveKeyUniform* keys, int count, int interpolation, float x) {
    if (!(x > keys[0].x)) {  // also NaN
        return {0, 0.0f};
    }
    if (x >= keys[count - 1].x) {
        return {count - 1, 0.0f};
    }
    int k = 0;
    while (k + 1 < count && keys[k + 1].x <= x) {
        ++k;
    }
    const auto interp = static_cast<Interpolation>(interpolation);
    if (interp == Interpolation::Constant) {
        return {k, 0.0f};
    }
    float t = (x - keys[k].x) / (keys[k + 1].x - keys[k].x);
    if (interp == Interpolation::Smooth) {
        t = t * t * (3.0f - 2.0f * t);
    }
    return {k, t};
}

inline float curveValue(const CurveKeyUniform* keys, int count, int interpolation, float x) {
    const CurveSegment seg = curveSegment(keys, count, interpolation, x);
    if (seg.t == 0.0f) {
        return keys[seg.key].y;
    }
    return keys[seg.key].y + (keys[seg.key + 1].y - keys[seg.key].y) * seg.t;
}

// A layer's uniforms at one pixel: the static layer itself, or (curveCount > 0) a copy
// with every driven field replaced by its curve at the pixel's depth or facing (n.v),
// and γ, sin(c/2) and the cut-off ramp scale 1/c recomputed where c or f is driven (γ in
// double, as SPEC §2 asks). `stops` points to the ramp at the pixel: a driven ramp is
// interpolated stop by stop into `scratch` (pos, colour and alpha).
struct PixelLayer {
    LayerUniforms L{};
    const RampStopUniform* stops = nullptr;
    RampStopUniform scratch[limits::kMaxRampStops]{};
};

inline const LayerUniforms& layerAtPixel(const FrameUniforms& F, const LayerUniforms& L, const Surface& s,
                                         PixelLayer& out) {
    out.stops = F.stops.data() + L.stopOffset;
    if (L.curveCount == 0) {
        return L;
    }
    out.L = L;
    LayerUniforms& P = out.L;
    const float facing = dot(s.n, s.v);
    bool profile = false;  // c or f driven
    for (int i = 0; i < L.curveCount; ++i) {
        const CurveUniform& c = F.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)];
        const float x = static_cast<PixelDriver>(c.driver) == PixelDriver::Depth ? s.depth : facing;
        const CurveKeyUniform* keys = F.keys.data() + c.keyOffset;
        if (static_cast<CurveTarget>(c.target) == CurveTarget::Ramp) {
            const CurveSegment seg = curveSegment(keys, c.keyCount, c.interpolation, x);
            const RampStopUniform* a = out.stops + seg.key * L.stopCount;
            const RampStopUniform* b = seg.t == 0.0f ? a : a + L.stopCount;
            for (int j = 0; j < L.stopCount; ++j) {
                RampStopUniform& dst = out.scratch[j];
                dst.pos = a[j].pos + (b[j].pos - a[j].pos) * seg.t;
                for (int ch = 0; ch < 4; ++ch) {
                    dst.color[ch] = a[j].color[ch] + (b[j].color[ch] - a[j].color[ch]) * seg.t;
                }
            }
            continue;
        }
        const float y = curveValue(keys, c.keyCount, c.interpolation, x);
        switch (static_cast<CurveTarget>(c.target)) {
            case CurveTarget::Specularity: P.specularity = y; break;
            case CurveTarget::Extent: P.extent = y; break;
            case CurveTarget::Cutoff:
                P.cutoff = y;
                profile = true;
                break;
            case CurveTarget::Falloff:
                P.falloff = y;
                profile = true;
                break;
            case CurveTarget::Anisotropy: P.anisotropy = y; break;
            case CurveTarget::Enhancement: P.enhancement = y; break;
            case CurveTarget::Transition: P.transition = y; break;
            case CurveTarget::Opacity: P.opacity = y; break;
            case CurveTarget::Tint: P.tint = y; break;
            case CurveTarget::Ramp: break;
        }
    }
    for (int i = 0; i < L.curveCount; ++i) {
        if (static_cast<CurveTarget>(
                F.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)].target) ==
            CurveTarget::Ramp) {
            out.stops = out.scratch;
        }
    }
    if (profile) {
        P.gamma = static_cast<float>(intensityExponent(P.falloff, P.cutoff));
        P.sinHalfCutoff = std::sin(0.5f * P.cutoff);
        if (static_cast<RampDomain>(P.rampDomain) == RampDomain::Cutoff) {
            P.rampScale = 1.0f / P.cutoff;
        }
    }
    return P;
}

// One colour channel of SPEC §4's layer blend: C blended with K at opacity a.
inline float blendChannel(BlendMode mode, float C, float K, float a) {
    switch (mode) {
        case BlendMode::Over: return C * (1.0f - a) + K * a;
        case BlendMode::Add: return C + K * a;
        case BlendMode::Multiply: return C * (1.0f - a + a * K);
        case BlendMode::Screen: return C + a * (K - C * K);
        case BlendMode::Lighten: return C + a * (std::max(C, K) - C);
        case BlendMode::Darken: return C + a * (std::min(C, K) - C);
    }
    return C;
}

// SPEC §4c: K.rgb *= (1 - t) + t a where the layer's tint t != 0 (t = 0 leaves K as it is).
inline void tintColor(const LayerUniforms& L, const Surface& s, Rgba& K) {
    if (L.tint != 0.0f) {
        K.r *= tintWeight(L.tint, s.albedo.x);
        K.g *= tintWeight(L.tint, s.albedo.y);
        K.b *= tintWeight(L.tint, s.albedo.z);
    }
}

// SPEC §4c: the composite's start, the base colour or ("base": "material") the albedo.
inline void compositeStart(const FrameUniforms& F, const Surface& s, float (&C)[3]) {
    if (F.baseFromAlbedo != 0) {
        C[0] = s.albedo.x, C[1] = s.albedo.y, C[2] = s.albedo.z;
    } else {
        C[0] = F.base[0], C[1] = F.base[1], C[2] = F.base[2];
    }
}

// One layer's sample at a shaded point.
struct LayerSample {
    float u = kPi;        // radians
    float intensity = 0;  // I(u)
    float rampPos = 0;    // p
    Rgba color;           // K = K_rgb(p) * light colour, a = I K_a opacity
};

inline LayerSample shadeLayer(const FrameUniforms& F, const LayerUniforms& layer, const Surface& s) {
    PixelLayer px;
    const LayerUniforms& L = layerAtPixel(F, layer, s, px);
    const Vec3f l{L.light[0], L.light[1], L.light[2]};
    LayerSample out;
    out.u = shadowedAngle(L, angleFromCentre(L, s, l), shadowAmount(L, s));
    out.intensity = intensity(L, out.u);
    out.rampPos = rampPosition(L, out.u);
    const Rgba k = rampColor(px.stops, L, out.rampPos);
    out.color = {k.r * L.lightColor[0], k.g * L.lightColor[1], k.b * L.lightColor[2], out.intensity * k.a * L.opacity};
    tintColor(L, s, out.color);
    return out;
}

// The composite C of SPEC §4 at a shaded point, in the blend space. `samples`, when not
// null, receives one LayerSample per entry of F.layers.
inline Rgba compositeLayers(const FrameUniforms& F, const Surface& s, LayerSample* samples = nullptr) {
    float C[3];
    compositeStart(F, s, C);
    for (std::size_t i = 0; i < F.layers.size(); ++i) {
        const LayerUniforms& L = F.layers[i];
        const LayerSample ls = shadeLayer(F, L, s);
        if (samples != nullptr) {
            samples[i] = ls;
        }
        const auto mode = static_cast<BlendMode>(L.blend);
        C[0] = blendChannel(mode, C[0], ls.color.r, ls.color.a);
        C[1] = blendChannel(mode, C[1], ls.color.g, ls.color.a);
        C[2] = blendChannel(mode, C[2], ls.color.b, ls.color.a);
    }
    return {C[0], C[1], C[2], 1.0f};
}

// The output of SPEC §4 for coverage A in the blend space: over an opaque background,
// background (1-A) + C A with alpha 1; over a transparent one, straight colour C, alpha A.
inline Rgba overBackground(const FrameUniforms& F, Rgba C, float A) {
    if (F.transparent != 0) {
        return A > 0.0f ? Rgba{C.r, C.g, C.b, A} : Rgba{0, 0, 0, 0};
    }
    return {F.background[0] * (1.0f - A) + C.r * A, F.background[1] * (1.0f - A) + C.g * A,
            F.background[2] * (1.0f - A) + C.b * A, 1.0f};
}

// SPEC §4: a pixel is shaded only where A > 0 and |N| > 1e-6.
inline bool isShaded(Vec3f N, float A) { return A > 0.0f && length(N) > 1e-6f; }

// SPEC §1: v toward the eye from view-space position P (perspective) or (0,0,1).
inline Vec3f viewDirection(bool perspective, Vec3f P) { return perspective ? normalize(-P) : Vec3f{0, 0, 1}; }

// SPEC §6 depth driver value of a pixel at view depth -P.z.
inline float depthDriver(const FrameUniforms& F, float pz) {
    return std::clamp((-pz - F.depthNear) * F.depthScale, 0.0f, 1.0f);
}

}  // namespace primshade::shading
