#version 450 core
// SPEC §5 screen curvature κ_s, exactly the rule of cpu::screenCurvature
// (src/cpu/shade.cpp): slopes n_x/n_z, n_y/n_z of unit normals with |n_z| kept >= 0.01;
// neighbours not shaded or whose view depth differs by more than 1% excluded; central
// differences where both neighbours count, one-sided where one does, else 0;
// κ_s = ½ (∂x + ∂y) · H/2 (H: the frame's height, uHalfHeight). Writes texel 1 again with κ replaced by κ_s.
#include "packing.glsl"

layout(binding = 0) uniform sampler2D uNormalView;    // texel 0
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1
layout(binding = 2) uniform sampler2D uPosition;      // view-space P (0 when absent)

uniform float uHalfHeight;  // H/2, H the whole frame's height (a band's targets are shorter)

layout(location = 0) out vec4 outTangentCover;

// Neighbour reads stay inside the image (their results are discarded at the border).
ivec2 inside(ivec2 q) { return clamp(q, ivec2(0), textureSize(uTangentCover, 0) - 1); }

bool valid(ivec2 q) { return texelFetch(uTangentCover, inside(q), 0).z > 0.0; }

vec2 slopes(ivec2 q) {
    vec3 n = octDecode(texelFetch(uNormalView, inside(q), 0).xy);
    float m = max(abs(n.z), 0.01);
    float nz = (floatBitsToUint(n.z) >> 31) != 0u ? -m : m;  // copysign
    return n.xy / nz;
}

float depthAt(ivec2 q) { return -texelFetch(uPosition, inside(q), 0).z; }

bool usable(ivec2 c, ivec2 nb, ivec2 size) {
    if (nb.x < 0 || nb.y < 0 || nb.x >= size.x || nb.y >= size.y || !valid(nb)) {
        return false;
    }
    float zc = depthAt(c);
    return abs(depthAt(nb) - zc) <= 0.01 * abs(zc);
}

// d/dstep of component `axis` of the slopes at c with neighbours lo (step -1), hi (+1).
float derivative(int axis, ivec2 c, ivec2 lo, ivec2 hi, ivec2 size) {
    bool l = usable(c, lo, size);
    bool h = usable(c, hi, size);
    if (l && h) {
        return 0.5 * (slopes(hi)[axis] - slopes(lo)[axis]);
    }
    if (h) {
        return slopes(hi)[axis] - slopes(c)[axis];
    }
    if (l) {
        return slopes(c)[axis] - slopes(lo)[axis];
    }
    return 0.0;
}

void main() {
    ivec2 c = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(uTangentCover, 0);
    vec4 tc = texelFetch(uTangentCover, c, 0);
    float kappa = 0.0;
    if (tc.z > 0.0) {
        float dx = derivative(0, c, c - ivec2(1, 0), c + ivec2(1, 0), size);
        // GL rows: +y (up) is row y + 1.
        float dy = derivative(1, c, c - ivec2(0, 1), c + ivec2(0, 1), size);
        kappa = 0.5 * (dx + dy) * uHalfHeight;
    }
    outTangentCover = vec4(tc.xyz, kappa);
}
