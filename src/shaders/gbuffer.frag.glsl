#version 450 core
// G-buffer pass, fragment stage: writes the packed texels of packing.glsl and the view
// position. Back faces flip their normal (gl_FrontFacing), so n always faces the eye side
// of the surface it belongs to. With PRIMSHADE_COVERAGE (anti-aliased silhouettes,
// renderer.cpp) A is the covered fraction of the pixel's samples in the coverage pass
// (coverage.frag), at least one sample's worth (the centre is covered); with
// PRIMSHADE_COVERAGE_COUNTS as well, from the CPU's count of covered samples instead.
//
// With PRIMSHADE_ALBEDO (a mesh with colours, textures or several materials; SPEC §4c) a
// fourth target holds the albedo (linear rgb: the material's factor x its base-colour
// texture, sRGB-decoded by the texture format and sampled mipmapped trilinear, x the vertex
// colour) and the material index, and a normal map perturbs n in the tangent frame of the
// UVs at the pixel (a cotangent frame from the derivatives of P and UV, Schüler 2013), so
// no tangents are stored for it; κ and T stay the mesh's.
#include "packing.glsl"

#if defined(PRIMSHADE_COVERAGE) && defined(PRIMSHADE_COVERAGE_COUNTS)
// The coverage pass computed on the CPU for a software rasteriser (software_coverage.hpp):
// the number of the pixel's 4 samples a triangle covers, the sum below exactly.
layout(binding = 4) uniform usampler2D uCoverageCounts;

float coverage() {
    float hits = float(texelFetch(uCoverageCounts, ivec2(gl_FragCoord.xy), 0).r);
    return max(hits, 1.0) / 4.0;
}
#elif defined(PRIMSHADE_COVERAGE)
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

#ifdef PRIMSHADE_ALBEDO
in vec4 vColor;
in vec2 vUv;
uniform vec4 uBaseColor;        // linear factor of the material
uniform int uHasBaseTexture;    // 1: uBaseTexture is the material's
uniform int uHasNormalMap;      // 1: uNormalMap is the material's (and normal maps are on)
uniform float uMaterialIndex;   // Mesh::materialIds of this draw
layout(binding = 5) uniform sampler2D uBaseTexture;  // sRGB8_A8, mipmaps, trilinear, row 0 = image top
layout(binding = 6) uniform sampler2D uNormalMap;    // RGBA8 (linear), mipmaps, trilinear

// Texture coordinates of an Assimp UV: the images are uploaded top row first.
vec2 imageCoord(vec2 uv) { return vec2(uv.x, 1.0 - uv.y); }

// n perturbed by the normal map: tangent-space m = 2 rgb - 1 (x along +u, y along +v, z
// along n) in the frame of dP/du, dP/dv at this pixel. Degenerate UVs keep n.
vec3 normalMapped(vec3 n, vec3 p, vec2 uv) {
    vec3 dp1 = dFdx(p), dp2 = dFdy(p);
    vec2 duv1 = dFdx(uv), duv2 = dFdy(uv);
    vec3 dp2perp = cross(dp2, n), dp1perp = cross(n, dp1);
    vec3 T = dp2perp * duv1.x + dp1perp * duv2.x;
    vec3 B = dp2perp * duv1.y + dp1perp * duv2.y;
    float m2 = max(dot(T, T), dot(B, B));
    vec3 m = texture(uNormalMap, imageCoord(uv)).xyz * 2.0 - 1.0;
    if (!(m2 > 0.0) || !(dot(m, m) > 1e-8)) {
        return n;
    }
    float inv = inversesqrt(m2);
    return normalize(mat3(T * inv, B * inv, n) * m);
}
layout(location = 3) out vec4 outAlbedo;  // linear albedo rgb, material index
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
#ifdef PRIMSHADE_ALBEDO
    if (uHasNormalMap != 0) {
        n = normalMapped(n, vPosition, vUv);
    }
    vec3 albedo = uBaseColor.rgb * vColor.rgb;
    if (uHasBaseTexture != 0) {
        albedo *= texture(uBaseTexture, imageCoord(vUv)).rgb;
    }
    outAlbedo = vec4(albedo, uMaterialIndex);
#endif
    vec3 v = uPerspective != 0 ? normalize(-vPosition) : vec3(0.0, 0.0, 1.0);
    float tLen = length(vTangent);
    vec2 t = tLen > 0.0 ? octEncode(vTangent / tLen) : vec2(kNoTangent);
    outNormalView = vec4(octEncode(n), octEncode(v));
    outTangentCover = vec4(t, coverage(), vCurvature);
    outPosition = vec4(vPosition, 1.0);
}
