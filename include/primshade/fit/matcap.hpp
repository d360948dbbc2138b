// MatCaps (lit-sphere textures): the style baked on a view-space unit sphere, and what the
// fit compares them with. A MatCap of size N is the sphere seen orthographically (v = +Z at
// every pixel), the disc inscribed in the N x N square, row 0 at the top, +Y up; outside the
// disc the style's background. Blender's Workbench, ZBrush and three.js'
// MeshMatcapMaterial read such a texture by the view-space normal.
#pragma once

#include <string>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::fit {

// The sphere's G-buffer: N at pixel centres inside the disc (view space), the rim's
// pixels whose centre is outside but some of whose area is inside with the normal of the
// nearest disc point; A the covered fraction (4x4 samples); P on a unit sphere centred at
// z = -2 (orthographic header, depth range [1, 3]); κ = 1 (SPEC §5: a sphere's); no tangents.
image::GBuffer matcapGBuffer(int size);

// What a MatCap cannot carry, one line per layer and feature, naming the layer (`layers[i]
// 'name': ...`): world- and object-space lights (baked fixed to the view), anchored lights
// (baked at their own direction), anisotropy (needs tangents; baked as 0), curvature
// enhancement (κ varies on a mesh; baked with the sphere's κ = 1), cast shadows (not baked).
std::vector<std::string> bakeWarnings(const Style& style);

// The style as the bake shades it: every light in view space at its direction, anchors
// dropped, anisotropy 0 (what bakeWarnings describes).
Style bakeableStyle(const Style& style);

struct MatcapBake {
    cpu::ShadedImage shaded;  // RGBA in the style's blend space
    FrameUniforms frame;
    // The file encodings (cpu::encodeDisplay / encodeLinear).
    image::ImageF display() const;  // sRGB-encoded, RGB (RGBA over a transparent background)
    image::ImageF linear() const;   // linear light, RGBA
};

// Bakes `style` (through bakeableStyle) as an N x N MatCap with the SIMD engine, SPEC §4b
// smoothing on, at `time` seconds. size in [8, 16384]. Throws Error for what resolveFrame
// refuses.
MatcapBake bakeMatcap(const Style& style, int size, double time = 0);

// The style with every light direction turned by `degrees` about the view's X (axis 'x')
// or Y (axis 'y') axis (a light written as angles becomes a direction); anchors dropped.
Style relight(const Style& style, char axis, double degrees);

// ΔE_OK = 100 x the Euclidean distance in OKLab (Björn Ottosson's, from linear sRGB).
struct Oklab {
    float L = 0, a = 0, b = 0;
};
Oklab oklabFromLinear(float r, float g, float b);
Oklab oklabFromDisplay(float r, float g, float b);  // sRGB-encoded in [0, 1]
inline float deltaE(const Oklab& x, const Oklab& y) {
    const float dl = x.L - y.L, da = x.a - y.a, db = x.b - y.b;
    return 100.0f * std::sqrt(dl * dl + da * da + db * db);
}

struct DiscError {
    double mean = 0;
    double p95 = 0;
    double max = 0;
    std::size_t pixels = 0;
};
// ΔE_OK between two display (sRGB-encoded) images of one square size (>= 3 channels) over
// the pixels whose centre is inside the disc by more than 1.5 pixels (the anti-aliased rim
// is left out) and finite in both. `map`, when given, receives ΔE per pixel (1 channel,
// 0 outside the disc).
DiscError discError(const image::ImageF& a, const image::ImageF& b, image::ImageF* map = nullptr);

}  // namespace primshade::fit
