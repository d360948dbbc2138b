// Anchored lights (SPEC §3 "snap" / "auto snap"): the light direction that puts a shading
// primitive's centre on a surface point.
//
// The centre of a primitive at a point is where its centre direction d (centreDirection in
// shading.hpp) meets the light: acos(d.l) = 0. For α = 0 (d = n) and α = 1 or λ = 0 (d
// does not depend on l) the light l = d solves it at once; otherwise d depends on l
// through the anisotropic half vector and the solver refines with damped fixed-point
// steps l <- normalize(l + d(l)). Everything here is in the float arithmetic of the
// reference (shading.hpp), so the solved light centres the primitive in the shaders too.
//
// Typical use, the editor's "snap" at a pixel (view-space P, N, T from the G-buffer):
//
//     FrameContext ctx = ...;                         // the frame's camera and matrices
//     const AnchorSurface at = anchorSurfaceAt(P, N, T, ctx.orthographic);
//     const AnchorSolution s = solveAnchorLight(at, specularity, anisotropy);   // view space
//     setLightDirection(layer.light, viewDirectionToLightSpace(s.light, layer.light.space, ctx));
//     layer.light.anchor = LightAnchor{viewPointToObject(P, ctx), viewNormalToObject(N, ctx)};
//
// snapLight() does all of that in one call. Per frame, resolveFrame (frame.hpp) solves
// every anchored light again with the anchor's point and normal moved to view space.
#pragma once

#include <array>
#include <optional>

#include "primshade/core/frame.hpp"
#include "primshade/core/style.hpp"

namespace primshade {

// SPEC §3: stop when the centre is within this angle (radians) of the point.
inline constexpr double kAnchorTolerance = 1e-4;
// SPEC §3: at most this many damped steps.
inline constexpr int kAnchorMaxSteps = 60;

// The surface at the anchor point, view space (SPEC §1 conventions).
struct AnchorSurface {
    Vec3d normal{0, 0, 1};   // n, any length > 0 (normalised by the solver)
    Vec3d view{0, 0, 1};     // v toward the eye, unit length
    Vec3d tangent{0, 0, 0};  // t, any length, need not be ⟂ n; 0 = unknown (SPEC §1 fallback)
};

struct AnchorSolution {
    Vec3d light{0, 0, 1};   // the unit view-space light l
    double angle = 0;       // acos(d.l) at the point for this l (radians), computed robustly
    int steps = 0;          // damped steps taken (0: l = d was within the tolerance)
    bool converged = true;  // angle < kAnchorTolerance; when false, `light` is the best l found
};

// v at a view-space point: normalize(-P) for a perspective camera, (0,0,1) orthographic.
// Precondition (perspective): |P| > 0.
Vec3d viewVectorAt(const Vec3d& viewPoint, bool orthographic);

// The anchor surface at view-space point P with view-space normal N and tangent T.
AnchorSurface anchorSurfaceAt(const Vec3d& viewPoint, const Vec3d& viewNormal, const Vec3d& viewTangent,
                              bool orthographic);

// The angle acos(d(l).l) at `at` for a layer with specularity α and anisotropy λ: 0 when
// the primitive's centre is exactly on the point. (u of SPEC §2 before the extent τκ is
// subtracted; with τκ > 0, u is 0 over a whole plateau, so this is what anchors measure.)
double anchorAngle(const AnchorSurface& at, double specularity, double anisotropy, const Vec3d& light);

// SPEC §3 snap: l = d with λ = 0, then up to kAnchorMaxSteps damped steps
// l <- normalize(l + d(l)) with the real λ until anchorAngle < kAnchorTolerance. Never
// throws; a non-converging case (strong anisotropy at grazing angles) returns the best l
// seen, with converged = false.
AnchorSolution solveAnchorLight(const AnchorSurface& at, double specularity, double anisotropy);

// Object space <-> view space with the frame's matrices (SPEC §7 row-vector convention:
// p_view = p_object * objectToWorld * worldToCamera; an absent objectToWorld is identity).
// Throws Error when the frame has no worldToCamera (no camera is known).
Vec3d objectPointToView(const Vec3d& p, const FrameContext& ctx);
Vec3d viewPointToObject(const Vec3d& p, const FrameContext& ctx);
// Normals by the inverse transpose of the linear part, re-normalised; directions
// (tangents, lights) by the linear part, re-normalised. Precondition: |n| > 0.
Vec3d objectNormalToView(const Vec3d& n, const FrameContext& ctx);
Vec3d viewNormalToObject(const Vec3d& n, const FrameContext& ctx);
Vec3d objectDirectionToView(const Vec3d& d, const FrameContext& ctx);
Vec3d viewDirectionToObject(const Vec3d& d, const FrameContext& ctx);

// A view-space light direction expressed in `space` (the inverse of resolveLightDirection's
// transform): view as it is; world through the inverse of worldToCamera; object further
// through the inverse of objectToWorld. Without a camera every space is view (SPEC §3).
Vec3d viewDirectionToLightSpace(const Vec3d& viewDir, LightSpace space, const FrameContext& ctx);

// Azimuth and elevation in degrees of a unit direction: the inverse of directionFromAngles
// (azimuth in (-180, 180], 0 at the poles).
std::array<double, 2> anglesFromDirection(const Vec3d& dir);

// Stores `dirInLightSpace` as the light's direction: a light written as a direction gets
// the vector; a light written as azimuth and elevation gets them as constants (a curve on
// them is replaced). The space, colour and anchor are kept.
void setLightDirection(Light& light, const Vec3d& dirInLightSpace);

struct SnapResult {
    LightAnchor anchor;        // object-space point and normal (and tangent when one was given)
    AnchorSolution solution;   // view space
    Vec3d direction{0, 0, 1};  // the solved light in the light's own space
};

// The editor's snap of `layer` at a pixel: view-space P, N and T (T = 0 unknown) of the
// G-buffer under the cursor. α and λ are the layer's values at the frame (time curves at
// ctx.time, per-pixel curves at the pixel's facing n.v and at `depth`, light_facing at the
// current direction). Sets layer.light's direction and anchor and returns them. Throws
// Error without a camera (worldToCamera) in `ctx`.
SnapResult snapLight(Layer& layer, const FrameContext& ctx, const Vec3d& viewPoint, const Vec3d& viewNormal,
                     const Vec3d& viewTangent, std::optional<double> depth = std::nullopt);

}  // namespace primshade
