#version 450 core
// The shading pass: the style of shading.glsl on the packed G-buffer of packing.glsl.
// Output: RGBA in the style's blend space (what cpu::shade's ShadedImage::color holds).
// Defining PRIMSHADE_SMOOTH selects the SPEC §4b edge-smoothed variant.
#include "packing.glsl"

#ifdef PRIMSHADE_SHADOWS
// SPEC §3b: s per casting layer at this pixel (shadow_resolve.frag, or an external
// G-buffer's S<i>), array layer = the layer's shadow slot.
layout(binding = 3) uniform sampler2DArray uShadows;
float shadowAt(int slot) {
    return texelFetch(uShadows, ivec3(min(ivec2(gl_FragCoord.xy), textureSize(uShadows, 0).xy - 1), slot), 0).r;
}
#endif

#include "shading.glsl"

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
