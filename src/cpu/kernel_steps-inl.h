// The model of the SIMD engine, written once: SPEC §2 and §4b steps over Highway vectors of
// pixels, each a template over a parameter policy (the table in
// include/primshade/core/shading.hpp names each step's reference and GLSL function).
//
//   Uniform  a static layer (LayerUniforms::curveCount == 0): every field is one float,
//            broadcast with vec(); the reference's scalar branches (α > 0, λ != 0, μ != 0,
//            γ = 0) are plain bools, so each folds into one path as in the reference.
//   Lanes    a layer with per-pixel curves (SPEC §6): every field is a vector, evaluated per
//            pixel from its depth or facing; each branch is a lane mask, and its DrivenFlags
//            bits ("some lane may take it", "every lane takes it") skip the code no lane
//            needs.
//
// The steps see a branch only through some(), every(), within(), select() and choose(), so
// one template is both instantiations, and on a static layer both give the same bits
// (tests/cpu/kernel_test.cpp). Included once per Highway target by kernel_geometry.cpp
// (prepareChunk) and kernel_bands.cpp (the passes), through their foreach_target.h.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <numbers>
#include <type_traits>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/limits.hpp"
#include "src/cpu/kernel.hpp"

// Per-target include guard (Highway's -inl.h convention).
#if defined(PRIMSHADE_CPU_KERNEL_STEPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef PRIMSHADE_CPU_KERNEL_STEPS_INL_H_
#undef PRIMSHADE_CPU_KERNEL_STEPS_INL_H_
#else
#define PRIMSHADE_CPU_KERNEL_STEPS_INL_H_
#endif

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "src/cpu/kernel_curves-inl.h"
#include "src/cpu/kernel_math-inl.h"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

inline constexpr std::size_t kChunk = 256;  // pixels per block; a multiple of every lane count

// ---------------------------------------------------------------------------------------
// Branches. A policy field is a float (Uniform) or a V (Lanes); a branch of the reference is
// a bool (Uniform) or a LaneBranch (Lanes).

HWY_INLINE V vec(D d, float x) { return hn::Set(d, x); }
HWY_INLINE V vec(D /*d*/, V x) { return x; }

// Which lanes of a driven layer take a branch, and what the layer's curves allow.
struct LaneBranch {
    bool some;  // some lane may take it
    bool all;   // every lane takes it
    M lanes;
};

HWY_INLINE bool some(bool taken) { return taken; }
HWY_INLINE bool some(const LaneBranch& b) { return b.some; }
HWY_INLINE bool every(bool taken) { return taken; }
HWY_INLINE bool every(const LaneBranch& b) { return b.all; }
// `m` restricted to the lanes taking the branch (code of a Uniform branch runs only where
// it is taken, so there m itself).
HWY_INLINE M within(bool /*taken*/, M m) { return m; }
HWY_INLINE M within(const LaneBranch& b, M m) { return b.all ? m : hn::And(b.lanes, m); }
HWY_INLINE V select(bool taken, V yes, V no) { return taken ? yes : no; }
HWY_INLINE V select(const LaneBranch& b, V yes, V no) { return hn::IfThenElse(b.lanes, yes, no); }
// yes() where the branch is taken, no() elsewhere, evaluating only what some lane needs.
template <class B, class Yes, class No>
HWY_INLINE V choose(const B& b, const Yes& yes, const No& no) {
    if (every(b)) {
        return yes();
    }
    if (!some(b)) {
        return no();
    }
    return select(b, yes(), no());
}

// ---------------------------------------------------------------------------------------
// Per-layer constants: the static ramp as segments, and the layer's flags.

struct RampSegment {
    float pos;     // start of the segment
    float end;     // end of the segment (the next stop's pos)
    float invLen;  // 1 / (pos_{i+1} - pos_i), 0 for an empty segment
    float c0[4];   // colour and alpha at the start
    float dc[4];   // change over the segment
    float c1[4];   // colour and alpha at the end
};

struct LayerPlan {
    std::vector<RampSegment> segments;  // stopCount - 1 of them
    float first[4];                     // the first stop's colour and alpha
    DrivenFlags may;
    // Where cos θ <= cosOutside, u >= c for every κ, so I = 0 (-2: nowhere known):
    // θ >= c + τ + |μ| >= c + τκ with the highest c, τ and |μ| the layer's curves reach, and
    // 1e-5 of cos θ to spare against the rounding of cos θ, acos and the tanh.
    float cosOutside = -2.0f;
};

inline LayerPlan planLayer(const FrameUniforms& frame, const LayerUniforms& L) {
    LayerPlan plan;
    const RampStopUniform* stops = frame.stops.data() + L.stopOffset;
    std::memcpy(plan.first, stops[0].color, sizeof plan.first);
    for (int i = 0; i + 1 < L.stopCount; ++i) {
        const RampStopUniform& a = stops[i];
        const RampStopUniform& b = stops[i + 1];
        RampSegment s{};
        s.pos = a.pos;
        s.end = b.pos;
        const float len = b.pos - a.pos;
        s.invLen = len > 0.0f ? 1.0f / len : 0.0f;
        for (int c = 0; c < 4; ++c) {
            s.c0[c] = a.color[c];
            s.dc[c] = b.color[c] - a.color[c];
            s.c1[c] = b.color[c];
        }
        plan.segments.push_back(s);
    }
    plan.may = drivenFlags(frame, L);
    // A driven value lies between its curve's lowest and highest keys (every interpolation
    // is a weighted mean of neighbouring keys, constant beyond the ends).
    const auto highest = [&](CurveTarget target, float value, bool magnitude) {
        double most = magnitude ? std::abs(value) : value;
        for (int i = 0; i < L.curveCount; ++i) {
            const CurveUniform& c = frame.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)];
            if (static_cast<CurveTarget>(c.target) != target) {
                continue;
            }
            most = magnitude ? 0.0 : -1e30;
            for (int k = 0; k < c.keyCount; ++k) {
                const float y = frame.keys[static_cast<std::size_t>(c.keyOffset) + static_cast<std::size_t>(k)].y;
                most = std::max(most, magnitude ? std::abs(static_cast<double>(y)) : static_cast<double>(y));
            }
        }
        return most;
    };
    const double reach =
        std::max(0.0, highest(CurveTarget::Cutoff, L.cutoff, false) + highest(CurveTarget::Extent, L.extent, false) +
                          highest(CurveTarget::Enhancement, L.enhancement, true));
    if (reach < std::numbers::pi) {
        plan.cosOutside = static_cast<float>(std::cos(reach) - 1e-5);
    }
    return plan;
}

// A static ramp (the layer's plan): every stop broadcast.
struct StaticRamp {
    const LayerPlan& plan;
    int segments() const { return static_cast<int>(plan.segments.size()); }
    V first(D d, int c) const { return hn::Set(d, plan.first[c]); }
    V pos(D d, int i) const { return hn::Set(d, seg(i).pos); }
    V end(D d, int i) const { return hn::Set(d, seg(i).end); }
    V invLen(D d, int i) const { return hn::Set(d, seg(i).invLen); }
    V c0(D d, int i, int c) const { return hn::Set(d, seg(i).c0[c]); }
    V dc(D d, int i, int c) const { return hn::Set(d, seg(i).dc[c]); }
    V c1(D d, int i, int c) const { return hn::Set(d, seg(i).c1[c]); }
    // The stop at or below p is taken whole: constant interpolation or an empty segment.
    bool held(D /*d*/, int i, Interpolation interp) const {
        return interp == Interpolation::Constant || seg(i).invLen == 0.0f;
    }
    const RampSegment& seg(int i) const { return plan.segments[static_cast<std::size_t>(i)]; }
};

// ---------------------------------------------------------------------------------------
// The shared geometry of one chunk (prepareChunk, kernel_geometry.cpp).

struct Chunk {
    HWY_ALIGN float n[3][kChunk];
    HWY_ALIGN float v[3][kChunk];
    HWY_ALIGN float t[3][kChunk];
    HWY_ALIGN float b[3][kChunk];
    HWY_ALIGN float kappa[kChunk];
    HWY_ALIGN float cov[kChunk];  // coverage, 0 where the pixel is not shaded
    HWY_ALIGN float C[3][kChunk];
    HWY_ALIGN float depth[kChunk];      // SPEC §6 depth driver (FrameUniforms::needsDepth)
    HWY_ALIGN float facing[kChunk];     // n.v (FrameUniforms::needsFacing)
    HWY_ALIGN float albedo[3][kChunk];  // SPEC §4c a in the blend space (FrameUniforms::needsAlbedo)
};

// Unit n, v, t, b, κ, coverage (and the drivers' depth and facing, and the albedo) of
// pixels [start, start + count); lanes beyond count are unshaded.
void prepareChunk(const KernelPlanes& in, const FrameUniforms& frame, bool needTangents, std::size_t start,
                  std::size_t count, Chunk& ch);
// SPEC §4c: the albedo of pixels [start, start + count) in the blend space (1 where the
// G-buffer has none), into ch.albedo; prepareChunk calls it where FrameUniforms::needsAlbedo.
void prepareAlbedo(const KernelPlanes& in, const FrameUniforms& frame, std::size_t start, std::size_t count, Chunk& ch);

// ---------------------------------------------------------------------------------------
// The parameter policies.

// γ within 1e-6 of 1, 2, 3 or 4 (q^γ then differs from q^n by under 4e-7): that n, else 0.
inline int integerGammaOf(float gamma) {
    for (int n = 1; n <= 4; ++n) {
        if (std::abs(gamma - static_cast<float>(n)) <= 1e-6f) {
            return n;
        }
    }
    return 0;
}

// A static layer (passed by value, so that its fields live in registers).
struct Uniform {
    static constexpr bool kDriven = false;
    float specularity, extent, cutoff, gamma, anisotropy, enhancement, transition, opacity, tint;
    float invSinHalfCutoff;  // 1 / sin(c/2)
    float halfInvSin2;       // 1 / (2 sin²(c/2)): s² = (1 - cos θ) halfInvSin2 where τκ = 0
    float rampScale;

    explicit Uniform(const LayerUniforms& L)
        : specularity(L.specularity),
          extent(L.extent),
          cutoff(L.cutoff),
          gamma(L.gamma),
          anisotropy(L.anisotropy),
          enhancement(L.enhancement),
          transition(L.transition),
          opacity(L.opacity),
          tint(L.tint),
          invSinHalfCutoff(1.0f / L.sinHalfCutoff),
          halfInvSin2(0.5f * invSinHalfCutoff * invSinHalfCutoff),
          rampScale(L.rampScale) {}

    bool specular() const { return specularity > 0.0f; }
    bool anisotropic() const { return anisotropy != 0.0f; }
    bool elongated() const { return anisotropy >= 0.0f; }
    bool enhanced() const { return enhancement != 0.0f; }
    bool hardStep() const { return gamma == 0.0f; }
    bool centred() const { return extent == 0.0f && enhancement == 0.0f; }  // τκ = 0
    int integerGamma() const { return integerGammaOf(gamma); }
    // SPEC §4c: an untinted static layer (t = 0) compiles without the tint; TintedUniform
    // is the same policy with it.
    static constexpr bool tinted() { return false; }
    template <class F>
    HWY_INLINE void withRamp(const LayerPlan& plan, const F& f) const {
        f(StaticRamp{plan});
    }
};

struct TintedUniform : Uniform {
    using Uniform::Uniform;
    static constexpr bool tinted() { return true; }
};

// A layer with per-pixel curves (layerAtPixel of shading.hpp, per lane): bind() computes
// its curves over a chunk, evaluate() loads them for one vector of pixels, and
// evaluateProfile() adds what follows from c and f where some pixel of it needs them.
struct Lanes {
    static constexpr bool kDriven = true;
    const FrameUniforms* frame = nullptr;
    const LayerUniforms* layer = nullptr;
    DrivenFlags may;
    V specularity, extent, cutoff, falloff, gamma, anisotropy, enhancement, transition, opacity, tint;
    V fEff, sinHalfFalloff;  // f_eff and sin(f_eff/2) (where c or f is driven)
    V invSinHalfCutoff;
    V halfInvSin2;  // where centredLanes
    V rampScale;
    bool centredLanes = false;
    V pos[limits::kMaxRampStops];  // a driven ramp's stops at each lane
    V col[limits::kMaxRampStops][4];
    // The chunk's segment weights, shared by its layers (newChunk() clears them), and the
    // bound layer's driven fields over the chunk (bind() computes them, evaluate() loads
    // them): a plane per curve target, and which field each fills.
    CurveWeights<kChunk> weights;
    static constexpr int kTargets = static_cast<int>(CurveTarget::Ramp);
    HWY_ALIGN float values[kTargets][kChunk];
    V* drivenField[kTargets];
    int drivenCount = 0;

    void newChunk() { weights.clear(); }

    // The field a curve target drives.
    V& fieldOf(CurveTarget target) {
        switch (target) {
            case CurveTarget::Specularity: return specularity;
            case CurveTarget::Extent: return extent;
            case CurveTarget::Cutoff: return cutoff;
            case CurveTarget::Falloff: return falloff;
            case CurveTarget::Anisotropy: return anisotropy;
            case CurveTarget::Enhancement: return enhancement;
            case CurveTarget::Transition: return transition;
            case CurveTarget::Opacity: return opacity;
            case CurveTarget::Tint:
            case CurveTarget::Ramp: break;
        }
        return tint;
    }

    // The layer's own values for the fields no curve drives (evaluate() overwrites the
    // driven ones per vector, evaluateProfile() γ, 1 / sin(c/2) and 1/c), and its curves'
    // values (curveValue of shading.hpp) over the chunk's first `count` pixels (whole
    // vectors) from the drivers' values there (null: 0), in one pass per curve and segment.
    void bind(const FrameUniforms& F, const LayerUniforms& L, const LayerPlan& p, const float* depth,
              const float* facing, std::size_t count) {
        frame = &F;
        layer = &L;
        may = p.may;
        const D d;
        const std::size_t N = hn::Lanes(d);
        specularity = hn::Set(d, L.specularity);
        extent = hn::Set(d, L.extent);
        cutoff = hn::Set(d, L.cutoff);
        falloff = hn::Set(d, L.falloff);
        gamma = hn::Set(d, L.gamma);
        anisotropy = hn::Set(d, L.anisotropy);
        enhancement = hn::Set(d, L.enhancement);
        transition = hn::Set(d, L.transition);
        opacity = hn::Set(d, L.opacity);
        tint = hn::Set(d, L.tint);
        invSinHalfCutoff = hn::Set(d, 1.0f / L.sinHalfCutoff);
        rampScale = hn::Set(d, L.rampScale);
        fEff = effectiveFalloffV(d, falloff);
        sinHalfFalloff = sinHalf(d, fEff);
        drivenCount = 0;
        for (int i = 0; i < L.curveCount; ++i) {
            const CurveUniform& c = F.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)];
            const auto target = static_cast<CurveTarget>(c.target);
            if (target == CurveTarget::Ramp) {  // evaluateRamp(), per vector
                continue;
            }
            const CurveKeyUniform* k = F.keys.data() + c.keyOffset;
            const float* x = static_cast<PixelDriver>(c.driver) == PixelDriver::Depth ? depth : facing;
            const auto interp = static_cast<Interpolation>(c.interpolation);
            int slot = 0;  // one plane per target (a later curve of the same target replaces it)
            while (slot < drivenCount && drivenField[slot] != &fieldOf(target)) {
                ++slot;
            }
            if (slot == drivenCount) {
                drivenField[drivenCount++] = &fieldOf(target);
            }
            float* y = values[slot];
            for (std::size_t o = 0; o < count; o += N) {
                hn::Store(hn::Set(d, k[0].y), d, y + o);
            }
            for (int j = 0; j + 1 < c.keyCount; ++j) {
                const float dy = k[j + 1].y - k[j].y;
                if (dy == 0.0f) {
                    continue;
                }
                const float* w = weights.weights(d, c, k, j, x, count);
                for (std::size_t o = 0; o < count; o += N) {
                    const V t =
                        w != nullptr ? hn::Load(d, w + o) : segmentWeightV(d, k, j, interp, driverLanes(d, x, o));
                    hn::Store(hn::MulAdd(hn::Set(d, dy), t, hn::Load(d, y + o)), d, y + o);
                }
            }
        }
    }

    // The driven fields of the vector at offset o of the chunk, whose drivers' values are
    // depth and facing.
    HWY_INLINE void evaluate(D d, std::size_t o, V depth, V facing) {
        const LayerUniforms& L = *layer;
        for (int i = 0; i < drivenCount; ++i) {
            *drivenField[i] = hn::Load(d, values[i] + o);
        }
        if (may.rampDriven) {
            for (int i = 0; i < L.curveCount; ++i) {
                const CurveUniform& c =
                    frame->curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)];
                if (static_cast<CurveTarget>(c.target) == CurveTarget::Ramp) {
                    const V x = static_cast<PixelDriver>(c.driver) == PixelDriver::Depth ? depth : facing;
                    evaluateRamp(d, c, frame->keys.data() + c.keyOffset, frame->stops.data() + L.stopOffset, x);
                }
            }
        }
        const V zero = hn::Zero(d);
        centredLanes = hn::AllTrue(d, hn::And(hn::Eq(extent, zero), hn::Eq(enhancement, zero)));
    }

    // The rest of the profile where c or f is driven: γ, 1 / sin(c/2) and the cut-off ramp's
    // 1/c per lane (after evaluate(); Pass::Exact calls it only for a vector with a pixel
    // inside the cut-off, the costly part of a driven layer).
    HWY_INLINE void evaluateProfile(D d) {
        if (may.profile) {
            if (may.falloffDriven) {  // else bind()'s
                fEff = effectiveFalloffV(d, falloff);
                sinHalfFalloff = sinHalf(d, fEff);
            }
            const V sinHalfC = sinHalf(d, cutoff);
            invSinHalfCutoff = reciprocalV(d, sinHalfC);
            gamma = intensityExponentV(d, fEff, sinHalfFalloff, cutoff, sinHalfC, invSinHalfCutoff);
        }
        evaluateRampScale(d);
        if (centredLanes) {
            halfInvSin2 = hn::Mul(hn::Mul(hn::Set(d, 0.5f), invSinHalfCutoff), invSinHalfCutoff);
        }
    }

    // Of the profile, the cut-off ramp's 1/c only (all that Pass::Angles needs for p).
    HWY_INLINE void evaluateRampScale(D d) {
        if (may.profile && static_cast<RampDomain>(layer->rampDomain) == RampDomain::Cutoff) {
            rampScale = reciprocalV(d, cutoff);
        }
    }

    // The keyed ramp at each lane: key ramps interpolated stop by stop.
    HWY_INLINE void evaluateRamp(D d, const CurveUniform& c, const CurveKeyUniform* k, const RampStopUniform* stops,
                                 V x) {
        const auto interp = static_cast<Interpolation>(c.interpolation);
        const int n = layer->stopCount;
        for (int j = 0; j < n; ++j) {
            pos[j] = hn::Set(d, stops[j].pos);
            for (int ch = 0; ch < 4; ++ch) {
                col[j][ch] = hn::Set(d, stops[j].color[ch]);
            }
        }
        for (int key = 0; key + 1 < c.keyCount; ++key) {
            const V t = segmentWeightV(d, k, key, interp, x);
            const RampStopUniform* a = stops + key * n;
            const RampStopUniform* b = a + n;
            for (int j = 0; j < n; ++j) {
                pos[j] = hn::MulAdd(hn::Set(d, b[j].pos - a[j].pos), t, pos[j]);
                for (int ch = 0; ch < 4; ++ch) {
                    col[j][ch] = hn::MulAdd(hn::Set(d, b[j].color[ch] - a[j].color[ch]), t, col[j][ch]);
                }
            }
        }
    }

    LaneBranch specular() const { return {may.specular.some, may.specular.all, hn::Gt(specularity, hn::Zero(D()))}; }
    LaneBranch anisotropic() const {
        return {may.anisotropic.some, may.anisotropic.all, hn::Ne(anisotropy, hn::Zero(D()))};
    }
    LaneBranch elongated() const { return {may.elongated.some, may.elongated.all, hn::Ge(anisotropy, hn::Zero(D()))}; }
    bool enhanced() const { return may.enhanced; }  // μ = 0 lanes add 0 · tanh: no mask needed
    bool tinted() const { return may.tinted; }      // t = 0 lanes multiply by exactly 1
    LaneBranch hardStep() const { return {may.hardStep.some, may.hardStep.all, hn::Eq(gamma, hn::Zero(D()))}; }
    // As Uniform's where c and f are not driven (γ is the layer's own), else 0.
    int integerGamma() const { return may.profile ? 0 : integerGammaOf(layer->gamma); }
    bool centred() const { return centredLanes; }  // τκ = 0 on every lane of the vector

    template <class F>
    HWY_INLINE void withRamp(const LayerPlan& plan, const F& f) const;
};

// A driven ramp: each lane's stops.
struct LaneRamp {
    const Lanes& L;
    int segments() const { return L.layer->stopCount - 1; }
    V first(D /*d*/, int c) const { return L.col[0][c]; }
    V pos(D /*d*/, int i) const { return L.pos[i]; }
    V end(D /*d*/, int i) const { return L.pos[i + 1]; }
    V invLen(D d, int i) const {
        const V len = hn::Sub(L.pos[i + 1], L.pos[i]);
        return hn::Div(hn::Set(d, 1.0f), hn::IfThenElse(hn::Le(len, hn::Zero(d)), hn::Set(d, 1.0f), len));
    }
    V c0(D /*d*/, int i, int c) const { return L.col[i][c]; }
    V dc(D /*d*/, int i, int c) const { return hn::Sub(L.col[i + 1][c], L.col[i][c]); }
    V c1(D /*d*/, int i, int c) const { return L.col[i + 1][c]; }
    LaneBranch held(D d, int i, Interpolation interp) const {
        const bool constant = interp == Interpolation::Constant;
        return {true, constant, hn::Le(hn::Sub(L.pos[i + 1], L.pos[i]), hn::Zero(d))};
    }
};

template <class F>
HWY_INLINE void Lanes::withRamp(const LayerPlan& plan, const F& f) const {
    if (may.rampDriven) {
        f(LaneRamp{*this});
    } else {
        f(StaticRamp{plan});
    }
}

// ---------------------------------------------------------------------------------------
// The steps (the names of shading.hpp with a V suffix).

// v' = reflect(-l, h') = 2 (h'.l) h' - l with h' = normalize(S (h.t) t + (1/S) (h.b) b + (h.n) n),
// for the lanes where `ok`; (px, py, pz) holds v on entry and keeps it elsewhere. h' is the
// same for any positive multiple of h and of the sum, so it is formed without a division
// from g = l + v (h = g / |g|) and the weights (wt, wb, wn) = (S², 1, S) or (1, W², W) with
// W = 1/S: q = wt (g.t) t + wb (g.b) b + wn (g.n) n; then v' = 2 (q.l) q / |q|² - l.
HWY_INLINE void anisotropicViewV(D d, V wt, V wb, V wn, V gx, V gy, V gz, const Chunk& ch, std::size_t o, V nx, V ny,
                                 V nz, V lx, V ly, V lz, M ok, V& px, V& py, V& pz) {
    const V tx = hn::Load(d, ch.t[0] + o), ty = hn::Load(d, ch.t[1] + o), tz = hn::Load(d, ch.t[2] + o);
    const V bx = hn::Load(d, ch.b[0] + o), by = hn::Load(d, ch.b[1] + o), bz = hn::Load(d, ch.b[2] + o);
    const V gt = hn::Mul(wt, dot3(gx, gy, gz, tx, ty, tz));
    const V gb = hn::Mul(wb, dot3(gx, gy, gz, bx, by, bz));
    const V gn = hn::Mul(wn, dot3(gx, gy, gz, nx, ny, nz));
    const V qx = hn::MulAdd(gt, tx, hn::MulAdd(gb, bx, hn::Mul(gn, nx)));
    const V qy = hn::MulAdd(gt, ty, hn::MulAdd(gb, by, hn::Mul(gn, ny)));
    const V qz = hn::MulAdd(gt, tz, hn::MulAdd(gb, bz, hn::Mul(gn, nz)));
    const V qq = dot3(qx, qy, qz, qx, qy, qz);
    const V k =
        hn::Div(hn::Mul(hn::Set(d, 2.0f), dot3(qx, qy, qz, lx, ly, lz)), hn::IfThenElse(ok, qq, hn::Set(d, 1.0f)));
    px = hn::IfThenElse(ok, hn::MulSub(k, qx, lx), px);
    py = hn::IfThenElse(ok, hn::MulSub(k, qy, ly), py);
    pz = hn::IfThenElse(ok, hn::MulSub(k, qz, lz), pz);
}

// The centre direction d of SPEC §2 into (dx, dy, dz): n where α <= 0; else the mirror
// blend, with anisotropy through v' where λ != 0 and |l + v| >= 1e-6.
template <class P>
HWY_INLINE void centreDirectionV(D d, const P& L, const Chunk& ch, std::size_t o, V lx, V ly, V lz, V nx, V ny, V nz,
                                 V& dx, V& dy, V& dz) {
    dx = nx, dy = ny, dz = nz;  // d = normalize(n) exactly
    const auto specular = L.specular();
    if (!some(specular)) {
        return;
    }
    const V one = hn::Set(d, 1.0f);
    const V vx = hn::Load(d, ch.v[0] + o);
    const V vy = hn::Load(d, ch.v[1] + o);
    const V vz = hn::Load(d, ch.v[2] + o);
    V px = vx, py = vy, pz = vz;  // v'
    const auto anisotropic = L.anisotropic();
    if (some(anisotropic)) {  // λ = 0 leaves h, hence v' = v, unchanged
        const V gx = hn::Add(lx, vx), gy = hn::Add(ly, vy), gz = hn::Add(lz, vz);                    // g = l + v
        const M ok = within(anisotropic, hn::Ge(dot3(gx, gy, gz, gx, gy, gz), hn::Set(d, 1e-12f)));  // |g| >= 1e-6
        const V eta = hn::MulAdd(hn::Set(d, 0.5f), dot3(lx, ly, lz, vx, vy, vz), hn::Set(d, 0.5f));
        const V lambda = vec(d, L.anisotropy);
        // S = 1 + eta (1/(1-λ) - 1) where λ >= 0, else W = 1/S = 1 + eta (1/(1+λ) - 1)
        const V slope = choose(
            L.elongated(), [&] { return hn::Sub(hn::Div(one, hn::Sub(one, lambda)), one); },
            [&] { return hn::Sub(hn::Div(one, hn::Add(one, lambda)), one); });
        const V SorW = hn::MulAdd(eta, slope, one);
        const V sq = hn::Mul(SorW, SorW);
        const V wt = select(L.elongated(), sq, one);
        const V wb = select(L.elongated(), one, sq);
        anisotropicViewV(d, wt, wb, SorW, gx, gy, gz, ch, o, nx, ny, nz, lx, ly, lz, ok, px, py, pz);
    }
    // r = reflect(-v', n) = 2 (n.v') n - v'
    const V twoNv = hn::Mul(hn::Set(d, 2.0f), dot3(nx, ny, nz, px, py, pz));
    const V rx = hn::MulSub(twoNv, nx, px), ry = hn::MulSub(twoNv, ny, py), rz = hn::MulSub(twoNv, nz, pz);
    const V a = vec(d, L.specularity);
    const V oneMinusA = hn::Sub(one, a);
    const V ex = hn::MulAdd(oneMinusA, nx, hn::Mul(a, rx));
    const V ey = hn::MulAdd(oneMinusA, ny, hn::Mul(a, ry));
    const V ez = hn::MulAdd(oneMinusA, nz, hn::Mul(a, rz));
    const V ee = dot3(ex, ey, ez, ex, ey, ez);
    const M ok = within(specular, hn::Ge(ee, hn::Set(d, 1e-12f)));  // |e| >= 1e-6
    const V einv = rsqrtV(d, hn::IfThenElse(ok, ee, one));
    dx = hn::IfThenElse(ok, hn::Mul(ex, einv), nx);
    dy = hn::IfThenElse(ok, hn::Mul(ey, einv), ny);
    dz = hn::IfThenElse(ok, hn::Mul(ez, einv), nz);
}

// u of SPEC §2 at offset o of the chunk: the angle from the centre minus τκ = τ + μ tanh(κ χ).
template <class P>
HWY_INLINE V cosFromCentreV(D d, const P& L, const LayerUniforms& U, const Chunk& ch, std::size_t o) {
    const V lx = hn::Set(d, U.light[0]);
    const V ly = hn::Set(d, U.light[1]);
    const V lz = hn::Set(d, U.light[2]);
    const V nx = hn::Load(d, ch.n[0] + o);
    const V ny = hn::Load(d, ch.n[1] + o);
    const V nz = hn::Load(d, ch.n[2] + o);
    V dx, dy, dz;
    centreDirectionV(d, L, ch, o, lx, ly, lz, nx, ny, nz, dx, dy, dz);
    return clampV(dot3(dx, dy, dz, lx, ly, lz), hn::Set(d, -1.0f), hn::Set(d, 1.0f));
}

// u = clamp(acos(cos θ) - τκ, 0, π).
template <class P>
HWY_INLINE V angleFromCosV(D d, const P& L, const Chunk& ch, std::size_t o, V cosTheta) {
    V tauKappa = vec(d, L.extent);
    if (some(L.enhanced())) {  // μ = 0 skips the tanh
        const V kappa = hn::Load(d, ch.kappa + o);
        tauKappa = hn::MulAdd(vec(d, L.enhancement), tanhV(d, hn::Mul(kappa, vec(d, L.transition))), tauKappa);
    }
    return clampV(hn::Sub(acosV(d, cosTheta), tauKappa), hn::Zero(d), hn::Set(d, std::numbers::pi_v<float>));
}

template <class P>
HWY_INLINE V angleFromCentreV(D d, const P& L, const LayerUniforms& U, const Chunk& ch, std::size_t o) {
    return angleFromCosV(d, L, ch, o, cosFromCentreV(d, L, U, ch, o));
}

// I(u) of SPEC §2 from u and s² = (sin(u/2) / sin(c/2))²: exp(γ log1p(-s²)) where s < 1
// and u < c, else 0; 1 inside for γ = 0. s² is not clamped, as in the reference and the
// SPEC: s < 1 in float gives s² <= 1 - 2^-23, and lanes with s >= 1 (log1p of -1 or less)
// are masked out.
template <class P>
HWY_INLINE V intensityFromV(D d, const P& L, V u, V s2) {
    const V one = hn::Set(d, 1.0f);
    const M inside = hn::And(hn::Lt(s2, one), hn::Lt(u, vec(d, L.cutoff)));
    return choose(
        L.hardStep(), [&] { return hn::IfThenElseZero(inside, one); },
        [&] {
            const int n = L.integerGamma();
            if (n > 0) {  // q^γ as products: γ = 1 (a wrapped or Lambert profile), 2, 3, 4
                const V q = hn::Sub(one, s2);
                V I = q;
                for (int k = 1; k < n; ++k) {
                    I = hn::Mul(I, q);
                }
                return hn::IfThenElseZero(inside, I);
            }
            // exp underflows to 0 below about -87.3; keep exp's argument in its range.
            const V x = hn::Mul(vec(d, L.gamma), log1pNegV(d, hn::Neg(s2)));
            const V lowest = hn::Set(d, -87.0f);
            return hn::IfThenElseZero(hn::And(inside, hn::Gt(x, lowest)), expNegV(d, hn::Max(x, lowest)));
        });
}

template <class P>
HWY_INLINE V intensityV(D d, const P& L, V u) {
    const V s = hn::Mul(sinHalf(d, u), vec(d, L.invSinHalfCutoff));
    return intensityFromV(d, L, u, hn::Mul(s, s));
}

// I(u) where u = θ = acos(cos θ) (τκ = 0: no extent, no enhancement): s² from the
// half-angle identity sin²(θ/2) = (1 - cos θ) / 2, without the sine.
template <class P>
HWY_INLINE V intensityV(D d, const P& L, V u, V cosTheta) {
    if (L.centred()) {
        return intensityFromV(d, L, u, hn::Mul(hn::Sub(hn::Set(d, 1.0f), cosTheta), vec(d, L.halfInvSin2)));
    }
    return intensityV(d, L, u);
}

// SPEC §4b: a hard step spread over the footprint w_u of u.
template <class P>
HWY_INLINE V smoothedStepV(D d, const P& L, V u, V wu) {
    const V inv = hn::Div(hn::Set(d, 1.0f), hn::Max(wu, hn::Set(d, 1e-6f)));
    return clampV(hn::MulAdd(hn::Sub(vec(d, L.cutoff), u), inv, hn::Set(d, 0.5f)), hn::Zero(d), hn::Set(d, 1.0f));
}

// I(u), smoothed where γ = 0; `wu()` loads the footprint, read only where some lane needs it.
template <class P, class Wu>
HWY_INLINE V intensitySmoothedV(D d, const P& L, V u, const Wu& wu) {
    return choose(
        L.hardStep(), [&] { return smoothedStepV(d, L, u, wu()); }, [&] { return intensityV(d, L, u); });
}

// p of SPEC §2: the ramp position.
template <class P>
HWY_INLINE V rampPositionV(D d, const P& L, const LayerUniforms& U, V u) {
    return clampV(hn::MulAdd(hn::Set(d, U.rampSlope), hn::Mul(u, vec(d, L.rampScale)), hn::Set(d, U.rampOffset)),
                  hn::Zero(d), hn::Set(d, 1.0f));
}

// K(p) of SPEC §2 as a selection over the segments (rampColor's search in shading.hpp):
// each segment p has reached replaces K by its value at p.
template <class R>
HWY_INLINE void rampColorV(D d, Interpolation interp, const R& ramp, V p, V (&K)[4]) {
    for (int c = 0; c < 4; ++c) {
        K[c] = ramp.first(d, c);
    }
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    for (int i = 0; i < ramp.segments(); ++i) {
        const auto held = ramp.held(d, i, interp);
        // held: the stop at or below p, i.e. the segment's end stop once p reaches it
        const auto heldK = [&](int c) { return hn::IfThenElse(hn::Ge(p, ramp.end(d, i)), ramp.c1(d, i, c), K[c]); };
        if (every(held)) {
            for (int c = 0; c < 4; ++c) {
                K[c] = heldK(c);
            }
            continue;
        }
        const V pos = ramp.pos(d, i);
        const M inSegment = hn::Ge(p, pos);
        V t = clampV(hn::Mul(hn::Sub(p, pos), ramp.invLen(d, i)), zero, one);
        if (interp == Interpolation::Smooth) {
            t = smoothstepV(d, t);
        }
        for (int c = 0; c < 4; ++c) {
            const V lerp = hn::IfThenElse(inSegment, hn::MulAdd(ramp.dc(d, i, c), t, ramp.c0(d, i, c)), K[c]);
            K[c] = some(held) ? select(held, heldK(c), lerp) : lerp;
        }
    }
}

// K(p) of a constant ramp smoothed over w_p (rampColorSmoothed): the first stop plus each
// jump times its spread weight; lanes with w_p <= 1e-6 take the exact step.
template <class R>
HWY_INLINE void rampColorSmoothedV(D d, const R& ramp, V p, V wp, V (&K)[4]) {
    for (int c = 0; c < 4; ++c) {
        K[c] = ramp.first(d, c);
    }
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V half = hn::Set(d, 0.5f);
    const M spread = hn::Gt(wp, hn::Set(d, 1e-6f));
    const V invW = hn::Div(one, hn::IfThenElse(spread, wp, one));
    for (int i = 0; i < ramp.segments(); ++i) {
        const V pos = ramp.end(d, i);
        const V linear = clampV(hn::MulAdd(hn::Sub(p, pos), invW, half), zero, one);
        const V t = hn::IfThenElse(spread, linear, hn::IfThenElseZero(hn::Ge(p, pos), one));
        for (int c = 0; c < 4; ++c) {
            K[c] = hn::MulAdd(ramp.dc(d, i, c), t, K[c]);
        }
    }
}

// blendChannel of shading.hpp.
HWY_INLINE V blendChannelV(BlendMode mode, V C, V K, V a, V one) {
    switch (mode) {
        case BlendMode::Over: return hn::MulAdd(K, a, hn::Mul(C, hn::Sub(one, a)));
        case BlendMode::Add: return hn::MulAdd(K, a, C);
        case BlendMode::Multiply: return hn::Mul(C, hn::MulAdd(a, K, hn::Sub(one, a)));
        case BlendMode::Screen: return hn::MulAdd(a, hn::NegMulAdd(C, K, K), C);
        case BlendMode::Lighten: return hn::MulAdd(a, hn::Sub(hn::Max(C, K), C), C);
        case BlendMode::Darken: return hn::MulAdd(a, hn::Sub(hn::Min(C, K), C), C);
    }
    return C;
}

// K = K_rgb(p) * light colour (SPEC §4c: times (1 - t) + t a where the layer is tinted),
// a = I K_a opacity, blended into the chunk's C at o.
template <class P>
HWY_INLINE void blendLayerV(D d, const P& L, const LayerUniforms& U, const V (&K)[4], V I, Chunk& ch, std::size_t o) {
    const V one = hn::Set(d, 1.0f);
    const auto mode = static_cast<BlendMode>(U.blend);
    const V a = hn::Mul(hn::Mul(I, K[3]), vec(d, L.opacity));
    if (L.tinted()) {  // SPEC §4c; an untinted layer runs the loop below, as before tints
        const V t = vec(d, L.tint);
        const V oneMinusT = hn::Sub(one, t);
        for (int c = 0; c < 3; ++c) {
            const V w = hn::Add(oneMinusT, hn::Mul(t, hn::Load(d, ch.albedo[c] + o)));
            const V Kc = hn::Mul(hn::Mul(K[c], hn::Set(d, U.lightColor[c])), w);
            const V C = hn::Load(d, ch.C[c] + o);
            hn::Store(blendChannelV(mode, C, Kc, a, one), d, ch.C[c] + o);
        }
        return;
    }
    for (int c = 0; c < 3; ++c) {
        const V Kc = hn::Mul(K[c], hn::Set(d, U.lightColor[c]));
        const V C = hn::Load(d, ch.C[c] + o);
        hn::Store(blendChannelV(mode, C, Kc, a, one), d, ch.C[c] + o);
    }
}

// The composite's start (compositeStart of shading.hpp): the base colour, or the albedo.
HWY_INLINE void startCompositeV(const FrameUniforms& frame, Chunk& ch) {
    for (int c = 0; c < 3; ++c) {
        if (frame.baseFromAlbedo != 0) {
            std::memcpy(ch.C[c], ch.albedo[c], sizeof ch.C[c]);
        } else {
            std::fill_n(ch.C[c], kChunk, frame.base[c]);
        }
    }
}

// ---------------------------------------------------------------------------------------
// One layer over one chunk.

enum class Pass {
    Exact,      // shadeSpan: u, I, p, K, blended into C; AOVs (exact values)
    Angles,     // shadeBands pass 1: u (π where not shaded) and p to the band's scratch; AOVs
    Composite,  // shadeBands pass 3: from u, p and their footprints, smoothed I and K, blended
};

// Where one layer reads and writes for `count` pixels of a chunk (pointers at the chunk's
// first pixel; null where not used).
struct LayerIo {
    const float* depth = nullptr;   // the drivers' values (null: not needed, 0)
    const float* facing = nullptr;  // (readable for whole vectors past count)
    const float* shadow = nullptr;  // Exact, Angles: SPEC §3b s of the layer's shadow slot, or null
    float* aovU = nullptr;          // Exact, Angles: AOVs or null
    float* aovI = nullptr;
    float* u = nullptr;  // Angles: written; Composite: read
    float* p = nullptr;
    const float* wu = nullptr;  // Composite: footprints (wu only where γ may be 0, wp for constant ramps)
    const float* wp = nullptr;
};

// shadeLayer of shading.hpp (with SPEC §4b in the Composite pass) for both policies: P is
// Uniform (by value) or Lanes&. U holds the fields no curve drives (light, ramp mapping,
// blend), `plan` the static ramp.
template <Pass kPass, class P>
inline void shadeLayerV(P L, const LayerUniforms& U, const LayerPlan& plan, Chunk& ch, std::size_t count,
                        const LayerIo& io) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V pi = hn::Set(d, std::numbers::pi_v<float>);
    const auto interp = static_cast<Interpolation>(U.rampInterpolation);
    for (std::size_t o = 0; o < count; o += N) {
        const std::size_t rem = std::min(N, count - o);
        if constexpr (std::remove_reference_t<P>::kDriven) {
            L.evaluate(d, o, driverLanes(d, io.depth, o), driverLanes(d, io.facing, o));
            if (kPass == Pass::Angles) {  // I only for the AOVs
                if (io.aovU != nullptr) {
                    L.evaluateProfile(d);
                } else {
                    L.evaluateRampScale(d);
                }
            }
        }
        if constexpr (kPass == Pass::Composite) {
            const V u = loadPart(d, io.u + o, rem, std::numbers::pi_v<float>);
            // Away from hard steps I is the exact one, 0 wherever u >= c: as in Pass::Exact,
            // such a vector adds nothing.
            if (!some(L.hardStep()) && hn::AllFalse(d, hn::Lt(u, vec(d, L.cutoff)))) {
                continue;
            }
            if constexpr (std::remove_reference_t<P>::kDriven) {
                // Nor where also every lane's smoothed step (γ = 0 lanes) is 0: then I = 0 on
                // every lane whatever its γ, so a driven layer skips the profile too.
                if (hn::AllFalse(d, hn::Lt(u, L.cutoff))) {
                    const V wu = loadPart(d, io.wu + o, rem, 0.0f);
                    const V inv = hn::Div(hn::Set(d, 1.0f), hn::Max(wu, hn::Set(d, 1e-6f)));
                    if (hn::AllTrue(d, hn::Le(hn::MulAdd(hn::Sub(L.cutoff, u), inv, hn::Set(d, 0.5f)), zero))) {
                        continue;
                    }
                }
                L.evaluateProfile(d);
            }
            const V p = loadPart(d, io.p + o, rem, 0.0f);
            const V I = intensitySmoothedV(d, L, u, [&] { return loadPart(d, io.wu + o, rem, 0.0f); });
            V K[4];
            if (interp == Interpolation::Constant) {
                const V wp = loadPart(d, io.wp + o, rem, 0.0f);
                L.withRamp(plan, [&](const auto& ramp) { rampColorSmoothedV(d, ramp, p, wp, K); });
            } else {
                L.withRamp(plan, [&](const auto& ramp) { rampColorV(d, interp, ramp, p, K); });
            }
            blendLayerV(d, L, U, K, I, ch, o);
        } else if constexpr (kPass == Pass::Angles) {
            const M shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
            const V u = hn::IfThenElse(
                shaded,
                shadowedAngleV(d, U.shadowStrength, io.shadow, ch.cov, o, rem, angleFromCentreV(d, L, U, ch, o)), pi);
            storePart(d, u, io.u + o, rem);
            storePart(d, rampPositionV(d, L, U, u), io.p + o, rem);
            if (io.aovU != nullptr) {
                storePart(d, u, io.aovU + o, rem);
                storePart(d, hn::IfThenElseZero(shaded, intensityV(d, L, u)), io.aovI + o, rem);
            }
        } else {
            // I = 0 wherever u >= c (SPEC §2), and a = 0 leaves C as it is in every blend
            // mode: a vector with no lane inside the cut-off adds nothing but its AOVs. The
            // bound on cos θ skips it before the acos and the tanh, u itself after them
            // (a shadow only moves u toward π, SPEC §3b, so the skips hold for u' too).
            const V cosTheta = cosFromCentreV(d, L, U, ch, o);
            const bool skip = io.aovU == nullptr;
            if (skip && hn::AllTrue(d, hn::Le(cosTheta, hn::Set(d, plan.cosOutside)))) {
                continue;
            }
            M moved = hn::FirstN(d, 0);
            const V u = shadowedAngleV(d, U.shadowStrength, io.shadow, ch.cov, o, rem,
                                       angleFromCosV(d, L, ch, o, cosTheta), &moved);
            if (skip && hn::AllFalse(d, hn::Lt(u, vec(d, L.cutoff)))) {
                continue;
            }
            if constexpr (std::remove_reference_t<P>::kDriven) {
                L.evaluateProfile(d);
            }
            // Where a shadow moved u, I from u' (cos θ is u's); elsewhere the unshadowed bits.
            V I = intensityV(d, L, u, cosTheta);
            if (!hn::AllFalse(d, moved)) {
                I = hn::IfThenElse(moved, intensityV(d, L, u), I);
            }
            V K[4];
            const V p = rampPositionV(d, L, U, u);
            L.withRamp(plan, [&](const auto& ramp) { rampColorV(d, interp, ramp, p, K); });
            blendLayerV(d, L, U, K, I, ch, o);
            if (io.aovU != nullptr) {
                const M shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
                storePart(d, hn::IfThenElse(shaded, u, pi), io.aovU + o, rem);
                storePart(d, hn::IfThenElseZero(shaded, I), io.aovI + o, rem);
            }
        }
    }
}

// A tinted static layer, kept out of line so that the untinted passes inline as before.
template <Pass kPass>
HWY_NOINLINE void shadeTintedLayer(const LayerUniforms& layer, const LayerPlan& plan, Chunk& ch, std::size_t count,
                                   const LayerIo& io) {
    shadeLayerV<kPass, TintedUniform>(TintedUniform(layer), layer, plan, ch, count, io);
}

// One layer by its policy: Uniform (TintedUniform where t != 0) for a static layer, Lanes
// (bound here) for a driven one.
template <Pass kPass>
inline void shadeLayer(const FrameUniforms& frame, const LayerUniforms& layer, const LayerPlan& plan, Lanes& lanes,
                       Chunk& ch, std::size_t count, const LayerIo& io) {
    if (layer.curveCount > 0) {
        lanes.bind(frame, layer, plan, io.depth, io.facing, count);
        shadeLayerV<kPass, Lanes&>(lanes, layer, plan, ch, count, io);
    } else if (layer.tint != 0.0f) {
        shadeTintedLayer<kPass>(layer, plan, ch, count, io);
    } else {
        shadeLayerV<kPass, Uniform>(Uniform(layer), layer, plan, ch, count, io);
    }
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
