// Anchored lights (SPEC §3): the snap solve and the space conversions it needs.
#include "primshade/core/anchor.hpp"

#include <cmath>
#include <numbers>

#include "primshade/core/error.hpp"
#include "primshade/core/shading.hpp"

namespace primshade {

namespace {

shading::Vec3f toFloat(const Vec3d& v) {
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

Vec3d toDouble(shading::Vec3f v) { return {v.x, v.y, v.z}; }

double length(const Vec3d& v) { return std::sqrt(dot(v, v)); }

// The angle between two unit vectors, accurate near 0 (acos is not).
double angleBetween(const Vec3d& a, const Vec3d& b) { return std::atan2(length(cross(a, b)), dot(a, b)); }

LayerUniforms primitive(double specularity, double anisotropy) {
    LayerUniforms L{};
    L.specularity = static_cast<float>(specularity);
    L.anisotropy = static_cast<float>(anisotropy);
    return L;
}

shading::Surface surfaceOf(const AnchorSurface& at) {
    return shading::makeSurface(toFloat(at.normal), shading::normalize(toFloat(at.view)), toFloat(at.tangent), 0.0f);
}

// d(l) of shading.hpp at the surface, in the reference's float arithmetic.
Vec3d centreOf(const LayerUniforms& L, const shading::Surface& s, const Vec3d& l) {
    return toDouble(shading::centreDirection(L, s, toFloat(l)));
}

Vec3d renormalised(const Vec3d& v, const char* what) {
    const double len = length(v);
    if (!(len > 1e-12) || !std::isfinite(len)) {
        throw Error(std::string("anchor: the frame's transforms map the ") + what + " to zero");
    }
    return {v[0] / len, v[1] / len, v[2] / len};
}

Mat4d objectToView(const FrameContext& ctx) {
    if (!ctx.worldToCamera) {
        throw Error("anchor: anchored lights need a camera (worldToCamera)");
    }
    return ctx.objectToWorld ? multiply(*ctx.objectToWorld, *ctx.worldToCamera) : *ctx.worldToCamera;
}

// n (L^-1)^T for the linear part L of m (row vectors).
Vec3d transformNormal(const Vec3d& n, const Mat4d& m) {
    const Mat4d inv = affineInverse(m);
    Vec3d out{};
    for (std::size_t c = 0; c < 3; ++c) {
        out[c] = n[0] * inv[c][0] + n[1] * inv[c][1] + n[2] * inv[c][2];
    }
    return out;
}

}  // namespace

Vec3d viewVectorAt(const Vec3d& viewPoint, bool orthographic) {
    if (orthographic) {
        return {0, 0, 1};
    }
    return normalized(Vec3d{-viewPoint[0], -viewPoint[1], -viewPoint[2]});
}

AnchorSurface anchorSurfaceAt(const Vec3d& viewPoint, const Vec3d& viewNormal, const Vec3d& viewTangent,
                              bool orthographic) {
    AnchorSurface at;
    at.normal = viewNormal;
    at.view = viewVectorAt(viewPoint, orthographic);
    at.tangent = viewTangent;
    return at;
}

double anchorAngle(const AnchorSurface& at, double specularity, double anisotropy, const Vec3d& light) {
    const shading::Surface s = surfaceOf(at);
    const Vec3d l = normalized(light);
    return angleBetween(centreOf(primitive(specularity, anisotropy), s, l), l);
}

AnchorSolution solveAnchorLight(const AnchorSurface& at, double specularity, double anisotropy) {
    const shading::Surface s = surfaceOf(at);
    const LayerUniforms real = primitive(specularity, anisotropy);
    // l = d with λ = 0: exact for α = 0, α = 1 or λ = 0 (d does not depend on l there).
    Vec3d l = centreOf(primitive(specularity, 0.0), s, toDouble(s.n));
    AnchorSolution best;
    best.light = l;
    best.angle = angleBetween(centreOf(real, s, l), l);
    best.steps = 0;
    for (int step = 1; step <= kAnchorMaxSteps && !(best.angle < kAnchorTolerance); ++step) {
        const Vec3d d = centreOf(real, s, l);
        const Vec3d sum{l[0] + d[0], l[1] + d[1], l[2] + d[2]};
        if (!(length(sum) > 1e-12)) {
            break;  // d = -l: no damped step exists
        }
        l = normalized(sum);
        const double angle = angleBetween(centreOf(real, s, l), l);
        if (angle < best.angle) {
            best.light = l;
            best.angle = angle;
            best.steps = step;
        }
    }
    best.converged = best.angle < kAnchorTolerance;
    return best;
}

Vec3d objectPointToView(const Vec3d& p, const FrameContext& ctx) { return transformPoint(p, objectToView(ctx)); }

Vec3d viewPointToObject(const Vec3d& p, const FrameContext& ctx) {
    return transformPoint(p, affineInverse(objectToView(ctx)));
}

Vec3d objectNormalToView(const Vec3d& n, const FrameContext& ctx) {
    return renormalised(transformNormal(n, objectToView(ctx)), "anchor normal");
}

Vec3d viewNormalToObject(const Vec3d& n, const FrameContext& ctx) {
    return renormalised(transformNormal(n, affineInverse(objectToView(ctx))), "anchor normal");
}

Vec3d objectDirectionToView(const Vec3d& d, const FrameContext& ctx) {
    return renormalised(transformDirection(d, objectToView(ctx)), "direction");
}

Vec3d viewDirectionToObject(const Vec3d& d, const FrameContext& ctx) {
    return renormalised(transformDirection(d, affineInverse(objectToView(ctx))), "direction");
}

Vec3d viewDirectionToLightSpace(const Vec3d& viewDir, LightSpace space, const FrameContext& ctx) {
    const Vec3d dir = normalized(viewDir);
    if (space == LightSpace::View || !ctx.worldToCamera) {
        return dir;
    }
    Vec3d world = renormalised(transformDirection(dir, affineInverse(*ctx.worldToCamera)), "light direction");
    if (space == LightSpace::World && ctx.worldLightTurnDeg != 0) {
        // Undo resolveLightDirection's turn about +Y (render --light-orbit).
        const double a = -ctx.worldLightTurnDeg * (std::numbers::pi / 180.0);
        const double c = std::cos(a), s = std::sin(a);
        world = {c * world[0] + s * world[2], world[1], -s * world[0] + c * world[2]};
    }
    if (space == LightSpace::Object && ctx.objectToWorld) {
        world = renormalised(transformDirection(world, affineInverse(*ctx.objectToWorld)), "light direction");
    }
    return world;
}

std::array<double, 2> anglesFromDirection(const Vec3d& dir) {
    const Vec3d d = normalized(dir);
    constexpr double kRadToDeg = 180.0 / std::numbers::pi;
    const double horizontal = std::hypot(d[0], d[2]);
    const double elevation = std::atan2(d[1], horizontal) * kRadToDeg;
    const double azimuth = horizontal > 0 ? std::atan2(d[0], d[2]) * kRadToDeg : 0.0;
    return {azimuth == -180.0 ? 180.0 : azimuth, elevation};
}

void setLightDirection(Light& light, const Vec3d& dirInLightSpace) {
    const Vec3d d = normalized(dirInLightSpace);
    if (std::holds_alternative<AzimuthElevation>(light.direction)) {
        const auto angles = anglesFromDirection(d);
        light.direction = AzimuthElevation{Param{angles[0]}, Param{angles[1]}};
    } else {
        light.direction = d;
    }
}

namespace {

// A parameter of the layer evaluated at the snap point.
double paramAt(const Param& p, const FrameContext& ctx, double facing, std::optional<double> depth, double lightFacing,
               const char* key) {
    const Curve* curve = p.curve();
    if (curve == nullptr) {
        return p.constant();
    }
    switch (curve->driver) {
        case Driver::Time: return curve->evaluate(ctx.time);
        case Driver::Facing: return curve->evaluate(facing);
        case Driver::LightFacing: return curve->evaluate(lightFacing);
        case Driver::Depth:
            if (!depth) {
                throw Error(std::string("snap: ") + key + " is driven by depth: the snap needs the point's depth");
            }
            return curve->evaluate(*depth);
        case Driver::Distance:
            if (!ctx.distance) {
                throw Error(std::string("snap: ") + key + ": the \"distance\" driver needs a camera (renders only)");
            }
            return curve->evaluate(*ctx.distance);
    }
    return p.constant();
}

}  // namespace

SnapResult snapLight(Layer& layer, const FrameContext& ctx, const Vec3d& viewPoint, const Vec3d& viewNormal,
                     const Vec3d& viewTangent, std::optional<double> depth) {
    if (!ctx.worldToCamera) {
        throw Error("snap: anchored lights need a camera (worldToCamera)");
    }
    if (!(length(viewNormal) > 0)) {
        throw Error("snap: the point has no normal");
    }
    const AnchorSurface at = anchorSurfaceAt(viewPoint, viewNormal, viewTangent, ctx.orthographic);
    const double facing = dot(normalized(viewNormal), at.view);
    const double lightFacing = resolveLightDirection(layer.light, ctx)[2];
    const double specularity = paramAt(layer.specularity, ctx, facing, depth, lightFacing, "specularity");
    const double anisotropy = paramAt(layer.anisotropy, ctx, facing, depth, lightFacing, "anisotropy");

    SnapResult result;
    result.solution = solveAnchorLight(at, specularity, anisotropy);
    result.direction = viewDirectionToLightSpace(result.solution.light, layer.light.space, ctx);
    result.anchor.point = viewPointToObject(viewPoint, ctx);
    result.anchor.normal = viewNormalToObject(viewNormal, ctx);
    if (length(viewTangent) > 0) {
        result.anchor.tangent = viewDirectionToObject(viewTangent, ctx);
    }
    setLightDirection(layer.light, result.direction);
    layer.light.anchor = result.anchor;
    return result;
}

}  // namespace primshade
