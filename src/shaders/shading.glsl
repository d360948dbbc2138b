// The GLSL mirror of include/primshade/core/shading.hpp (SPEC §2, §4, §4b): the same
// functions (same names, same order, same constants); the table at the top of shading.hpp
// lists each step's C++, SIMD kernel and GLSL function and where they may differ. Changes
// go to all three, and tests/gl/shading_test.cpp checks GLSL and C++ agree.
//
// Layers and ramp stops are FrameUniforms::layers and ::stops, either compiled in as
// constants (PRIMSHADE_SPECIALIZED) or uploaded unchanged (std430); in the generic programs
// every loop is bounded by a uniform count (llvmpipe runs every unrolled iteration).

const float kPi = 3.14159265358979;

// The structs of frame.hpp (LayerUniforms, CurveUniform, CurveKeyUniform, RampStopUniform),
// the enumeration constants (kTarget*, kBlend*, kInterpolation*, kRampDomain*, kDriver*)
// and the limits (kMax*): generated from the C++ side by src/gl/prelude.cpp.
#pragma primshade_prelude

#if defined(PRIMSHADE_SPECIALIZED)
// The specialized program (programs.cpp, specializedDefines): the frame itself as
// constants. PRIMSHADE_SPECIALIZED declares `const int uLayerCount`, `const LayerUniforms
// layers[]` and `const RampStopUniform stops[]`, and PRIMSHADE_LAYERS is the layer loop
// unrolled (PRIMSHADE_LAYER(0) ... PRIMSHADE_LAYER(n-1)), so that every parameter is a
// constant the compiler folds into the code: 8 layers at 1080p ran 5x faster on llvmpipe.
PRIMSHADE_SPECIALIZED
#elif defined(PRIMSHADE_STORAGE_BUFFERS)
// Any count: shader storage buffers holding FrameUniforms::layers and ::stops as they are.
layout(std430, binding = 0) readonly restrict buffer LayerBuffer { LayerUniforms layers[]; };
layout(std430, binding = 1) readonly restrict buffer StopBuffer { RampStopUniform stops[]; };
layout(std430, binding = 2) readonly restrict buffer CurveBuffer { CurveUniform curves[]; };
layout(std430, binding = 3) readonly restrict buffer KeyBuffer { CurveKeyUniform keys[]; };
uniform int uLayerCount;  // FrameUniforms::layers.size()
#else
// One program for every frame where the stops fit (renderer.cpp picks it): the same bytes
// in uniform blocks, whose std140 layout equals std430 for these structs (no arrays, vec4
// first). llvmpipe reads a uniform block at a dynamically uniform index as one scalar
// load, but gathers a storage buffer per pixel: 8 layers at 1080p ran 2.6x faster this way.
// The sizes are programs.hpp's kMaxUniform* (stops and keys: 64 KiB each).
layout(std140, binding = 0) uniform LayerBlock { LayerUniforms layers[kMaxUniformLayers]; };
layout(std140, binding = 1) uniform StopBlock { RampStopUniform stops[kMaxUniformStops]; };
layout(std140, binding = 2) uniform CurveBlock { CurveUniform curves[kMaxUniformCurves]; };
layout(std140, binding = 3) uniform KeyBlock { CurveKeyUniform keys[kMaxUniformKeys]; };
uniform int uLayerCount;  // FrameUniforms::layers.size()
#endif

// SPEC §1: the tangent made orthogonal to the unit normal n.
vec3 orthonormalTangent(vec3 n, vec3 t) {
    float tLen = length(t);
    if (tLen > 0.0) {
        t = (1.0 / tLen) * t;
    }
    vec3 tp = t - dot(t, n) * n;
    float len = length(tp);
    if (len >= 1e-4) {
        return (1.0 / len) * tp;
    }
    vec3 axis = abs(n.y) > 0.9999 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
    return normalize(axis - dot(axis, n) * n);
}

// The per-pixel geometry every layer shares.
struct Surface {
    vec3 n;
    vec3 v;
    vec3 t;
    vec3 b;
    float kappa;
    float depth;     // SPEC §6 depth driver value
    float time;      // seconds; drives kDriverTime curves (exported code only, gl/export.hpp)
    float distance;  // camera to scene centre; drives kDriverDistance curves (exported code only)
    vec3 albedo;     // SPEC §4c: a in the blend space (1 without albedo; shade.frag sets it)
};

Surface makeSurface(vec3 n, vec3 v, vec3 t, float kappa) {
    Surface s;
    s.n = normalize(n);
    s.v = v;
    s.t = orthonormalTangent(s.n, t);
    s.b = cross(s.n, s.t);
    s.kappa = kappa;
    s.depth = 0.0;
    s.time = 0.0;
    s.distance = 0.0;
    s.albedo = vec3(1.0);
    return s;
}

// The centre direction d of SPEC §2.
vec3 centreDirection(LayerUniforms L, Surface s, vec3 l) {
    float alpha = L.alpha;
    if (alpha <= 0.0) {
        return s.n;
    }
    vec3 vp = s.v;  // v'
    float lambda = L.anisotropy;
    vec3 lv = l + s.v;
    float lvLen = length(lv);
    if (lambda != 0.0 && lvLen >= 1e-6) {
        vec3 h = (1.0 / lvLen) * lv;
        float eta = 0.5 + 0.5 * dot(l, s.v);
        float S = lambda >= 0.0 ? eta / (1.0 - lambda) + (1.0 - eta)
                                : 1.0 / (eta / (1.0 + lambda) + (1.0 - eta));
        vec3 hp = normalize((S * dot(h, s.t)) * s.t + ((1.0 / S) * dot(h, s.b)) * s.b + dot(h, s.n) * s.n);
        vp = reflect(-l, hp);
    }
    vec3 r = reflect(-vp, s.n);
    vec3 dd = (1.0 - alpha) * s.n + alpha * r;
    float ddLen = length(dd);
    return ddLen < 1e-6 ? s.n : (1.0 / ddLen) * dd;
}

// u of SPEC §2.
float angleFromCentre(LayerUniforms L, Surface s, vec3 l) {
    vec3 d = centreDirection(L, s, l);
    float tauKappa = L.extent + L.enhancement * tanh(s.kappa * L.transition);
    float theta = acos(clamp(dot(d, l), -1.0, 1.0));
    return clamp(theta - tauKappa, 0.0, kPi);
}

// log1p(-x) as SPEC §2 allows where no log1p exists (the C++ reference uses std::log1p,
// the SIMD kernel Highway's Log1p).
// SPEC §3b: u moved toward π by the shadow amount: u' = u + strength s (π - u). The host
// defines PRIMSHADE_SHADOWS and `float shadowAt(int slot)` (s at this pixel for the casting
// layer of that slot) before including this file; without them every layer is fully lit.
float shadowedAngle(LayerUniforms L, float u) {
#ifdef PRIMSHADE_SHADOWS
    if (L.shadowStrength != 0.0 && L.shadowSlot >= 0) {
        return u + L.shadowStrength * shadowAt(L.shadowSlot) * (kPi - u);
    }
#endif
    return u;
}

float log1pNeg(float x) { return x < 1e-4 ? -x * (1.0 + 0.5 * x) : log(1.0 - x); }

// I(u) of SPEC §2, exactly 0 at and beyond c.
float intensity(LayerUniforms L, float u) {
    float s = sin(0.5 * u) / L.sinHalfCutoff;
    if (s >= 1.0 || u >= L.cutoff) {
        return 0.0;
    }
    return exp(L.gamma * log1pNeg(s * s));
}

// p of SPEC §2.
float rampPosition(LayerUniforms L, float u) {
    return clamp(L.rampOffset + L.rampSlope * (u * L.rampScale), 0.0, 1.0);
}

// Stop i (an index into stops[]) of the layer's ramp at this pixel: the stop itself, or
// for a driven ramp (rampKeyWeight > 0) interpolated toward the next key ramp's stop.
float stopPos(LayerUniforms L, int i) {
    if (L.rampKeyWeight == 0.0) {
        return stops[i].pos;
    }
    float a = stops[i].pos;
    return a + (stops[i - L.stopOffset + L.rampKeyNext].pos - a) * L.rampKeyWeight;
}

vec4 stopColor(LayerUniforms L, int i) {
    if (L.rampKeyWeight == 0.0) {
        return stops[i].color;
    }
    vec4 a = stops[i].color;
    return a + (stops[i - L.stopOffset + L.rampKeyNext].color - a) * L.rampKeyWeight;
}

// K(p) of SPEC §2. The search of shading.hpp ("largest i with pos_i <= p") is a
// selection over the stops here, so that every load is at a uniform index (no per-pixel
// gathers) and the loop count is the same for every pixel.
vec4 rampColor(LayerUniforms L, float p) {
    int first = L.stopOffset;
    int last = first + L.stopCount - 1;
    if (p < stopPos(L, first)) {  // at pos_0 itself: the last stop there (docs/SPEC_NOTES.md #3)
        return stopColor(L, first);
    }
    if (p >= stopPos(L, last)) {
        return stopColor(L, last);
    }
    // s0 = stop i, s1 = stop i + 1 for the largest i with pos_i <= p (pos_i <= p < pos_{i+1}).
    vec4 c0 = stopColor(L, first);
    float p0 = stopPos(L, first);
    int second = min(first + 1, last);  // count >= 2 here; min keeps the read in range
    vec4 c1 = stopColor(L, second);
    float p1 = stopPos(L, second);
    for (int j = first + 1; j < last; ++j) {
        if (stopPos(L, j) <= p) {
            c0 = stopColor(L, j);
            p0 = stopPos(L, j);
            c1 = stopColor(L, j + 1);
            p1 = stopPos(L, j + 1);
        }
    }
    if (L.rampInterpolation == kInterpolationConstant) {
        return c0;
    }
    float t = (p - p0) / (p1 - p0);
    if (L.rampInterpolation == kInterpolationSmooth) {
        t = t * t * (3.0 - 2.0 * t);
    }
    return c0 + (c1 - c0) * t;
}

// SPEC §4b edge smoothing: w_u, w_p = |d/dx| + |d/dy| in pixels (coarse derivatives).

// A hard step (γ = 0) spread over the pixel footprint of u.
float smoothedStep(LayerUniforms L, float u, float wu) {
    return clamp((L.cutoff - u) / max(wu, 1e-6) + 0.5, 0.0, 1.0);
}

// I(u), smoothed where γ = 0.
float intensitySmoothed(LayerUniforms L, float u, float wu) {
    return L.gamma == 0.0 ? smoothedStep(L, u, wu) : intensity(L, u);
}

// K(p) of a constant ramp with each jump spread over |p - pos_i| < w_p / 2.
vec4 rampColorSmoothed(LayerUniforms L, float p, float wp) {
    if (L.rampInterpolation != kInterpolationConstant || !(wp > 1e-6)) {
        return rampColor(L, p);
    }
    int first = L.stopOffset;
    vec4 K = stopColor(L, first);
    for (int i = 1; i < L.stopCount; ++i) {
        float t = clamp((p - stopPos(L, first + i)) / wp + 0.5, 0.0, 1.0);
        K += (stopColor(L, first + i) - stopColor(L, first + i - 1)) * t;
    }
    return K;
}

// SPEC §6 per-pixel drivers (layerAtPixel of shading.hpp). A curve at driver value x:
// the segment (largest k with x_k <= x) and the weight toward key k + 1.
void curveSegment(CurveUniform c, float x, out int key, out float t) {
    int first = c.keyOffset;
    int last = first + c.keyCount - 1;
    key = 0;
    t = 0.0;
    if (!(x > keys[first].x)) {
        return;
    }
    if (x >= keys[last].x) {
        key = c.keyCount - 1;
        return;
    }
    for (int j = first + 1; j < last; ++j) {
        if (keys[j].x <= x) {
            key = j - first;
        }
    }
    if (c.interpolation == kInterpolationConstant) {
        return;
    }
    float x0 = keys[first + key].x;
    t = (x - x0) / (keys[first + key + 1].x - x0);
    if (c.interpolation == kInterpolationSmooth) {
        t = t * t * (3.0 - 2.0 * t);
    }
}

float curveValue(CurveUniform c, float x) {
    int key;
    float t;
    curveSegment(c, x, key, t);
    float y0 = keys[c.keyOffset + key].y;
    return t == 0.0 ? y0 : y0 + (keys[c.keyOffset + key + 1].y - y0) * t;
}

// γ of SPEC §2 for f and c in radians (intensityExponent, in float).
float intensityExponent(float falloff, float cutoff) {
    float fEff = max(falloff, 0.01 * kPi / 180.0);
    if (fEff >= cutoff) {
        return 0.0;
    }
    float s = sin(0.5 * fEff) / sin(0.5 * cutoff);
    return log(0.5) / log1pNeg(s * s);
}

// The value of a curve's driver at this pixel: depth or facing n.v, or in exported code
// (gl/export.hpp, frames resolved with FrameContext::frameDriversAsCurves) the frame's
// time, the layer's light_facing l.z or the distance.
float curveDriverValue(int driver, LayerUniforms L, Surface s, float facing) {
    if (driver == kDriverDepth) {
        return s.depth;
    }
    if (driver == kDriverFacing) {
        return facing;
    }
    if (driver == kDriverTime) {
        return s.time;
    }
    return driver == kDriverLightFacing ? L.light.z : s.distance;
}

// The layer at this pixel: every driven field replaced by its curve at the pixel's depth
// or facing n.v; γ, sin(c/2) and 1/c again where c or f is driven.
LayerUniforms layerAtPixel(LayerUniforms L, Surface s) {
    float facing = dot(s.n, s.v);
    bool profile = false;
    for (int i = 0; i < L.curveCount; ++i) {
        CurveUniform c = curves[L.curveOffset + i];
        float x = curveDriverValue(c.driver, L, s, facing);
        if (c.target == kTargetRamp) {
            int key;
            float t;
            curveSegment(c, x, key, t);
            L.stopOffset += key * L.stopCount;
            L.rampKeyNext = L.stopOffset + (t == 0.0 ? 0 : L.stopCount);
            L.rampKeyWeight = t;
            continue;
        }
        float y = curveValue(c, x);
        if (c.target == kTargetSpecularity) {
            L.alpha = y;
        } else if (c.target == kTargetExtent) {
            L.extent = y;
        } else if (c.target == kTargetCutoff) {
            L.cutoff = y;
            profile = true;
        } else if (c.target == kTargetFalloff) {
            L.falloff = y;
            profile = true;
        } else if (c.target == kTargetAnisotropy) {
            L.anisotropy = y;
        } else if (c.target == kTargetEnhancement) {
            L.enhancement = y;
        } else if (c.target == kTargetTransition) {
            L.transition = y;
        } else if (c.target == kTargetOpacity) {
            L.opacity = y;
        } else if (c.target == kTargetTint) {
            L.tint = y;
        }
    }
    if (profile) {
        L.gamma = intensityExponent(L.falloff, L.cutoff);
        L.sinHalfCutoff = sin(0.5 * L.cutoff);
        if (L.rampDomain == kRampDomainCutoff) {
            L.rampScale = 1.0 / L.cutoff;
        }
    }
    return L;
}

// SPEC §4's layer blend, per channel (blendChannel of shading.hpp on rgb).
vec3 blendChannel(int mode, vec3 C, vec3 K, float a) {
    if (mode == kBlendOver) {
        return C * (1.0 - a) + K * a;
    }
    if (mode == kBlendAdd) {
        return C + K * a;
    }
    if (mode == kBlendMultiply) {
        return C * (1.0 - a + a * K);
    }
    if (mode == kBlendScreen) {
        return C + a * (K - C * K);
    }
    if (mode == kBlendLighten) {
        return C + a * (max(C, K) - C);
    }
    if (mode == kBlendDarken) {
        return C + a * (min(C, K) - C);
    }
    return C;
}

// One layer's sample at a shaded point.
struct LayerSample {
    float u;          // radians
    float intensity;  // I(u)
    float rampPos;    // p
    vec4 color;       // K_rgb(p) * light colour, a = I K_a opacity
};

LayerSample shadeLayer(LayerUniforms L, Surface s) {
    vec3 l = L.light.xyz;
    LayerSample o;
    o.u = shadowedAngle(L, angleFromCentre(L, s, l));
    o.intensity = intensity(L, o.u);
    o.rampPos = rampPosition(L, o.u);
    vec4 k = rampColor(L, o.rampPos);
    o.color = vec4(k.rgb * L.lightColor.rgb, o.intensity * k.a * L.opacity);
    return o;
}

// SPEC §4b footprints, exactly as cpu::shade computes them (src/cpu/shade.cpp,
// quadFootprints): per 2x2 quad of GL window pixels (quads at even x and y, i.e. image
// rows paired from the bottom), forward differences from the quad's lower-left pixel,
// dx = f(1,0) - f(0,0) and dy = f(0,1) - f(0,0), each taken only where both pixels are
// covered (else 0), the same footprint |dx| + |dy| for the four pixels.
//
// They are assembled from fine derivatives (per row and per column in every GL 4.5
// implementation) rather than dFdxCoarse/dFdyCoarse, whose choice of row and column is
// the driver's: llvmpipe's coarse derivatives are per row and column (= fine).
struct Quad {
    float qx, qy;          // this pixel's position in its quad, 0 or 1
    bool dxOk, dyOk;       // (0,0) and (1,0) covered; (0,0) and (0,1) covered
};

// `covered`: shaded and inside the image (helper pixels beyond the image are not).
Quad makeQuad(bool covered) {
    Quad q;
    ivec2 pix = ivec2(gl_FragCoord.xy);
    q.qx = float(pix.x & 1);
    q.qy = float(pix.y & 1);
    float c = covered ? 1.0 : 0.0;
    float cx = dFdxFine(c);                   // c(1,qy) - c(0,qy)
    float c0 = c - q.qx * cx;                 // c(0,qy)
    float c00 = c0 - q.qy * dFdyFine(c0);     // c(0,0)
    float c10 = c00 + (cx - q.qy * dFdyFine(cx));
    float cy = dFdyFine(c);                   // c(qx,1) - c(qx,0)
    float c01 = c00 + (cy - q.qx * dFdxFine(cy));
    q.dxOk = c00 > 0.5 && c10 > 0.5;
    q.dyOk = c00 > 0.5 && c01 > 0.5;
    return q;
}

// |∂f/∂x| + |∂f/∂y| of SPEC §4b for f evaluated at every pixel of the quad.
float quadFootprint(float f, Quad q) {
    float h = dFdxFine(f);                    // f(1,qy) - f(0,qy)
    float dx = h - q.qy * dFdyFine(h);        // f(1,0) - f(0,0)
    float k = dFdyFine(f);                    // f(qx,1) - f(qx,0)
    float dy = k - q.qx * dFdxFine(k);        // f(0,1) - f(0,0)
    return (q.dxOk ? abs(dx) : 0.0) + (q.dyOk ? abs(dy) : 0.0);
}

// shadeLayer with SPEC §4b smoothing. Every pixel runs it (derivatives need uniform
// control flow); pixels not shaded take u = π, as their AOVs do.
LayerSample shadeLayerSmoothed(LayerUniforms L, Surface s, bool shaded, Quad q) {
    vec3 l = L.light.xyz;
    LayerSample o;
    o.u = shaded ? shadowedAngle(L, angleFromCentre(L, s, l)) : kPi;
    o.rampPos = rampPosition(L, o.u);
    float wu = quadFootprint(o.u, q);
    float wp = quadFootprint(o.rampPos, q);
    o.intensity = intensitySmoothed(L, o.u, wu);
    vec4 k = rampColorSmoothed(L, o.rampPos, wp);
    o.color = vec4(k.rgb * L.lightColor.rgb, o.intensity * k.a * L.opacity);
    return o;
}

// One layer of SPEC §4's loop: its sample blended over C (the loop body of shading.hpp's
// compositeLayers, a function here so that the specialized program can unroll the loop).
// SPEC §4c tint: K(u) (x the light colour) times (1 - t) + t a, a the pixel's albedo in the
// blend space; t = 0 leaves K as it is (the specialized program folds the test away).
vec3 compositeLayer(vec3 C, LayerUniforms L, Surface s, bool shaded, bool smoothed, Quad q) {
    if (L.curveCount > 0) {
        L = layerAtPixel(L, s);
    }
    // if/else, not ?: (WebGL's GLSL ES rejects the conditional operator on structs).
    LayerSample ls;
    if (smoothed) {
        ls = shadeLayerSmoothed(L, s, shaded, q);
    } else {
        ls = shadeLayer(L, s);
    }
    vec3 K = ls.color.rgb;
    if (L.tint != 0.0) {
        K *= (1.0 - L.tint) + L.tint * s.albedo;
    }
    return blendChannel(L.blend, C, K, ls.color.a);
}

// The composite C of SPEC §4 in the blend space.
// `inImage`: the pixel is inside the image (false for helper pixels beyond it).
vec3 compositeLayers(vec3 base, Surface s, bool shaded, bool smoothed, bool inImage) {
    vec3 C = base;
    Quad q;
    if (smoothed) {
        q = makeQuad(shaded && inImage);
    }
#ifdef PRIMSHADE_SPECIALIZED
    // Constant indices: a loop over the constant array would keep it in memory.
    // PRIMSHADE_FRAME_LAYER(i): layer i for this frame (exported code resolves lights there).
#ifndef PRIMSHADE_FRAME_LAYER
#define PRIMSHADE_FRAME_LAYER(i) layers[i]
#endif
#define PRIMSHADE_LAYER(i) C = compositeLayer(C, PRIMSHADE_FRAME_LAYER(i), s, shaded, smoothed, q);
    PRIMSHADE_LAYERS
#else
    for (int i = 0; i < uLayerCount; ++i) {
        C = compositeLayer(C, layers[i], s, shaded, smoothed, q);
    }
#endif
    return C;
}

// SPEC §4 output for coverage A: opaque background: background (1-A) + C A, alpha 1;
// transparent: straight colour C, alpha A.
vec4 overBackground(vec4 background, bool transparent, vec3 C, float A) {
    if (transparent) {
        return A > 0.0 ? vec4(C, A) : vec4(0.0);
    }
    return vec4(background.rgb * (1.0 - A) + C * A, 1.0);
}
