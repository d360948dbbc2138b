// `render` with ink lines (SPEC §6b): --lines-svg (a still and a sequence's frames), the
// line AOV, the warnings, and a malformed "lines" key as one clear line (exit 1).
#include <gtest/gtest.h>

#include <regex>

#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

constexpr const char* kInk =
    R"({"primshade_style": 1, "base": "#ffffff", "layers": [], "lines": [{"kinds": ["silhouette"], "width": 3}]})";

TEST_F(Cli, LinesSvgHoldsTheStrokesOfTheRender) {
    write("ink.json", kInk);
    const Result r = run("render -s " + path("ink.json").string() + " --size 160x120 -o " + path("a.png").string() +
                         " --lines-svg " + path("a.svg").string() + " --aov-dir " + path("aov").string());
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string svg = slurp(path("a.svg"));
    EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"160\" height=\"120\""), std::string::npos);
    const std::regex pathRe("<path d=\"M");
    EXPECT_GE(std::distance(std::sregex_iterator(svg.begin(), svg.end(), pathRe), std::sregex_iterator()), 1);
    // The line AOV: alpha of the strokes, 1 on them, 0 away from them.
    const image::ImageF lines = image::readPfm(path("aov/lines.pfm"));
    ASSERT_EQ(lines.width, 160);
    float maximum = 0;
    int covered = 0;
    for (const float v : lines.data) {
        maximum = std::max(maximum, v);
        covered += v > 0.5f ? 1 : 0;
    }
    EXPECT_NEAR(maximum, 1.0f, 1e-5f);
    EXPECT_GT(covered, 200);
    EXPECT_LT(covered, 160 * 120 / 4);
}

TEST_F(Cli, LinesSvgPerFrameOfASequence) {
    write("ink.json", kInk);
    const Result r = run("render -s " + path("ink.json").string() + " --size 64x48 --frames 0:1 -o " +
                         path("f_##.png").string() + " --lines-svg " + path("l_##.svg").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(path("l_00.svg")));
    EXPECT_TRUE(fs::exists(path("l_01.svg")));
}

TEST_F(Cli, LinesSvgMisuseIsAUsageError) {
    write("ink.json", kInk);
    Result r = run("render -s " + path("ink.json").string() + " -o " + path("a.png").string() + " --lines-svg " +
                   path("a.pdf").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--lines-svg"), std::string::npos) << r.err;
    r = run("render -s " + path("ink.json").string() + " --frames 0:1 -o " + path("f_##.png").string() +
            " --lines-svg " + path("one.svg").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("'#'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("a.png")));
}

TEST_F(Cli, MalformedLinesKeyIsOneLineAndExitOne) {
    write("bad.json", R"({"primshade_style": 1, "layers": [], "lines": [{"kinds": ["silhouete"], "width": 2}]})");
    const Result r = run("render -s " + path("bad.json").string() + " --size 32x32 -o " + path("x.png").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("lines[0].kinds[0]: \"silhouete\" is not one of"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("did you mean \"silhouette\""), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("x.png")));
}

TEST_F(Cli, KindsNotDrawnAreWarnedAndShadeSaysItDrawsNoLines) {
    write("k.json", R"({"primshade_style": 1, "layers": [], "lines": [{"kinds": ["silhouette", "contour"]}]})");
    Result r = run("render -s " + path("k.json").string() + " --size 32x32 -o " + path("x.png").string() +
                   " --gbuffer-out " + path("g.exr").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("not drawn"), std::string::npos) << r.err;  // every kind is drawn
    r = run("shade " + path("g.exr").string() + " -s " + path("k.json").string() + " -o " + path("y.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("shade of a G-buffer draws none"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace primshade
