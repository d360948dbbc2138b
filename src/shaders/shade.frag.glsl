#version 450 core
// The shading pass: the style of shading.glsl on the packed G-buffer of packing.glsl.
// Output: RGBA in the style's blend space (what cpu::shade's ShadedImage::color holds).
// Defining PRIMSHADE_SMOOTH selects the SPEC §4b edge-smoothed variant.
#include "packing.glsl"

#if defined(PRIMSHADE_SHADOWS) && defined(PRIMSHADE_SHADOW_MAPS)
// SPEC §3b: s per casting layer looked up here, in the shading pass, from the layer's shadow
// map at this pixel's point (no pass of its own). PRIMSHADE_SHADOW_SOFT_SLOTS: bit k set where
// slot k's light is soft (a constant in the specialized program and in the program for
// frames whose lights are all hard, so that only the code a light needs is run).
#include "shadow_lookup.glsl"
#ifndef PRIMSHADE_SHADOW_SOFT_SLOTS
uniform uint uShadowSoftSlots;
#define PRIMSHADE_SHADOW_SOFT_SLOTS uShadowSoftSlots
#endif
#ifdef PRIMSHADE_SHADOW_ENTRIES
const int kShadowEntry[] = int[](PRIMSHADE_SHADOW_ENTRIES);  // slots of one light look it up once
#define PRIMSHADE_SHADOW_ENTRY(slot) kShadowEntry[slot]
#else
uniform int uShadowEntry[kMaxShadowSlots];
#define PRIMSHADE_SHADOW_ENTRY(slot) uShadowEntry[slot]
#endif
vec3 gShadowPoint = vec3(0.0);   // this pixel's view-space P and n, and whether it is covered (set in main)
vec3 gShadowNormal = vec3(0.0, 0.0, 1.0);
bool gShadowCovered = false;
float shadowAt(int slot) {
    bool soft = ((PRIMSHADE_SHADOW_SOFT_SLOTS >> uint(slot)) & 1u) != 0u;
    return shadowAmount(PRIMSHADE_SHADOW_ENTRY(slot), gShadowPoint, gShadowNormal, soft, gShadowCovered);
}
#elif defined(PRIMSHADE_SHADOWS)
// SPEC §3b: s per casting layer at this pixel from the amounts texture (an external
// G-buffer's S<i>, or shadow_resolve.frag's for frames of more casting layers than the
// lookup takes), slot k in channel k % 4 of array layer k / 4.
layout(binding = 6) uniform sampler2DArray uShadows;
float shadowAt(int slot) {
    ivec2 q = min(ivec2(gl_FragCoord.xy), textureSize(uShadows, 0).xy - 1);
    return texelFetch(uShadows, ivec3(q, slot / 4), 0)[slot % 4];
}
#endif

#include "shading.glsl"

layout(binding = 0) uniform sampler2D uNormalView;    // texel 0
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1
layout(binding = 2) uniform sampler2D uPosition;      // view-space P (the depth driver)
uniform int uNeedsDepth;   // FrameUniforms::needsDepth
uniform float uDepthNear;  // FrameUniforms::depthNear
uniform float uDepthScale; // FrameUniforms::depthScale

// SPEC §4c: albedo (linear rgb) and material index of the G-buffer, the style's use of it,
// and the per-material passes (renderer.cpp, Renderer::renderShading of a FrameSet): the
// pass of style uStyle writes the pixels whose material's style is uStyle (uncovered ones
// and materials beyond the table: style 0), in the PRIMSHADE_MATERIAL_STYLES variant only.
layout(binding = 3) uniform sampler2D uAlbedo;   // rgb albedo, w material index
layout(binding = 7) uniform isampler2D uStyleOf;  // row 0: material index -> style
uniform int uHasAlbedo;       // 1: the G-buffer has albedo and material planes
uniform int uBaseFromAlbedo;  // FrameUniforms::baseFromAlbedo
uniform int uAlbedoSrgb;      // 1: the blend space is sRGB (a is encoded before use)
uniform int uNeedsAlbedo;     // FrameUniforms::needsAlbedo (base = material, or a layer's tint)
uniform int uStyle;           // this pass's style, or -1

// linearToSrgb of core/color.hpp.
float albedoToSrgb(float x) { return x <= 0.0031308 ? x * 12.92 : 1.055 * pow(x, 1.0 / 2.4) - 0.055; }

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
#if defined(PRIMSHADE_SHADOWS) && defined(PRIMSHADE_SHADOW_MAPS)
    gShadowPoint = texelFetch(uPosition, q, 0).xyz;
    gShadowNormal = octDecode(t0.xy);
    gShadowCovered = shaded;
#endif
    if (uNeedsDepth != 0) {
        s.depth = clamp((-texelFetch(uPosition, q, 0).z - uDepthNear) * uDepthScale, 0.0, 1.0);
    }
    // A style without base = material or tint reads nothing (s.albedo stays 1, unused) and
    // costs what it did before SPEC §4c; the material index is read for per-material passes.
    vec4 albedo = uHasAlbedo != 0 && (uNeedsAlbedo != 0 || uStyle >= 0) ? texelFetch(uAlbedo, q, 0)
                                                                         : vec4(1.0, 1.0, 1.0, 0.0);
    if (uNeedsAlbedo != 0) {
        if (uAlbedoSrgb != 0) {
            s.albedo = vec3(albedoToSrgb(albedo.r), albedoToSrgb(albedo.g), albedoToSrgb(albedo.b));
        } else {
            s.albedo = albedo.rgb;
        }
    }
    bool mine = true;
#ifdef PRIMSHADE_MATERIAL_STYLES
    if (uStyle >= 0) {
        int m = int(albedo.w);
        int style = 0;
        if (shaded && m >= 0 && m < textureSize(uStyleOf, 0).x) {
            style = texelFetch(uStyleOf, ivec2(m, 0), 0).r;
        }
        mine = style == uStyle;
#ifdef PRIMSHADE_SMOOTH
        // A quad with none of this style's pixels leaves as a whole (its derivatives are
        // its own); the others shade every pixel and keep this style's.
        float c = mine ? 1.0 : 0.0;
        float cx = dFdxFine(c);
        if (c + abs(cx) + abs(dFdyFine(c)) + abs(dFdyFine(cx)) == 0.0) {
            discard;
        }
#else
        if (!mine) {
            discard;
        }
#endif
    }
#endif
    vec3 base = uBaseFromAlbedo != 0 ? s.albedo : uBase.rgb;
#ifdef PRIMSHADE_SMOOTH
    vec3 C = compositeLayers(base, s, shaded, true, inImage);
#ifdef PRIMSHADE_MATERIAL_STYLES
    if (!mine) {
        discard;
    }
#endif
#else
    vec3 C = compositeLayers(base, s, shaded, false, inImage);
#endif
    outColor = shaded ? overBackground(uBackground, uTransparent != 0, C, A)
                      : overBackground(uBackground, uTransparent != 0, vec3(0.0), 0.0);
}
