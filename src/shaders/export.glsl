// The text of `primshade export glsl` (gl/export.hpp, src/gl/export.cpp): shading.glsl with
// an entry point that a host's own fragment shader calls. No #version: the exporter resolves
// the preprocessor branches on PRIMSHADE_SPECIALIZED (the style inlined as constants; else
// the generic program of shading.glsl's uniform blocks, filled by the host), PRIMSHADE_SMOOTH
// (SPEC §4b) and PRIMSHADE_ES (GLSL ES 3.00), and fills the PRIMSHADE_SPECIALIZED,
// PRIMSHADE_LAYERS and PRIMSHADE_EXPORT_FRAME lines. Branches on other names (the host's
// PRIMSHADE_ORTHOGRAPHIC) stay in the text.
#ifdef PRIMSHADE_ES
// GLSL ES 3.00 has only dFdx and dFdy (fine or coarse is the driver's; fine on llvmpipe,
// ANGLE and most GPUs): SPEC §4b's quads are then exact where they are fine.
#define dFdxFine dFdx
#define dFdyFine dFdy
#endif
#include "shading.glsl"

// SPEC §3 light angles (degrees): azimuth turns about +Y from +Z toward +X, elevation rises
// from the XZ plane toward +Y.
vec3 primshade_lightFromAngles(float azimuthDeg, float elevationDeg) {
    float az = radians(azimuthDeg);
    float el = radians(elevationDeg);
    return vec3(sin(az) * cos(el), sin(el), cos(az) * cos(el));
}

// SPEC §3 anchors, as core's solveAnchorLight (anchor.cpp): the light that puts the layer's
// centre on a view-space point with normal n, view v and tangent t: l = d with λ = 0, then
// up to 60 damped steps l <- normalize(l + d(l)) with the real λ until the angle between
// d(l) and l is below 1e-4 (the best l seen).
float primshade_angleBetween(vec3 a, vec3 b) { return atan(length(cross(a, b)), dot(a, b)); }

vec3 primshade_anchorLight(LayerUniforms L, vec3 n, vec3 v, vec3 t) {
    Surface s = makeSurface(n, v, t, 0.0);
    float lambda = L.anisotropy;
    L.anisotropy = 0.0;
    vec3 l = centreDirection(L, s, s.n);
    L.anisotropy = lambda;
    vec3 best = l;
    float bestAngle = primshade_angleBetween(centreDirection(L, s, l), l);
    for (int step = 1; step <= 60 && !(bestAngle < 1e-4); ++step) {
        vec3 sum = l + centreDirection(L, s, l);
        if (!(length(sum) > 1e-12)) {
            break;  // d = -l: no damped step exists
        }
        l = normalize(sum);
        float angle = primshade_angleBetween(centreDirection(L, s, l), l);
        if (angle < bestAngle) {
            best = l;
            bestAngle = angle;
        }
    }
    return best;
}

// The view-space view vector at a view-space point.
vec3 primshade_viewAt(vec3 p) {
#ifdef PRIMSHADE_ORTHOGRAPHIC
    return vec3(0.0, 0.0, 1.0);
#else
    return normalize(-p);
#endif
}

// The sRGB decoding of color.hpp (IEC 61966-2-1, the same formula above 1).
float primshade_srgbToLinear(float e) {
    return e <= 0.04045 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
}

// A blend-space colour (FrameUniforms::blendSpace) as linear light.
vec3 primshade_toLinear(vec3 c, int blendSpace) {
    if (blendSpace == kBlendSpaceLinear) {
        return c;
    }
    return vec3(primshade_srgbToLinear(c.r), primshade_srgbToLinear(c.g), primshade_srgbToLinear(c.b));
}

#ifdef PRIMSHADE_SPECIALIZED
// The frame: primshade_base, _background, _transparent, _blendSpace, _curvatureScale,
// _needsDepth, _depthNear, _depthScale and _distance as constants (or, where the host must
// give them, uniforms), and frameLayer<i>(Surface) for layers whose light moves per frame.
PRIMSHADE_EXPORT_FRAME
#else
// The generic program: FrameUniforms of core/frame.hpp, uploaded by the host (the JSON of
// `export glsl --uniforms` describes every block, field and uniform).
uniform vec4 primshade_base;           // FrameUniforms::base, rgb in the blend space
uniform vec4 primshade_background;     // FrameUniforms::background, rgba in the blend space
uniform int primshade_transparent;     // 1: transparent background
uniform int primshade_blendSpace;      // kBlendSpaceSrgb or kBlendSpaceLinear
uniform float primshade_curvatureScale;
uniform int primshade_needsDepth;      // some layer has a depth-driven curve
uniform float primshade_depthNear;     // SPEC §6 depth = clamp((-P.z - near) * scale, 0, 1)
uniform float primshade_depthScale;    // 1 / (far - near)
uniform float primshade_distance;      // camera to scene centre (kDriverDistance curves)
#endif

// The style at one fragment (SPEC §2 to §4b). position, normal, tangent: view space
// (camera at the origin looking down -Z); normal any length (0: not shaded, the
// background); tangent any length, 0 = unknown; curvature: κ of SPEC §5 before the style's
// scale (0 when the host has none); time: seconds. Returns linear RGB and straight alpha:
// (colour, 1) where shaded, else the background (alpha 0 when transparent). Uses
// derivatives (SPEC §4b): call it in uniform control flow, from a fragment shader.
vec4 primshade_shade(vec3 position, vec3 normal, vec3 tangent, float curvature, float time) {
    bool shaded = dot(normal, normal) > 1e-12;  // |N| > 1e-6
#ifdef PRIMSHADE_ORTHOGRAPHIC
    vec3 v = vec3(0.0, 0.0, 1.0);
#else
    vec3 v = shaded ? normalize(-position) : vec3(0.0, 0.0, 1.0);
#endif
    Surface s = makeSurface(shaded ? normal : vec3(0.0, 0.0, 1.0), v, tangent, curvature * primshade_curvatureScale);
    s.time = time;
    s.distance = primshade_distance;
    if (primshade_needsDepth != 0) {
        s.depth = clamp((-position.z - primshade_depthNear) * primshade_depthScale, 0.0, 1.0);
    }
#ifdef PRIMSHADE_SMOOTH
    vec3 C = compositeLayers(primshade_base.rgb, s, shaded, true, true);
#else
    vec3 C = compositeLayers(primshade_base.rgb, s, shaded, false, true);
#endif
    if (!shaded) {
        return primshade_transparent != 0 ? vec4(0.0)
                                          : vec4(primshade_toLinear(primshade_background.rgb, primshade_blendSpace), 1.0);
    }
    return vec4(primshade_toLinear(C, primshade_blendSpace), 1.0);
}
