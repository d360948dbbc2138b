#version 450 core
// Coverage rim (renderer.cpp, renderGBuffer): one full-screen pass after the G-buffer pass
// of the anti-aliased coverage (gbuffer.frag with PRIMSHADE_COVERAGE wrote A where the
// pixel centre is covered). A pixel whose centre the mesh missed while some of its coverage
// samples hit it (the outer rim of a silhouette) takes every attribute (n, v, t, κ, P) of
// its nearest covered pixel (and its albedo and material with PRIMSHADE_ALBEDO): an edge neighbour first (left, right, below, above), else a
// corner neighbour, the nearest to the camera among equals; with A = the mean of its
// samples. With no covered pixel in the 3 x 3 neighbourhood it stays background (A = 0).
//
// Writes the rim pixels only (the others are discarded) and reads only covered centres
// (the depth texture tells which), so no texel is both read and written in the pass.
layout(binding = 0) uniform sampler2D uNormalView;    // texel 0
layout(binding = 1) uniform sampler2D uTangentCover;  // texel 1
layout(binding = 2) uniform sampler2D uPosition;      // view-space P
layout(binding = 3) uniform sampler2D uDepth;         // the G-buffer pass's depth: < 1 where covered
#ifdef PRIMSHADE_COVERAGE_COUNTS
layout(binding = 4) uniform usampler2D uCoverageCounts;  // covered samples of 4 (software_coverage.hpp)
#else
layout(binding = 4) uniform sampler2DMS uCoverage;    // the coverage pass (coverage.frag)
#endif

#ifdef PRIMSHADE_ALBEDO
layout(binding = 5) uniform sampler2D uAlbedo;  // the G-buffer pass's fourth target
layout(location = 3) out vec4 outAlbedo;
#endif

layout(location = 0) out vec4 outNormalView;
layout(location = 1) out vec4 outTangentCover;
layout(location = 2) out vec4 outPosition;

void main() {
    ivec2 c = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(uDepth, 0);
    if (any(greaterThanEqual(c, size)) || texelFetch(uDepth, c, 0).r < 1.0) {
        discard;  // beyond the image (the full-screen triangle), or a covered centre
    }
#ifdef PRIMSHADE_COVERAGE_COUNTS
    int n = 4;
    float hits = float(texelFetch(uCoverageCounts, c, 0).r);
#else
    int n = textureSamples(uCoverage);
    float hits = 0.0;
    for (int i = 0; i < n; ++i) {
        hits += texelFetch(uCoverage, c, i).r;
    }
#endif
    if (!(hits > 0.0)) {
        discard;
    }
    const ivec2 kOffsets[8] = ivec2[8](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1), ivec2(-1, -1),
                                       ivec2(1, -1), ivec2(-1, 1), ivec2(1, 1));
    ivec2 best = ivec2(-1);
    float bestDepth = 2.0;
    for (int k = 0; k < 8; ++k) {
        if (k == 4 && best.x >= 0) {
            break;  // an edge neighbour beats every corner neighbour
        }
        ivec2 q = c + kOffsets[k];
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
            continue;
        }
        float d = texelFetch(uDepth, q, 0).r;
        if (d < 1.0 && d < bestDepth) {
            best = q;
            bestDepth = d;
        }
    }
    if (best.x < 0) {
        discard;
    }
    vec4 t1 = texelFetch(uTangentCover, best, 0);
    outNormalView = texelFetch(uNormalView, best, 0);
    outTangentCover = vec4(t1.xy, hits / float(n), t1.w);
    outPosition = texelFetch(uPosition, best, 0);
#ifdef PRIMSHADE_ALBEDO
    outAlbedo = texelFetch(uAlbedo, best, 0);
#endif
}
