#version 450 core
// G-buffer pass, fragment stage: writes the packed texels of packing.glsl and the view
// position. Back faces flip their normal (gl_FrontFacing), so n always faces the eye side
// of the surface it belongs to.
#include "packing.glsl"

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
    outTangentCover = vec4(t, 1.0, vCurvature);
    outPosition = vec4(vPosition, 1.0);
}
