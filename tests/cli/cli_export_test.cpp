// `primshade export glsl`: the files it writes, what it prints, and its errors (one line,
// exit 2 for misuse, 1 for input and I/O errors, no file left behind).
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <sys/stat.h>

#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

using namespace clitest;

TEST_F(Cli, ExportGlslWritesTheInlinedCode) {
    const Result r = run("export glsl builtin:comic -o " + path("look.glsl").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + path("look.glsl").string() + " (GLSL 4.50, inlined)\n");
    // comic's ink line set is not part of the per-pixel function: one warning line says so.
    EXPECT_EQ(r.err.rfind("primshade: warning: lines: the style's 1 line set is not exported", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const std::string text = slurp(path("look.glsl"));
    EXPECT_EQ(text.rfind("// primshade look \"comic\" (the style inlined), GLSL 4.50 core.", 0), 0u);
    EXPECT_NE(text.find("vec4 primshade_shade("), std::string::npos);
    EXPECT_EQ(listing(), std::vector<std::string>{"look.glsl"});
}

TEST_F(Cli, ExportGlslUniformsWritesTheJsonBeside) {
    const Result r = run("export glsl builtin:sunset --es --uniforms -o " + path("look.frag").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + path("look.frag").string() + " and " + path("look.json").string() +
                         " (GLSL ES 3.00, uniform blocks)\n");
    EXPECT_NE(slurp(path("look.json")).find("\"LayerBlock\""), std::string::npos);
    const Result named = run("export glsl builtin:sunset --uniforms -q --json " + path("u.json").string() + " -o " +
                             path("b.glsl").string());
    ASSERT_EQ(named.code, 0) << named.err;
    EXPECT_EQ(named.out, "");
    EXPECT_EQ(listing(), (std::vector<std::string>{"b.glsl", "look.frag", "look.json", "u.json"}));
}

TEST_F(Cli, ExportGlslNamesTheHostsUniforms) {
    const Result r = run("export glsl builtin:wrapped -o " + path("w.glsl").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("the host sets uniform mat3 primshade_viewFromWorld"), std::string::npos) << r.out;
}

TEST_F(Cli, ExportGlslWarnsForAnAnchoredLight) {
    write("a.json", R"({"primshade_style": 1, "layers": [{"name": "pin",
      "light": {"direction": [0, 0, 1], "space": "view", "anchor": {"point": [0, 0, 0]}}}]})");
    const Result r = run("export glsl " + path("a.json").string() + " -q -o " + path("a.glsl").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1);
    EXPECT_EQ(r.err.rfind("primshade: warning: layers[0] (pin): the anchor has no normal", 0), 0u) << r.err;
}

TEST_F(Cli, ExportGlslErrorsAreOneLineAndLeaveNoFile) {
    write("bad.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}, "cutoff": 500}]})");
    write("ro.glsl", "keep me");
    ::chmod(path("ro.glsl").c_str(), 0444);
    fs::create_directories(path("dir.glsl"));
    struct Case {
        std::string args;
        int code;
        std::string expect;
    };
    const std::vector<Case> cases{
        {"export glsl builtin:comic", 2, "output"},
        {"export glsl -o " + path("x.glsl").string(), 2, "style"},
        {"export", 2, "which format"},
        {"export hlsl builtin:comic -o " + path("x.glsl").string(), 2, "export hlsl: unknown format"},
        {"export glsl builtin:comic -o " + path("x.hlsl").string(), 2, ".glsl or .frag"},
        {"export glsl builtin:comic --json " + path("x.json").string() + " -o " + path("x.glsl").string(), 2,
         "uniforms"},
        {"export glsl builtin:comic --uniforms --json " + path("x.txt").string() + " -o " + path("x.glsl").string(), 2,
         ".json"},
        {"export glsl builtin:nothing -o " + path("x.glsl").string(), 2, "unknown preset"},
        {"export glsl " + path("bad.json").string() + " -o " + path("x.glsl").string(), 1, "cutoff"},
        {"export glsl " + path("missing.json").string() + " -o " + path("x.glsl").string(), 1, "missing.json"},
        {"export glsl builtin:comic -o " + path("ro.glsl").string(), 1, "read-only"},
        {"export glsl builtin:comic -o " + path("dir.glsl").string(), 1, "dir.glsl"},
        {"export glsl builtin:comic -o " + path("nodir/x.glsl").string(), 1, "nodir"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    }
    EXPECT_EQ(slurp(path("ro.glsl")), "keep me");
    EXPECT_EQ(listing(), (std::vector<std::string>{"bad.json", "dir.glsl", "ro.glsl"}));
}

TEST_F(Cli, BakeXtoonWritesTheLut) {
    write("d.json", R"({"primshade_style": 1, "depth_range": [1, 3], "layers": [{"name": "tones",
      "light": {"direction": [0.6, 0.6, 0.5], "space": "view"}, "cutoff": 180, "falloff": 180,
      "ramp": {"driver": "depth", "keys": [[0.2, {"stops": [{"pos": 0, "color": "#ffe3ba"}, {"pos": 0.5, "color": "#6e3f63"}],
               "interpolation": "constant", "domain": "full"}], [0.8, {"stops": [{"pos": 0, "color": "#efe3d6"},
               {"pos": 0.5, "color": "#c4b3b8"}]}]]}}]})");
    const Result r =
        run("bake xtoon " + path("d.json").string() + " --axis depth --size 64x32 -o " + path("lut.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "wrote " + path("lut.png").string() + " (X-Toon LUT 64x32, n.l across, depth up, exact)\n");
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(pngColorType(path("lut.png")), 2);  // RGB
    const Result exr =
        run("bake xtoon " + path("d.json").string() + " --axis facing -q -o " + path("lut.exr").string());
    ASSERT_EQ(exr.code, 0) << exr.err;
    EXPECT_EQ(exr.out, "");
    EXPECT_NE(exr.err.find("warning: layers[0] (tones): its depth-driven curves are baked at depth 0"),
              std::string::npos)
        << exr.err;
    const Result preset = run("bake xtoon builtin:xtoon-depth --axis depth -o " + path("p.png").string());
    ASSERT_EQ(preset.code, 0) << preset.err;
    EXPECT_NE(preset.err.find("layers[1] (highlight): specularity > 0"), std::string::npos) << preset.err;
    EXPECT_NE(preset.out.find("approximate"), std::string::npos) << preset.out;
}

TEST_F(Cli, BakeXtoonErrorsAreOneLineAndLeaveNoFile) {
    write("ro.png", "keep me");
    ::chmod(path("ro.png").c_str(), 0444);
    const std::string x = " -o " + path("x.png").string();
    struct Case {
        std::string args;
        int code;
        std::string expect;
    };
    const std::vector<Case> cases{
        {"bake", 2, "which texture"},
        {"bake toon builtin:comic --axis depth" + x, 2, "bake toon: unknown bake"},
        {"bake xtoon builtin:comic" + x, 2, "axis"},
        {"bake xtoon builtin:comic --axis height" + x, 2, "axis"},
        {"bake xtoon builtin:comic --axis depth -o " + path("x.jpg").string(), 2, ".png (sRGB 8-bit) or .exr"},
        {"bake xtoon builtin:comic --axis depth -o " + path("x.tga").string(), 2, "x.tga"},
        {"bake xtoon builtin:comic --axis depth --size 8192x16" + x, 2, "at most 4096x4096"},
        {"bake xtoon builtin:comic --axis depth --size 0x16" + x, 2, "--size"},
        {"bake xtoon builtin:comic --axis depth --time inf" + x, 2, "time"},
        {"bake xtoon builtin:nothing --axis depth" + x, 2, "unknown preset"},
        {"bake xtoon builtin:comic --axis depth -o " + path("ro.png").string(), 1, "read-only"},
        {"bake xtoon builtin:comic --axis depth -o " + path("no/x.png").string(), 1, "no"},
    };
    for (const Case& c : cases) {
        const Result r = run(c.args);
        EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
    }
    EXPECT_EQ(slurp(path("ro.png")), "keep me");
    EXPECT_EQ(listing(), std::vector<std::string>{"ro.png"});
}

}  // namespace
}  // namespace primshade
