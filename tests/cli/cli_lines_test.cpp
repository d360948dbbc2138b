// `render` with ink lines (SPEC §6b): --lines-svg (a still and a sequence's frames), the
// line AOV, the warnings, and a malformed "lines" key as one clear line (exit 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

TEST_F(Cli, EveryKindIsDrawnAndShadeSaysWhatItCannotDraw) {
    write("k.json", R"({"primshade_style": 1, "layers": [], "lines": [{"kinds": ["silhouette", "contour"]},
        {"kinds": ["border", "intersection", "material"]}]})");
    Result r = run("render -s " + path("k.json").string() + " --size 32x32 -o " + path("x.png").string() +
                   " --gbuffer-out " + path("g.exr").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("not drawn"), std::string::npos) << r.err;  // every kind is drawn
    r = run("shade " + path("g.exr").string() + " -s " + path("k.json").string() + " -o " + path("y.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("warning: shade draws the style's lines from the G-buffer's pixels (no mesh): silhouette "
                         "and crease approximated from depth and normal jumps; material not drawn (no M); contour, "
                         "border, intersection not drawn (render draws them from the mesh); taper is not applied"),
              std::string::npos)
        << r.err;
}

// The largest distance (pixels, searched up to 6) from a pixel where `a` > 0.5 to one where
// `b` > 0.5.
double farthestInk(const image::ImageF& a, const image::ImageF& b) {
    double worst = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            if (a.row(y)[x] <= 0.5f) {
                continue;
            }
            double best = 7;
            for (int j = std::max(0, y - 6); j <= std::min(b.height - 1, y + 6); ++j) {
                for (int i = std::max(0, x - 6); i <= std::min(b.width - 1, x + 6); ++i) {
                    if (b.row(j)[i] > 0.5f) {
                        best = std::min(best, std::hypot(i - x, j - y));
                    }
                }
            }
            worst = std::max(worst, best);
        }
    }
    return worst;
}

// shade of render's own G-buffer draws the cube's silhouette where render drew it: the
// line AOVs (alpha) of both, compared. Measured (docs/lines.md): every inked pixel of
// either within 1.0 px of an inked pixel of the other, total ink 2.5% more in shade;
// bounded at 1 px and 6%.
TEST_F(Cli, ShadeOfRendersGBufferRedrawsItsSilhouette) {
    write("sil.json", R"({"primshade_style": 1, "base": "#ffffff", "layers": [],
        "lines": [{"kinds": ["silhouette"], "width": 2.5, "color": "#000000"}]})");
    const std::string cube = PRIMSHADE_SOURCE_DIR "/tests/data/lines/cube.obj";
    Result r =
        run("render " + cube + " --flat -s " + path("sil.json").string() + " --size 320x240 -o " +
            path("r.png").string() + " --gbuffer-out " + path("g.exr").string() + " --aov-dir " + path("ra").string());
    ASSERT_EQ(r.code, 0) << r.err;
    r = run("shade " + path("g.exr").string() + " -s " + path("sil.json").string() + " -o " + path("s.png").string() +
            " --aov-dir " + path("sa").string());
    ASSERT_EQ(r.code, 0) << r.err;
    const image::ImageF rendered = image::readPfm(path("ra/lines.pfm"));
    const image::ImageF shaded = image::readPfm(path("sa/lines.pfm"));
    ASSERT_EQ(rendered.width, shaded.width);
    double inkR = 0, inkS = 0;
    for (std::size_t i = 0; i < rendered.data.size(); ++i) {
        inkR += rendered.data[i];
        inkS += shaded.data[i];
    }
    ASSERT_GT(inkR, 500.0);
    const double ratio = inkS / inkR, there = farthestInk(rendered, shaded), back = farthestInk(shaded, rendered);
    EXPECT_NEAR(ratio, 1.0, 0.06);
    EXPECT_LE(there, 1.0) << "a rendered stroke pixel not redrawn by shade";
    EXPECT_LE(back, 1.0) << "a shade stroke pixel away from render's";
}

}  // namespace
}  // namespace primshade
