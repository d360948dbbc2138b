// The shadow amount s of SPEC §3b at one view-space point for one casting layer's shadow map
// (src/gl/shadow_pass.cpp), shared by the shading pass (shade.frag.glsl, PRIMSHADE_SHADOW_MAPS:
// s where it is used, no pass of its own) and the resolve pass (shadow_resolve.frag.glsl: the
// G-buffer's S<i> for a read-back). The fraction of the light's disc hidden from the point,
// estimated by percentage-closer filtering (Reeves et al. 1987) whose width comes from the
// light's angular size and the blocker distance (PCSS, Fernando 2005).
//   hard (softness 0): one hardware 2x2 bilinear comparison (s in {0, 1} but at shadow edges);
//   soft: a blocker search, then PCF over the penumbra width (d_receiver - d_blocker)
//     tan(softness / 2), on a fixed Vogel disc (no per-pixel rotation: the same surface point
//     gives the same s frame after frame, so edges do not crawl).
// The caller says which (a compile-time constant where it can: llvmpipe runs both sides of a
// branch, so a hard light must not carry the soft light's 48 taps).
// Self-shadowing of faceted meshes is avoided by a normal offset (Holbein 2011): the lookup
// point moves along n by up to two texels, more at grazing light, and a small depth bias of
// half a texel covers the rest; the filter's taps compare against the receiver's own plane
// (receiver plane depth bias, Isidoro 2006), so a wide filter on a sloped face does not
// shadow the face with itself.
// A point facing away from the light is shadowed by its own surface (the part of the light's
// disc below its horizon: all of it where n.l <= 0 for a hard light), as the exact ray cast
// of SPEC §3b gives; the map cannot tell, since the offset point leaves the surface's shadow
// near the light's silhouette.

const int kMaxShadowSlots = 16;  // detail::kMaxShadowMapSlots: more casting layers resolve first

layout(binding = 5) uniform sampler2DArrayShadow uShadowCompare;  // the maps, compare, linear
layout(binding = 4) uniform sampler2DArray uShadowDepth;          // the same, raw depth, nearest

uniform mat4 uShadowViewToMap[kMaxShadowSlots];  // view space to map (u, v in [0, 1], depth in [0, 1])
uniform vec4 uShadowLight[kMaxShadowSlots];      // l in view space (unit, toward the light), tan(softness / 2)
uniform int uShadowLayer[kMaxShadowSlots];       // the map's array layer (slots with one light share one)
uniform float uShadowTexel;       // one map texel in view-space units
uniform float uShadowDepthTexel;  // one map texel in depth units
uniform float uShadowDepthToView; // view-space units per depth unit
uniform float uShadowMapSize;     // texels a side

// The filter's taps: a fixed Vogel disc (tap i at radius sqrt((i + 0.5) / kShadowTaps), angle
// i times the golden angle), turned tap by tap with one rotation (no constant array).
const int kShadowTaps = 24;
const float kShadowGolden = 2.39996323;
const mat2 kShadowTurn = mat2(cos(kShadowGolden), sin(kShadowGolden), -sin(kShadowGolden), cos(kShadowGolden));

uniform int uShadowTaps;  // kShadowTaps: a uniform, so that the loops below are not unrolled

// The lit fraction around map point m within `radius` texels (PCF of bilinear comparisons),
// each tap against the receiver's plane (depth slope dz per unit of uv), over `taps` taps
// (kShadowTaps, or 0 where the caller needs none).
float shadowLitFraction(float layer, vec3 m, float radius, vec2 dz, int taps) {
    float lit = 0.0;
    vec2 dir = vec2(1.0, 0.0);
    for (int i = 0; i < taps; ++i) {
        vec2 o = dir * (sqrt((float(i) + 0.5) / float(kShadowTaps)) * radius / uShadowMapSize);
        lit += texture(uShadowCompare, vec4(m.xy + o, layer, m.z + dot(dz, o)));
        dir = kShadowTurn * dir;
    }
    return lit / float(kShadowTaps);
}

// s at the point P (view space) with unit normal n, for the light of uniform entry `slot` and
// its map; 0 where not `covered`.
// Written without early returns: llvmpipe runs every branch of an `if` for all pixels, but it
// leaves a loop once no pixel of its group runs it, so the soft light's two loops of taps take
// their trip count from whether a pixel needs them (covered, inside the map, above its
// horizon; a blocker found) and whole groups of lit or background pixels skip them.
float shadowAmount(int slot, vec3 P, vec3 n, bool soft, bool covered) {
    float z = float(uShadowLayer[slot]);
    vec3 l = uShadowLight[slot].xyz;
    float tanHalf = uShadowLight[slot].w;
    float nl = clamp(dot(n, l), -1.0, 1.0);
    vec3 lookup = P + n * (uShadowTexel * (0.5 + 1.5 * sqrt(1.0 - nl * nl)));
    vec3 m = (uShadowViewToMap[slot] * vec4(lookup, 1.0)).xyz;
    m.z -= 0.5 * uShadowDepthTexel;
    // Outside the scene's bounds nothing casts.
    bool inside = covered && all(greaterThanEqual(m, vec3(0.0))) && all(lessThanEqual(m, vec3(1.0)));
    if (!soft) {
        return !inside ? 0.0 : nl <= 0.0 ? 1.0 : 1.0 - texture(uShadowCompare, vec4(m.xy, z, m.z));
    }
    // The part of the disc below the point's horizon (elevation asin(n.l), disc diameter
    // 2 atan(tanHalf)).
    float horizon = clamp(0.5 - asin(nl) / (2.0 * atan(tanHalf)), 0.0, 1.0);
    bool search = inside && horizon < 1.0;
    // The receiver's plane in map space: depth = m.z + dz . (uv - m.xy) (the map's axes are
    // orthogonal and equally scaled, so n maps like a direction); slopes beyond 50 (n.l below
    // 0.02) are clamped.
    vec3 nm = normalize(mat3(uShadowViewToMap[slot]) * n);
    vec2 dz = clamp(-nm.xy / min(nm.z, -1e-3), vec2(-50.0), vec2(50.0));
    // Blocker search: the largest penumbra a blocker at the map's near plane could give.
    float radius = clamp(m.z * uShadowDepthToView * tanHalf / uShadowTexel, 1.0, 64.0);
    float blockers = 0.0, sum = 0.0;
    vec2 dir = vec2(1.0, 0.0);
    int searchTaps = search ? uShadowTaps : 0;
    for (int i = 0; i < searchTaps; ++i) {
        vec2 o = dir * (sqrt((float(i) + 0.5) / float(kShadowTaps)) * radius / uShadowMapSize);
        dir = kShadowTurn * dir;
        float d = texture(uShadowDepth, vec3(m.xy + o, z)).r;
        if (d < m.z + dot(dz, o)) {
            blockers += 1.0;
            sum += d;
        }
    }
    bool filtered = search && blockers > 0.0;
    float penumbra = filtered ? (m.z - sum / blockers) * uShadowDepthToView * tanHalf / uShadowTexel : 1.0;  // texels
    float lit = shadowLitFraction(z, m, clamp(penumbra, 1.0, 64.0), dz, filtered ? uShadowTaps : 0);
    return !inside ? 0.0 : horizon >= 1.0 ? 1.0 : !filtered ? horizon : max(horizon, 1.0 - lit);
}
