// The JSON of `primshade export glsl --uniforms` (export_text.hpp): the generic program's
// blocks and fields, generated from prelude.cpp's field lists, and the style's frame.
#include <cstring>
#include <nlohmann/json.hpp>

#include "export_text.hpp"
#include "prelude.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

namespace {

using Json = nlohmann::ordered_json;

const char* typeName(GlslField::Type t) {
    switch (t) {
        case GlslField::Type::Float: return "float";
        case GlslField::Type::Int: return "int";
        case GlslField::Type::Vec4: return "vec4";
    }
    return "float";
}

// The schema key a LayerUniforms field carries ("alpha" is specularity's), or "".
const char* paramOfField(std::string_view field) {
    if (field == "alpha") {
        return "specularity";
    }
    for (const LayerParamInfo& p : kLayerParams) {
        if (field == p.key) {
            return p.key;
        }
    }
    return "";
}

Json structJson(const GlslStruct& s) {
    Json fields = Json::array();
    for (const GlslField& f : s.fields) {
        Json j{{"name", f.name}, {"type", typeName(f.type)}, {"offset", f.offset}};
        if (f.meaning[0] != '\0') {
            j["meaning"] = f.meaning;
        }
        if (const char* p = paramOfField(f.name); &s == &layerUniformsStruct() && p[0] != '\0') {
            j["param"] = p;
        }
        fields.push_back(std::move(j));
    }
    return Json{{"size", s.size}, {"fields", std::move(fields)}};
}

// One struct value as {field: value}, read through the field list.
Json valueJson(const GlslStruct& s, const void* object) {
    const auto* bytes = static_cast<const unsigned char*>(object);
    Json j = Json::object();
    for (const GlslField& f : s.fields) {
        if (f.type == GlslField::Type::Int) {
            std::int32_t k = 0;
            std::memcpy(&k, bytes + f.offset, sizeof k);
            j[f.name] = k;
        } else if (f.type == GlslField::Type::Float) {
            float x = 0;
            std::memcpy(&x, bytes + f.offset, sizeof x);
            j[f.name] = x;
        } else {
            float v[4];
            std::memcpy(v, bytes + f.offset, sizeof v);
            j[f.name] = {v[0], v[1], v[2], v[3]};
        }
    }
    return j;
}

template <typename T>
Json arrayJson(const GlslStruct& s, const std::vector<T>& items) {
    Json a = Json::array();
    for (const T& item : items) {
        a.push_back(valueJson(s, &item));
    }
    return a;
}

}  // namespace

std::string uniformsJson(const Style& style, const GlslExportOptions& options) {
    const bool es = options.dialect == GlslDialect::Es300;
    Json j;
    j["primshade_uniforms"] = 1;
    j["glsl"] = es ? "300 es" : "450";
    j["entry"] = "vec4 primshade_shade(vec3 position, vec3 normal, vec3 tangent, float curvature, float time)";
    j["smooth"] = options.smooth;
    const auto block = [&](const char* name, const char* member, const GlslStruct& s, std::size_t capacity,
                           int binding) {
        Json b{{"name", name}, {"member", member}, {"struct", s.name}, {"layout", "std140"}};
        if (!es) {
            b["binding"] = binding;
        }
        b["capacity"] = capacity;
        b["stride"] = s.size;
        b["size"] = s.size * capacity;
        return b;
    };
    j["blocks"] = {block("LayerBlock", "layers", layerUniformsStruct(), kMaxUniformLayers, 0),
                   block("StopBlock", "stops", rampStopStruct(), kMaxUniformStops, 1),
                   block("CurveBlock", "curves", curveStruct(), kMaxUniformCurves, 2),
                   block("KeyBlock", "keys", curveKeyStruct(), kMaxUniformKeys, 3)};
    j["structs"] = Json::object();
    for (const GlslStruct* s : {&layerUniformsStruct(), &rampStopStruct(), &curveStruct(), &curveKeyStruct()}) {
        j["structs"][s->name] = structJson(*s);
    }
    const auto uniform = [](const char* name, const char* type, const char* meaning) {
        return Json{{"name", name}, {"type", type}, {"meaning", meaning}};
    };
    j["uniforms"] = {
        uniform("uLayerCount", "int", "FrameUniforms::layers.size(), <= LayerBlock capacity"),
        uniform("primshade_base", "vec4", "the style's base colour, rgb in the blend space"),
        uniform("primshade_background", "vec4", "rgba in the blend space; (0,0,0,0) when transparent"),
        uniform("primshade_transparent", "int", "1: transparent background"),
        uniform("primshade_blendSpace", "int", "kBlendSpaceSrgb or kBlendSpaceLinear"),
        uniform("primshade_curvatureScale", "float", "the style's curvature.scale"),
        uniform("primshade_needsDepth", "int", "1: some curve has kDriverDepth"),
        uniform("primshade_depthNear", "float", "depth driver: near view depth, scene units"),
        uniform("primshade_depthScale", "float", "depth driver: 1 / (far - near)"),
        uniform("primshade_distance", "float", "camera to scene centre, scene units (kDriverDistance curves)"),
    };
    j["constants"] = Json::object();
    for (const GlslConstant& c : glslConstants()) {
        j["constants"][c.name] = c.value;
    }
    Json params = Json::array();
    for (const LayerParamInfo& p : kLayerParams) {
        params.push_back({{"key", p.key},
                          {"field", p.id == LayerParamId::Specularity ? "alpha" : p.key},
                          {"symbol", p.symbol},
                          {"unit", p.toUniform == 1 ? "" : "deg"},
                          {"domain", {p.min, p.max}},
                          {"toUniform", p.toUniform},
                          {"target", static_cast<int>(p.target)}});
    }
    j["params"] = std::move(params);

    // The style's frame at time 0 without a camera, with time, light_facing and distance
    // curves kept for the code (so only moving lights need the host per frame).
    FrameContext ctx;
    ctx.frameDriversAsCurves = true;
    ctx.distance = 0;
    if (!style.depthRange) {
        ctx.depthRange = std::array<double, 2>{0, 1};
    }
    const FrameUniforms f = resolveFrame(style, ctx);
    Json frame;
    frame["note"] =
        "resolveFrame at time 0 without a camera (world and object lights as written, in their own space: the host "
        "turns them into view space per frame); time, light_facing and distance curves are kept as curves";
    frame["base"] = {f.base[0], f.base[1], f.base[2], f.base[3]};
    frame["background"] = {f.background[0], f.background[1], f.background[2], f.background[3]};
    frame["transparent"] = f.transparent;
    frame["blendSpace"] = f.blendSpace;
    frame["curvatureScale"] = f.curvatureScale;
    frame["needsDepth"] = f.needsDepth ? 1 : 0;
    if (style.depthRange) {
        frame["depthNear"] = f.depthNear;
        frame["depthScale"] = f.depthScale;
    } else {
        frame["depthNear"] = nullptr;  // the host's (no depth_range in the style)
        frame["depthScale"] = nullptr;
    }
    Json layers = arrayJson(layerUniformsStruct(), f.layers);
    for (std::size_t i = 0; i < f.layers.size(); ++i) {
        const Layer& layer = style.layers[static_cast<std::size_t>(f.layers[i].sourceIndex)];
        layers[i]["name"] = layer.name;
        layers[i]["lightSpace"] = enumName(layer.light.space);
    }
    frame["layers"] = std::move(layers);
    frame["stops"] = arrayJson(rampStopStruct(), f.stops);
    frame["curves"] = arrayJson(curveStruct(), f.curves);
    frame["keys"] = arrayJson(curveKeyStruct(), f.keys);
    j["frame"] = std::move(frame);
    return j.dump(1) + "\n";
}

}  // namespace primshade::gl::detail
