// Frame setup (SPEC §2, §3, §4, §6): file values to shader uniforms.
#include "primshade/core/frame.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "primshade/core/anchor.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/layer_schema.hpp"

namespace primshade {

namespace {

constexpr double kDegToRad = kDegreesToRadians;

// The value of driver `d` for this frame; lightFacing is l.v with v = (0,0,1), when known.
double driverValue(Driver d, const FrameContext& ctx, std::optional<double> lightFacing, const std::string& where) {
    switch (d) {
        case Driver::Time: return ctx.time;
        case Driver::Distance:
            if (!ctx.distance) {
                throw Error(where + ": the \"distance\" driver needs a camera (renders only)");
            }
            return *ctx.distance;
        case Driver::LightFacing:
            if (!lightFacing) {
                throw Error(where + ": a light's own direction cannot be driven by \"light_facing\"");
            }
            return *lightFacing;
        case Driver::Depth:
        case Driver::Facing: break;
    }
    throw Error(where + ": a light's direction is one per layer: the per-pixel driver \"" + std::string(enumName(d)) +
                "\" cannot drive it");
}

double evaluateParam(const Param& p, const FrameContext& ctx, std::optional<double> lightFacing,
                     const std::string& where) {
    if (p.isConstant()) {
        return p.constant();
    }
    return p.curve()->evaluate(driverValue(p.curve()->driver, ctx, lightFacing, where));
}

std::array<float, 3> toBlendSpace(const Color& c, BlendSpace space) {
    if (space == BlendSpace::Linear) {
        return {static_cast<float>(srgbToLinear(c.r)), static_cast<float>(srgbToLinear(c.g)),
                static_cast<float>(srgbToLinear(c.b))};
    }
    return {static_cast<float>(c.r), static_cast<float>(c.g), static_cast<float>(c.b)};
}

// Converts the ramp's stop colours in place to the blend space.
void toBlendSpace(Ramp& ramp, BlendSpace space) {
    if (space != BlendSpace::Linear) {
        return;
    }
    for (RampStop& stop : ramp.stops) {
        stop.color = {srgbToLinear(stop.color.r), srgbToLinear(stop.color.g), srgbToLinear(stop.color.b)};
    }
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }

PixelDriver pixelDriver(Driver d) {
    switch (d) {
        case Driver::Depth: return PixelDriver::Depth;
        case Driver::Facing: return PixelDriver::Facing;
        case Driver::Time: return PixelDriver::Time;
        case Driver::LightFacing: return PixelDriver::LightFacing;
        case Driver::Distance: return PixelDriver::Distance;
    }
    return PixelDriver::Facing;
}

}  // namespace

double intensityExponent(double falloffRad, double cutoffRad) {
    const double fEff = std::max(falloffRad, 0.01 * kDegToRad);
    if (fEff >= cutoffRad) {
        return 0.0;
    }
    const double s = std::sin(fEff / 2) / std::sin(cutoffRad / 2);
    return std::log(0.5) / std::log1p(-s * s);
}

Vec3d resolveLightDirection(const Light& light, const FrameContext& ctx) {
    Vec3d dir{};
    if (const auto* raw = std::get_if<Vec3d>(&light.direction)) {
        dir = normalized(*raw);
    } else {
        const auto& angles = std::get<AzimuthElevation>(light.direction);
        const double az = evaluateParam(angles.azimuth, ctx, std::nullopt, "light.azimuth");
        const double el = evaluateParam(angles.elevation, ctx, std::nullopt, "light.elevation");
        dir = directionFromAngles(az, el);
    }
    if (light.space == LightSpace::View || !ctx.worldToCamera) {
        return dir;
    }
    if (light.space == LightSpace::Object && ctx.objectToWorld) {
        dir = transformDirection(dir, *ctx.objectToWorld);
    }
    if (light.space == LightSpace::World && ctx.worldLightTurnDeg != 0) {
        // About +Y, as the azimuth turns (from +Z toward +X).
        const double a = ctx.worldLightTurnDeg * (3.14159265358979323846 / 180.0);
        const double c = std::cos(a), s = std::sin(a);
        dir = {c * dir[0] + s * dir[2], dir[1], -s * dir[0] + c * dir[2]};
    }
    const Vec3d view = transformDirection(dir, *ctx.worldToCamera);
    const double len = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
    if (!(len > 1e-12) || !std::isfinite(len)) {
        throw Error("light: the camera transform maps the light direction to zero");
    }
    return {view[0] / len, view[1] / len, view[2] / len};
}

Ramp evaluateRamp(const RampParam& ramp, double x) {
    if (const auto* plain = std::get_if<Ramp>(&ramp)) {
        return *plain;
    }
    const auto& keyed = std::get<RampCurve>(ramp);
    const auto& keys = keyed.keys;
    if (x <= keys.front().x || keys.size() == 1) {
        return keys.front().ramp;
    }
    if (x >= keys.back().x) {
        Ramp last = keys.back().ramp;
        const Ramp& first = keys.front().ramp;
        last.interpolation = first.interpolation;
        last.domain = first.domain;
        last.offset = first.offset;
        last.slope = first.slope;
        return last;
    }
    std::size_t i = 0;
    while (i + 1 < keys.size() && keys[i + 1].x <= x) {
        ++i;
    }
    const Ramp& a = keys[i].ramp;
    const Ramp& b = keys[i + 1].ramp;
    double t = (x - keys[i].x) / (keys[i + 1].x - keys[i].x);
    if (keyed.interpolation == Interpolation::Constant) {
        t = 0;
    } else if (keyed.interpolation == Interpolation::Smooth) {
        t = smoothWeight(t);
    }
    Ramp out = keys.front().ramp;  // interpolation, domain, offset, slope of the first key
    for (std::size_t s = 0; s < out.stops.size(); ++s) {
        out.stops[s].pos = lerp(a.stops[s].pos, b.stops[s].pos, t);
        out.stops[s].alpha = lerp(a.stops[s].alpha, b.stops[s].alpha, t);
        out.stops[s].color = {lerp(a.stops[s].color.r, b.stops[s].color.r, t),
                              lerp(a.stops[s].color.g, b.stops[s].color.g, t),
                              lerp(a.stops[s].color.b, b.stops[s].color.b, t)};
    }
    return out;
}

namespace {

// Driver values at one point (the anchor's), for per-pixel curves evaluated once.
struct PointDrivers {
    std::optional<double> depth;  // absent: no depth range
    double facing = 0;
};

bool usesDepth(const Param& p) { return p.curve() != nullptr && p.curve()->driver == Driver::Depth; }

bool layerUsesDepth(const Layer& layer) {
    const auto* keyed = std::get_if<RampCurve>(&layer.ramp);
    return std::any_of(kLayerParams.begin(), kLayerParams.end(),
                       [&](const LayerParamInfo& p) { return usesDepth(layer.*p.member); }) ||
           (keyed != nullptr && keyed->driver == Driver::Depth);
}

// The depth driver's (near, far) of SPEC §6 for this frame, or nullopt.
std::optional<std::array<double, 2>> depthRangeFor(const Style& style, const FrameContext& ctx) {
    if (style.depthRange) {
        return std::array<double, 2>{style.depthRange->near, style.depthRange->far};
    }
    return ctx.depthRange;
}

// The surface and light of an anchored layer, solved in view space (SPEC §3).
Vec3d solveAnchor(const Layer& layer, const FrameContext& ctx, const std::string& where,
                  const std::optional<std::array<double, 2>>& range) {
    const LightAnchor& anchor = *layer.light.anchor;
    const std::string at = where + ".light.anchor";
    if (!ctx.worldToCamera || !ctx.objectToWorld) {
        throw Error(at +
                    ": an anchored light needs the camera and object transforms (in a G-buffer: the worldToCamera "
                    "and primshade:objectToWorld header attributes)");
    }
    const Vec3d point = objectPointToView(anchor.point, ctx);
    if (!ctx.orthographic && !(std::sqrt(dot(point, point)) > 1e-12)) {
        throw Error(at + ": the point is at the camera");
    }
    AnchorSample sample;
    std::optional<AnchorSample> found;
    if (ctx.anchorSurface && (!anchor.normal || !anchor.tangent)) {
        found = ctx.anchorSurface(anchor.point, point);
    }
    if (anchor.normal) {
        sample.normal = objectNormalToView(*anchor.normal, ctx);
        if (anchor.tangent) {  // 0: unknown, the SPEC §1 fallback
            if (dot(*anchor.tangent, *anchor.tangent) > 0) {
                sample.tangent = objectDirectionToView(*anchor.tangent, ctx);
            }
        } else if (found) {
            sample.tangent = found->tangent;  // the surface's where there is one
        }
    } else {
        if (!found) {
            throw Error(at +
                        ": no surface at the point (it is off screen, hidden or outside the G-buffer's positions); "
                        "give the anchor its \"normal\" (snap writes it)");
        }
        sample = *found;
    }
    const AnchorSurface surface = anchorSurfaceAt(point, sample.normal, sample.tangent, ctx.orthographic);
    // α and λ at the point: per-pixel drivers there, light_facing of the light as written.
    PointDrivers drivers;
    drivers.facing = dot(normalized(sample.normal), surface.view);
    if (range) {
        const double span = (*range)[1] - (*range)[0];
        drivers.depth = std::clamp((-point[2] - (*range)[0]) / span, 0.0, 1.0);
    }
    const double writtenFacing = resolveLightDirection(layer.light, ctx)[2];
    const auto atPoint = [&](const Param& p, const char* key) {
        const Curve* c = p.curve();
        if (c == nullptr || !isPerPixel(c->driver)) {
            return evaluateParam(p, ctx, writtenFacing, where + "." + key);
        }
        return c->evaluate(c->driver == Driver::Facing ? drivers.facing : drivers.depth.value_or(0));
    };
    return solveAnchorLight(surface, atPoint(layer.specularity, "specularity"), atPoint(layer.anisotropy, "anisotropy"))
        .light;
}

}  // namespace

FrameUniforms resolveFrame(const Style& style, const FrameContext& ctx) {
    FrameUniforms frame{};
    const BlendSpace space = style.blendSpace;
    const auto base = toBlendSpace(style.base, space);
    frame.base[0] = base[0];
    frame.base[1] = base[1];
    frame.base[2] = base[2];
    frame.base[3] = 1;
    frame.transparent = style.background.transparent ? 1 : 0;
    if (!style.background.transparent) {
        const auto bg = toBlendSpace(style.background.color, space);
        frame.background[0] = bg[0];
        frame.background[1] = bg[1];
        frame.background[2] = bg[2];
        frame.background[3] = 1;
    }
    frame.blendSpace = static_cast<std::int32_t>(space);
    frame.curvatureSource = static_cast<std::int32_t>(style.curvature.source);
    frame.curvatureScale = static_cast<float>(style.curvature.scale);
    frame.baseFromAlbedo = style.baseFromMaterial ? 1 : 0;
    frame.needsAlbedo = style.baseFromMaterial;

    // Drivers kept as curves: the per-pixel ones, and with frameDriversAsCurves every one.
    const auto asCurve = [&](Driver d) { return isPerPixel(d) || ctx.frameDriversAsCurves; };

    // SPEC §6 depth range, checked where some enabled layer is depth-driven.
    const std::optional<std::array<double, 2>> range = depthRangeFor(style, ctx);
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        const Layer& layer = style.layers[i];
        if (!layer.enabled || !layerUsesDepth(layer)) {
            continue;
        }
        const std::string where = "layers[" + std::to_string(i) + "]";
        if (!range) {
            throw Error(where +
                        ": the \"depth\" driver needs a depth range: the style's depth_range, or view positions (P) "
                        "in the G-buffer");
        }
        if (!((*range)[1] - (*range)[0] >= 1e-6)) {
            throw Error(where + ": the \"depth\" driver needs far - near >= 1e-6, got the depth range [" +
                        std::to_string((*range)[0]) + ", " + std::to_string((*range)[1]) +
                        "] (set the style's depth_range)");
        }
        frame.needsDepth = true;
    }
    if (frame.needsDepth) {
        frame.depthNear = static_cast<float>((*range)[0]);
        frame.depthScale = static_cast<float>(1.0 / ((*range)[1] - (*range)[0]));
    }

    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        const Layer& layer = style.layers[i];
        if (!layer.enabled) {
            continue;
        }
        const std::string where = "layers[" + std::to_string(i) + "]";
        LayerUniforms u{};
        Vec3d l{};
        try {
            l = layer.light.anchor ? solveAnchor(layer, ctx, where, frame.needsDepth ? range : std::nullopt)
                                   : resolveLightDirection(layer.light, ctx);
        } catch (const Error& e) {
            const std::string what = e.what();
            throw Error(what.rfind(where, 0) == 0 ? what : where + "." + what);
        }
        const double lightFacing = l[2];
        u.curveOffset = static_cast<std::int32_t>(frame.curves.size());
        // A per-frame param's value; a per-pixel one's value at its first key (the
        // uniform field is then replaced per pixel) and its curve in frame.curves.
        const auto param = [&](const Param& p, const char* key, CurveTarget target, double scale) {
            const Curve* c = p.curve();
            if (c == nullptr || !asCurve(c->driver)) {
                return evaluateParam(p, ctx, lightFacing, where + "." + key) * scale;
            }
            CurveUniform cu{};
            cu.target = static_cast<std::int32_t>(target);
            cu.driver = static_cast<std::int32_t>(pixelDriver(c->driver));
            cu.interpolation = static_cast<std::int32_t>(c->interpolation);
            cu.keyOffset = static_cast<std::int32_t>(frame.keys.size());
            cu.keyCount = static_cast<std::int32_t>(c->keys.size());
            for (const CurveKey& k : c->keys) {
                frame.keys.push_back(CurveKeyUniform{static_cast<float>(k.x), static_cast<float>(k.y * scale), {0, 0}});
            }
            frame.curves.push_back(cu);
            frame.needsFacing = frame.needsFacing || c->driver == Driver::Facing;
            return c->keys.front().y * scale;
        };
        u.light[0] = static_cast<float>(l[0]);
        u.light[1] = static_cast<float>(l[1]);
        u.light[2] = static_cast<float>(l[2]);
        const auto lc = toBlendSpace(layer.light.color, space);
        u.lightColor[0] = lc[0];
        u.lightColor[1] = lc[1];
        u.lightColor[2] = lc[2];

        // Every parameter in the uniforms' unit (kLayerParams: key, curve target, scale).
        std::array<double, kLayerParamCount> value{};
        for (const LayerParamInfo& p : kLayerParams) {
            value[static_cast<std::size_t>(p.id)] = param(layer.*p.member, p.key, p.target, p.toUniform);
        }
        const auto at = [&](LayerParamId id) { return value[static_cast<std::size_t>(id)]; };
        const double cutoff = at(LayerParamId::Cutoff);
        const double falloff = at(LayerParamId::Falloff);
        u.specularity = static_cast<float>(at(LayerParamId::Specularity));
        u.extent = static_cast<float>(at(LayerParamId::Extent));
        u.cutoff = static_cast<float>(cutoff);
        u.falloff = static_cast<float>(falloff);
        u.gamma = static_cast<float>(intensityExponent(falloff, cutoff));
        u.anisotropy = static_cast<float>(at(LayerParamId::Anisotropy));
        u.enhancement = static_cast<float>(at(LayerParamId::Enhancement));
        u.transition = static_cast<float>(at(LayerParamId::Transition));
        u.opacity = static_cast<float>(at(LayerParamId::Opacity));
        u.tint = static_cast<float>(at(LayerParamId::Tint));
        const Curve* tintCurve = layer.tint.curve();
        frame.needsAlbedo =
            frame.needsAlbedo || u.tint != 0.0f || (tintCurve != nullptr && isPerPixel(tintCurve->driver));
        u.sinHalfCutoff = static_cast<float>(std::sin(cutoff / 2));
        u.blend = static_cast<std::int32_t>(layer.blend);
        u.sourceIndex = static_cast<std::int32_t>(i);
        u.shadowSlot = -1;
        if (const auto& shadows = layer.light.shadows) {
            u.shadowSlot = static_cast<std::int32_t>(frame.shadowLayers().size());
            u.shadowStrength = static_cast<float>(shadows->strength);
            u.shadowSoftness = static_cast<float>(shadows->softness * kDegreesToRadians);
        }

        // Ramp colours in the blend space: keyed ramps interpolate there, stop by stop.
        Ramp ramp;
        std::vector<Ramp> keyRamps;  // a per-pixel keyed ramp: every key, in the blend space
        if (const auto* keyed = std::get_if<RampCurve>(&layer.ramp)) {
            RampCurve inSpace = *keyed;
            for (RampKey& key : inSpace.keys) {
                toBlendSpace(key.ramp, space);
            }
            if (asCurve(keyed->driver)) {
                ramp = inSpace.keys.front().ramp;
                CurveUniform cu{};
                cu.target = static_cast<std::int32_t>(CurveTarget::Ramp);
                cu.driver = static_cast<std::int32_t>(pixelDriver(keyed->driver));
                cu.interpolation = static_cast<std::int32_t>(keyed->interpolation);
                cu.keyOffset = static_cast<std::int32_t>(frame.keys.size());
                cu.keyCount = static_cast<std::int32_t>(inSpace.keys.size());
                for (std::size_t k = 0; k < inSpace.keys.size(); ++k) {
                    frame.keys.push_back(
                        CurveKeyUniform{static_cast<float>(inSpace.keys[k].x), static_cast<float>(k), {0, 0}});
                    keyRamps.push_back(inSpace.keys[k].ramp);
                }
                frame.curves.push_back(cu);
                frame.needsFacing = frame.needsFacing || keyed->driver == Driver::Facing;
            } else {
                ramp = evaluateRamp(inSpace, driverValue(keyed->driver, ctx, lightFacing, where + ".ramp"));
            }
        } else {
            ramp = std::get<Ramp>(layer.ramp);
            toBlendSpace(ramp, space);
        }
        if (keyRamps.empty()) {
            keyRamps.push_back(ramp);
        }
        u.curveCount = static_cast<std::int32_t>(frame.curves.size()) - u.curveOffset;
        if (u.curveCount == 0) {
            u.curveOffset = 0;
        }
        u.rampOffset = static_cast<float>(ramp.offset);
        u.rampSlope = static_cast<float>(ramp.slope);
        u.rampScale = static_cast<float>(ramp.domain == RampDomain::Cutoff ? 1.0 / cutoff : 1.0 / std::numbers::pi);
        u.rampDomain = static_cast<std::int32_t>(ramp.domain);
        u.rampInterpolation = static_cast<std::int32_t>(ramp.interpolation);
        u.stopOffset = static_cast<std::int32_t>(frame.stops.size());
        u.stopCount = static_cast<std::int32_t>(ramp.stops.size());
        for (const Ramp& r : keyRamps) {
            for (const RampStop& stop : r.stops) {
                RampStopUniform s{};
                s.color[0] = static_cast<float>(stop.color.r);
                s.color[1] = static_cast<float>(stop.color.g);
                s.color[2] = static_cast<float>(stop.color.b);
                s.color[3] = static_cast<float>(stop.alpha);
                s.pos = static_cast<float>(stop.pos);
                frame.stops.push_back(s);
            }
        }
        frame.layers.push_back(u);
    }
    return frame;
}

FrameSet resolveFrames(const Style& style, const std::vector<std::string>& materialNames, const FrameContext& ctx) {
    FrameSet set;
    set.styles.push_back(resolveFrame(style, ctx));
    if (style.materials.empty()) {
        return set;
    }
    // One FrameUniforms per material style some material uses, in the style's order.
    std::vector<std::int32_t> styleOfEntry(style.materials.size(), -1);
    set.styleOfMaterial.assign(materialNames.size(), 0);
    for (std::size_t m = 0; m < materialNames.size(); ++m) {
        const MaterialStyle* entry = materialStyleFor(style, materialNames[m]);
        if (entry == nullptr) {
            continue;
        }
        const auto e = static_cast<std::size_t>(entry - style.materials.data());
        if (styleOfEntry[e] < 0) {
            Style own = entry->style;
            own.background = style.background;
            own.blendSpace = style.blendSpace;
            own.materials.clear();
            try {
                set.styles.push_back(resolveFrame(own, ctx));
            } catch (const Error& err) {
                throw Error("materials." + entry->pattern + "." + err.what());
            }
            styleOfEntry[e] = static_cast<std::int32_t>(set.styles.size() - 1);
        }
        set.styleOfMaterial[m] = styleOfEntry[e];
    }
    return set;
}

}  // namespace primshade
