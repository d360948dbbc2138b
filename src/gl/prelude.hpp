// The GLSL prelude of the shading programs (internal): the uniform structs, enumeration
// constants and limits that shading.glsl uses, generated from the C++ side (core's
// frame.hpp, layer_schema.hpp and limits.hpp, and programs.hpp), so that no hand-written
// copy of the uniform layout lives in src/shaders. shaderText puts it where a source has
// the line `#pragma primshade_prelude`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace primshade::gl::detail {

// The line of a GLSL source that shaderText replaces with glslPrelude().
inline constexpr std::string_view kPreludeMarker = "#pragma primshade_prelude";

// One member of a uniform struct as GLSL declares it; `offset` is its byte offset in the
// C++ struct (std430: every scalar 4 bytes, vec4 16, aligned as the C++ struct is).
struct GlslField {
    enum class Type { Float, Int, Vec4 };
    Type type;
    const char* name;
    std::size_t offset;
    const char* meaning = "";  // unit and range, for the JSON of `export glsl --uniforms`
};

// A uniform struct: its GLSL name, C++ size and members in order (they tile the C++
// struct, padding included, which static_asserts in prelude.cpp check).
struct GlslStruct {
    const char* name;
    std::size_t size;
    std::span<const GlslField> fields;
};

// LayerUniforms, RampStopUniform, CurveUniform and CurveKeyUniform of frame.hpp.
const GlslStruct& layerUniformsStruct();
const GlslStruct& rampStopStruct();
const GlslStruct& curveStruct();
const GlslStruct& curveKeyStruct();

// One `const int` of the prelude: kTarget* (CurveTarget), kBlend* (BlendMode),
// kInterpolation* (Interpolation), kRampDomain* (RampDomain), kDriver* (PixelDriver) and
// the kMax* limits, in the prelude's order.
struct GlslConstant {
    std::string name;
    std::int64_t value;
};
const std::vector<GlslConstant>& glslConstants();

// The prelude's text: the four structs, then `const int` lines for kTarget* (CurveTarget),
// kBlend* (BlendMode), kInterpolation* (Interpolation), kDriver* (PixelDriver),
// kRampDomain* (RampDomain) and the kMax* limits.
const std::string& glslPrelude();

// A float as a GLSL literal that reads back as the same float (9 significant digits; "1.0",
// never the int "1").
void appendFloatLiteral(std::string& out, float f);

// `object`'s bytes (a `s`) as a GLSL constructor: "LayerUniforms(vec4(...), 0.5, ...)", every
// float with 9 significant digits (so it reads back as the same float).
void appendConstructor(std::string& out, const GlslStruct& s, const void* object);

}  // namespace primshade::gl::detail
