// `primshade export glsl`: a style as one self-contained piece of fragment-shader code that
// any GLSL 4.50 core or GLSL ES 3.00 shader can paste (no #version, no primshade headers),
// with the entry point
//
//     vec4 primshade_shade(vec3 position, vec3 normal, vec3 tangent, float curvature, float time)
//
// (view space, camera at the origin looking down -Z, as primshade's G-buffer; returns
// linear RGB and straight alpha, the style's background where normal is 0). The code is
// src/shaders/shading.glsl and export.glsl with the prelude generated from the C++ structs
// (src/gl/prelude.cpp): the shaders of `primshade render`, not a copy. docs/export.md is the
// user's guide. Text only: no GL context is needed.
#pragma once

#include <string>
#include <vector>

#include "primshade/core/style.hpp"

namespace primshade::gl {

enum class GlslDialect {
    Core450,  // GLSL 4.50 core (SPEC §4b from dFdxFine/dFdyFine)
    Es300,    // GLSL ES 3.00 (WebGL2): dFdx/dFdy, no binding qualifiers, precision statements
};

struct GlslExportOptions {
    GlslDialect dialect = GlslDialect::Core450;
    // false: the style's frame inlined as constants, layers unrolled (the specialized program
    // of gl::Renderer), time curves, world/object lights and driven light angles evaluated
    // in the code. true: the generic program, style-independent: core/frame.hpp's
    // FrameUniforms in std140 uniform blocks that the host fills (GlslExport::json).
    bool uniforms = false;
    bool smooth = true;  // SPEC §4b edge smoothing (render's default); false: --no-smooth
};

// A uniform the host must set for the inlined code (only where the style needs it).
struct HostUniform {
    std::string name;     // e.g. "primshade_viewFromWorld"
    std::string type;     // GLSL type, e.g. "mat3"
    std::string meaning;  // one line: space, unit, what primshade's G-buffer header gives
};

struct GlslExport {
    std::string glsl;
    // With `uniforms`: the JSON description of the blocks (names, binding, capacity, std140
    // stride), each struct's fields (offset, type, unit, the style key it carries, domain),
    // the plain uniforms, the enumeration constants, and the style's frame at time 0
    // without a camera (layer by layer, naming the style's layer). Empty otherwise.
    std::string json;
    std::vector<HostUniform> hostUniforms;  // inlined code: what the host must set
    // "layers[2] (rim): ..." for what the exported code cannot carry: an anchor without a
    // normal (kept as written: its surface needs the mesh), an anisotropic anchor without a
    // tangent, an anchor with driven α or λ; anchors in the generic variant (the host's).
    std::vector<std::string> warnings;
};

// Throws Error for what the style cannot evaluate without a camera per frame as core's
// resolveFrame would (a light driven by a per-pixel or light_facing driver).
GlslExport exportGlsl(const Style& input, const GlslExportOptions& options = {});

}  // namespace primshade::gl
