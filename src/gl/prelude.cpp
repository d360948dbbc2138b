// The GLSL prelude generated from the C++ side (prelude.hpp).
#include "prelude.hpp"

#include <array>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/limits.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

namespace {

using T = GlslField::Type;

// The members of frame.hpp's structs in order. The padding of LayerUniforms is GLSL's
// per-pixel scratch (a driven ramp at one pixel: the next key ramp's first stop and the
// weight toward it, layerAtPixel in shading.glsl); the uniforms hold 0 there.
constexpr std::array kLayerFields{
    GlslField{T::Vec4, "light", offsetof(LayerUniforms, light), "l: unit vector, view space (xyz; w unused)"},
    GlslField{T::Vec4, "lightColor", offsetof(LayerUniforms, lightColor),
              "light colour, rgb in the blend space (w unused)"},
    GlslField{T::Float, "alpha", offsetof(LayerUniforms, specularity), "α specularity, [0, 1] (style key specularity)"},
    GlslField{T::Float, "extent", offsetof(LayerUniforms, extent), "τ extent, radians"},
    GlslField{T::Float, "cutoff", offsetof(LayerUniforms, cutoff), "c cut-off, radians"},
    GlslField{T::Float, "gamma", offsetof(LayerUniforms, gamma), "γ of SPEC §2 from f and c (0: hard step at c)"},
    GlslField{T::Float, "anisotropy", offsetof(LayerUniforms, anisotropy), "λ anisotropy, [-0.999, 0.999]"},
    GlslField{T::Float, "enhancement", offsetof(LayerUniforms, enhancement), "μ enhancement, radians"},
    GlslField{T::Float, "transition", offsetof(LayerUniforms, transition), "χ transition"},
    GlslField{T::Float, "opacity", offsetof(LayerUniforms, opacity), "opacity, [0, 1]"},
    GlslField{T::Float, "sinHalfCutoff", offsetof(LayerUniforms, sinHalfCutoff), "sin(c / 2)"},
    GlslField{T::Float, "rampOffset", offsetof(LayerUniforms, rampOffset), "ramp offset"},
    GlslField{T::Float, "rampSlope", offsetof(LayerUniforms, rampSlope), "ramp slope"},
    GlslField{T::Float, "rampScale", offsetof(LayerUniforms, rampScale),
              "1 / c (domain cutoff) or 1 / π (domain full)"},
    GlslField{T::Int, "blend", offsetof(LayerUniforms, blend), "kBlend*"},
    GlslField{T::Int, "stopOffset", offsetof(LayerUniforms, stopOffset), "first stop of the layer in stops[]"},
    GlslField{T::Int, "stopCount", offsetof(LayerUniforms, stopCount), "stops per ramp (>= 1)"},
    GlslField{T::Int, "rampInterpolation", offsetof(LayerUniforms, rampInterpolation), "kInterpolation*"},
    GlslField{T::Int, "sourceIndex", offsetof(LayerUniforms, sourceIndex),
              "index of the layer in the style (disabled ones counted)"},
    GlslField{T::Int, "curveOffset", offsetof(LayerUniforms, curveOffset), "first curve of the layer in curves[]"},
    GlslField{T::Int, "curveCount", offsetof(LayerUniforms, curveCount), "curves of the layer (0: static)"},
    GlslField{T::Float, "falloff", offsetof(LayerUniforms, falloff), "f fall-off, radians"},
    GlslField{T::Int, "rampDomain", offsetof(LayerUniforms, rampDomain), "kRampDomain*"},
    GlslField{T::Int, "rampKeyNext", offsetof(LayerUniforms, pad), "GLSL scratch: 0"},
    GlslField{T::Float, "rampKeyWeight", offsetof(LayerUniforms, pad) + 4, "GLSL scratch: 0"},
    GlslField{T::Float, "tint", offsetof(LayerUniforms, tint), "t tint of SPEC §4c, [0, 1] (0: untinted)"},
    GlslField{T::Float, "shadowStrength", offsetof(LayerUniforms, shadowStrength),
              "SPEC §3b strength, [0, 1] (0: no shadow step)"},
    GlslField{T::Int, "shadowSlot", offsetof(LayerUniforms, shadowSlot),
              "-1, or the casting layer's slot (shadowAt's argument)"},
    GlslField{T::Float, "shadowSoftness", offsetof(LayerUniforms, shadowSoftness),
              "the light's angular diameter, radians"},
    GlslField{T::Int, "shadowPad", offsetof(LayerUniforms, shadowPad), "unused"},
};

constexpr std::array kStopFields{
    GlslField{T::Vec4, "color", offsetof(RampStopUniform, color), "rgb in the blend space, a = the stop alpha"},
    GlslField{T::Float, "pos", offsetof(RampStopUniform, pos), "[0, 1], non-decreasing"},
    GlslField{T::Float, "pad0", offsetof(RampStopUniform, pad)},
    GlslField{T::Float, "pad1", offsetof(RampStopUniform, pad) + 4},
    GlslField{T::Float, "pad2", offsetof(RampStopUniform, pad) + 8},
};

constexpr std::array kCurveFields{
    GlslField{T::Int, "target", offsetof(CurveUniform, target), "kTarget*: the field it replaces"},
    GlslField{T::Int, "driver", offsetof(CurveUniform, driver), "kDriver*"},
    GlslField{T::Int, "interpolation", offsetof(CurveUniform, interpolation), "kInterpolation*"},
    GlslField{T::Int, "keyOffset", offsetof(CurveUniform, keyOffset), "first key in keys[]"},
    GlslField{T::Int, "keyCount", offsetof(CurveUniform, keyCount), ">= 1, x strictly increasing"},
    GlslField{T::Int, "pad0", offsetof(CurveUniform, pad)},
    GlslField{T::Int, "pad1", offsetof(CurveUniform, pad) + 4},
    GlslField{T::Int, "pad2", offsetof(CurveUniform, pad) + 8},
};

constexpr std::array kKeyFields{
    GlslField{T::Float, "x", offsetof(CurveKeyUniform, x), "driver value"},
    GlslField{T::Float, "y", offsetof(CurveKeyUniform, y),
              "value in the field's unit (radians for angles); kTargetRamp: the key ramp's index"},
    GlslField{T::Float, "pad0", offsetof(CurveKeyUniform, pad)},
    GlslField{T::Float, "pad1", offsetof(CurveKeyUniform, pad) + 4},
};

constexpr std::size_t glslSize(T type) { return type == T::Vec4 ? 16 : 4; }

// The fields tile [0, size) in order, each at std430's alignment (vec4 at 16 bytes, scalars
// at 4), so that GLSL's std430 (and std140, for these structs) layout is the C++ one: a
// field added to a C++ struct without its row here changes its size and fails these.
template <std::size_t N>
constexpr bool tiles(const std::array<GlslField, N>& fields, std::size_t size) {
    std::size_t at = 0;
    for (const GlslField& f : fields) {
        if (f.offset != at || at % glslSize(f.type) != 0) {
            return false;
        }
        at += glslSize(f.type);
    }
    return at == size && size % 16 == 0;
}
static_assert(tiles(kLayerFields, sizeof(LayerUniforms)), "kLayerFields must list LayerUniforms (frame.hpp)");
static_assert(tiles(kStopFields, sizeof(RampStopUniform)), "kStopFields must list RampStopUniform (frame.hpp)");
static_assert(tiles(kCurveFields, sizeof(CurveUniform)), "kCurveFields must list CurveUniform (frame.hpp)");
static_assert(tiles(kKeyFields, sizeof(CurveKeyUniform)), "kKeyFields must list CurveKeyUniform (frame.hpp)");

const char* glslTypeName(T type) {
    switch (type) {
        case T::Float: return "float";
        case T::Int: return "int";
        case T::Vec4: return "vec4";
    }
    return "float";
}

void appendStructDeclaration(std::string& out, const GlslStruct& s) {
    out += "struct ";
    out += s.name;
    out += " {\n";
    for (const GlslField& f : s.fields) {
        out += "    ";
        out += glslTypeName(f.type);
        out += ' ';
        out += f.name;
        out += ";\n";
    }
    out += "};\n";
}

// "light_facing" -> "LightFacing".
std::string camelCase(std::string_view name) {
    std::string out;
    bool upper = true;
    for (const char c : name) {
        if (c == '_') {
            upper = true;
            continue;
        }
        out += upper && c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
        upper = false;
    }
    return out;
}

void appendConstant(std::string& out, std::string_view name, std::int64_t value) {
    out += "const int ";
    out += name;
    out += " = ";
    out += std::to_string(value);
    out += ";\n";
}

}  // namespace

// A float as a GLSL literal that reads back as the same float (9 significant digits).
void appendFloatLiteral(std::string& out, float f) {
    std::array<char, 32> buf{};
    const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), f, std::chars_format::general, 9);
    std::string_view text(buf.data(), ec == std::errc{} ? static_cast<std::size_t>(end - buf.data()) : 0);
    out += text;
    if (text.find_first_of(".en") == std::string_view::npos) {
        out += ".0";  // "1" would be an int literal
    }
}

const GlslStruct& layerUniformsStruct() {
    static constexpr GlslStruct s{"LayerUniforms", sizeof(LayerUniforms), kLayerFields};
    return s;
}

const GlslStruct& rampStopStruct() {
    static constexpr GlslStruct s{"RampStopUniform", sizeof(RampStopUniform), kStopFields};
    return s;
}

const GlslStruct& curveStruct() {
    static constexpr GlslStruct s{"CurveUniform", sizeof(CurveUniform), kCurveFields};
    return s;
}

const GlslStruct& curveKeyStruct() {
    static constexpr GlslStruct s{"CurveKeyUniform", sizeof(CurveKeyUniform), kKeyFields};
    return s;
}

const std::vector<GlslConstant>& glslConstants() {
    static const std::vector<GlslConstant> constants = [] {
        std::vector<GlslConstant> out;
        const auto add = [&](std::string name, std::int64_t value) { out.push_back({std::move(name), value}); };
        const auto addEnum = [&]<typename E>(std::string_view prefix, E) {
            for (const EnumName<E>& e : enumNames<E>()) {
                add(std::string(prefix) + camelCase(e.name), static_cast<std::int64_t>(e.value));
            }
        };
        for (const LayerParamInfo& p : kLayerParams) {
            add("kTarget" + camelCase(p.key), static_cast<std::int64_t>(p.target));
        }
        add("kTargetRamp", static_cast<std::int64_t>(CurveTarget::Ramp));
        addEnum("kBlend", BlendMode{});
        addEnum("kInterpolation", Interpolation{});
        addEnum("kRampDomain", RampDomain{});
        addEnum("kBlendSpace", BlendSpace{});
        add("kDriverDepth", static_cast<std::int64_t>(PixelDriver::Depth));
        add("kDriverFacing", static_cast<std::int64_t>(PixelDriver::Facing));
        add("kDriverTime", static_cast<std::int64_t>(PixelDriver::Time));
        add("kDriverLightFacing", static_cast<std::int64_t>(PixelDriver::LightFacing));
        add("kDriverDistance", static_cast<std::int64_t>(PixelDriver::Distance));
        add("kMaxLayers", static_cast<std::int64_t>(limits::kMaxLayers));
        add("kMaxRampStops", static_cast<std::int64_t>(limits::kMaxRampStops));
        add("kMaxUniformLayers", static_cast<std::int64_t>(kMaxUniformLayers));
        add("kMaxUniformStops", static_cast<std::int64_t>(kMaxUniformStops));
        add("kMaxUniformCurves", static_cast<std::int64_t>(kMaxUniformCurves));
        add("kMaxUniformKeys", static_cast<std::int64_t>(kMaxUniformKeys));
        return out;
    }();
    return constants;
}

const std::string& glslPrelude() {
    static const std::string text = [] {
        std::string out = "// ---- begin the prelude generated by src/gl/prelude.cpp (frame.hpp, layer_schema.hpp)\n";
        for (const GlslStruct* s : {&layerUniformsStruct(), &curveStruct(), &curveKeyStruct(), &rampStopStruct()}) {
            appendStructDeclaration(out, *s);
        }
        for (const GlslConstant& c : glslConstants()) {
            appendConstant(out, c.name, c.value);
        }
        out += "// ---- end the prelude\n";
        return out;
    }();
    return text;
}

void appendConstructor(std::string& out, const GlslStruct& s, const void* object) {
    const auto* bytes = static_cast<const unsigned char*>(object);
    out += s.name;
    out += '(';
    bool first = true;
    for (const GlslField& f : s.fields) {
        out += first ? "" : ", ";
        first = false;
        if (f.type == T::Int) {
            std::int32_t k = 0;
            std::memcpy(&k, bytes + f.offset, sizeof k);
            out += std::to_string(k);
        } else if (f.type == T::Float) {
            float x = 0;
            std::memcpy(&x, bytes + f.offset, sizeof x);
            appendFloatLiteral(out, x);
        } else {
            std::array<float, 4> v{};
            std::memcpy(v.data(), bytes + f.offset, sizeof v);
            out += "vec4(";
            for (std::size_t i = 0; i < 4; ++i) {
                out += i > 0 ? ", " : "";
                appendFloatLiteral(out, v[i]);
            }
            out += ')';
        }
    }
    out += ')';
}

}  // namespace primshade::gl::detail
