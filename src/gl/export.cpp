// `primshade export glsl` (gl/export.hpp): export.glsl (which includes shading.glsl) with
// the generated prelude, its preprocessor branches resolved for the variant, and the
// style's frame written in as constants (the specialized program's, programs.cpp).
#include "primshade/gl/export.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "export_text.hpp"
#include "prelude.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "programs.hpp"

namespace primshade::gl {

namespace {

using detail::appendFloatLiteral;

std::string floatText(double x) {
    std::string s;
    appendFloatLiteral(s, static_cast<float>(x));
    return s;
}

std::string vec4Text(const float* v) {
    return "vec4(" + floatText(v[0]) + ", " + floatText(v[1]) + ", " + floatText(v[2]) + ", " + floatText(v[3]) + ")";
}

std::string layerWhere(const Style& style, std::size_t index) {
    const std::string& name = style.layers[index].name;
    return "layers[" + std::to_string(index) + "]" + (name.empty() ? "" : " (" + name + ")");
}

bool usesDriver(const Param& p, Driver d) { return p.curve() != nullptr && p.curve()->driver == d; }

bool layerUsesDriver(const Layer& layer, Driver d) {
    if (const auto* keyed = std::get_if<RampCurve>(&layer.ramp); keyed != nullptr && keyed->driver == d) {
        return true;
    }
    if (const auto* angles = std::get_if<AzimuthElevation>(&layer.light.direction);
        angles != nullptr && (usesDriver(angles->azimuth, d) || usesDriver(angles->elevation, d))) {
        return true;
    }
    return std::any_of(kLayerParams.begin(), kLayerParams.end(),
                       [&](const LayerParamInfo& p) { return usesDriver(layer.*p.member, d); });
}

using detail::ExportNeeds;

ExportNeeds needsOf(const Style& style) {
    ExportNeeds n;
    for (const Layer& layer : style.layers) {
        if (!layer.enabled) {
            continue;
        }
        n.time = n.time || layerUsesDriver(layer, Driver::Time);
        n.distance = n.distance || layerUsesDriver(layer, Driver::Distance);
        n.depthRange = n.depthRange || (layerUsesDriver(layer, Driver::Depth) && !style.depthRange);
        const bool curved = !layer.enhancement.isConstant() || layer.enhancement.constant() != 0;
        n.kappa = n.kappa || curved;
        const bool aniso = !layer.anisotropy.isConstant() || layer.anisotropy.constant() != 0;
        const bool specular = !layer.specularity.isConstant() || layer.specularity.constant() > 0;
        n.tangents = n.tangents || (aniso && specular);
        n.viewFromWorld = n.viewFromWorld || layer.light.space == LightSpace::World;
        n.viewFromObject = n.viewFromObject || layer.light.space == LightSpace::Object;
    }
    return n;
}

// One layer's light for the frame, in GLSL: empty where the constant layer's light is the
// frame's (a view-space light of fixed direction).
// The GLSL vec3 of v.
std::string vec3Text(const Vec3d& v) {
    return "vec3(" + floatText(v[0]) + ", " + floatText(v[1]) + ", " + floatText(v[2]) + ")";
}

// An anchor with its own normal, solved per fragment at the point moved to view space.
std::string anchorFunction(const LightAnchor& anchor, std::size_t i) {
    const std::string n = std::to_string(i);
    std::string f = "LayerUniforms primshade_frameLayer" + n + "(float time, float distance) {\n";
    f += "    LayerUniforms L = layers[" + n + "];\n";
    f += "    // SPEC §3 anchor: the object-space point " + vec3Text(anchor.point) + " and its normal.\n";
    f += "    vec3 p = (primshade_objectToView * vec4(" + vec3Text(anchor.point) + ", 1.0)).xyz;\n";
    f += "    mat3 m = mat3(primshade_objectToView);\n";
    f += "    vec3 n = transpose(inverse(m)) * " + vec3Text(*anchor.normal) + ";\n";
    const bool tangent = anchor.tangent && dot(*anchor.tangent, *anchor.tangent) > 0;
    f += "    vec3 t = " + (tangent ? "m * " + vec3Text(*anchor.tangent) : std::string("vec3(0.0)")) + ";\n";
    f += "    L.light.xyz = primshade_anchorLight(L, normalize(n), primshade_viewAt(p), t);\n";
    f += "    return L;\n}\n";
    return f;
}

std::string frameLayerFunction(const Style& style, const Style& input, FrameUniforms& frame, std::size_t i) {
    const LayerUniforms& u = frame.layers[i];
    const Layer& layer = style.layers[static_cast<std::size_t>(u.sourceIndex)];
    const Light& light = layer.light;
    if (const auto& anchor = input.layers[static_cast<std::size_t>(u.sourceIndex)].light.anchor;
        anchor && anchor->normal) {
        return anchorFunction(*anchor, i);
    }
    const auto* angles = std::get_if<AzimuthElevation>(&light.direction);
    const bool drivenAngles = angles != nullptr && (!angles->azimuth.isConstant() || !angles->elevation.isConstant());
    if (light.space == LightSpace::View && !drivenAngles) {
        return {};
    }
    const auto angle = [&](const Param& p) {
        if (p.isConstant()) {
            return floatText(p.constant());
        }
        const Curve& c = *p.curve();
        CurveUniform cu{};
        cu.target = -1;  // no field: read by index below
        cu.driver = static_cast<std::int32_t>(c.driver == Driver::Distance ? PixelDriver::Distance : PixelDriver::Time);
        cu.interpolation = static_cast<std::int32_t>(c.interpolation);
        cu.keyOffset = static_cast<std::int32_t>(frame.keys.size());
        cu.keyCount = static_cast<std::int32_t>(c.keys.size());
        for (const CurveKey& k : c.keys) {
            frame.keys.push_back(CurveKeyUniform{static_cast<float>(k.x), static_cast<float>(k.y), {0, 0}});
        }
        frame.curves.push_back(cu);
        return "curveValue(curves[" + std::to_string(frame.curves.size() - 1) + "], " +
               (c.driver == Driver::Distance ? "distance" : "time") + ")";
    };
    const std::string n = std::to_string(i);
    std::string f = "LayerUniforms primshade_frameLayer" + n + "(float time, float distance) {\n";
    f += "    LayerUniforms L = layers[" + n + "];\n";
    if (drivenAngles) {
        const std::string az = angle(angles->azimuth);
        const std::string el = angle(angles->elevation);
        f += "    vec3 d = primshade_lightFromAngles(" + az + ", " + el + ");  // degrees\n";
    } else {
        f += "    vec3 d = L.light.xyz;  // as written, in the light's space\n";
    }
    if (light.space == LightSpace::World) {
        f += "    L.light.xyz = normalize(primshade_viewFromWorld * d);\n";
    } else if (light.space == LightSpace::Object) {
        f += "    L.light.xyz = normalize(primshade_viewFromObject * d);\n";
    } else {
        f += "    L.light.xyz = d;\n";
    }
    f += "    return L;\n}\n";
    return f;
}

void addHostUniform(GlslExport& out, std::string name, std::string type, std::string meaning) {
    out.hostUniforms.push_back({std::move(name), std::move(type), std::move(meaning)});
}

}  // namespace

GlslExport exportGlsl(const Style& input, const GlslExportOptions& options) {
    GlslExport out;
    const bool es = options.dialect == GlslDialect::Es300;
    Style style = input;
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        Layer& layer = style.layers[i];
        if (layer.enabled && layer.light.anchor) {
            const bool solved = !options.uniforms && layer.light.anchor->normal;
            if (!solved) {
                out.warnings.push_back(
                    layerWhere(style, i) +
                    (options.uniforms
                         ? ": the anchored light is the host's: resolveFrame solves it per frame (the JSON's frame "
                           "holds it as written)"
                         : ": the anchor has no normal: the light is exported as written (its last snap); solving "
                           "it per frame needs the mesh's surface at the point (snap writes the normal)"));
            } else if (const auto& t = layer.light.anchor->tangent;
                       (!t || !(dot(*t, *t) > 0)) &&
                       (!layer.anisotropy.isConstant() || layer.anisotropy.constant() != 0)) {
                out.warnings.push_back(layerWhere(style, i) +
                                       ": the anisotropic anchor has no tangent: it is solved with SPEC §1's fallback "
                                       "tangent (render takes the mesh's at the point)");
            } else if (!layer.specularity.isConstant() || !layer.anisotropy.isConstant()) {
                out.warnings.push_back(layerWhere(style, i) +
                                       ": the anchor is solved with the first keys of its driven specularity or "
                                       "anisotropy (render evaluates them at the point)");
            }
        }
        layer.light.anchor.reset();
        if (layer.enabled && layer.light.shadows) {
            out.warnings.push_back(layerWhere(style, i) +
                                   ": the light's cast shadows are not exported (the function has no shadow maps): "
                                   "the layer is shaded fully lit");
        }
        layer.light.shadows.reset();
    }
    if (!style.lines.empty()) {
        out.warnings.push_back("lines: the style's " + std::to_string(style.lines.size()) +
                               (style.lines.size() == 1 ? " line set is" : " line sets are") +
                               " not exported (render draws lines as strokes found on the mesh, SPEC §6b; the "
                               "function shades pixels)");
        style.lines.clear();
    }
    const ExportNeeds needs = needsOf(style);

    std::set<std::string> defined;
    if (options.smooth) {
        defined.insert("PRIMSHADE_SMOOTH");
    }
    if (es) {
        defined.insert("PRIMSHADE_ES");
    }
    std::map<std::string, std::string> lines;
    if (options.uniforms) {
        // Checks the style as a frame would (and gives the JSON its values).
        out.json = detail::uniformsJson(style, options);
    } else {
        defined.insert("PRIMSHADE_SPECIALIZED");
        defined.insert("PRIMSHADE_FRAME_LAYER");
        FrameContext ctx;
        ctx.frameDriversAsCurves = true;
        ctx.distance = 0;  // a distance-driven light angle is evaluated in the code
        if (!style.depthRange) {
            ctx.depthRange = std::array<double, 2>{0, 1};  // the host's, in the code
        }
        FrameUniforms frame = resolveFrame(style, ctx);
        std::vector<std::string> functions(frame.layers.size());
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            functions[i] = frameLayerFunction(style, input, frame, i);
        }
        std::string decl = detail::specializedConstants(frame, "\n");
        std::string layersLine;
        std::string frameText;
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            const std::string n = std::to_string(i);
            if (functions[i].empty()) {
                layersLine += (i == 0 ? "" : " ") + std::string("PRIMSHADE_LAYER(layers[") + n + "])";
            } else {
                decl += "\nLayerUniforms primshade_frameLayer" + n + "(float time, float distance);";
                layersLine += (i == 0 ? "" : " ") + std::string("PRIMSHADE_LAYER(primshade_frameLayer") + n +
                              "(s.time, s.distance))";
            }
        }
        decl += "\n// Layer i of this frame (compositeLayers' PRIMSHADE_LAYER): layers[i] or primshade_frameLayer<i>.";
        decl += "\n#define PRIMSHADE_FRAME_LAYER(layer) layer";
        lines["PRIMSHADE_SPECIALIZED"] = decl;
        lines["PRIMSHADE_LAYERS"] = layersLine.empty() ? "// (no enabled layers)" : layersLine;

        frameText += "const vec4 primshade_base = " + vec4Text(frame.base) + ";  // blend space\n";
        frameText += "const vec4 primshade_background = " + vec4Text(frame.background) + ";  // blend space\n";
        frameText += "const int primshade_transparent = " + std::to_string(frame.transparent) + ";\n";
        frameText += "const int primshade_blendSpace = " + std::to_string(frame.blendSpace) + ";\n";
        frameText += "const float primshade_curvatureScale = " + floatText(frame.curvatureScale) + ";\n";
        frameText += "const int primshade_needsDepth = " + std::to_string(frame.needsDepth ? 1 : 0) + ";\n";
        if (frame.needsDepth && !style.depthRange) {
            frameText += "uniform float primshade_depthNear;   // host: the depth driver's near (view depth)\n";
            frameText += "uniform float primshade_depthScale;  // host: 1 / (far - near)\n";
            addHostUniform(out, "primshade_depthNear", "float",
                           "the depth driver's near view depth, scene units (the style has no depth_range; "
                           "primshade render uses the scene bounding sphere's nearest point)");
            addHostUniform(out, "primshade_depthScale", "float", "1 / (far - near) of the depth driver");
        } else {
            frameText += "const float primshade_depthNear = " + floatText(frame.depthNear) + ";\n";
            frameText += "const float primshade_depthScale = " + floatText(frame.depthScale) + ";\n";
        }
        if (needs.distance) {
            frameText += "uniform float primshade_distance;  // host: camera to scene centre, scene units\n";
            addHostUniform(out, "primshade_distance", "float", "camera to scene centre, scene units (distance driver)");
        } else {
            frameText += "const float primshade_distance = 0.0;  // no distance driver\n";
        }
        if (needs.viewFromWorld) {
            frameText += "uniform mat3 primshade_viewFromWorld;   // host: world to view, rotation part\n";
            addHostUniform(out, "primshade_viewFromWorld", "mat3",
                           "world to view directions (mat3 of the view matrix) for world-space lights");
        }
        if (std::any_of(input.layers.begin(), input.layers.end(),
                        [](const Layer& l) { return l.enabled && l.light.anchor && l.light.anchor->normal; })) {
            frameText += "uniform mat4 primshade_objectToView;  // host: the model-view matrix (anchored lights)\n";
            addHostUniform(out, "primshade_objectToView", "mat4",
                           "object to view (the model-view matrix) for anchored lights (SPEC §3)");
        }
        if (needs.viewFromObject) {
            frameText += "uniform mat3 primshade_viewFromObject;  // host: object to view, rotation part\n";
            addHostUniform(out, "primshade_viewFromObject", "mat3",
                           "object to view directions (mat3 of the model-view matrix) for object-space lights");
        }
        for (const std::string& f : functions) {
            frameText += f;
        }
        lines["PRIMSHADE_EXPORT_FRAME"] = frameText;
    }
    std::string body = detail::resolveBranches(detail::exportSource(),
                                               {"PRIMSHADE_SPECIALIZED", "PRIMSHADE_STORAGE_BUFFERS",
                                                "PRIMSHADE_SMOOTH", "PRIMSHADE_ES", "PRIMSHADE_FRAME_LAYER"},
                                               defined, lines);
    if (es) {
        body = detail::withoutBindings(body);
    }
    // export.glsl's opening comment is about the exporter; the usage comment replaces it.
    while (body.rfind("//", 0) == 0) {
        const auto eol = body.find('\n');
        body.erase(0, eol == std::string::npos ? body.size() : eol + 1);
    }
    out.glsl = detail::usageComment(input, options, out, needs) +
               (es ? "precision highp float;\nprecision highp int;\n" : "") + body + detail::undefines(body);
    return out;
}

}  // namespace primshade::gl
