// The packed G-buffer the shading pass reads: two RGBA32F texels per pixel.
//
//   texel 0: octahedral n (xy), octahedral v (zw)          view space, unit vectors
//   texel 1: octahedral t (xy, or kNoTangent), A (z), κ (w)
//
// A is 0 where the pixel is not shaded (SPEC §4: coverage 0 or |N| <= 1e-6), so the
// shading pass tests A > 0 only. v is normalize(-P) (perspective) or (0,0,1)
// (orthographic), so P itself is not needed for shading; the view position is kept in a
// third target for read-back and screen curvature only.

// Octahedral encoding of a unit vector to [-1, 1]^2 (Meyer et al., "On floating-point
// normal vectors", 2010).
vec2 octEncode(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 e = n.xy;
    if (n.z < 0.0) {
        e = (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0, n.y >= 0.0 ? 1.0 : -1.0);
    }
    return e;
}

// The unit vector of an octahedral code.
vec3 octDecode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.x += n.x >= 0.0 ? -t : t;
    n.y += n.y >= 0.0 ? -t : t;
    return normalize(n);
}

// Marks "no tangent" (T = 0) in texel 1: outside the octahedral domain.
const float kNoTangent = 4.0;
