// The text pieces of `primshade export glsl` (export_text.hpp).
#include "export_text.hpp"

#include <algorithm>
#include <regex>
#include <stdexcept>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "programs.hpp"

namespace primshade::gl::detail {

namespace {

std::string_view trimmed(std::string_view s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) {
        return {};
    }
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

// "#ifdef X" -> ("ifdef", "X"); "#if defined(X)" -> ("if", "X"); else ("", "").
std::pair<std::string, std::string> directive(std::string_view line) {
    const std::string_view t = trimmed(line);
    if (t.empty() || t[0] != '#') {
        return {};
    }
    std::string_view rest = trimmed(t.substr(1));
    const auto space = rest.find_first_of(" \t(");
    const std::string word(rest.substr(0, space));
    std::string_view arg = space == std::string_view::npos ? std::string_view{} : trimmed(rest.substr(space));
    if (arg.starts_with("defined")) {
        arg = trimmed(arg.substr(7));
    }
    if (arg.starts_with("(") && arg.ends_with(")")) {
        arg = trimmed(arg.substr(1, arg.size() - 2));
    }
    return {word, std::string(arg)};
}

}  // namespace

std::string exportSource() { return shaderText("export.glsl"); }

std::string resolveBranches(std::string_view text, const std::set<std::string>& managed,
                            const std::set<std::string>& defined, const std::map<std::string, std::string>& lines) {
    struct Frame {
        bool managed;
        bool parentActive;
        bool active;
        bool taken;
    };
    std::vector<Frame> stack;
    std::string out;
    const auto active = [&] { return stack.empty() || stack.back().active; };
    std::size_t at = 0;
    while (at < text.size()) {
        const auto eol = text.find('\n', at);
        const std::string_view line =
            text.substr(at, eol == std::string_view::npos ? std::string_view::npos : eol - at);
        at = eol == std::string_view::npos ? text.size() : eol + 1;
        const auto [word, name] = directive(line);
        const bool isManaged = managed.count(name) > 0;
        const auto emit = [&] {
            out += line;
            out += '\n';
        };
        if (word == "ifdef" || word == "ifndef" || word == "if") {
            const bool parent = active();
            if (isManaged) {
                const bool cond = (defined.count(name) > 0) == (word != "ifndef");
                stack.push_back({true, parent, parent && cond, cond});
            } else {
                stack.push_back({false, parent, parent, true});
                if (parent) {
                    emit();
                }
            }
            continue;
        }
        if (word == "elif" || word == "else" || word == "endif") {
            if (stack.empty()) {
                throw std::logic_error("export.glsl: #" + word + " without #if");
            }
            Frame& f = stack.back();
            if (!f.managed) {
                if (f.parentActive) {
                    emit();
                }
                if (word == "endif") {
                    stack.pop_back();
                }
                continue;
            }
            if (word == "endif") {
                stack.pop_back();
            } else if (word == "else") {
                f.active = f.parentActive && !f.taken;
                f.taken = true;
            } else {
                if (!isManaged) {
                    throw std::logic_error("export.glsl: #elif on " + name + " inside a resolved #if");
                }
                const bool cond = defined.count(name) > 0;
                f.active = f.parentActive && !f.taken && cond;
                f.taken = f.taken || cond;
            }
            continue;
        }
        if (!active()) {
            continue;
        }
        if (const auto it = lines.find(std::string(trimmed(line))); it != lines.end()) {
            out += it->second;
            if (!it->second.empty() && it->second.back() != '\n') {
                out += '\n';
            }
            continue;
        }
        emit();
    }
    if (!stack.empty()) {
        throw std::logic_error("export.glsl: #if without #endif");
    }
    return out;
}

std::string withoutBindings(std::string_view text) {
    static const std::regex binding(R"(layout\(std140, binding = [0-9]+\))");
    return std::regex_replace(std::string(text), binding, "layout(std140)");
}

std::string undefines(std::string_view text) {
    static const std::regex define(R"(^[ \t]*#define[ \t]+([A-Za-z_][A-Za-z0-9_]*))", std::regex::multiline);
    std::vector<std::string> names;
    const std::string s(text);
    for (auto it = std::sregex_iterator(s.begin(), s.end(), define); it != std::sregex_iterator(); ++it) {
        const std::string name = (*it)[1];
        if (std::find(names.begin(), names.end(), name) == names.end()) {
            names.push_back(name);
        }
    }
    std::string out;
    for (const std::string& n : names) {
        out += "#undef " + n + "\n";
    }
    return out;
}

namespace {

// ALU operations of one layer in the exported code: the SPIR-V instructions (arithmetic,
// logic, calls to GLSL.std.450, branches; not loads, constants or composites) that
// glslangValidator -G -Os makes of the layer's unrolled code, measured per kind of layer
// (tests/gl/export_test.cpp holds this estimate to the count within 15%).
int layerOps(const Layer& layer, bool smooth) {
    const auto nonZero = [](const Param& p) { return !p.isConstant() || p.constant() != 0; };
    int ops = smooth ? 123 : 84;  // u (acos), I(u) (sin, log, exp), the ramp, the blend; §4b footprints
    const bool hardStep =
        layer.cutoff.isConstant() && layer.falloff.isConstant() && layer.falloff.constant() >= layer.cutoff.constant();
    if (hardStep) {
        ops -= 9;  // γ = 0: no log or exp
    }
    if (nonZero(layer.specularity)) {
        ops += 17;  // the mirror direction
        if (nonZero(layer.anisotropy)) {
            ops += 12;  // the anisotropic half vector
        }
    }
    const bool driven = std::holds_alternative<RampCurve>(layer.ramp) ||
                        std::any_of(kLayerParams.begin(), kLayerParams.end(),
                                    [&](const LayerParamInfo& p) { return !(layer.*p.member).isConstant(); });
    if (driven) {
        ops += smooth ? 200 : 183;  // layerAtPixel: the curves' search, γ and sin(c/2) per pixel
    }
    return ops;
}

const char* driverName(Driver d) { return enumName(d); }

}  // namespace

std::string usageComment(const Style& style, const GlslExportOptions& options, const GlslExport& out,
                         const ExportNeeds& needs) {
    const bool es = options.dialect == GlslDialect::Es300;
    std::string c;
    c += "// primshade look";
    c += style.name.empty() ? std::string() : " \"" + style.name + "\"";
    c += options.uniforms ? " (generic program: FrameUniforms in uniform blocks)" : " (the style inlined)";
    c += es ? ", GLSL ES 3.00" : ", GLSL 4.50 core";
    c += ". Written by `primshade export glsl`;\n";
    c += "// paste it into a fragment shader (no #version here) and call, in uniform control flow:\n//\n";
    c += "//   vec4 primshade_shade(vec3 position, vec3 normal, vec3 tangent, float curvature, float time)\n//\n";
    c += "// Inputs, all in VIEW space (camera at the origin looking down -Z, +Y up, as OpenGL's):\n";
    c += "//   position   the fragment's view-space position, scene units (v = normalize(-position);\n";
    c += "//              #define PRIMSHADE_ORTHOGRAPHIC before this code for v = (0,0,1))\n";
    c += "//   normal     the shading normal, any length (normalised here); 0: not shaded (background)\n";
    c += "//   tangent    surface tangent, any length, need not be orthogonal to the normal; 0: unknown\n";
    c += "//   curvature  signed mean curvature κ, convex > 0, normalised so a sphere gives 1 (object-space\n";
    c += "//              per-vertex, or screen-space κ_s if the style says \"screen\"), before the style's\n";
    c += "//              scale; pass 0 when the host has none\n";
    c += "//   time       seconds (time-driven curves)\n";
    c += "// Returns LINEAR RGB and straight alpha: (colour, 1) where shaded, else the style's\n";
    c += "// background (alpha 0 when transparent). Coverage (MSAA, blending over the background) is the host's.\n";
    c += "// Edge smoothing (SPEC §4b) ";
    c += options.smooth ? (es ? "uses dFdx/dFdy (fine derivatives where the driver gives them) over 2x2 quads,\n"
                              : "uses dFdxFine/dFdyFine over 2x2 quads of gl_FragCoord,\n")
                        : "is off (exported with --no-smooth).\n";
    if (options.smooth) {
        c += "// so every pixel of a quad must run this function (no early return, no discard before it).\n";
    }
    c += "//\n// The host gives:";
    bool any = false;
    if (options.uniforms) {
        c += "\n//   the uniform blocks LayerBlock, StopBlock, CurveBlock, KeyBlock (std140) and the plain\n";
        c += "//   uniforms uLayerCount, primshade_* of the JSON written beside this file: core/frame.hpp's\n";
        c += "//   FrameUniforms, resolved per frame (lights in view space, time curves evaluated).";
        any = true;
    } else {
        for (const HostUniform& u : out.hostUniforms) {
            c += "\n//   uniform " + u.type + " " + u.name + ": " + u.meaning;
            any = true;
        }
    }
    if (needs.time) {
        c += "\n//   time: some parameter or light is time-driven";
        any = true;
    }
    if (needs.kappa) {
        c += "\n//   curvature: some layer's enhancement uses κ (0 disables the effect)";
        any = true;
    }
    if (needs.tangents) {
        c += "\n//   tangent: some layer is anisotropic (0 falls back to a tangent from +Y)";
        any = true;
    }
    if (!any) {
        c += " position and normal only (no time, κ or tangents in this style).";
    }
    c += "\n//\n// Cost, ALU operations per layer (SPIR-V instructions of its unrolled code, glslang -Os;\n";
    c += "// loops over ramp stops and curve keys run once per stop or key):\n";
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        const Layer& layer = style.layers[i];
        if (!layer.enabled) {
            continue;
        }
        c += "//   layers[" + std::to_string(i) + "]" + (layer.name.empty() ? "" : " " + layer.name) + ": ~" +
             std::to_string(layerOps(layer, options.smooth));
        std::vector<std::string> drivers;
        for (const Driver d : {Driver::Time, Driver::Depth, Driver::Facing, Driver::LightFacing, Driver::Distance}) {
            const auto uses = [&](const Param& p) { return p.curve() != nullptr && p.curve()->driver == d; };
            bool used = std::any_of(kLayerParams.begin(), kLayerParams.end(),
                                    [&](const LayerParamInfo& p) { return uses(layer.*p.member); });
            const auto* keyed = std::get_if<RampCurve>(&layer.ramp);
            used = used || (keyed != nullptr && keyed->driver == d);
            if (used) {
                drivers.emplace_back(driverName(d));
            }
        }
        if (!drivers.empty()) {
            c += " (driven by";
            for (const std::string& d : drivers) {
                c += " " + d;
            }
            c += ")";
        }
        c += "\n";
    }
    c += "//   plus ~30 per fragment (the surface frame, the sRGB decoding).\n";
    for (const std::string& w : out.warnings) {
        c += "// WARNING " + w + "\n";
    }
    c += "\n";
    return c;
}

}  // namespace primshade::gl::detail
