#version 450 core
// G-buffer pass, fragment stage: writes the packed texels of packing.glsl and the view
// position. Back faces flip their normal (gl_FrontFacing), so n always faces the eye side
// of the surface it belongs to. With PRIMSHADE_COVERAGE (anti-aliased silhouettes,
// renderer.cpp) A is the covered fraction of the pixel's samples in the coverage pass
// (coverage.frag), at least one sample's worth (the centre is covered).
#include "packing.glsl"

#ifdef PRIMSHADE_COVERAGE
layout(binding = 4) uniform sampler2DMS uCoverage;

float coverage() {
    ivec2 c = ivec2(gl_FragCoord.xy);
    int n = textureSamples(uCoverage);
    float hits = 0.0;
    for (int i = 0; i < n; ++i) {
        hits += texelFetch(uCoverage, c, i).r;
    }
    return max(hits, 1.0) / float(n);
}
#else
float coverage() { return 1.0; }
#endif

in vec3 vPosition;
in vec3 vNormal;
in vec3 vTangent;
in float vCurvature;

uniform int uPerspective;  // 1: v = normalize(-P); 0: v = (0,0,1)

layout(location = 0) out vec4 outNormalView;     // oct n, oct v
layout(location = 1) out vec4 outTangentCover;   // oct t, A, κ
layout(location = 2) out vec4 outPosition;       // view-space P, w = 1

void main() {
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 v = uPerspective != 0 ? normalize(-vPosition) : vec3(0.0, 0.0, 1.0);
    float tLen = length(vTangent);
    vec2 t = tLen > 0.0 ? octEncode(vTangent / tLen) : vec2(kNoTangent);
    outNormalView = vec4(octEncode(n), octEncode(v));
    outTangentCover = vec4(t, coverage(), vCurvature);
    outPosition = vec4(vPosition, 1.0);
}
