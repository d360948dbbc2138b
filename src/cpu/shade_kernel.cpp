// The SIMD engine of primshade::cpu: SPEC §2 and §4 over blocks of pixels, structure of
// arrays, Highway vectors with run-time target dispatch. It mirrors the scalar reference
// in include/primshade/core/shading.hpp step by step (same formulas, same order, same
// per-layer branches); tests compare the two.
//
// Per chunk of kChunk pixels: (1) prepare the geometry every layer shares (unit n, v,
// t, b, κ, coverage) into local arrays; (2) composite the layers bottom first, each a
// loop over vectors; (3) put the result over the background and store RGBA.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/cpu/shade_kernel.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <numbers>
#include <vector>

#include "primshade/core/limits.hpp"
#include "src/cpu/kernel.hpp"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

namespace {

constexpr std::size_t kChunk = 256;  // pixels per block; a multiple of every lane count

using D = hn::ScalableTag<float>;
using V = hn::Vec<D>;

// Loads `count` (<= Lanes) floats; lanes beyond count read `fill`.
HWY_INLINE V loadPart(D d, const float* p, std::size_t count, float fill) {
    if (count == hn::Lanes(d)) {
        return hn::LoadU(d, p);
    }
    HWY_ALIGN float tmp[hn::MaxLanes(D())];
    for (std::size_t i = 0; i < hn::Lanes(d); ++i) {
        tmp[i] = i < count ? p[i] : fill;
    }
    return hn::Load(d, tmp);
}

HWY_INLINE void storePart(D d, V v, float* p, std::size_t count) {
    if (count == hn::Lanes(d)) {
        hn::StoreU(v, d, p);
        return;
    }
    HWY_ALIGN float tmp[hn::MaxLanes(D())];
    hn::Store(v, d, tmp);
    std::memcpy(p, tmp, count * sizeof(float));
}

HWY_INLINE V dot3(V ax, V ay, V az, V bx, V by, V bz) {
    return hn::MulAdd(ax, bx, hn::MulAdd(ay, by, hn::Mul(az, bz)));
}

HWY_INLINE V clampV(V x, V lo, V hi) { return hn::Min(hn::Max(x, lo), hi); }

// sin(u / 2) for u in [0, π]: the Taylor series of sin to x^11 on [0, π/2] (absolute error
// below 6e-8, relative error far smaller near 0), cheaper than a range-reducing sin.
HWY_INLINE V sinHalf(D d, V u) {
    const V x = hn::Mul(hn::Set(d, 0.5f), u);
    const V x2 = hn::Mul(x, x);
    V p = hn::Set(d, -1.0f / 39916800.0f);
    p = hn::MulAdd(p, x2, hn::Set(d, 1.0f / 362880.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, -1.0f / 5040.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, 1.0f / 120.0f));
    p = hn::MulAdd(p, x2, hn::Set(d, -1.0f / 6.0f));
    return hn::MulAdd(hn::Mul(p, x2), x, x);
}

// Per-layer constants that the vector loop needs beyond LayerUniforms.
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
};

LayerPlan planLayer(const FrameUniforms& frame, const LayerUniforms& L) {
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
    return plan;
}

// The shared geometry of one chunk.
struct Chunk {
    HWY_ALIGN float n[3][kChunk];
    HWY_ALIGN float v[3][kChunk];
    HWY_ALIGN float t[3][kChunk];
    HWY_ALIGN float b[3][kChunk];
    HWY_ALIGN float kappa[kChunk];
    HWY_ALIGN float cov[kChunk];  // coverage, 0 where the pixel is not shaded
    HWY_ALIGN float C[3][kChunk];
    HWY_ALIGN float depth[kChunk];   // SPEC §6 depth driver (FrameUniforms::needsDepth)
    HWY_ALIGN float facing[kChunk];  // n.v (FrameUniforms::needsFacing)
};

void prepareChunk(const KernelPlanes& in, const FrameUniforms& frame, bool needTangents, std::size_t start,
                  std::size_t count, Chunk& ch) {
    const float curvatureScale = frame.curvatureScale;
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    for (std::size_t o = 0; o < kChunk; o += N) {
        const std::size_t rem = o < count ? std::min(N, count - o) : 0;
        const std::size_t g = start + o;
        V Nx = zero, Ny = zero, Nz = zero, A = zero;
        if (rem > 0) {
            Nx = loadPart(d, in.nx + g, rem, 0.0f);
            Ny = loadPart(d, in.ny + g, rem, 0.0f);
            Nz = loadPart(d, in.nz + g, rem, 0.0f);
        }
        const V len = hn::Sqrt(dot3(Nx, Ny, Nz, Nx, Ny, Nz));
        if (rem > 0) {
            A = in.coverage != nullptr ? loadPart(d, in.coverage + g, rem, 0.0f)
                                       : hn::IfThenElseZero(hn::Gt(len, hn::Set(d, 0.5f)), one);
        }
        const auto shaded = hn::And(hn::Gt(A, zero), hn::Gt(len, hn::Set(d, 1e-6f)));
        const V inv = hn::Div(one, hn::IfThenElse(shaded, len, one));
        const V nx = hn::IfThenElseZero(shaded, hn::Mul(Nx, inv));
        const V ny = hn::IfThenElseZero(shaded, hn::Mul(Ny, inv));
        const V nz = hn::IfThenElse(shaded, hn::Mul(Nz, inv), one);
        hn::Store(nx, d, ch.n[0] + o);
        hn::Store(ny, d, ch.n[1] + o);
        hn::Store(nz, d, ch.n[2] + o);
        hn::Store(hn::IfThenElseZero(shaded, A), d, ch.cov + o);

        V vx = zero, vy = zero, vz = one;
        if (in.px != nullptr && rem > 0) {
            const V Px = loadPart(d, in.px + g, rem, 0.0f);
            const V Py = loadPart(d, in.py + g, rem, 0.0f);
            const V Pz = loadPart(d, in.pz + g, rem, 1.0f);
            const V plen = hn::Sqrt(dot3(Px, Py, Pz, Px, Py, Pz));
            const auto ok = hn::And(shaded, hn::Gt(plen, zero));
            const V pinv = hn::Div(hn::Set(d, -1.0f), hn::IfThenElse(ok, plen, one));
            vx = hn::IfThenElse(ok, hn::Mul(Px, pinv), zero);
            vy = hn::IfThenElse(ok, hn::Mul(Py, pinv), zero);
            vz = hn::IfThenElse(ok, hn::Mul(Pz, pinv), one);
        }
        hn::Store(vx, d, ch.v[0] + o);
        hn::Store(vy, d, ch.v[1] + o);
        hn::Store(vz, d, ch.v[2] + o);
        if (frame.needsFacing) {
            hn::Store(dot3(nx, ny, nz, vx, vy, vz), d, ch.facing + o);
        }
        if (frame.needsDepth) {
            V depth = zero;
            if (in.depthZ != nullptr && rem > 0) {
                const V Pz = loadPart(d, in.depthZ + g, rem, 0.0f);
                depth = clampV(hn::Mul(hn::Sub(hn::Neg(Pz), hn::Set(d, frame.depthNear)), hn::Set(d, frame.depthScale)),
                               zero, one);
            }
            hn::Store(depth, d, ch.depth + o);
        }

        const V k = (in.kappa != nullptr && rem > 0)
                        ? hn::Mul(loadPart(d, in.kappa + g, rem, 0.0f), hn::Set(d, curvatureScale))
                        : zero;
        hn::Store(hn::IfThenElseZero(shaded, k), d, ch.kappa + o);

        if (needTangents) {
            V Tx = zero, Ty = zero, Tz = zero;
            if (in.tx != nullptr && rem > 0) {
                Tx = loadPart(d, in.tx + g, rem, 0.0f);
                Ty = loadPart(d, in.ty + g, rem, 0.0f);
                Tz = loadPart(d, in.tz + g, rem, 0.0f);
            }
            // SPEC §1 (orthonormalTangent): normalise, project, fall back below 1e-4.
            const V tlen = hn::Sqrt(dot3(Tx, Ty, Tz, Tx, Ty, Tz));
            const V tinv = hn::Div(one, hn::IfThenElse(hn::Gt(tlen, zero), tlen, one));
            Tx = hn::Mul(Tx, tinv);
            Ty = hn::Mul(Ty, tinv);
            Tz = hn::Mul(Tz, tinv);
            const V tn = dot3(Tx, Ty, Tz, nx, ny, nz);
            const V ux = hn::NegMulAdd(tn, nx, Tx);
            const V uy = hn::NegMulAdd(tn, ny, Ty);
            const V uz = hn::NegMulAdd(tn, nz, Tz);
            const V ulen = hn::Sqrt(dot3(ux, uy, uz, ux, uy, uz));
            const auto useX = hn::Gt(hn::Abs(ny), hn::Set(d, 0.9999f));
            const V ax = hn::IfThenElseZero(useX, one);
            const V ay = hn::IfThenZeroElse(useX, one);
            const V an = hn::IfThenElse(useX, nx, ny);  // axis . n
            const V fx = hn::NegMulAdd(an, nx, ax);
            const V fy = hn::NegMulAdd(an, ny, ay);
            const V fz = hn::NegMulAdd(an, nz, zero);
            const V finv = hn::Div(one, hn::Sqrt(dot3(fx, fy, fz, fx, fy, fz)));
            const auto proj = hn::Ge(ulen, hn::Set(d, 1e-4f));
            const V uinv = hn::Div(one, hn::IfThenElse(proj, ulen, one));
            const V tx = hn::IfThenElse(proj, hn::Mul(ux, uinv), hn::Mul(fx, finv));
            const V ty = hn::IfThenElse(proj, hn::Mul(uy, uinv), hn::Mul(fy, finv));
            const V tz = hn::IfThenElse(proj, hn::Mul(uz, uinv), hn::Mul(fz, finv));
            hn::Store(tx, d, ch.t[0] + o);
            hn::Store(ty, d, ch.t[1] + o);
            hn::Store(tz, d, ch.t[2] + o);
            // b = n x t
            hn::Store(hn::Sub(hn::Mul(ny, tz), hn::Mul(nz, ty)), d, ch.b[0] + o);
            hn::Store(hn::Sub(hn::Mul(nz, tx), hn::Mul(nx, tz)), d, ch.b[1] + o);
            hn::Store(hn::Sub(hn::Mul(nx, ty), hn::Mul(ny, tx)), d, ch.b[2] + o);
        }
    }
}

// K(p) for one vector: selection over the stops (rampColor in shading.hpp).
HWY_INLINE void rampColorV(D d, const LayerUniforms& L, const LayerPlan& plan, V p, V (&K)[4]) {
    for (int c = 0; c < 4; ++c) {
        K[c] = hn::Set(d, plan.first[c]);
    }
    const auto interp = static_cast<Interpolation>(L.rampInterpolation);
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    for (const RampSegment& s : plan.segments) {
        if (interp == Interpolation::Constant || s.invLen == 0.0f) {
            // the stop at or below p: the segment's end stop once p reaches it
            const auto m = hn::Ge(p, hn::Set(d, s.end));
            for (int c = 0; c < 4; ++c) {
                K[c] = hn::IfThenElse(m, hn::Set(d, s.c1[c]), K[c]);
            }
            continue;
        }
        const auto m = hn::Ge(p, hn::Set(d, s.pos));
        V t = clampV(hn::Mul(hn::Sub(p, hn::Set(d, s.pos)), hn::Set(d, s.invLen)), zero, one);
        if (interp == Interpolation::Smooth) {
            t = hn::Mul(hn::Mul(t, t), hn::NegMulAdd(hn::Set(d, 2.0f), t, hn::Set(d, 3.0f)));
        }
        for (int c = 0; c < 4; ++c) {
            K[c] = hn::IfThenElse(m, hn::MulAdd(hn::Set(d, s.dc[c]), t, hn::Set(d, s.c0[c])), K[c]);
        }
    }
}

HWY_INLINE V blendV(BlendMode mode, V C, V K, V a, V one) {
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

// u of one vector of pixels at offset o of the chunk (angleFromCentre with centreDirection).
// SPEC §2 for the lanes where `ok`: h' = normalize(S (h.t) t + (1/S) (h.b) b + (h.n) n) and
// v' = reflect(-l, h') = 2 (h'.l) h' - l; (px, py, pz) holds v on entry and keeps it elsewhere.
// Shared by the static and the per-pixel (driven) layer paths.
HWY_INLINE void anisotropicView(D d, V S, V hx, V hy, V hz, const Chunk& ch, std::size_t o, V nx, V ny, V nz, V lx,
                                V ly, V lz, hn::Mask<D> ok, V& px, V& py, V& pz) {
    const V one = hn::Set(d, 1.0f);
    const V tx = hn::Load(d, ch.t[0] + o), ty = hn::Load(d, ch.t[1] + o), tz = hn::Load(d, ch.t[2] + o);
    const V bx = hn::Load(d, ch.b[0] + o), by = hn::Load(d, ch.b[1] + o), bz = hn::Load(d, ch.b[2] + o);
    const V ht = hn::Mul(S, dot3(hx, hy, hz, tx, ty, tz));
    const V hb = hn::Div(dot3(hx, hy, hz, bx, by, bz), S);
    const V hn_ = dot3(hx, hy, hz, nx, ny, nz);
    V qx = hn::MulAdd(ht, tx, hn::MulAdd(hb, bx, hn::Mul(hn_, nx)));
    V qy = hn::MulAdd(ht, ty, hn::MulAdd(hb, by, hn::Mul(hn_, ny)));
    V qz = hn::MulAdd(ht, tz, hn::MulAdd(hb, bz, hn::Mul(hn_, nz)));
    const V qinv = hn::Div(one, hn::Sqrt(dot3(qx, qy, qz, qx, qy, qz)));
    qx = hn::Mul(qx, qinv);
    qy = hn::Mul(qy, qinv);
    qz = hn::Mul(qz, qinv);
    const V twoQl = hn::Mul(hn::Set(d, 2.0f), dot3(qx, qy, qz, lx, ly, lz));
    px = hn::IfThenElse(ok, hn::MulSub(twoQl, qx, lx), px);
    py = hn::IfThenElse(ok, hn::MulSub(twoQl, qy, ly), py);
    pz = hn::IfThenElse(ok, hn::MulSub(twoQl, qz, lz), pz);
}

HWY_INLINE V angleV(D d, const LayerUniforms& L, const Chunk& ch, std::size_t o) {
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V pi = hn::Set(d, std::numbers::pi_v<float>);
    const V lx = hn::Set(d, L.light[0]);
    const V ly = hn::Set(d, L.light[1]);
    const V lz = hn::Set(d, L.light[2]);
    const float alpha = L.alpha;
    const float lambda = L.anisotropy;
    const V nx = hn::Load(d, ch.n[0] + o);
    const V ny = hn::Load(d, ch.n[1] + o);
    const V nz = hn::Load(d, ch.n[2] + o);
    V dx = nx, dy = ny, dz = nz;
    if (alpha > 0.0f) {  // centreDirection
        const V vx = hn::Load(d, ch.v[0] + o);
        const V vy = hn::Load(d, ch.v[1] + o);
        const V vz = hn::Load(d, ch.v[2] + o);
        V px = vx, py = vy, pz = vz;  // v'
        if (lambda != 0.0f) {
            const V lvx = hn::Add(lx, vx), lvy = hn::Add(ly, vy), lvz = hn::Add(lz, vz);
            const V lvLen = hn::Sqrt(dot3(lvx, lvy, lvz, lvx, lvy, lvz));
            const auto ok = hn::Ge(lvLen, hn::Set(d, 1e-6f));
            const V inv = hn::Div(one, hn::IfThenElse(ok, lvLen, one));
            const V hx = hn::Mul(lvx, inv), hy = hn::Mul(lvy, inv), hz = hn::Mul(lvz, inv);
            const V eta = hn::MulAdd(hn::Set(d, 0.5f), dot3(lx, ly, lz, vx, vy, vz), hn::Set(d, 0.5f));
            const V rest = hn::Sub(one, eta);
            const V S = lambda >= 0.0f ? hn::Add(hn::Div(eta, hn::Set(d, 1.0f - lambda)), rest)
                                       : hn::Div(one, hn::Add(hn::Div(eta, hn::Set(d, 1.0f + lambda)), rest));
            anisotropicView(d, S, hx, hy, hz, ch, o, nx, ny, nz, lx, ly, lz, ok, px, py, pz);
        }
        // r = reflect(-v', n) = 2 (n.v') n - v'
        const V twoNv = hn::Mul(hn::Set(d, 2.0f), dot3(nx, ny, nz, px, py, pz));
        const V rx = hn::MulSub(twoNv, nx, px), ry = hn::MulSub(twoNv, ny, py), rz = hn::MulSub(twoNv, nz, pz);
        const V a = hn::Set(d, alpha);
        const V oneMinusA = hn::Set(d, 1.0f - alpha);
        const V ex = hn::MulAdd(oneMinusA, nx, hn::Mul(a, rx));
        const V ey = hn::MulAdd(oneMinusA, ny, hn::Mul(a, ry));
        const V ez = hn::MulAdd(oneMinusA, nz, hn::Mul(a, rz));
        const V eLen = hn::Sqrt(dot3(ex, ey, ez, ex, ey, ez));
        const auto ok = hn::Ge(eLen, hn::Set(d, 1e-6f));
        const V einv = hn::Div(one, hn::IfThenElse(ok, eLen, one));
        dx = hn::IfThenElse(ok, hn::Mul(ex, einv), nx);
        dy = hn::IfThenElse(ok, hn::Mul(ey, einv), ny);
        dz = hn::IfThenElse(ok, hn::Mul(ez, einv), nz);
    }
    // angleFromCentre
    V tauKappa = hn::Set(d, L.extent);
    if (L.enhancement != 0.0f) {
        const V kappa = hn::Load(d, ch.kappa + o);
        tauKappa =
            hn::MulAdd(hn::Set(d, L.enhancement), hn::Tanh(d, hn::Mul(kappa, hn::Set(d, L.transition))), tauKappa);
    }
    const V cosTheta = clampV(dot3(dx, dy, dz, lx, ly, lz), hn::Set(d, -1.0f), one);
    return clampV(hn::Sub(hn::Acos(d, cosTheta), tauKappa), zero, pi);
}

// I(u) (intensity).
HWY_INLINE V intensityV(D d, const LayerUniforms& L, V u) {
    const V one = hn::Set(d, 1.0f);
    const V s = hn::Mul(sinHalf(d, u), hn::Set(d, 1.0f / L.sinHalfCutoff));
    const auto inside = hn::And(hn::Lt(s, one), hn::Lt(u, hn::Set(d, L.cutoff)));
    if (L.gamma == 0.0f) {
        return hn::IfThenElseZero(inside, one);
    }
    const V logq = hn::Log1p(d, hn::Neg(hn::Mul(s, s)));
    // exp underflows to 0 below about -87.3; keep Exp's argument in its range.
    const V x = hn::Mul(hn::Set(d, L.gamma), logq);
    const V lowest = hn::Set(d, -87.0f);
    return hn::IfThenElseZero(hn::And(inside, hn::Gt(x, lowest)), hn::Exp(d, hn::Max(x, lowest)));
}

// p (rampPosition).
HWY_INLINE V rampPositionV(D d, const LayerUniforms& L, V u) {
    return clampV(hn::MulAdd(hn::Set(d, L.rampSlope), hn::Mul(u, hn::Set(d, L.rampScale)), hn::Set(d, L.rampOffset)),
                  hn::Zero(d), hn::Set(d, 1.0f));
}

// K = K_rgb(p) * light colour, a = I K_a opacity, blended into the chunk's C at o.
HWY_INLINE void blendLayerV(D d, const LayerUniforms& L, const V (&K)[4], V I, Chunk& ch, std::size_t o) {
    const V one = hn::Set(d, 1.0f);
    const auto mode = static_cast<BlendMode>(L.blend);
    const V a = hn::Mul(hn::Mul(I, K[3]), hn::Set(d, L.opacity));
    for (int c = 0; c < 3; ++c) {
        const V Kc = hn::Mul(K[c], hn::Set(d, L.lightColor[c]));
        const V C = hn::Load(d, ch.C[c] + o);
        hn::Store(blendV(mode, C, Kc, a, one), d, ch.C[c] + o);
    }
}

// One layer over the chunk, unsmoothed (exact model values), with optional AOVs.
void shadeLayerChunk(const LayerUniforms& L, const LayerPlan& plan, Chunk& ch, std::size_t start, std::size_t count,
                     float* aovU, float* aovI) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V pi = hn::Set(d, std::numbers::pi_v<float>);
    for (std::size_t o = 0; o < count; o += N) {
        const V u = angleV(d, L, ch, o);
        const V I = intensityV(d, L, u);
        V K[4];
        rampColorV(d, L, plan, rampPositionV(d, L, u), K);
        blendLayerV(d, L, K, I, ch, o);
        if (aovU != nullptr) {
            const auto shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
            const std::size_t rem = std::min(N, count - o);
            storePart(d, hn::IfThenElse(shaded, u, pi), aovU + start + o, rem);
            storePart(d, hn::IfThenElseZero(shaded, I), aovI + start + o, rem);
        }
    }
}

// K(p) of a constant ramp smoothed over w_p (rampColorSmoothed): c0 plus each jump times
// its spread weight; lanes with w_p <= 1e-6 take the exact step.
HWY_INLINE void rampColorSmoothedV(D d, const LayerPlan& plan, V p, V wp, V (&K)[4]) {
    for (int c = 0; c < 4; ++c) {
        K[c] = hn::Set(d, plan.first[c]);
    }
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V half = hn::Set(d, 0.5f);
    const auto spread = hn::Gt(wp, hn::Set(d, 1e-6f));
    const V invW = hn::Div(one, hn::IfThenElse(spread, wp, one));
    for (const RampSegment& s : plan.segments) {
        const V pos = hn::Set(d, s.end);
        const V linear = clampV(hn::MulAdd(hn::Sub(p, pos), invW, half), zero, one);
        const V t = hn::IfThenElse(spread, linear, hn::IfThenElseZero(hn::Ge(p, pos), one));
        for (int c = 0; c < 4; ++c) {
            K[c] = hn::MulAdd(hn::Set(d, s.dc[c]), t, K[c]);
        }
    }
}

// ---------------------------------------------------------------------------------------
// Per-pixel drivers (SPEC §6): a layer with curves (LayerUniforms::curveCount > 0) takes this
// path; static layers never do. Every driven field becomes a vector of lanes, evaluated
// from the pixel's depth or facing (layerAtPixel of shading.hpp), and the steps of the
// static path run on those vectors, with the reference's scalar branches as lane masks.

bool drives(const FrameUniforms& frame, const LayerUniforms& L, CurveTarget target) {
    for (int i = 0; i < L.curveCount; ++i) {
        if (static_cast<CurveTarget>(
                frame.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)].target) == target) {
            return true;
        }
    }
    return false;
}

// Whether some pixel of a driven layer may take the anisotropic branch (needs t and b).
bool layerMayBeAnisotropic(const FrameUniforms& frame, const LayerUniforms& L) {
    if (L.curveCount == 0) {
        return false;
    }
    const bool alphaMay = L.alpha > 0.0f || drives(frame, L, CurveTarget::Specularity);
    const bool lambdaMay = L.anisotropy != 0.0f || drives(frame, L, CurveTarget::Anisotropy);
    return alphaMay && lambdaMay;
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
        t = hn::Mul(hn::Mul(t, t), hn::NegMulAdd(hn::Set(d, 2.0f), t, hn::Set(d, 3.0f)));
    }
    return t;
}

HWY_INLINE V curveV(D d, const CurveUniform& c, const CurveKeyUniform* k, V x) {
    V y = hn::Set(d, k[0].y);
    const auto interp = static_cast<Interpolation>(c.interpolation);
    for (int j = 0; j + 1 < c.keyCount; ++j) {
        const float dy = k[j + 1].y - k[j].y;
        if (dy != 0.0f) {
            y = hn::MulAdd(hn::Set(d, dy), segmentWeightV(d, k, j, interp, x), y);
        }
    }
    return y;
}

// A driven layer's fields for one vector of pixels.
struct LaneLayer {
    V alpha, extent, cutoff, falloff, gamma, lambda, mu, chi, opacity, sinHalfCutoff, rampScale;
    bool rampDriven = false;
    V pos[limits::kMaxRampStops];
    V col[limits::kMaxRampStops][4];
};

// ln(1/2) / log1p(-s(f_eff)^2), 0 where f_eff >= c (intensityExponent, in float per lane).
HWY_INLINE V gammaV(D d, V falloff, V cutoff, V sinHalfC) {
    const V fEff = hn::Max(falloff, hn::Set(d, 0.01f * std::numbers::pi_v<float> / 180.0f));
    const V sf = hn::Div(sinHalf(d, fEff), sinHalfC);
    const V g = hn::Div(hn::Set(d, -0.69314718055994531f), hn::Log1p(d, hn::Neg(hn::Mul(sf, sf))));
    return hn::IfThenZeroElse(hn::Ge(fEff, cutoff), g);
}

void evalLanes(D d, const FrameUniforms& frame, const LayerUniforms& L, const RampStopUniform* stops, V depth, V facing,
               LaneLayer& P) {
    P.alpha = hn::Set(d, L.alpha);
    P.extent = hn::Set(d, L.extent);
    P.cutoff = hn::Set(d, L.cutoff);
    P.falloff = hn::Set(d, L.falloff);
    P.lambda = hn::Set(d, L.anisotropy);
    P.mu = hn::Set(d, L.enhancement);
    P.chi = hn::Set(d, L.transition);
    P.opacity = hn::Set(d, L.opacity);
    P.gamma = hn::Set(d, L.gamma);
    P.sinHalfCutoff = hn::Set(d, L.sinHalfCutoff);
    P.rampScale = hn::Set(d, L.rampScale);
    P.rampDriven = false;
    bool profile = false;
    for (int i = 0; i < L.curveCount; ++i) {
        const CurveUniform& c = frame.curves[static_cast<std::size_t>(L.curveOffset) + static_cast<std::size_t>(i)];
        const V x = static_cast<PixelDriver>(c.driver) == PixelDriver::Depth ? depth : facing;
        const CurveKeyUniform* k = frame.keys.data() + c.keyOffset;
        const auto target = static_cast<CurveTarget>(c.target);
        if (target == CurveTarget::Ramp) {
            P.rampDriven = true;
            const auto interp = static_cast<Interpolation>(c.interpolation);
            const int n = L.stopCount;
            for (int j = 0; j < n; ++j) {
                P.pos[j] = hn::Set(d, stops[j].pos);
                for (int ch = 0; ch < 4; ++ch) {
                    P.col[j][ch] = hn::Set(d, stops[j].color[ch]);
                }
            }
            for (int key = 0; key + 1 < c.keyCount; ++key) {
                const V t = segmentWeightV(d, k, key, interp, x);
                const RampStopUniform* a = stops + key * n;
                const RampStopUniform* b = a + n;
                for (int j = 0; j < n; ++j) {
                    P.pos[j] = hn::MulAdd(hn::Set(d, b[j].pos - a[j].pos), t, P.pos[j]);
                    for (int ch = 0; ch < 4; ++ch) {
                        P.col[j][ch] = hn::MulAdd(hn::Set(d, b[j].color[ch] - a[j].color[ch]), t, P.col[j][ch]);
                    }
                }
            }
            continue;
        }
        const V y = curveV(d, c, k, x);
        switch (target) {
            case CurveTarget::Specularity: P.alpha = y; break;
            case CurveTarget::Extent: P.extent = y; break;
            case CurveTarget::Cutoff:
                P.cutoff = y;
                profile = true;
                break;
            case CurveTarget::Falloff:
                P.falloff = y;
                profile = true;
                break;
            case CurveTarget::Anisotropy: P.lambda = y; break;
            case CurveTarget::Enhancement: P.mu = y; break;
            case CurveTarget::Transition: P.chi = y; break;
            case CurveTarget::Opacity: P.opacity = y; break;
            case CurveTarget::Ramp: break;
        }
    }
    if (profile) {
        P.sinHalfCutoff = sinHalf(d, P.cutoff);
        P.gamma = gammaV(d, P.falloff, P.cutoff, P.sinHalfCutoff);
        if (static_cast<RampDomain>(L.rampDomain) == RampDomain::Cutoff) {
            P.rampScale = hn::Div(hn::Set(d, 1.0f), P.cutoff);
        }
    }
}

// u per lane (angleFromCentre with lane parameters); `aniso`: some lane may have α > 0 and λ != 0.
HWY_INLINE V angleLanesV(D d, const LayerUniforms& L, const LaneLayer& P, bool aniso, bool enhanced, const Chunk& ch,
                         std::size_t o) {
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V lx = hn::Set(d, L.light[0]);
    const V ly = hn::Set(d, L.light[1]);
    const V lz = hn::Set(d, L.light[2]);
    const V nx = hn::Load(d, ch.n[0] + o);
    const V ny = hn::Load(d, ch.n[1] + o);
    const V nz = hn::Load(d, ch.n[2] + o);
    const V vx = hn::Load(d, ch.v[0] + o);
    const V vy = hn::Load(d, ch.v[1] + o);
    const V vz = hn::Load(d, ch.v[2] + o);
    V px = vx, py = vy, pz = vz;  // v'
    if (aniso) {
        const V lambda = P.lambda;
        const V lvx = hn::Add(lx, vx), lvy = hn::Add(ly, vy), lvz = hn::Add(lz, vz);
        const V lvLen = hn::Sqrt(dot3(lvx, lvy, lvz, lvx, lvy, lvz));
        const auto ok = hn::And(hn::Ge(lvLen, hn::Set(d, 1e-6f)), hn::Ne(lambda, zero));
        const V inv = hn::Div(one, hn::IfThenElse(ok, lvLen, one));
        const V hx = hn::Mul(lvx, inv), hy = hn::Mul(lvy, inv), hz = hn::Mul(lvz, inv);
        const V eta = hn::MulAdd(hn::Set(d, 0.5f), dot3(lx, ly, lz, vx, vy, vz), hn::Set(d, 0.5f));
        const V rest = hn::Sub(one, eta);
        const V Spos = hn::Add(hn::Div(eta, hn::Sub(one, lambda)), rest);
        const V Sneg = hn::Div(one, hn::Add(hn::Div(eta, hn::Add(one, lambda)), rest));
        const V S = hn::IfThenElse(hn::Ge(lambda, zero), Spos, Sneg);
        anisotropicView(d, S, hx, hy, hz, ch, o, nx, ny, nz, lx, ly, lz, ok, px, py, pz);
    }
    const V twoNv = hn::Mul(hn::Set(d, 2.0f), dot3(nx, ny, nz, px, py, pz));
    const V rx = hn::MulSub(twoNv, nx, px), ry = hn::MulSub(twoNv, ny, py), rz = hn::MulSub(twoNv, nz, pz);
    const V a = P.alpha;
    const V oneMinusA = hn::Sub(one, a);
    const V ex = hn::MulAdd(oneMinusA, nx, hn::Mul(a, rx));
    const V ey = hn::MulAdd(oneMinusA, ny, hn::Mul(a, ry));
    const V ez = hn::MulAdd(oneMinusA, nz, hn::Mul(a, rz));
    const V eLen = hn::Sqrt(dot3(ex, ey, ez, ex, ey, ez));
    const auto use = hn::And(hn::Gt(a, zero), hn::Ge(eLen, hn::Set(d, 1e-6f)));  // else d = n
    const V einv = hn::Div(one, hn::IfThenElse(use, eLen, one));
    const V dx = hn::IfThenElse(use, hn::Mul(ex, einv), nx);
    const V dy = hn::IfThenElse(use, hn::Mul(ey, einv), ny);
    const V dz = hn::IfThenElse(use, hn::Mul(ez, einv), nz);
    V tauKappa = P.extent;
    if (enhanced) {
        const V kappa = hn::Load(d, ch.kappa + o);
        tauKappa = hn::MulAdd(P.mu, hn::Tanh(d, hn::Mul(kappa, P.chi)), tauKappa);
    }
    const V cosTheta = clampV(dot3(dx, dy, dz, lx, ly, lz), hn::Set(d, -1.0f), one);
    return clampV(hn::Sub(hn::Acos(d, cosTheta), tauKappa), zero, hn::Set(d, std::numbers::pi_v<float>));
}

// I(u) per lane (intensity).
HWY_INLINE V intensityLanesV(D d, const LaneLayer& P, V u) {
    const V one = hn::Set(d, 1.0f);
    const V s = hn::Div(sinHalf(d, u), P.sinHalfCutoff);
    const auto inside = hn::And(hn::Lt(s, one), hn::Lt(u, P.cutoff));
    const V x = hn::Mul(P.gamma, hn::Log1p(d, hn::Neg(hn::Min(hn::Mul(s, s), hn::Set(d, 0.99999994f)))));
    const V lowest = hn::Set(d, -87.0f);
    const V soft = hn::IfThenElseZero(hn::Gt(x, lowest), hn::Exp(d, hn::Max(x, lowest)));
    const V I = hn::IfThenElse(hn::Eq(P.gamma, hn::Zero(d)), one, soft);
    return hn::IfThenElseZero(inside, I);
}

HWY_INLINE V rampPositionLanesV(D d, const LayerUniforms& L, const LaneLayer& P, V u) {
    return clampV(hn::MulAdd(hn::Set(d, L.rampSlope), hn::Mul(u, P.rampScale), hn::Set(d, L.rampOffset)), hn::Zero(d),
                  hn::Set(d, 1.0f));
}

// K(p) of a driven ramp, per lane (rampColor over the lane's stops).
HWY_INLINE void rampColorLanesV(D d, const LayerUniforms& L, const LaneLayer& P, V p, V (&K)[4]) {
    const int n = L.stopCount;
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    for (int c = 0; c < 4; ++c) {
        K[c] = P.col[0][c];
    }
    const bool constant = static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant;
    const bool smooth = static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Smooth;
    for (int i = 0; i + 1 < n; ++i) {
        const V len = hn::Sub(P.pos[i + 1], P.pos[i]);
        const auto jumpAt = hn::Ge(p, P.pos[i + 1]);
        if (constant) {
            for (int c = 0; c < 4; ++c) {
                K[c] = hn::IfThenElse(jumpAt, P.col[i + 1][c], K[c]);
            }
            continue;
        }
        const auto empty = hn::Le(len, zero);
        const V inv = hn::Div(one, hn::IfThenElse(empty, one, len));
        V t = clampV(hn::Mul(hn::Sub(p, P.pos[i]), inv), zero, one);
        if (smooth) {
            t = hn::Mul(hn::Mul(t, t), hn::NegMulAdd(hn::Set(d, 2.0f), t, hn::Set(d, 3.0f)));
        }
        const auto inSeg = hn::Ge(p, P.pos[i]);
        for (int c = 0; c < 4; ++c) {
            const V lerp = hn::MulAdd(hn::Sub(P.col[i + 1][c], P.col[i][c]), t, P.col[i][c]);
            const V viaLerp = hn::IfThenElse(inSeg, lerp, K[c]);
            K[c] = hn::IfThenElse(empty, hn::IfThenElse(jumpAt, P.col[i + 1][c], K[c]), viaLerp);
        }
    }
}

// K(p) of a driven constant ramp smoothed over w_p (rampColorSmoothed), per lane.
HWY_INLINE void rampColorSmoothedLanesV(D d, const LayerUniforms& L, const LaneLayer& P, V p, V wp, V (&K)[4]) {
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V half = hn::Set(d, 0.5f);
    const auto spread = hn::Gt(wp, hn::Set(d, 1e-6f));
    const V invW = hn::Div(one, hn::IfThenElse(spread, wp, one));
    for (int c = 0; c < 4; ++c) {
        K[c] = P.col[0][c];
    }
    for (int i = 1; i < L.stopCount; ++i) {
        const V linear = clampV(hn::MulAdd(hn::Sub(p, P.pos[i]), invW, half), zero, one);
        const V t = hn::IfThenElse(spread, linear, hn::IfThenElseZero(hn::Ge(p, P.pos[i]), one));
        for (int c = 0; c < 4; ++c) {
            K[c] = hn::MulAdd(hn::Sub(P.col[i][c], P.col[i - 1][c]), t, K[c]);
        }
    }
}

// K(p) of a driven layer: its lane ramp when the ramp is driven, else the static plan.
HWY_INLINE void layerRampV(D d, const LayerUniforms& L, const LayerPlan& plan, const LaneLayer& P, V p, V (&K)[4]) {
    if (P.rampDriven) {
        rampColorLanesV(d, L, P, p, K);
    } else {
        rampColorV(d, L, plan, p, K);
    }
}

// K blended into the chunk's C with a per-lane opacity (blendLayerV).
HWY_INLINE void blendLanesV(D d, const LayerUniforms& L, const V (&K)[4], V I, V opacity, Chunk& ch, std::size_t o) {
    const V one = hn::Set(d, 1.0f);
    const auto mode = static_cast<BlendMode>(L.blend);
    const V a = hn::Mul(hn::Mul(I, K[3]), opacity);
    for (int c = 0; c < 3; ++c) {
        const V Kc = hn::Mul(K[c], hn::Set(d, L.lightColor[c]));
        const V C = hn::Load(d, ch.C[c] + o);
        hn::Store(blendV(mode, C, Kc, a, one), d, ch.C[c] + o);
    }
}

struct DrivenFlags {
    bool aniso;
    bool enhanced;
};

DrivenFlags drivenFlags(const FrameUniforms& frame, const LayerUniforms& L) {
    return {layerMayBeAnisotropic(frame, L), L.enhancement != 0.0f || drives(frame, L, CurveTarget::Enhancement)};
}

HWY_INLINE V laneDepth(D d, const FrameUniforms& frame, const float* depth, std::size_t o) {
    return frame.needsDepth ? hn::LoadU(d, depth + o) : hn::Zero(d);
}
HWY_INLINE V laneFacing(D d, const FrameUniforms& frame, const float* facing, std::size_t o) {
    return frame.needsFacing ? hn::LoadU(d, facing + o) : hn::Zero(d);
}

// One driven layer over the chunk, unsmoothed, with optional AOVs (shadeLayerChunk).
void shadeDrivenLayerChunk(const FrameUniforms& frame, const LayerUniforms& L, const LayerPlan& plan, Chunk& ch,
                           std::size_t start, std::size_t count, float* aovU, float* aovI, LaneLayer& P) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const V zero = hn::Zero(d);
    const V pi = hn::Set(d, std::numbers::pi_v<float>);
    const DrivenFlags flags = drivenFlags(frame, L);
    const RampStopUniform* stops = frame.stops.data() + L.stopOffset;
    for (std::size_t o = 0; o < count; o += N) {
        evalLanes(d, frame, L, stops, laneDepth(d, frame, ch.depth, o), laneFacing(d, frame, ch.facing, o), P);
        const V u = angleLanesV(d, L, P, flags.aniso, flags.enhanced, ch, o);
        const V I = intensityLanesV(d, P, u);
        V K[4];
        layerRampV(d, L, plan, P, rampPositionLanesV(d, L, P, u), K);
        blendLanesV(d, L, K, I, P.opacity, ch, o);
        if (aovU != nullptr) {
            const auto shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
            const std::size_t rem = std::min(N, count - o);
            storePart(d, hn::IfThenElse(shaded, u, pi), aovU + start + o, rem);
            storePart(d, hn::IfThenElseZero(shaded, I), aovI + start + o, rem);
        }
    }
}

// Scratch of one band: per layer u and p (then their footprints), coverage, and the
// per-pixel driver values of SPEC §6.
struct BandScratch {
    std::vector<float> u, p, wu, wp, cov, depth, facing;
    void resize(std::size_t layers, std::size_t pixels) {
        u.resize(layers * pixels);
        p.resize(layers * pixels);
        wu.resize(layers * pixels);
        wp.resize(layers * pixels);
        cov.resize(pixels);
        depth.resize(pixels + kChunk);
        facing.resize(pixels + kChunk);
    }
};

// RGBA over the background for one vector of the chunk (overBackground).
HWY_INLINE void storeOutputV(D d, const FrameUniforms& frame, const Chunk& ch, std::size_t o, std::size_t rem,
                             float* dst) {
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0f);
    const V A = hn::Load(d, ch.cov + o);
    V rgb[3];
    V alphaOut;
    if (frame.transparent != 0) {
        const auto covered = hn::Gt(A, zero);
        for (int c = 0; c < 3; ++c) {
            rgb[c] = hn::IfThenElseZero(covered, hn::Load(d, ch.C[c] + o));
        }
        alphaOut = A;
    } else {
        const V notA = hn::Sub(one, A);
        for (int c = 0; c < 3; ++c) {
            rgb[c] = hn::MulAdd(hn::Set(d, frame.background[c]), notA, hn::Mul(hn::Load(d, ch.C[c] + o), A));
        }
        alphaOut = one;
    }
    if (rem == hn::Lanes(d)) {
        hn::StoreInterleaved4(rgb[0], rgb[1], rgb[2], alphaOut, d, dst);
    } else {
        HWY_ALIGN float tmp[4 * hn::MaxLanes(D())];
        hn::StoreInterleaved4(rgb[0], rgb[1], rgb[2], alphaOut, d, tmp);
        std::memcpy(dst, tmp, 4 * rem * sizeof(float));
    }
}

std::vector<LayerPlan> planLayers(const FrameUniforms& frame, bool& needTangents) {
    std::vector<LayerPlan> plans;
    plans.reserve(frame.layers.size());
    needTangents = false;
    for (const LayerUniforms& L : frame.layers) {
        plans.push_back(planLayer(frame, L));
        needTangents = needTangents || (L.alpha > 0.0f && L.anisotropy != 0.0f) || layerMayBeAnisotropic(frame, L);
    }
    return plans;
}

}  // namespace

namespace {

void shadeOneBand(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out,
                  const std::vector<LayerPlan>& plans, bool needTangents, const Band& band, std::size_t width,
                  BandScratch& scratch, Chunk& ch, LaneLayer& lanes) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const std::size_t layers = frame.layers.size();
    const std::size_t rows = band.rows;
    const std::size_t pixels = rows * width;
    const std::size_t begin = band.firstRow * width;
    const V pi = hn::Set(d, std::numbers::pi_v<float>);
    const V zero = hn::Zero(d);

    // Pass 1: exact u and p per layer (u = π, p = p(π) where not shaded), AOVs.
    for (std::size_t local = 0; local < pixels; local += kChunk) {
        const std::size_t count = std::min(kChunk, pixels - local);
        prepareChunk(in, frame, needTangents, begin + local, count, ch);
        std::memcpy(scratch.cov.data() + local, ch.cov, count * sizeof(float));
        if (frame.needsDepth) {
            std::memcpy(scratch.depth.data() + local, ch.depth, kChunk * sizeof(float));
        }
        if (frame.needsFacing) {
            std::memcpy(scratch.facing.data() + local, ch.facing, kChunk * sizeof(float));
        }
        for (std::size_t l = 0; l < layers; ++l) {
            const LayerUniforms& L = frame.layers[l];
            float* uOut = scratch.u.data() + l * pixels + local;
            float* pOut = scratch.p.data() + l * pixels + local;
            if (L.curveCount > 0) {
                const DrivenFlags flags = drivenFlags(frame, L);
                const RampStopUniform* stops = frame.stops.data() + L.stopOffset;
                for (std::size_t o = 0; o < count; o += N) {
                    const std::size_t rem = std::min(N, count - o);
                    const auto shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
                    evalLanes(d, frame, L, stops, laneDepth(d, frame, ch.depth, o), laneFacing(d, frame, ch.facing, o),
                              lanes);
                    const V u =
                        hn::IfThenElse(shaded, angleLanesV(d, L, lanes, flags.aniso, flags.enhanced, ch, o), pi);
                    storePart(d, u, uOut + o, rem);
                    storePart(d, rampPositionLanesV(d, L, lanes, u), pOut + o, rem);
                    if (out.u != nullptr) {
                        storePart(d, u, out.u[l] + begin + local + o, rem);
                        storePart(d, hn::IfThenElseZero(shaded, intensityLanesV(d, lanes, u)),
                                  out.intensity[l] + begin + local + o, rem);
                    }
                }
                continue;
            }
            for (std::size_t o = 0; o < count; o += N) {
                const std::size_t rem = std::min(N, count - o);
                const auto shaded = hn::Gt(hn::Load(d, ch.cov + o), zero);
                const V u = hn::IfThenElse(shaded, angleV(d, L, ch, o), pi);
                storePart(d, u, uOut + o, rem);
                storePart(d, rampPositionV(d, L, u), pOut + o, rem);
                if (out.u != nullptr) {
                    storePart(d, u, out.u[l] + begin + local + o, rem);
                    storePart(d, hn::IfThenElseZero(shaded, intensityV(d, L, u)), out.intensity[l] + begin + local + o,
                              rem);
                }
            }
        }
    }
    // Pass 2: footprints per quad, where pass 3 reads them: u's for a hard step (γ = 0),
    // the ramp position's for a constant ramp; both for a layer with per-pixel curves
    // (its γ may be 0 at some pixels only).
    for (std::size_t l = 0; l < layers; ++l) {
        const LayerUniforms& L = frame.layers[l];
        const bool driven = L.curveCount > 0;
        if (driven || L.gamma == 0.0f) {
            detail::quadFootprints(scratch.u.data() + l * pixels, scratch.cov.data(), rows, width,
                                   scratch.wu.data() + l * pixels);
        }
        if (static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant) {
            detail::quadFootprints(scratch.p.data() + l * pixels, scratch.cov.data(), rows, width,
                                   scratch.wp.data() + l * pixels);
        }
    }
    // Pass 3: composite with smoothed hard steps and constant ramps.
    for (std::size_t local = 0; local < pixels; local += kChunk) {
        const std::size_t count = std::min(kChunk, pixels - local);
        std::fill_n(ch.cov, kChunk, 0.0f);
        std::memcpy(ch.cov, scratch.cov.data() + local, count * sizeof(float));
        for (int c = 0; c < 3; ++c) {
            std::fill_n(ch.C[c], kChunk, frame.base[c]);
        }
        for (std::size_t l = 0; l < layers; ++l) {
            const LayerUniforms& L = frame.layers[l];
            const std::size_t at = l * pixels + local;
            const bool constantRamp = static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant;
            if (L.curveCount > 0) {
                const RampStopUniform* stops = frame.stops.data() + L.stopOffset;
                for (std::size_t o = 0; o < count; o += N) {
                    const std::size_t rem = std::min(N, count - o);
                    evalLanes(d, frame, L, stops, laneDepth(d, frame, scratch.depth.data() + local, o),
                              laneFacing(d, frame, scratch.facing.data() + local, o), lanes);
                    const V u = loadPart(d, scratch.u.data() + at + o, rem, std::numbers::pi_v<float>);
                    const V p = loadPart(d, scratch.p.data() + at + o, rem, 0.0f);
                    const V wu = hn::Max(loadPart(d, scratch.wu.data() + at + o, rem, 0.0f), hn::Set(d, 1e-6f));
                    const V hard =
                        clampV(hn::MulAdd(hn::Sub(lanes.cutoff, u), hn::Div(hn::Set(d, 1.0f), wu), hn::Set(d, 0.5f)),
                               zero, hn::Set(d, 1.0f));
                    const V I = hn::IfThenElse(hn::Eq(lanes.gamma, zero), hard, intensityLanesV(d, lanes, u));
                    V K[4];
                    if (constantRamp) {
                        const V wp = loadPart(d, scratch.wp.data() + at + o, rem, 0.0f);
                        if (lanes.rampDriven) {
                            rampColorSmoothedLanesV(d, L, lanes, p, wp, K);
                        } else {
                            rampColorSmoothedV(d, plans[l], p, wp, K);
                        }
                    } else {
                        layerRampV(d, L, plans[l], lanes, p, K);
                    }
                    blendLanesV(d, L, K, I, lanes.opacity, ch, o);
                }
                continue;
            }
            for (std::size_t o = 0; o < count; o += N) {
                const std::size_t rem = std::min(N, count - o);
                const V u = loadPart(d, scratch.u.data() + at + o, rem, std::numbers::pi_v<float>);
                const V p = loadPart(d, scratch.p.data() + at + o, rem, 0.0f);
                V I;
                if (L.gamma == 0.0f) {  // smoothedStep
                    const V wu = hn::Max(loadPart(d, scratch.wu.data() + at + o, rem, 0.0f), hn::Set(d, 1e-6f));
                    I = clampV(
                        hn::MulAdd(hn::Sub(hn::Set(d, L.cutoff), u), hn::Div(hn::Set(d, 1.0f), wu), hn::Set(d, 0.5f)),
                        zero, hn::Set(d, 1.0f));
                } else {
                    I = intensityV(d, L, u);
                }
                V K[4];
                if (constantRamp) {
                    rampColorSmoothedV(d, plans[l], p, loadPart(d, scratch.wp.data() + at + o, rem, 0.0f), K);
                } else {
                    rampColorV(d, L, plans[l], p, K);
                }
                blendLayerV(d, L, K, I, ch, o);
            }
        }
        for (std::size_t o = 0; o < count; o += N) {
            storeOutputV(d, frame, ch, o, std::min(N, count - o), out.rgba + 4 * (begin + local + o));
        }
    }
}

}  // namespace

void ShadeBands(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                std::size_t bandCount, std::size_t width) {
    bool needTangents = false;
    const std::vector<LayerPlan> plans = planLayers(frame, needTangents);
    BandScratch scratch;
    scratch.resize(frame.layers.size(), 2 * width);
    auto chunk = std::make_unique<Chunk>();
    const auto lanes = std::make_unique<LaneLayer>();
    for (std::size_t i = 0; i < bandCount; ++i) {
        shadeOneBand(in, frame, out, plans, needTangents, bands[i], width, scratch, *chunk, *lanes);
    }
}

void ShadeSpan(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, std::size_t begin,
               std::size_t end) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    bool needTangents = false;
    const std::vector<LayerPlan> plans = planLayers(frame, needTangents);
    auto chunk = std::make_unique<Chunk>();
    Chunk& ch = *chunk;
    const auto lanes = std::make_unique<LaneLayer>();
    for (std::size_t start = begin; start < end; start += kChunk) {
        const std::size_t count = std::min(kChunk, end - start);
        prepareChunk(in, frame, needTangents, start, count, ch);
        for (int c = 0; c < 3; ++c) {
            std::fill_n(ch.C[c], kChunk, frame.base[c]);
        }
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            float* aovU = out.u != nullptr ? out.u[i] : nullptr;
            float* aovI = out.intensity != nullptr ? out.intensity[i] : nullptr;
            if (frame.layers[i].curveCount > 0) {
                shadeDrivenLayerChunk(frame, frame.layers[i], plans[i], ch, start, count, aovU, aovI, *lanes);
            } else {
                shadeLayerChunk(frame.layers[i], plans[i], ch, start, count, aovU, aovI);
            }
        }
        for (std::size_t o = 0; o < count; o += N) {
            storeOutputV(d, frame, ch, o, std::min(N, count - o), out.rgba + 4 * (start + o));
        }
    }
}

namespace {

// The sRGB transfer functions of IEC 61966-2-1 (core/color.cpp), vectorised:
// pow(x, y) as exp(y log x), within a few float ulps of std::pow.
HWY_INLINE V transferV(D d, V x, Transfer transfer) {
    if (transfer == Transfer::SrgbToLinear) {
        const V curve = hn::Exp(
            d,
            hn::Mul(hn::Set(d, 2.4f), hn::Log(d, hn::Mul(hn::Add(x, hn::Set(d, 0.055f)), hn::Set(d, 1.0f / 1.055f)))));
        return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.04045f)), hn::Div(x, hn::Set(d, 12.92f)), curve);
    }
    if (transfer == Transfer::LinearToSrgb) {
        const V curve = hn::MulSub(hn::Set(d, 1.055f), hn::Exp(d, hn::Mul(hn::Log(d, x), hn::Set(d, 1.0f / 2.4f))),
                                   hn::Set(d, 0.055f));
        return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.0031308f)), hn::Mul(x, hn::Set(d, 12.92f)), curve);
    }
    return x;
}

}  // namespace

void EncodeSpan(const float* rgba, float* out, int channels, Transfer transfer, bool premultiply, std::size_t begin,
                std::size_t end) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const auto ch = static_cast<std::size_t>(channels);
    for (std::size_t i = begin; i < end; i += N) {
        const std::size_t rem = std::min(N, end - i);
        HWY_ALIGN float in[4 * hn::MaxLanes(D())] = {};
        std::memcpy(in, rgba + 4 * i, 4 * rem * sizeof(float));
        V r, g, b, a;
        hn::LoadInterleaved4(d, in, r, g, b, a);
        r = transferV(d, r, transfer);
        g = transferV(d, g, transfer);
        b = transferV(d, b, transfer);
        if (premultiply) {
            r = hn::Mul(r, a);
            g = hn::Mul(g, a);
            b = hn::Mul(b, a);
        }
        HWY_ALIGN float tmp[4 * hn::MaxLanes(D())];
        float* dst = rem == N ? out + ch * i : tmp;
        if (ch == 4) {
            hn::StoreInterleaved4(r, g, b, a, d, dst);
        } else {
            hn::StoreInterleaved3(r, g, b, d, dst);
        }
        if (rem != N) {
            std::memcpy(out + ch * i, tmp, ch * rem * sizeof(float));
        }
    }
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace primshade::cpu::detail {

HWY_EXPORT(ShadeSpan);
HWY_EXPORT(EncodeSpan);
HWY_EXPORT(ShadeBands);

void shadeBands(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                std::size_t bandCount, std::size_t width) {
    HWY_DYNAMIC_DISPATCH(ShadeBands)(in, frame, out, bands, bandCount, width);
}

void encodeSpan(const float* rgba, float* out, int channels, Transfer transfer, bool premultiply, std::size_t begin,
                std::size_t end) {
    HWY_DYNAMIC_DISPATCH(EncodeSpan)(rgba, out, channels, transfer, premultiply, begin, end);
}

void shadeSpan(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, std::size_t begin,
               std::size_t end) {
    HWY_DYNAMIC_DISPATCH(ShadeSpan)(in, frame, out, begin, end);
}

}  // namespace primshade::cpu::detail
#endif
