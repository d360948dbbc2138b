// `primshade export glsl`: the files it writes, what it prints, and its errors (one line,
// exit 2 for misuse, 1 for input and I/O errors, no file left behind).
#include <gtest/gtest.h>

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
    EXPECT_EQ(r.err, "");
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
      "light": {"direction": [0, 0, 1], "space": "view", "anchor": {"point": [0, 0, 0], "normal": [0, 0, 1]}}}]})");
    const Result r = run("export glsl " + path("a.json").string() + " -q -o " + path("a.glsl").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1);
    EXPECT_EQ(r.err.rfind("primshade: warning: layers[0] (pin): the anchored light", 0), 0u) << r.err;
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

}  // namespace
}  // namespace primshade
