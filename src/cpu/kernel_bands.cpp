// The passes of the SIMD engine of primshade::cpu: SPEC §2 and §4 over blocks of pixels,
// structure of arrays, Highway vectors with run-time target dispatch. The model itself is
// kernel_steps-inl.h (one template per step, for static and driven layers); the shared
// geometry is kernel_geometry.cpp.
//
// shadeSpan, per chunk of kChunk pixels: (1) prepare the geometry every layer shares;
// (2) composite the layers bottom first (shadeLayer, Pass::Exact); (3) put the result over
// the background and store RGBA. shadeBands (SPEC §4b edge smoothing), per quad band:
// (1) u and p of every layer (Pass::Angles); (2) their footprints per quad; (3) composite
// with smoothed hard steps and constant ramps (Pass::Composite).

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/cpu/kernel_bands.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

#include "src/cpu/kernel.hpp"
#include "src/cpu/kernel_steps-inl.h"

HWY_BEFORE_NAMESPACE();
namespace primshade::cpu::detail::HWY_NAMESPACE {

namespace {

static_assert(kChunk <= kCachePad, "AngleCache pads its driver planes by one chunk");

// Scratch of one band: per layer u and p (then their footprints), coverage, and the
// per-pixel driver values of SPEC §6.
struct BandScratch {
    std::vector<float> u, p, wu, wp, cov, depth, facing;
    std::vector<float> ragged;  // pass 3's last chunk where it ends inside a vector (raggedCopy)
    void resize(std::size_t layers, std::size_t pixels) {
        ragged.resize((4 * layers + 2) * kChunk);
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

// SPEC §3b: the shadow plane of layer L from pixel `start`, or null (no step).
const float* shadowOf(const KernelPlanes& in, const LayerUniforms& L, std::size_t start) {
    if (in.shadow == nullptr || L.shadowSlot < 0 || L.shadowStrength == 0.0f) {
        return nullptr;
    }
    const float* plane = in.shadow[L.shadowSlot];
    return plane != nullptr ? plane + start : nullptr;
}

std::vector<LayerPlan> planLayers(const FrameUniforms& frame, bool& needTangents) {
    std::vector<LayerPlan> plans;
    plans.reserve(frame.layers.size());
    needTangents = false;
    for (const LayerUniforms& L : frame.layers) {
        plans.push_back(planLayer(frame, L));
        needTangents = needTangents || mayBeAnisotropic(plans.back().may);
    }
    return plans;
}

// Where one band's pass 1 writes and passes 2 and 3 read: the band's scratch, or the
// whole image's AngleCache at the band's first pixel; which layers pass 1 computes.
struct BandPlanes {
    float* cov = nullptr;
    float* depth = nullptr;
    float* facing = nullptr;
    std::vector<float*> u, p;
    const std::vector<char>* recompute = nullptr;  // null: every layer
    bool geometry = true;                          // pass 1 writes cov, depth and facing
};

BandPlanes scratchPlanes(BandScratch& scratch, std::size_t layers, std::size_t pixels) {
    BandPlanes b;
    b.cov = scratch.cov.data();
    b.depth = scratch.depth.data();
    b.facing = scratch.facing.data();
    for (std::size_t l = 0; l < layers; ++l) {
        b.u.push_back(scratch.u.data() + l * pixels);
        b.p.push_back(scratch.p.data() + l * pixels);
    }
    return b;
}

void shadeOneBand(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out,
                  const std::vector<LayerPlan>& plans, bool needTangents, const Band& band, std::size_t width,
                  BandScratch& scratch, const BandPlanes& at, Chunk& ch, Lanes& lanes) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    const std::size_t layers = frame.layers.size();
    const std::size_t rows = band.rows;
    const std::size_t pixels = rows * width;
    const std::size_t begin = band.firstRow * width;
    const auto computes = [&](std::size_t l) { return at.recompute == nullptr || (*at.recompute)[l] != 0; };
    bool anyLayer = false;
    for (std::size_t l = 0; l < layers; ++l) {
        anyLayer = anyLayer || computes(l);
    }

    // Pass 1: exact u and p per layer (u = π, p = p(π) where not shaded), AOVs.
    for (std::size_t local = 0; local < pixels && (anyLayer || at.geometry); local += kChunk) {
        const std::size_t count = std::min(kChunk, pixels - local);
        prepareChunk(in, frame, needTangents, begin + local, count, ch);
        lanes.newChunk();
        if (at.geometry) {
            // The chunk's `count` values only: in the AngleCache the next pixels are another
            // band's, which another thread may have written already. The lanes past `count`
            // that pass 3 loads (whole vectors, read from the planes' padding or the next
            // pixels) are computed and never stored.
            std::memcpy(at.cov + local, ch.cov, count * sizeof(float));
            if (frame.needsDepth) {
                std::memcpy(at.depth + local, ch.depth, count * sizeof(float));
            }
            if (frame.needsFacing) {
                std::memcpy(at.facing + local, ch.facing, count * sizeof(float));
            }
        }
        for (std::size_t l = 0; l < layers; ++l) {
            if (!computes(l)) {
                continue;
            }
            LayerIo io;
            io.depth = frame.needsDepth ? ch.depth : nullptr;
            io.facing = frame.needsFacing ? ch.facing : nullptr;
            io.u = at.u[l] + local;
            io.p = at.p[l] + local;
            io.shadow = shadowOf(in, frame.layers[l], begin + local);
            if (out.u != nullptr) {
                io.aovU = out.u[l] + begin + local;
                io.aovI = out.intensity[l] + begin + local;
            }
            shadeLayer<Pass::Angles>(frame, frame.layers[l], plans[l], lanes, ch, count, io);
        }
    }
    // Pass 2: footprints per quad, where pass 3 reads them: u's where γ may be 0 (a hard
    // step; per pixel where c or f is driven), the ramp position's for a constant ramp.
    for (std::size_t l = 0; l < layers; ++l) {
        const LayerUniforms& L = frame.layers[l];
        if (plans[l].may.hardStep.some) {
            detail::quadFootprints(at.u[l], at.cov, rows, width, scratch.wu.data() + l * pixels);
        }
        if (static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant) {
            detail::quadFootprints(at.p[l], at.cov, rows, width, scratch.wp.data() + l * pixels);
        }
    }
    // Pass 3: composite with smoothed hard steps and constant ramps.
    for (std::size_t local = 0; local < pixels; local += kChunk) {
        const std::size_t count = std::min(kChunk, pixels - local);
        std::fill_n(ch.cov, kChunk, 0.0f);
        std::memcpy(ch.cov, at.cov + local, count * sizeof(float));
        if (frame.needsAlbedo) {  // read again (pass 1's chunk is gone)
            prepareAlbedo(in, frame, begin + local, count, ch);
        }
        // A chunk that ends inside a vector: the layers load whole vectors, and past the
        // band's last pixel lie the end of the scratch planes or, in an AngleCache, the next
        // band's pixels, which another thread may be writing. Its values are read from a copy
        // padded with zeros (the lanes past `count` are computed and never stored).
        const bool ragged = count % N != 0;
        float* spare = scratch.ragged.data();
        const auto readable = [&](float* plane) -> float* {
            if (plane == nullptr || !ragged) {
                return plane;
            }
            float* copy = spare;
            spare += kChunk;
            std::memcpy(copy, plane, count * sizeof(float));
            std::fill(copy + count, copy + kChunk, 0.0f);
            return copy;
        };
        const float* depth = readable(frame.needsDepth ? at.depth + local : nullptr);
        const float* facing = readable(frame.needsFacing ? at.facing + local : nullptr);
        startCompositeV(frame, ch);
        lanes.newChunk();
        for (std::size_t l = 0; l < layers; ++l) {
            const std::size_t w = l * pixels + local;
            LayerIo io;
            io.depth = depth;
            io.facing = facing;
            io.u = readable(at.u[l] + local);
            io.p = readable(at.p[l] + local);
            io.wu = readable(scratch.wu.data() + w);
            io.wp = readable(scratch.wp.data() + w);
            shadeLayer<Pass::Composite>(frame, frame.layers[l], plans[l], lanes, ch, count, io);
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
    const auto lanes = std::make_unique<Lanes>();
    const BandPlanes at = scratchPlanes(scratch, frame.layers.size(), 2 * width);
    for (std::size_t i = 0; i < bandCount; ++i) {
        shadeOneBand(in, frame, out, plans, needTangents, bands[i], width, scratch, at, *chunk, *lanes);
    }
}

void ShadeBandsCached(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                      std::size_t bandCount, std::size_t width, AngleCache& cache, const std::vector<char>& recompute,
                      bool geometry) {
    bool needTangents = false;
    const std::vector<LayerPlan> plans = planLayers(frame, needTangents);
    BandScratch scratch;  // the footprints
    scratch.resize(frame.layers.size(), 2 * width);
    auto chunk = std::make_unique<Chunk>();
    const auto lanes = std::make_unique<Lanes>();
    const std::size_t layers = frame.layers.size();
    BandPlanes at;
    at.recompute = &recompute;
    at.geometry = geometry;
    at.u.assign(layers, nullptr);
    at.p.assign(layers, nullptr);
    for (std::size_t i = 0; i < bandCount; ++i) {
        const std::size_t begin = bands[i].firstRow * width;
        at.cov = cache.cov.data() + begin;
        at.depth = frame.needsDepth ? cache.depth.data() + begin : nullptr;
        at.facing = frame.needsFacing ? cache.facing.data() + begin : nullptr;
        for (std::size_t l = 0; l < layers; ++l) {
            at.u[l] = cache.u[l].data() + begin;
            at.p[l] = cache.p[l].data() + begin;
        }
        shadeOneBand(in, frame, out, plans, needTangents, bands[i], width, scratch, at, *chunk, *lanes);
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
    const auto lanes = std::make_unique<Lanes>();
    for (std::size_t start = begin; start < end; start += kChunk) {
        const std::size_t count = std::min(kChunk, end - start);
        prepareChunk(in, frame, needTangents, start, count, ch);
        startCompositeV(frame, ch);
        lanes->newChunk();
        for (std::size_t l = 0; l < frame.layers.size(); ++l) {
            LayerIo io;
            io.depth = frame.needsDepth ? ch.depth : nullptr;
            io.facing = frame.needsFacing ? ch.facing : nullptr;
            io.shadow = shadowOf(in, frame.layers[l], start);
            if (out.u != nullptr) {
                io.aovU = out.u[l] + start;
            }
            if (out.intensity != nullptr) {
                io.aovI = out.intensity[l] + start;
            }
            shadeLayer<Pass::Exact>(frame, frame.layers[l], plans[l], *lanes, ch, count, io);
        }
        for (std::size_t o = 0; o < count; o += N) {
            storeOutputV(d, frame, ch, o, std::min(N, count - o), out.rgba + 4 * (start + o));
        }
    }
}

// The per-lane γ of a driven layer (intensityExponentV) over arrays, for the tests.
void IntensityExponents(const float* falloff, const float* cutoff, float* gamma, std::size_t count) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    for (std::size_t i = 0; i < count; i += N) {
        const std::size_t rem = std::min(N, count - i);
        const V f = loadPart(d, falloff + i, rem, 1.0f);
        const V c = loadPart(d, cutoff + i, rem, 1.0f);
        const V fEff = effectiveFalloffV(d, f);
        const V sinHalfC = sinHalf(d, c);
        storePart(d, intensityExponentV(d, fEff, sinHalf(d, fEff), c, sinHalfC, reciprocalV(d, sinHalfC)), gamma + i,
                  rem);
    }
}

void KernelFunctionV(KernelFunction function, const float* x, float* y, std::size_t count) {
    const D d;
    const std::size_t N = hn::Lanes(d);
    for (std::size_t i = 0; i < count; i += N) {
        const std::size_t rem = std::min(N, count - i);
        const V v = loadPart(d, x + i, rem, 0.0f);
        V r = v;
        switch (function) {
            case KernelFunction::Acos: r = acosV(d, v); break;
            case KernelFunction::Log1pNeg: r = log1pNegV(d, v); break;
            case KernelFunction::ExpNeg: r = expNegV(d, v); break;
            case KernelFunction::Tanh: r = tanhV(d, v); break;
            case KernelFunction::Rsqrt:
                r = rsqrtV(d, hn::IfThenElse(hn::Gt(v, hn::Zero(d)), v, hn::Set(d, 1.0f)));
                break;
            case KernelFunction::Reciprocal:
                r = reciprocalV(d, hn::IfThenElse(hn::Eq(v, hn::Zero(d)), hn::Set(d, 1.0f), v));
                break;
        }
        storePart(d, r, y + i, rem);
    }
}

}  // namespace primshade::cpu::detail::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace primshade::cpu::detail {

HWY_EXPORT(ShadeSpan);
HWY_EXPORT(ShadeBands);
HWY_EXPORT(ShadeBandsCached);
HWY_EXPORT(IntensityExponents);
HWY_EXPORT(KernelFunctionV);

void shadeBands(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                std::size_t bandCount, std::size_t width) {
    HWY_DYNAMIC_DISPATCH(ShadeBands)(in, frame, out, bands, bandCount, width);
}

void shadeBandsCached(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, const Band* bands,
                      std::size_t bandCount, std::size_t width, AngleCache& cache, const std::vector<char>& recompute,
                      bool geometry) {
    HWY_DYNAMIC_DISPATCH(ShadeBandsCached)(in, frame, out, bands, bandCount, width, cache, recompute, geometry);
}

void shadeSpan(const KernelPlanes& in, const FrameUniforms& frame, const KernelOutputs& out, std::size_t begin,
               std::size_t end) {
    HWY_DYNAMIC_DISPATCH(ShadeSpan)(in, frame, out, begin, end);
}

void intensityExponents(const float* falloff, const float* cutoff, float* gamma, std::size_t count) {
    HWY_DYNAMIC_DISPATCH(IntensityExponents)(falloff, cutoff, gamma, count);
}

void kernelFunction(KernelFunction function, const float* x, float* y, std::size_t count) {
    HWY_DYNAMIC_DISPATCH(KernelFunctionV)(function, x, y, count);
}

}  // namespace primshade::cpu::detail
#endif
