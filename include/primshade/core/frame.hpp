// Frame setup: a Style (file values, degrees, curves) resolved for one frame into the
// float uniforms that every shading implementation consumes: the C++ reference
// (shading.hpp), the SIMD CPU engine (primshade::cpu) and the GLSL shaders, whose struct
// declarations are generated from these (src/gl/prelude.cpp).
//
// The layout is the GPU one (std430: vec4-aligned, no bool, no padding surprises), so the
// same bytes can be uploaded to a shader storage buffer unchanged.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/layer_schema.hpp"
#include "primshade/core/style.hpp"

namespace primshade {

// One ramp stop in the style's blend space.
struct RampStopUniform {
    float color[4];  // rgb in blend space, a = stop alpha
    float pos;       // [0, 1]
    float pad[3];
    bool operator==(const RampStopUniform&) const = default;
};
static_assert(sizeof(RampStopUniform) == 32);

// One enabled layer, every angle in radians, every vector unit length in view space.
struct LayerUniforms {
    float light[4];       // l (xyz), w unused
    float lightColor[4];  // rgb in blend space, w unused
    float specularity;    // α
    float extent;         // τ, radians
    float cutoff;         // c, radians
    float gamma;          // γ of the intensity profile; 0 = hard step at c
    float anisotropy;     // λ
    float enhancement;    // μ, radians
    float transition;     // χ
    float opacity;        // [0, 1]
    float sinHalfCutoff;  // sin(c / 2)
    float rampOffset;
    float rampSlope;
    float rampScale;                 // 1 / c (domain cutoff) or 1 / π (domain full)
    std::int32_t blend;              // BlendMode
    std::int32_t stopOffset;         // first stop in FrameUniforms::stops
    std::int32_t stopCount;          // >= 1
    std::int32_t rampInterpolation;  // Interpolation
    std::int32_t sourceIndex;        // index in Style::layers (AOV names)
    // Per-pixel drivers (SPEC §6): curves [curveOffset, curveOffset + curveCount) of
    // FrameUniforms::curves replace the fields above per pixel; 0 = a static layer (the
    // fast path of every engine). With a driven ramp, the layer's stops hold one ramp of
    // stopCount stops per key, key after key.
    std::int32_t curveOffset;
    std::int32_t curveCount;
    float falloff;            // f, radians (per-pixel γ where c or f is driven)
    std::int32_t rampDomain;  // RampDomain (per-pixel 1/c where c is driven)
    std::int32_t pad[2];      // the GLSL prelude keeps its per-pixel scratch here
    float tint;               // t of SPEC §4c, [0, 1]: K.rgb *= (1 - t) + t a; 0 = untinted
    // SPEC §3b cast shadows: u' = u + shadowStrength s (π - u), s the shadow amount of slot
    // shadowSlot at the pixel. A layer whose light casts none has shadowSlot -1 and strength
    // 0; every engine skips the step where shadowStrength is 0 (so zeroed uniforms cast none).
    float shadowStrength;        // [0, 1]
    std::int32_t shadowSlot;     // -1, or this frame's k-th casting layer (in layers' order)
    float shadowSoftness;        // the light's angular diameter, radians (the renderer's filter width)
    std::int32_t shadowPad = 0;  // unused
    bool operator==(const LayerUniforms&) const = default;
};
static_assert(sizeof(LayerUniforms) == 144);
static_assert(offsetof(LayerUniforms, tint) == 124);

// The per-pixel drivers of SPEC §6 (CurveUniform::driver). Time, LightFacing and Distance
// are per-frame drivers kept as curves only with FrameContext::frameDriversAsCurves, for
// the exported GLSL (gl/export.hpp), which evaluates them per pixel; the engines of
// primshade::cpu and gl::Renderer never see them.
enum class PixelDriver : std::int32_t { Depth, Facing, Time, LightFacing, Distance };

// One per-pixel curve: keys [keyOffset, keyOffset + keyCount) of FrameUniforms::keys.
struct CurveUniform {
    std::int32_t target;         // CurveTarget
    std::int32_t driver;         // PixelDriver
    std::int32_t interpolation;  // Interpolation
    std::int32_t keyOffset;
    std::int32_t keyCount;  // >= 1
    std::int32_t pad[3];
    bool operator==(const CurveUniform&) const = default;
};
static_assert(sizeof(CurveUniform) == 32);

// One key: driver value x, value y in the uniform's unit (radians for angles).
struct CurveKeyUniform {
    float x;
    float y;
    float pad[2];
    bool operator==(const CurveKeyUniform&) const = default;
};
static_assert(sizeof(CurveKeyUniform) == 16);

struct FrameUniforms {
    float base[4];                 // rgb in blend space
    float background[4];           // rgba in blend space; a = 0 when transparent
    std::int32_t blendSpace;       // BlendSpace
    std::int32_t transparent;      // 1 when the background is transparent
    std::int32_t curvatureSource;  // CurvatureSource
    float curvatureScale;
    // SPEC §4c: 1 when the composite starts from the albedo ("base": "material"), else 0.
    std::int32_t baseFromAlbedo = 0;
    // SPEC §6 depth = clamp((-P.z - depthNear) * depthScale, 0, 1), depthScale = 1/(far - near).
    float depthNear = 0;
    float depthScale = 0;
    bool needsDepth = false;             // some layer has a depth-driven curve (needs P)
    bool needsFacing = false;            // some layer has a facing-driven curve
    bool needsAlbedo = false;            // baseFromAlbedo, or some layer's tint may be != 0 (SPEC §4c)
    std::vector<LayerUniforms> layers;   // enabled layers only, bottom first
    std::vector<RampStopUniform> stops;  // every layer's stops, concatenated
    std::vector<CurveUniform> curves;    // every layer's per-pixel curves, concatenated
    std::vector<CurveKeyUniform> keys;   // every curve's keys, concatenated

    bool hasPixelDrivers() const { return !curves.empty(); }
    // SPEC §3b: the layers whose light casts shadows (shadowSlot k is shadowLayers()[k]), and
    // their style index (LayerUniforms::sourceIndex), which names the G-buffer's S<i>.
    std::vector<std::size_t> shadowLayers() const {
        std::vector<std::size_t> out;
        for (std::size_t i = 0; i < layers.size(); ++i) {
            if (layers[i].shadowSlot >= 0) {
                out.push_back(i);
            }
        }
        return out;
    }
    // Every field (a field added later is compared too): the view's "same frame as the
    // last GL frame" test.
    bool operator==(const FrameUniforms&) const = default;
};

// The view-space surface at an anchored light's point (FrameContext::anchorSurface).
struct AnchorSample {
    Vec3d normal{0, 0, 1};   // view space, any length > 0
    Vec3d tangent{0, 0, 0};  // view space, 0 = unknown
};

// What a frame knows about its camera and time.
struct FrameContext {
    double time = 0;  // seconds, drives "time" curves
    // Row-vector matrices (p' = p * M), as in the OpenEXR header. Absent: no camera is
    // known, and world and object lights coincide with view lights (SPEC §3).
    std::optional<Mat4d> worldToCamera;
    std::optional<Mat4d> objectToWorld;
    std::optional<double> distance;  // camera to scene centre (renders only)
    bool orthographic = false;       // v = (0,0,1) instead of normalize(-P) (anchors)
    // The depth driver's (near, far) where the style has no depth_range (SPEC §6: the
    // G-buffer's primshade:depthRange or covered pixels, a render's bounding sphere).
    std::optional<std::array<double, 2>> depthRange;
    // The surface at an anchor's point for anchors without a normal (render: the closest
    // mesh point; shade: the G-buffer pixel there). Arguments: the point in object and
    // view space. Empty function or nullopt: no surface there (an error for that anchor).
    std::function<std::optional<AnchorSample>(const Vec3d& objectPoint, const Vec3d& viewPoint)> anchorSurface;
    double worldLightTurnDeg = 0;  // world-space lights turned about world +Y, degrees (render --light-orbit)
    // Export only (gl/export.hpp): layer parameters and ramps driven by time, light_facing or
    // distance become FrameUniforms::curves (PixelDriver::Time, ::LightFacing, ::Distance)
    // like the per-pixel ones, instead of being evaluated here; a distance driver then needs
    // no `distance`. Lights are resolved as without it. Not for cpu::shade or gl::Renderer.
    bool frameDriversAsCurves = false;
};

// SPEC §4c: a style with per-material styles, resolved for one frame and one G-buffer's
// material names. styles[0] is the top-level style (background, blend space, AOVs and every
// pixel whose material has no style of its own); styles[k > 0] the material styles that
// some material uses, resolved with the top-level blend space and background.
struct FrameSet {
    std::vector<FrameUniforms> styles;          // at least one
    std::vector<std::int32_t> styleOfMaterial;  // per material index: an index into styles
    // The style index of material index `material` (0 outside styleOfMaterial).
    std::size_t styleFor(int material) const {
        return material >= 0 && static_cast<std::size_t>(material) < styleOfMaterial.size()
                   ? static_cast<std::size_t>(styleOfMaterial[static_cast<std::size_t>(material)])
                   : 0;
    }
    bool single() const { return styles.size() == 1; }
};

// Resolves `style` and its per-material styles (Style::materials, matched against
// `materialNames` by materialStyleFor) for one frame. Errors as resolveFrame's, a material
// style's prefixed with "materials.GLOB.".
FrameSet resolveFrames(const Style& style, const std::vector<std::string>& materialNames, const FrameContext& ctx);

// Resolves `style` for one frame. Per-frame drivers (time, distance, light_facing) are
// evaluated here; per-pixel ones (depth, facing) become FrameUniforms::curves. Anchored
// lights are solved (anchor.hpp) at their point moved to view space. Throws Error (naming
// the layer and key) for what this frame cannot evaluate: a distance driver without a
// distance, a depth driver without a depth range (or far - near < 1e-6), an anchored light
// without a camera and object transform or without a surface at its point.
FrameUniforms resolveFrame(const Style& style, const FrameContext& ctx);

// γ for fall-off f and cut-off c (radians), computed in double precision (SPEC §2):
// f_eff = max(f, 0.01°); γ = ln(1/2) / log1p(-s(f_eff)^2) when f_eff < c, else 0.
double intensityExponent(double falloffRad, double cutoffRad);

// The unit view-space light direction for `light` evaluated at `time` (before anchors).
Vec3d resolveLightDirection(const Light& light, const FrameContext& ctx);

// A keyed ramp evaluated at driver value x (stop by stop); a plain ramp as it is.
Ramp evaluateRamp(const RampParam& ramp, double x);

}  // namespace primshade
