#version 450 core
// The G-buffer's shadow amounts S<i> (SPEC §3b) for a read-back (src/gl/shadow_pass.cpp,
// ShadowPass::resolve): up to four casting layers a pass, packed into one RGBA texel (the
// light of uniform entry c in channel c), by shadow_lookup.glsl's shadowAmount, the function
// the shading pass calls itself. PRIMSHADE_SHADOW_CHANNELS: how many channels this pass fills
// (1 to 4); PRIMSHADE_SHADOW_SOFT: bit c set where channel c's light is soft.
#include "packing.glsl"
#include "shadow_lookup.glsl"

#ifndef PRIMSHADE_SHADOW_CHANNELS
#define PRIMSHADE_SHADOW_CHANNELS 1
#endif
#ifndef PRIMSHADE_SHADOW_SOFT
#define PRIMSHADE_SHADOW_SOFT 0
#endif

layout(binding = 0) uniform sampler2D uNormalView;    // texel 0: oct n
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1: A in z
layout(binding = 2) uniform sampler2D uPosition;      // view-space P

layout(location = 0) out vec4 outShadow;

void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    q = min(q, textureSize(uPosition, 0) - 1);
    outShadow = vec4(0.0);
    bool covered = texelFetch(uTangentCover, q, 0).z > 0.0;
    vec3 n = octDecode(texelFetch(uNormalView, q, 0).xy);
    vec3 P = texelFetch(uPosition, q, 0).xyz;
    for (int c = 0; c < PRIMSHADE_SHADOW_CHANNELS; ++c) {
        outShadow[c] = shadowAmount(c, P, n, ((PRIMSHADE_SHADOW_SOFT >> c) & 1) != 0, covered);
    }
}
