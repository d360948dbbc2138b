// SPEC §6 per-pixel curves in the SIMD engine (one definition per Highway target, included
// by kernel_steps-inl.h): which branches of the model a layer's curves may open, a curve's
// segment weights, the weights one chunk's layers share, and the per-pixel intensity
// exponent γ of a driven layer.

#include <cstddef>
#include <cstdint>
#include <numbers>

#include "primshade/core/frame.hpp"

// Per-target include guard (Highway's -inl.h convention).
#if defined(PRIMSHADE_CPU_KERNEL_CURVES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PRIMSHADE_CPU_KERNEL_CURVES_INL_H_
#undef PRIMSHADE_CPU_KERNEL_CURVES_INL_H_
#else
#define PRIMSHADE_CPU_KERNEL_CURVES_INL_H_
#endif

#include <hwy/highway.h>

#include "src/cpu/kernel_math-inl.h"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Whether some or every pixel of a layer takes a branch: its static value, unless a curve
// drives the field it depends on.
struct Branch {
    bool some = false;
    bool all = false;
};
inline Branch branchOf(bool staticValue, bool driven) { return {staticValue || driven, staticValue && !driven}; }

inline bool drives(const FrameUniforms& frame, const LayerUniforms& L, CurveTarget target) {
    for (int i = 0; i < L.curveCount; ++i) {
        if (static_cast<CurveTarget>(
                frame.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)].target) == target) {
            return true;
        }
    }
    return false;
}

// The "may" bits of a layer's branches (exact for a static layer).
struct DrivenFlags {
    Branch specular;             // α > 0 (centreDirection's mirror-centred path)
    Branch anisotropic;          // λ != 0
    Branch elongated;            // λ >= 0 (which form of S)
    Branch hardStep;             // γ = 0
    bool enhanced = false;       // μ != 0 somewhere (the tanh)
    bool tinted = false;         // t != 0 somewhere (SPEC §4c tint)
    bool profile = false;        // c or f driven: γ, sin(c/2) and 1/c per pixel
    bool falloffDriven = false;  // f driven: sin(f_eff/2) per pixel too
    bool rampDriven = false;     // a keyed ramp
};

inline DrivenFlags drivenFlags(const FrameUniforms& frame, const LayerUniforms& L) {
    DrivenFlags f;
    const bool anisotropyDriven = drives(frame, L, CurveTarget::Anisotropy);
    f.falloffDriven = drives(frame, L, CurveTarget::Falloff);
    f.profile = drives(frame, L, CurveTarget::Cutoff) || f.falloffDriven;
    f.specular = branchOf(L.specularity > 0.0f, drives(frame, L, CurveTarget::Specularity));
    f.anisotropic = branchOf(L.anisotropy != 0.0f, anisotropyDriven);
    f.elongated = branchOf(L.anisotropy >= 0.0f, anisotropyDriven);
    f.hardStep = branchOf(L.gamma == 0.0f, f.profile);
    f.enhanced = L.enhancement != 0.0f || drives(frame, L, CurveTarget::Enhancement);
    f.tinted = L.tint != 0.0f || drives(frame, L, CurveTarget::Tint);
    f.rampDriven = drives(frame, L, CurveTarget::Ramp);
    return f;
}

// Whether some pixel of the layer may take the anisotropic path (needs t and b).
inline bool mayBeAnisotropic(const DrivenFlags& f) { return f.specular.some && f.anisotropic.some; }

// The drivers' values of the vector at offset o (null: 0).
HWY_INLINE V driverLanes(D d, const float* values, std::size_t o) {
    return values != nullptr ? hn::LoadU(d, values + o) : hn::Zero(d);
}

// The weight t_j toward key j + 1 of segment j, per lane: the curve is
// y_0 + sum_j (y_{j+1} - y_j) t_j(x) (curveSegment of shading.hpp in closed form).
HWY_INLINE V segmentWeightV(D d, const CurveKeyUniform* k, int j, Interpolation interp, V x) {
    const V one = hn::Set(d, 1.0f);
    const V x1 = hn::Set(d, k[j + 1].x);
    if (interp == Interpolation::Constant) {
        return hn::IfThenElseZero(hn::Ge(x, x1), one);
    }
    const float inv = 1.0f / (k[j + 1].x - k[j].x);
    V t = clampV(hn::Mul(hn::Sub(x, hn::Set(d, k[j].x)), hn::Set(d, inv)), hn::Zero(d), one);
    // At and beyond the next key exactly 1 (the reference returns y_{j+1} there).
    t = hn::IfThenElse(hn::Ge(x, x1), one, t);
    if (interp == Interpolation::Smooth) {
        t = smoothstepV(d, t);
    }
    return t;
}

// The segment weights of one chunk of kPixels pixels, shared by every curve (of any layer)
// with the same driver, interpolation and keys x_j and x_{j+1}: a style often keys many
// layers over one driver at the same points (0 and 1 of facing or depth), so each weight is
// computed once per chunk, by the first layer that needs it, and read by the others.
template <std::size_t kPixels>
struct CurveWeights {
    static constexpr int kPlanes = 16;  // distinct segments per chunk
    struct Key {
        std::int32_t driver, interpolation;
        float x0, x1;
        bool operator==(const Key&) const = default;
    };
    Key keys[kPlanes];
    int planes = 0;
    HWY_ALIGN float w[kPlanes][kPixels];

    void clear() { planes = 0; }

    // t_j of curve c over the chunk's first `count` pixels (whole vectors) of its driver's
    // values x (null: 0), or null where the chunk's planes are all taken.
    const float* weights(D d, const CurveUniform& c, const CurveKeyUniform* k, int j, const float* x,
                         std::size_t count) {
        const Key key{c.driver, c.interpolation, k[j].x, k[j + 1].x};
        for (int i = 0; i < planes; ++i) {
            if (keys[i] == key) {
                return w[i];
            }
        }
        if (planes == kPlanes) {
            return nullptr;
        }
        keys[planes] = key;
        float* plane = w[planes++];
        const auto interp = static_cast<Interpolation>(c.interpolation);
        for (std::size_t o = 0; o < count; o += hn::Lanes(d)) {
            hn::Store(segmentWeightV(d, k, j, interp, driverLanes(d, x, o)), d, plane + o);
        }
        return plane;
    }
};

// f_eff = max(f, 0.01°) of SPEC §2.
HWY_INLINE V effectiveFalloffV(D d, V falloff) {
    return hn::Max(falloff, hn::Set(d, 0.01f * std::numbers::pi_v<float> / 180.0f));
}

// γ = ln(1/2) / log1p(-s(f_eff)^2), 0 where f_eff >= c: intensityExponent of frame.cpp per
// lane, in float (tests/cpu/kernel_test.cpp bounds it against the double one), from f_eff,
// sin(f_eff/2), sin(c/2) and 1 / sin(c/2), without a division.
HWY_INLINE V intensityExponentV(D d, V fEff, V sinHalfFalloff, V cutoff, V sinHalfCutoff, V invSinHalfCutoff) {
    const V sf = quotientV(sinHalfFalloff, sinHalfCutoff, invSinHalfCutoff);
    const M soft = hn::Lt(fEff, cutoff);  // else γ = 0; keeps -sf² in the domain of log1pNegV
    const V x = hn::IfThenElse(soft, hn::Neg(hn::Mul(sf, sf)), hn::Set(d, -0.5f));
    return hn::IfThenElseZero(soft, hn::Mul(hn::Set(d, -0.69314718055994531f), reciprocalV(d, log1pNegV(d, x))));
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
