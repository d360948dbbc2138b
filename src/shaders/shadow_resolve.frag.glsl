#version 450 core
// The shadow amount s of SPEC §3b for one casting layer at every G-buffer pixel (src/gl/
// shadow_pass.cpp), from that layer's shadow map: the fraction of the light's disc hidden
// from the point, estimated by percentage-closer filtering (Reeves et al. 1987) whose width
// comes from the light's angular size and the blocker distance (PCSS, Fernando 2005).
//   softness 0: one hardware 2x2 bilinear comparison (s in {0, 1} but at shadow edges);
//   softness > 0: a blocker search, then PCF over the penumbra width (d_receiver -
//     d_blocker) tan(softness / 2), on a fixed Vogel disc (no per-pixel rotation: the
//     same surface point gives the same s frame after frame, so edges do not crawl).
// Self-shadowing of faceted meshes is avoided by a normal offset (Holbein 2011): the
// lookup point moves along n by up to two texels, more at grazing light, and a small
// depth bias of half a texel covers the rest; the filter's taps compare against the
// receiver's own plane (receiver plane depth bias, Isidoro 2006), so a wide filter on a
// sloped face does not shadow the face with itself.
// A point facing away from the light is shadowed by its own surface (the part of the
// light's disc below its horizon: all of it where n.l <= 0 for a hard light), as the exact
// ray cast of SPEC §3b gives; the map cannot tell, since the offset point leaves the
// surface's shadow near the light's silhouette.
#include "packing.glsl"

layout(binding = 0) uniform sampler2D uNormalView;    // texel 0: oct n
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1: A in z
layout(binding = 2) uniform sampler2D uPosition;      // view-space P
layout(binding = 5) uniform sampler2DArrayShadow uMapCompare;  // the maps, compare, linear
layout(binding = 6) uniform sampler2DArray uMapDepth;          // the same, raw depth, nearest

uniform int uSlot;            // the map's layer
uniform mat4 uViewToMap;      // view space to map (u, v in [0, 1], depth in [0, 1])
uniform vec3 uLight;          // l in view space (unit, toward the light)
uniform float uTexel;         // one map texel in view-space units
uniform float uDepthTexel;    // one map texel in depth units
uniform float uDepthToView;   // view-space units per depth unit
uniform float uTanHalf;       // tan(softness / 2); 0: a hard light
uniform float uMapSize;       // texels a side

layout(location = 0) out float outShadow;

// The filter's taps: a fixed Vogel disc (tap i at radius sqrt((i + 0.5) / kTaps), angle i
// times the golden angle), turned tap by tap with one rotation (no constant array).
const int kTaps = 24;
const float kGolden = 2.39996323;
const mat2 kTurn = mat2(cos(kGolden), sin(kGolden), -sin(kGolden), cos(kGolden));

// The lit fraction around map point m within `radius` texels (PCF of bilinear comparisons),
// each tap against the receiver's plane (depth slope dz per unit of uv).
float litFraction(vec3 m, float radius, vec2 dz) {
    float lit = 0.0;
    vec2 dir = vec2(1.0, 0.0);
    for (int i = 0; i < kTaps; ++i) {
        vec2 o = dir * (sqrt((float(i) + 0.5) / float(kTaps)) * radius / uMapSize);
        lit += texture(uMapCompare, vec4(m.xy + o, float(uSlot), m.z + dot(dz, o)));
        dir = kTurn * dir;
    }
    return lit / float(kTaps);
}

void main() {
    ivec2 q = ivec2(gl_FragCoord.xy);
    q = min(q, textureSize(uPosition, 0) - 1);
    if (!(texelFetch(uTangentCover, q, 0).z > 0.0)) {
        outShadow = 0.0;
        return;
    }
    vec3 n = octDecode(texelFetch(uNormalView, q, 0).xy);
    vec3 P = texelFetch(uPosition, q, 0).xyz;
    float nl = clamp(dot(n, uLight), -1.0, 1.0);
    vec3 lookup = P + n * (uTexel * (0.5 + 1.5 * sqrt(1.0 - nl * nl)));
    vec3 m = (uViewToMap * vec4(lookup, 1.0)).xyz;
    m.z -= 0.5 * uDepthTexel;
    if (any(lessThan(m, vec3(0.0))) || any(greaterThan(m, vec3(1.0)))) {
        outShadow = 0.0;  // outside the scene's bounds: nothing casts there
        return;
    }
    // The part of the disc below the point's horizon (elevation asin(n.l), disc diameter
    // 2 atan(uTanHalf)).
    float horizon = uTanHalf <= 0.0 ? (nl <= 0.0 ? 1.0 : 0.0)
                                    : clamp(0.5 - asin(nl) / (2.0 * atan(uTanHalf)), 0.0, 1.0);
    if (horizon >= 1.0) {
        outShadow = 1.0;
        return;
    }
    if (uTanHalf <= 0.0) {
        outShadow = 1.0 - texture(uMapCompare, vec4(m.xy, float(uSlot), m.z));
        return;
    }
    // The receiver's plane in map space: depth = m.z + dz . (uv - m.xy) (the map's axes are
    // orthogonal and equally scaled, so n maps like a direction); slopes beyond 50 (n.l below
    // 0.02) are clamped.
    vec3 nm = normalize(mat3(uViewToMap) * n);
    vec2 dz = clamp(-nm.xy / min(nm.z, -1e-3), vec2(-50.0), vec2(50.0));
    // Blocker search: the largest penumbra a blocker at the map's near plane could give.
    float search = clamp(m.z * uDepthToView * uTanHalf / uTexel, 1.0, 64.0);
    float blockers = 0.0, sum = 0.0;
    vec2 dir = vec2(1.0, 0.0);
    for (int i = 0; i < kTaps; ++i) {
        vec2 o = dir * (sqrt((float(i) + 0.5) / float(kTaps)) * search / uMapSize);
        dir = kTurn * dir;
        float d = texture(uMapDepth, vec3(m.xy + o, float(uSlot))).r;
        if (d < m.z + dot(dz, o)) {
            blockers += 1.0;
            sum += d;
        }
    }
    if (blockers == 0.0) {
        outShadow = horizon;
        return;
    }
    float penumbra = (m.z - sum / blockers) * uDepthToView * uTanHalf / uTexel;  // radius, texels
    outShadow = max(horizon, 1.0 - litFraction(m, clamp(penumbra, 1.0, 64.0), dz));
}
