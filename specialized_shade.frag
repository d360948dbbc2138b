#version 450 core
#define PRIMSHADE_SPECIALIZED const int uLayerCount = 6; const LayerUniforms layers[6] = LayerUniforms[](LayerUniforms(vec4(-0.388262421, 0.845262468, 0.367128909, 0.0), vec4(0.0646598712, 0.298118621, 0.213557363, 0.0), 0.956953049, 0.0, 0.926778674, 0.457207084, 0.0, 0.0, -0.296709329, 0.0985646993, 0.446982563, 0.0, 1.0, 0.318309873, 2, 0, 1, 0, 0, 0, 0, 0.811854899, 1, 0, 0.0, 0), LayerUniforms(vec4(0.923994005, 0.187693894, 0.333175689, 0.0), vec4(0.773364902, 0.549835145, 0.149804249, 0.0), 0.3787058, 0.0, 2.6171782, 0.0, 0.419246733, 0.00288036582, 2.75265288, 0.942565441, 0.965820193, 0.0, 1.0, 0.382090896, 0, 1, 5, 0, 1, 0, 0, 2.66630769, 0, 1, 0.0, 0), LayerUniforms(vec4(0.186392918, 0.562066615, 0.805815637, 0.0), vec4(0.254084706, 0.137064889, 0.156570047, 0.0), 0.0, 0.418453962, 2.17459321, 0.436448246, -0.867514312, 0.0, -4.19840002, 0.241091862, 0.885373414, 0.0, 1.0, 0.318309873, 3, 6, 5, 0, 2, 0, 0, 1.82086718, 1, 6, 0.0, 0), LayerUniforms(vec4(0.572166264, -0.686071098, 0.449368656, 0.0), vec4(0.377735376, 0.676266372, 0.151557237, 0.0), 0.0, 0.0, 1.53118992, 1.47681642, 0.0, 0.0, -6.96578217, 0.808131695, 0.692966044, 0.0, 1.0, 0.653086841, 4, 11, 2, 1, 3, 0, 0, 0.875986159, 0, 11, 0.0, 0), LayerUniforms(vec4(-0.754171014, -0.572127044, 0.322330147, 0.0), vec4(0.882228255, 0.675398946, 0.199979693, 0.0), 0.740249634, 0.0, 2.20816016, 0.0, 0.0, -0.403856069, 1.34832036, 0.896938264, 0.893050671, 0.0, 1.0, 0.45286569, 2, 13, 5, 0, 4, 0, 0, 2.27240038, 0, 13, 0.0, 0), LayerUniforms(vec4(-0.0146659976, 0.616725862, 0.787041366, 0.0), vec4(0.510525763, 0.0915366262, 0.934911013, 0.0), 1.0, 0.0710887387, 0.238578111, 1.37303293, 0.785580695, 0.0, -2.64623523, 0.37270838, 0.119006343, 0.0, 0.886951268, 4.19149923, 3, 18, 3, 1, 5, 0, 0, 0.149992451, 0, 18, 0.0, 0)); const RampStopUniform stops[21] = RampStopUniform[](RampStopUniform(vec4(0.133915991, 0.611267269, 0.253880203, 0.398324311), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.429056436, 0.488583744, 0.12735872, 1.0), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0107939383, 0.901784062, 0.472293347, 1.0), 0.155789927, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0454902686, 0.447833419, 0.477152765, 1.0), 0.534897268, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.152182579, 0.0138531998, 0.494252205, 1.0), 0.546813786, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.557018995, 0.100144513, 0.589583158, 1.0), 0.635179162, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0390216932, 0.334973186, 0.164788038, 0.457498997), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.394105166, 0.0975340605, 0.56027168, 1.0), 0.0146463644, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.366285205, 0.103500478, 0.151416183, 0.392976582), 0.182121947, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.123910323, 0.580147803, 0.0786930248, 0.503213048), 0.309139192, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.215557888, 0.00281378068, 0.26361236, 1.0), 0.693683028, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0204733498, 0.102770321, 0.0335440971, 1.0), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0949730054, 0.266946256, 0.0223534051, 1.0), 0.0215011165, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.569760859, 0.546012521, 0.0393354669, 1.0), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0328107476, 0.368691474, 0.232387945, 0.913966775), 0.391647309, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.976014972, 0.0136120524, 0.77572614, 0.232377931), 0.637101948, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.0986315608, 0.000146207836, 0.490727425, 1.0), 0.755625188, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.158557177, 0.228175953, 0.00847660005, 1.0), 1.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.81778419, 0.0020148803, 0.310240209, 0.443255842), 0.0, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.148237154, 0.0370659344, 0.569803834, 1.0), 0.214578852, 0.0, 0.0, 0.0), RampStopUniform(vec4(0.257704228, 0.799896896, 0.960943758, 1.0), 0.420657843, 0.0, 0.0, 0.0)); const CurveUniform curves[1] = CurveUniform[](CurveUniform(0, 0, 0, 0, 0, 0, 0, 0)); const CurveKeyUniform keys[1] = CurveKeyUniform[](CurveKeyUniform(0.0, 0.0, 0.0, 0.0));
#define PRIMSHADE_LAYERS PRIMSHADE_LAYER(0) PRIMSHADE_LAYER(1) PRIMSHADE_LAYER(2) PRIMSHADE_LAYER(3) PRIMSHADE_LAYER(4) PRIMSHADE_LAYER(5)
// The shading pass: the style of shading.glsl on the packed G-buffer of packing.glsl.
// Output: RGBA in the style's blend space (what cpu::shade's ShadedImage::color holds).
// Defining PRIMSHADE_SMOOTH selects the SPEC §4b edge-smoothed variant.
// ---- begin packing.glsl
// The packed G-buffer the shading pass reads: two RGBA32F texels per pixel.
//
//   texel 0: octahedral n (xy), octahedral v (zw)          view space, unit vectors
//   texel 1: octahedral t (xy, or kNoTangent), A (z), κ (w)
//
// A is 0 where the pixel is not shaded (SPEC §4: coverage 0 or |N| <= 1e-6), so the
// shading pass tests A > 0 only. v is normalize(-P) (perspective) or (0,0,1)
// (orthographic), so P itself is not needed for shading; the view position is kept in a
// third target for read-back and screen curvature only.

// Octahedral encoding of a unit vector to [-1, 1]^2 (Meyer et al., "On floating-point
// normal vectors", 2010).
vec2 octEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.xy;
    if (n.z < 0.0) {
        e = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    }
    return e;
}

// The unit vector of an octahedral code.
vec3 octDecode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

// Marks "no tangent" (T = 0) in texel 1: outside the octahedral domain.
const float kNoTangent = 4.0;
// ---- end packing.glsl
// ---- begin shading.glsl
// The GLSL mirror of include/primshade/core/shading.hpp (SPEC §2, §4, §4b): the same
// functions in the same order with the same constants. Changes go to both files, and
// tests/gl/gl_shading_test.cpp checks the two agree.
//
// Layers and ramp stops are FrameUniforms::layers and ::stops, either compiled in as
// constants (PRIMSHADE_SPECIALIZED) or uploaded unchanged (std430); in the generic programs
// every loop is bounded by a uniform count (llvmpipe runs every unrolled iteration).

const float kPi = 3.14159265358979;

// BlendMode and Interpolation of include/primshade/core/style.hpp and param.hpp.
const int kBlendOver = 0;
const int kBlendAdd = 1;
const int kBlendMultiply = 2;
const int kBlendScreen = 3;
const int kBlendLighten = 4;
const int kBlendDarken = 5;
const int kInterpolationLinear = 0;
const int kInterpolationSmooth = 1;
const int kInterpolationConstant = 2;

// LayerUniforms of frame.hpp: angles in radians, vectors unit length in view space.
struct LayerUniforms {
    vec4 light;       // l (xyz)
    vec4 lightColor;  // rgb in blend space
    float alpha;      // α, specularity
    float extent;     // τ
    float cutoff;     // c
    float gamma;      // γ; 0 = hard step at c
    float anisotropy; // λ
    float enhancement;// μ
    float transition; // χ
    float opacity;
    float sinHalfCutoff;
    float rampOffset;
    float rampSlope;
    float rampScale;
    int blend;
    int stopOffset;
    int stopCount;
    int rampInterpolation;
    int sourceIndex;
    int curveOffset;   // per-pixel curves (SPEC §6): curves[curveOffset .. + curveCount)
    int curveCount;    // 0: a static layer
    float falloff;     // f (per-pixel γ)
    int rampDomain;    // 0 cutoff, 1 full
    int rampKeyNext;   // a driven ramp at this pixel: the next key ramp's first stop
    float rampKeyWeight;  // ... and the weight toward it (0: the stops at stopOffset)
    int pad0;
};

// CurveUniform and CurveKeyUniform of frame.hpp.
struct CurveUniform {
    int target;         // CurveTarget
    int driver;         // 0 depth, 1 facing
    int interpolation;
    int keyOffset;
    int keyCount;
    int pad0;
    int pad1;
    int pad2;
};

struct CurveKeyUniform {
    float x;
    float y;
    float pad0;
    float pad1;
};

const int kTargetSpecularity = 0;
const int kTargetExtent = 1;
const int kTargetCutoff = 2;
const int kTargetFalloff = 3;
const int kTargetAnisotropy = 4;
const int kTargetEnhancement = 5;
const int kTargetTransition = 6;
const int kTargetOpacity = 7;
const int kTargetRamp = 8;

// RampStopUniform of frame.hpp.
struct RampStopUniform {
    vec4 color;  // rgb in blend space, a = stop alpha
    float pos;
    float pad0;
    float pad1;
    float pad2;
};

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
const int kMaxLayers = 64;           // limits.hpp kMaxLayers
const int kMaxUniformStops = 2048;   // 64 KiB, GL_MAX_UNIFORM_BLOCK_SIZE's minimum is 16 KiB
layout(std140, binding = 0) uniform LayerBlock { LayerUniforms layers[kMaxLayers]; };
layout(std140, binding = 1) uniform StopBlock { RampStopUniform stops[kMaxUniformStops]; };
const int kMaxUniformCurves = 576;   // 64 layers x 9 driven fields
const int kMaxUniformKeys = 4096;    // 64 KiB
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
    float depth;  // SPEC §6 depth driver value
};

Surface makeSurface(vec3 n, vec3 v, vec3 t, float kappa) {
    Surface s;
    s.n = normalize(n);
    s.v = v;
    s.t = orthonormalTangent(s.n, t);
    s.b = cross(s.n, s.t);
    s.kappa = kappa;
    s.depth = 0.0;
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

// log1p(-x) as SPEC §2 allows where no log1p exists.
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

// The layer at this pixel: every driven field replaced by its curve at the pixel's depth
// or facing n.v; γ, sin(c/2) and 1/c again where c or f is driven.
LayerUniforms layerAtPixel(LayerUniforms L, Surface s) {
    float facing = dot(s.n, s.v);
    bool profile = false;
    for (int i = 0; i < L.curveCount; ++i) {
        CurveUniform c = curves[L.curveOffset + i];
        float x = c.driver == 0 ? s.depth : facing;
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
        }
    }
    if (profile) {
        L.gamma = intensityExponent(L.falloff, L.cutoff);
        L.sinHalfCutoff = sin(0.5 * L.cutoff);
        if (L.rampDomain == 0) {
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
    o.u = angleFromCentre(L, s, l);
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
    o.u = shaded ? angleFromCentre(L, s, l) : kPi;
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
vec3 compositeLayer(vec3 C, LayerUniforms L, Surface s, bool shaded, bool smoothed, Quad q) {
    if (L.curveCount > 0) {
        L = layerAtPixel(L, s);
    }
    LayerSample ls = smoothed ? shadeLayerSmoothed(L, s, shaded, q) : shadeLayer(L, s);
    return blendChannel(L.blend, C, ls.color.rgb, ls.color.a);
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
#define PRIMSHADE_LAYER(i) C = compositeLayer(C, layers[i], s, shaded, smoothed, q);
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
// ---- end shading.glsl

layout(binding = 0) uniform sampler2D uNormalView;    // texel 0
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1
layout(binding = 2) uniform sampler2D uPosition;      // view-space P (the depth driver)
uniform int uNeedsDepth;   // FrameUniforms::needsDepth
uniform float uDepthNear;  // FrameUniforms::depthNear
uniform float uDepthScale; // FrameUniforms::depthScale

uniform vec4 uBase;        // rgb in blend space
uniform vec4 uBackground;  // rgba in blend space
uniform int uTransparent;  // 1: transparent background
uniform float uCurvatureScale;

layout(location = 0) out vec4 outColor;

void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    bool inImage = all(lessThan(q, textureSize(uNormalView, 0)));
    q = min(q, textureSize(uNormalView, 0) - 1);  // helper pixels beyond the image
    vec4 t0 = texelFetch(uNormalView, q, 0);
    vec4 t1 = texelFetch(uTangentCover, q, 0);
    float A = t1.z;
    bool shaded = A > 0.0;
    vec3 T = t1.x > 2.0 ? vec3(0.0) : octDecode(t1.xy);
    Surface s = makeSurface(octDecode(t0.xy), octDecode(t0.zw), T, t1.w * uCurvatureScale);
    if (uNeedsDepth != 0) {
        s.depth = clamp((-texelFetch(uPosition, q, 0).z - uDepthNear) * uDepthScale, 0.0, 1.0);
    }
#ifdef PRIMSHADE_SMOOTH
    vec3 C = compositeLayers(uBase.rgb, s, shaded, true, inImage);
#else
    vec3 C = compositeLayers(uBase.rgb, s, shaded, false, inImage);
#endif
    outColor = shaded ? overBackground(uBackground, uTransparent != 0, C, A)
                      : overBackground(uBackground, uTransparent != 0, vec3(0.0), 0.0);
}
