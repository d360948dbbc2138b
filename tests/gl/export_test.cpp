// gl::exportGlsl (gl/export.hpp): every preset in both dialects and both variants passes
// glslangValidator inside a minimal shader; the text carries no #version and leaves no
// macro behind; the JSON of --uniforms describes the blocks as the driver lays them out
// (offsets from prelude.cpp's field list, checked against the C++ structs); styles that
// need host inputs say so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/gl/export.hpp"

namespace primshade {
namespace {

using gl::GlslDialect;
using gl::GlslExportOptions;

// A host's fragment shader around the exported code.
std::string hostShader(const std::string& exported, GlslDialect dialect) {
    if (dialect == GlslDialect::Es300) {
        return "#version 300 es\n" + exported +
               "precision highp float;\nin vec3 vP;\nin vec3 vN;\nin vec3 vT;\nin float vK;\nuniform float uTime;\n"
               "out vec4 outColor;\nvoid main() { outColor = primshade_shade(vP, vN, vT, vK, uTime); }\n";
    }
    return "#version 450 core\n" + exported +
           "layout(location = 0) in vec3 vP;\nlayout(location = 1) in vec3 vN;\nlayout(location = 2) in vec3 vT;\n"
           "layout(location = 3) in float vK;\nuniform float uTime;\nlayout(location = 0) out vec4 outColor;\n"
           "void main() { outColor = primshade_shade(vP, vN, vT, vK, uTime); }\n";
}

#ifdef PRIMSHADE_GLSLANG_VALIDATOR
std::string glslangErrors(const std::string& text, const std::string& name) {
    const std::filesystem::path file = std::filesystem::path(testing::TempDir()) / (name + ".frag");
    std::ofstream(file) << text;
    const std::filesystem::path log = file.string() + ".log";
    const std::string command =
        std::string(PRIMSHADE_GLSLANG_VALIDATOR) + " " + file.string() + " > " + log.string() + " 2>&1";
    if (std::system(command.c_str()) == 0) {
        return {};
    }
    std::ifstream in(log);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(GlslExport, EveryPresetValidatesWithGlslangInBothDialectsAndVariants) {
    int checked = 0;
    std::vector<std::string> names = presetStyleNames();
    names.emplace_back("anchored");  // comic with an anchored light (solved in the code)
    for (const std::string& name : names) {
        Style style = loadStyleOrPreset(name == "anchored" ? "builtin:comic" : "builtin:" + name);
        if (name == "anchored") {
            style.layers[2].light.anchor = LightAnchor{{0.1, 0.2, 0.3}, Vec3d{0, 0.6, 0.8}, Vec3d{1, 0, 0}};
        }
        for (const GlslDialect dialect : {GlslDialect::Core450, GlslDialect::Es300}) {
            for (const bool uniforms : {false, true}) {
                for (const bool smooth : {true, false}) {
                    GlslExportOptions o;
                    o.dialect = dialect;
                    o.uniforms = uniforms;
                    o.smooth = smooth;
                    const gl::GlslExport e = gl::exportGlsl(style, o);
                    const std::string tag = name + (dialect == GlslDialect::Es300 ? "_es" : "_450") +
                                            (uniforms ? "_uniforms" : "_inline") + (smooth ? "" : "_nosmooth");
                    EXPECT_EQ(glslangErrors(hostShader(e.glsl, dialect), tag), "") << tag;
                    ++checked;
                }
            }
        }
    }
    EXPECT_GE(checked, 15 * 8);
}

// The SPIR-V instructions glslang makes of `exported` that the usage comment counts
// (arithmetic, logic, GLSL.std.450 calls, branches; not loads, constants, composites).
int spirvOps(const std::string& exported, const std::string& name) {
    const std::filesystem::path dir = testing::TempDir();
    const std::filesystem::path frag = dir / (name + ".frag"), spv = dir / (name + ".spv"), dis = dir / (name + ".txt");
    std::ofstream(frag) << "#version 450 core\n"
                        << exported
                        << "layout(location = 0) in vec3 vP;\nlayout(location = 1) in vec3 vN;\n"
                           "layout(location = 2) in vec3 vT;\nlayout(location = 3) in float vK;\n"
                           "layout(location = 4) in float vTime;\nlayout(location = 0) out vec4 outColor;\n"
                           "void main() { outColor = primshade_shade(vP, vN, vT, vK, vTime); }\n";
    const std::string command = std::string(PRIMSHADE_GLSLANG_VALIDATOR) + " -G -Os -H -o " + spv.string() + " " +
                                frag.string() + " > " + dis.string() + " 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << name;
    std::ifstream in(dis);
    int ops = 0;
    // glslang's -H lines: "  id: type(name) Op args" (or "id: Op args" for types).
    const char* skipped[] = {"Load",       "AccessChain",      "Variable",           "Constant",      "Type", "Label",
                             "Function",   "CompositeExtract", "CompositeConstruct", "VectorShuffle", "Phi",  "Undef",
                             "CopyObject", "String",           "ExtInstImport"};
    for (std::string line; std::getline(in, line);) {
        std::istringstream words(line);
        std::string id, first, second;
        words >> id >> first >> second;
        if (id.empty() || id.back() != ':' || id.find_first_not_of("0123456789:") != std::string::npos) {
            continue;
        }
        const std::string& op = first.find('(') != std::string::npos ? second : first;
        ops += std::none_of(std::begin(skipped), std::end(skipped), [&](const char* k) { return op.rfind(k, 0) == 0; })
                   ? 1
                   : 0;
    }
    return ops;
}

// The usage comment's "layers[0]...: ~N".
int commentOps(const std::string& exported) {
    const auto at = exported.find("//   layers[0]");
    const auto tilde = exported.find('~', at);
    return std::atoi(exported.c_str() + tilde + 1);
}

TEST(GlslExport, UsageCommentCountsTheOpsGlslangMakes) {
    const std::string light = R"("light": {"direction": [0.4, 0.6, 0.7], "space": "view"})";
    const std::vector<std::pair<std::string, std::string>> kinds{
        {"diffuse", "{" + light + R"(, "cutoff": 90, "falloff": 60})"},
        {"hard", "{" + light + R"(, "cutoff": 90, "falloff": 90})"},
        {"highlight", "{" + light + R"(, "specularity": 1, "cutoff": 20, "falloff": 10})"},
        {"anisotropic", "{" + light + R"(, "specularity": 1, "anisotropy": 0.6, "cutoff": 20, "falloff": 10})"},
        {"facing", "{" + light + R"(, "cutoff": {"driver": "facing", "keys": [[0, 40], [1, 120]]}, "falloff": 60})"},
    };
    for (const auto& [kind, layer] : kinds) {
        for (const bool smooth : {true, false}) {
            GlslExportOptions o;
            o.smooth = smooth;
            const auto style = [&, &layer = layer, &kind = kind](int n) {
                std::string layers = layer;
                for (int i = 1; i < n; ++i) {
                    layers += ", " + layer;
                }
                return parseStyle(R"({"primshade_style": 1, "layers": [)" + layers + "]}", kind);
            };
            const std::string one = gl::exportGlsl(style(1), o).glsl;
            const std::string two = gl::exportGlsl(style(2), o).glsl;
            const std::string tag = kind + (smooth ? "" : "_nosmooth");
            const int measured = spirvOps(two, tag + "_2") - spirvOps(one, tag + "_1");
            const int estimated = commentOps(two);
            std::printf("%s: %d SPIR-V ops per layer, the comment says %d\n", tag.c_str(), measured, estimated);
            EXPECT_NEAR(estimated, measured, 0.15 * measured) << tag;
        }
    }
}

TEST(GlslExport, OrthographicHostDefineValidates) {
    const Style style = loadStyleOrPreset("builtin:comic");
    for (const GlslDialect dialect : {GlslDialect::Core450, GlslDialect::Es300}) {
        GlslExportOptions o;
        o.dialect = dialect;
        std::string text = hostShader(gl::exportGlsl(style, o).glsl, dialect);
        text.insert(text.find('\n') + 1, "#define PRIMSHADE_ORTHOGRAPHIC\n");
        EXPECT_EQ(glslangErrors(text, dialect == GlslDialect::Es300 ? "ortho_es" : "ortho_450"), "");
    }
}
#endif

TEST(GlslExport, TextIsPasteable) {
    const Style style = loadStyleOrPreset("builtin:default");
    for (const GlslDialect dialect : {GlslDialect::Core450, GlslDialect::Es300}) {
        for (const bool uniforms : {false, true}) {
            GlslExportOptions o;
            o.dialect = dialect;
            o.uniforms = uniforms;
            const std::string text = gl::exportGlsl(style, o).glsl;
            EXPECT_EQ(text.find("\n#version"), std::string::npos);
            EXPECT_EQ(text.find("\n#include"), std::string::npos);
            EXPECT_EQ(text.find("#pragma primshade_prelude"), std::string::npos);
            EXPECT_NE(text.find("vec4 primshade_shade(vec3 position, vec3 normal, vec3 tangent, float curvature, "
                                "float time)"),
                      std::string::npos);
            EXPECT_EQ(text.rfind("//", 0), 0u) << "starts with the usage comment";
            // Every macro the text defines is undefined at its end (the host's code after it is unaffected).
            std::size_t at = 0;
            while ((at = text.find("\n#define ", at)) != std::string::npos) {
                at += 9;
                const std::string macro = text.substr(at, text.find_first_of(" (\n", at) - at);
                EXPECT_NE(text.find("#undef " + macro + "\n"), std::string::npos) << macro;
            }
            EXPECT_EQ(text.find("binding") == std::string::npos, dialect == GlslDialect::Es300 || !uniforms);
            EXPECT_EQ(text.find("precision highp float;") != std::string::npos, dialect == GlslDialect::Es300);
        }
    }
}

TEST(GlslExport, InlinedStyleNamesWhatTheHostGives) {
    // sunset: a world-space light whose angles follow time curves.
    const gl::GlslExport sunset = gl::exportGlsl(loadStyleOrPreset("builtin:sunset"));
    ASSERT_EQ(sunset.hostUniforms.size(), 1u);
    EXPECT_EQ(sunset.hostUniforms[0].name, "primshade_viewFromWorld");
    EXPECT_NE(sunset.glsl.find("uniform mat3 primshade_viewFromWorld;"), std::string::npos);
    EXPECT_NE(sunset.glsl.find("primshade_lightFromAngles(curveValue(curves["), std::string::npos);
    EXPECT_NE(sunset.glsl.find("//   time: some parameter or light is time-driven"), std::string::npos);
    // xtoon-depth: depth-driven without a depth_range: the host gives near and 1/(far-near).
    const gl::GlslExport xtoon = gl::exportGlsl(loadStyleOrPreset("builtin:xtoon-depth"));
    ASSERT_EQ(xtoon.hostUniforms.size(), 2u);
    EXPECT_EQ(xtoon.hostUniforms[0].name, "primshade_depthNear");
    EXPECT_EQ(xtoon.hostUniforms[1].name, "primshade_depthScale");
    // A view-space style needs nothing.
    const gl::GlslExport comic = gl::exportGlsl(loadStyleOrPreset("builtin:comic"));
    EXPECT_TRUE(comic.hostUniforms.empty());
    // Its ink line set is not exported: one warning says so (render draws lines from the mesh).
    ASSERT_EQ(comic.warnings.size(), 1u);
    EXPECT_EQ(comic.warnings[0].rfind("lines: the style's 1 line set is not exported", 0), 0u) << comic.warnings[0];
    EXPECT_NE(comic.glsl.find("const int uLayerCount = 3;"), std::string::npos);
    EXPECT_NE(comic.glsl.find("ALU operations per layer"), std::string::npos);
}

TEST(GlslExport, AnchoredLightsAreSolvedInTheCodeOrNamed) {
    Style style = loadStyleOrPreset("builtin:comic");
    style.lines.clear();  // not exported, with a warning of their own (above)
    style.layers[1].name = "pinned";
    style.layers[1].light.anchor = LightAnchor{{0.1, 0.2, 0.3}, Vec3d{0, 0, 1}, std::nullopt};
    // With its normal: solved per fragment at the point the host's model-view matrix moves.
    const gl::GlslExport solved = gl::exportGlsl(style);
    EXPECT_TRUE(solved.warnings.empty());
    ASSERT_EQ(solved.hostUniforms.size(), 1u);
    EXPECT_EQ(solved.hostUniforms[0].name, "primshade_objectToView");
    EXPECT_NE(solved.glsl.find("L.light.xyz = primshade_anchorLight(L, normalize(n), primshade_viewAt(p), t);"),
              std::string::npos);
    // Without: as written, with a warning naming the layer.
    style.layers[1].light.anchor->normal.reset();
    const gl::GlslExport e = gl::exportGlsl(style);
    ASSERT_EQ(e.warnings.size(), 1u);
    EXPECT_EQ(e.warnings[0].rfind("layers[1] (pinned): the anchor has no normal", 0), 0u) << e.warnings[0];
    EXPECT_NE(e.glsl.find("// WARNING layers[1] (pinned)"), std::string::npos);
    EXPECT_TRUE(e.hostUniforms.empty());
}

TEST(GlslExport, LightDrivenPerPixelIsAnError) {
    Style style = loadStyleOrPreset("builtin:comic");
    AzimuthElevation angles;
    angles.azimuth = Param(Curve{Driver::Facing, {{0, 0}, {1, 30}}, Interpolation::Linear});
    style.layers[0].light.direction = angles;
    EXPECT_THROW(gl::exportGlsl(style), Error);
}

TEST(GlslExport, UniformsJsonDescribesTheBlocksAndTheFrame) {
    const Style style = loadStyleOrPreset("builtin:xtoon-depth");
    GlslExportOptions o;
    o.uniforms = true;
    o.dialect = GlslDialect::Es300;
    const auto j = nlohmann::json::parse(gl::exportGlsl(style, o).json);
    EXPECT_EQ(j["glsl"], "300 es");
    ASSERT_EQ(j["blocks"].size(), 4u);
    EXPECT_EQ(j["blocks"][0]["name"], "LayerBlock");
    EXPECT_FALSE(j["blocks"][0].contains("binding"));  // ES 3.00: bound by name
    EXPECT_EQ(j["blocks"][0]["stride"], sizeof(LayerUniforms));
    const auto& fields = j["structs"]["LayerUniforms"]["fields"];
    const auto field = [&](const char* name) {
        for (const auto& f : fields) {
            if (f["name"] == name) {
                return f;
            }
        }
        return nlohmann::json();
    };
    EXPECT_EQ(field("cutoff")["offset"], offsetof(LayerUniforms, cutoff));
    EXPECT_EQ(field("alpha")["param"], "specularity");
    EXPECT_EQ(field("falloff")["offset"], offsetof(LayerUniforms, falloff));
    EXPECT_EQ(field("curveCount")["type"], "int");
    EXPECT_EQ(j["constants"]["kDriverDepth"], 0);
    EXPECT_EQ(j["constants"]["kDriverTime"], static_cast<int>(PixelDriver::Time));
    EXPECT_EQ(j["constants"]["kBlendScreen"], static_cast<int>(BlendMode::Screen));
    // The frame: two layers, the first with a depth-keyed ramp of 2 keys x 3 stops.
    const auto& frame = j["frame"];
    ASSERT_EQ(frame["layers"].size(), 2u);
    EXPECT_EQ(frame["layers"][0]["name"], "tones");
    EXPECT_EQ(frame["layers"][0]["stopCount"], 3);
    EXPECT_EQ(frame["stops"].size(), 6u + 1u);
    EXPECT_EQ(frame["needsDepth"], 1);
    EXPECT_TRUE(frame["depthNear"].is_null());  // the host's: the style has no depth_range
    EXPECT_EQ(frame["curves"][0]["driver"], static_cast<int>(PixelDriver::Depth));
}

TEST(GlslExport, TimeCurvesStayCurvesForTheCode) {
    // With frameDriversAsCurves, a time-driven opacity is a curve the code evaluates from
    // primshade_shade's time; resolveFrame without it evaluates the curve once.
    const Style style = loadStyleOrPreset("builtin:sunset");
    FrameContext ctx;
    ctx.frameDriversAsCurves = true;
    const FrameUniforms asCurves = resolveFrame(style, ctx);
    const FrameUniforms once = resolveFrame(style, FrameContext{});
    EXPECT_TRUE(once.curves.empty());
    ASSERT_FALSE(asCurves.curves.empty());
    for (const CurveUniform& c : asCurves.curves) {
        EXPECT_EQ(c.driver, static_cast<int>(PixelDriver::Time));
    }
    // The ramp keyed on time: 3 key ramps of 2 stops laid out key after key.
    EXPECT_EQ(asCurves.layers[0].stopCount, 2);
    EXPECT_EQ(asCurves.stops.size(), 3u * 2u + 1u + 1u);
}

}  // namespace
}  // namespace primshade
