// Style files (SPEC §8): the canonical writer. Every key is written, defaults included, in
// the schema's order (style_io.hpp: schemaKeys; the layer parameters are layer_schema.hpp's),
// so that parseStyle(serializeStyle(s)) == s and a saved file diffs cleanly against the
// file it was opened from once that file is canonical.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "primshade/core/file_io.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade {

namespace {

using ordered = nlohmann::ordered_json;

// Integral values print without ".0"; everything else with the shortest digits that read
// back as the same double (nlohmann's dtoa). -0.0 stays a float so its sign survives.
ordered numberJson(double x) {
    constexpr double kExactInteger = 9007199254740992.0;  // 2^53
    if (std::isfinite(x) && x == std::trunc(x) && std::fabs(x) <= kExactInteger && !(x == 0 && std::signbit(x))) {
        return ordered(static_cast<std::int64_t>(x));
    }
    return ordered(x);
}

// "#rrggbb" when every channel is exactly k / 255.0 (so reading reproduces the double),
// else [r, g, b].
ordered colorJson(const Color& color) {
    const std::array<double, 3> channels{color.r, color.g, color.b};
    std::string hex = "#";
    constexpr std::string_view kDigits = "0123456789abcdef";
    for (const double c : channels) {
        const double scaled = std::round(c * 255.0);
        if (!(scaled >= 0 && scaled <= 255) || static_cast<int>(scaled) / 255.0 != c) {
            return ordered::array({numberJson(color.r), numberJson(color.g), numberJson(color.b)});
        }
        const int k = static_cast<int>(scaled);
        hex += kDigits[static_cast<std::size_t>(k / 16)];
        hex += kDigits[static_cast<std::size_t>(k % 16)];
    }
    return ordered(hex);
}

ordered vec3Json(const Vec3d& v) { return ordered::array({numberJson(v[0]), numberJson(v[1]), numberJson(v[2])}); }

ordered paramJson(const Param& param) {
    const Curve* curvePointer = param.curve();
    if (curvePointer == nullptr) {
        return numberJson(param.constant());
    }
    const Curve& curve = *curvePointer;
    ordered keys = ordered::array();
    for (const CurveKey& key : curve.keys) {
        keys.push_back(ordered::array({numberJson(key.x), numberJson(key.y)}));
    }
    ordered out = ordered::object();
    out["driver"] = enumName(curve.driver);
    out["keys"] = std::move(keys);
    out["interpolation"] = enumName(curve.interpolation);
    return out;
}

ordered rampJson(const Ramp& ramp) {
    ordered stops = ordered::array();
    for (const RampStop& stop : ramp.stops) {
        ordered s = ordered::object();
        s["pos"] = numberJson(stop.pos);
        s["color"] = colorJson(stop.color);
        s["alpha"] = numberJson(stop.alpha);
        stops.push_back(std::move(s));
    }
    ordered out = ordered::object();
    out["stops"] = std::move(stops);
    out["interpolation"] = enumName(ramp.interpolation);
    out["domain"] = enumName(ramp.domain);
    out["offset"] = numberJson(ramp.offset);
    out["slope"] = numberJson(ramp.slope);
    return out;
}

ordered rampParamJson(const RampParam& param) {
    if (const Ramp* ramp = std::get_if<Ramp>(&param)) {
        return rampJson(*ramp);
    }
    const RampCurve& curve = std::get<RampCurve>(param);
    ordered keys = ordered::array();
    for (const RampKey& key : curve.keys) {
        keys.push_back(ordered::array({numberJson(key.x), rampJson(key.ramp)}));
    }
    ordered out = ordered::object();
    out["driver"] = enumName(curve.driver);
    out["keys"] = std::move(keys);
    out["interpolation"] = enumName(curve.interpolation);
    return out;
}

ordered lightJson(const Light& light) {
    ordered out = ordered::object();
    if (const Vec3d* direction = std::get_if<Vec3d>(&light.direction)) {
        out["direction"] = vec3Json(*direction);
    } else {
        const AzimuthElevation& angles = std::get<AzimuthElevation>(light.direction);
        out["azimuth"] = paramJson(angles.azimuth);
        out["elevation"] = paramJson(angles.elevation);
    }
    out["space"] = enumName(light.space);
    out["color"] = colorJson(light.color);
    if (light.anchor) {
        ordered anchor = ordered::object({{"point", vec3Json(light.anchor->point)}});
        if (light.anchor->normal) {
            anchor["normal"] = vec3Json(*light.anchor->normal);
        }
        if (light.anchor->tangent) {
            anchor["tangent"] = vec3Json(*light.anchor->tangent);
        }
        out["anchor"] = std::move(anchor);
    }
    if (light.shadows) {
        out["shadows"] = ordered::object(
            {{"softness", numberJson(light.shadows->softness)}, {"strength", numberJson(light.shadows->strength)}});
    }
    return out;
}

ordered layerJson(const Layer& layer) {
    ordered out = ordered::object();
    out["name"] = layer.name;
    if (!layer.description.empty()) {
        out["description"] = layer.description;
    }
    out["enabled"] = layer.enabled;
    out["blend"] = enumName(layer.blend);
    // kLayerParams in the reader's order: opacity before the light, SPEC §2's after it.
    const auto writeParams = [&](bool primitive) {
        for (const LayerParamInfo& p : kLayerParams) {
            if (p.primitive == primitive) {
                out[p.key] = paramJson(layer.*p.member);
            }
        }
    };
    writeParams(false);
    out["light"] = lightJson(layer.light);
    writeParams(true);
    out["ramp"] = rampParamJson(layer.ramp);
    return out;
}

// The style's keys; `inlineMaterial`: a material's inline style (SPEC §4c), without the
// version, background, blend_space and materials.
ordered styleJson(const Style& style, bool inlineMaterial = false) {
    ordered out = ordered::object();
    if (!inlineMaterial) {
        out["primshade_style"] = kStyleFormatVersion;
    }
    out["name"] = style.name;
    if (!style.description.empty()) {
        out["description"] = style.description;
    }
    out["base"] = style.baseFromMaterial ? ordered("material") : colorJson(style.base);
    if (!inlineMaterial) {
        out["background"] = style.background.transparent ? ordered("transparent") : colorJson(style.background.color);
        out["blend_space"] = enumName(style.blendSpace);
    }
    ordered curvature = ordered::object();
    curvature["source"] = enumName(style.curvature.source);
    curvature["scale"] = numberJson(style.curvature.scale);
    out["curvature"] = std::move(curvature);
    if (style.depthRange) {
        out["depth_range"] = ordered::array({numberJson(style.depthRange->near), numberJson(style.depthRange->far)});
    }
    ordered layers = ordered::array();
    for (const Layer& layer : style.layers) {
        layers.push_back(layerJson(layer));
    }
    out["layers"] = std::move(layers);
    if (!inlineMaterial && !style.materials.empty()) {
        ordered materials = ordered::object();
        for (const MaterialStyle& m : style.materials) {
            materials[m.pattern] = m.path.empty() ? styleJson(m.style, true) : ordered(m.path);
        }
        out["materials"] = std::move(materials);
    }
    return out;
}

std::string scalarText(const ordered& value) { return value.dump(-1, ' ', false, ordered::error_handler_t::replace); }

// One-line form: {"pos": 0, "color": "#ffffff", "alpha": 1}, [0.4, 0.6, 0.7].
std::string compactText(const ordered& value) {
    if (value.is_object()) {
        std::string out = "{";
        bool first = true;
        for (const auto& item : value.items()) {
            out += (first ? "" : ", ") + scalarText(ordered(item.key())) + ": " + compactText(item.value());
            first = false;
        }
        return out + "}";
    }
    if (value.is_array()) {
        std::string out = "[";
        for (std::size_t i = 0; i < value.size(); ++i) {
            out += (i > 0 ? ", " : "") + compactText(value[i]);
        }
        return out + "]";
    }
    return scalarText(value);
}

// True when no object lies inside `value` (`value` itself may be one).
bool holdsNoObject(const ordered& value) {
    return std::all_of(value.begin(), value.end(),
                       [](const ordered& v) { return !v.is_object() && (v.is_primitive() || holdsNoObject(v)); });
}

constexpr std::size_t kMaxInlineWidth = 72;

// Pretty printing with a 2-space indent; a container holding no object whose one-line
// form is short (colours, vectors, curve keys, ramp stops) stays on one line.
void writePretty(const ordered& value, std::size_t indent, std::string& out) {
    if (value.is_primitive()) {
        out += scalarText(value);
        return;
    }
    if (indent > 0 && holdsNoObject(value)) {
        const std::string inlineText = compactText(value);
        if (inlineText.size() <= kMaxInlineWidth) {
            out += inlineText;
            return;
        }
    }
    const std::string inner(indent + 2, ' ');
    const bool object = value.is_object();
    if (value.empty()) {
        out += object ? "{}" : "[]";
        return;
    }
    out += object ? "{\n" : "[\n";
    bool first = true;
    for (const auto& item : value.items()) {
        out += first ? "" : ",\n";
        first = false;
        out += inner;
        if (object) {
            out += scalarText(ordered(item.key())) + ": ";
        }
        writePretty(item.value(), indent + 2, out);
    }
    out += '\n';
    out.append(indent, ' ');
    out += object ? '}' : ']';
}

}  // namespace

std::string serializeStyle(const Style& style) {
    std::string out;
    writePretty(styleJson(style), 0, out);
    out += "\n";
    return out;
}

void saveStyle(const Style& style, const std::filesystem::path& path) { writeFileAtomic(path, serializeStyle(style)); }

}  // namespace primshade
