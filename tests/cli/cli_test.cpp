// The CLI as a test harness: runs the primshade binary, checks exit codes, stderr and
// output files, and compares `shade` outputs with the SPEC oracle.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

#include "primshade/core/style_io.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"
#include "tests/support/oracle.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

const char* kGoodStyle = R"({"primshade_style": 1, "layers": [
  {"light": {"direction": [0.3, 0.5, 0.8], "space": "view"}, "cutoff": 90, "falloff": 60,
   "ramp": {"stops": [{"pos": 0, "color": "#ffcc88"}, {"pos": 1, "color": "#442244"}]}}]})";

TEST_F(Cli, VersionAndHelp) {
    const Result v = run("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_NE(v.out.find("primshade 0."), std::string::npos) << v.out;
    for (const char* cmd : {"--help", "shade --help", "validate --help", "presets --help"}) {
        const Result h = run(cmd);
        EXPECT_EQ(h.code, 0) << cmd;
        EXPECT_NE(h.out.find("Usage"), std::string::npos) << cmd;
    }
}

TEST_F(Cli, MisuseIsExitCodeTwoWithOneLine) {
    write("s.json", kGoodStyle);
    for (const std::string& args :
         {std::string(""), "shade builtin:shapes -s " + path("s.json").string(),
          "shade builtin:shapes -s " + path("s.json").string() + " -o " + path("x.tiff").string(),
          std::string("frobnicate"), "shade builtin:shapes --size 0x5 -s builtin:default -o " + path("y.png").string(),
          "shade builtin:nothing -s builtin:default -o " + path("z.png").string(),
          "shade builtin:shapes -s builtin:nothing -o " + path("z.png").string()}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    EXPECT_EQ(listing(), std::vector<std::string>{"s.json"});
}

TEST_F(Cli, BadInputIsExitCodeOneWithOneLineAndNoOutput) {
    write("s.json", kGoodStyle);
    write("garbage.json", "{\"primshade_style\": 1, \"layers\": [ {\"light\": ");
    write("zero.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 0]}}]})");
    write("nan.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [NaN, 0, 1]}}]})");
    write("newer.json", R"({"primshade_style": 7, "layers": []})");
    for (const char* folder : {"truncated", "huge", "garbage"}) {
        fs::create_directories(path(folder));
    }
    write("truncated/normal.pfm", "PF\n1920 1080\n-1\n" + std::string(1000, '\0'));
    write("huge/normal.pfm", "PF\n100000 100000\n-1\n" + std::string(64, '\0'));
    write("garbage/normal.pfm", "this is not an image at all");
    write("empty.exr", "");
    fs::create_directories(path("mismatch"));
    image::GBuffer small = test::randomGBuffer(8, 8, 1, false, false);
    small.k.clear();
    small.a.clear();
    image::writeGBufferPfm(path("mismatch"), small);
    image::ImageF cov(9, 8, 1);
    image::writePfm(path("mismatch") / "coverage.pfm", cov);
    fs::create_directories(path("nogbuffer"));
    const std::string style = " -s " + path("s.json").string();
    struct Case {
        std::string args;
        std::string expect;  // a substring of the message
    };
    const std::vector<Case> cases{
        {"shade " + path("missing.exr").string() + style, "missing.exr"},
        {"shade " + path("truncated").string() + style, "truncated"},
        {"shade " + path("huge").string() + style, "limit"},
        {"shade " + path("garbage").string() + style, "normal.pfm"},
        {"shade " + path("empty.exr").string() + style, "empty.exr"},
        {"shade " + path("mismatch").string() + style, "size"},
        {"shade " + path("nogbuffer").string() + style, "normal.pfm"},
        {"shade builtin:shapes -s " + path("garbage.json").string(), "garbage.json"},
        {"shade builtin:shapes -s " + path("zero.json").string(), "direction"},
        {"shade builtin:shapes -s " + path("nan.json").string(), "nan.json"},
        {"shade builtin:shapes -s " + path("newer.json").string(), "newer primshade"},
        {"shade builtin:shapes -s " + path("missing.json").string(), "missing.json"},
    };
    for (const Case& c : cases) {
        for (const char* ext : {".png", ".exr", ".pfm"}) {
            const Result r =
                run(c.args + " -o " + path(std::string("out") + ext).string() + " --aov-dir " + path("aovs").string());
            EXPECT_EQ(r.code, 1) << c.args << "\n" << r.err;
            EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
            EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
            EXPECT_FALSE(fs::exists(path(std::string("out") + ext))) << c.args;
        }
    }
    // No temporary left behind anywhere.
    for (const auto& name : listing()) {
        EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
    }
}

// SPEC §3 and §6 in `shade`: what a G-buffer cannot give is one line, exit 1, no output.
TEST_F(Cli, DynamicStylesNeedWhatTheGBufferHas) {
    fs::create_directories(path("flat"));
    image::writeGBufferPfm(path("flat"), test::randomGBuffer(16, 12, 3, false, false));  // no P, no matrices
    fs::create_directories(path("persp"));
    image::writeGBufferPfm(path("persp"), test::randomGBuffer(16, 12, 4, true, true));  // P, no matrices
    write("anchor.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1],
        "anchor": {"point": [0, 0, -5], "normal": [0, 0, 1]}}, "specularity": 0.5}]})");
    write("depth.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]},
        "cutoff": {"driver": "depth", "keys": [[0, 40], [1, 120]]}}]})");
    write("facing.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]},
        "opacity": {"driver": "facing", "keys": [[0, 0], [1, 1]]}}]})");
    write("distance.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]},
        "extent": {"driver": "distance", "keys": [[0, 0], [10, 20]]}}]})");
    struct Case {
        std::string gbuffer, style, expect;
    };
    for (const Case& c : std::vector<Case>{{"persp", "anchor.json", "worldToCamera"},
                                           {"flat", "depth.json", "depth"},
                                           {"persp", "distance.json", "distance"}}) {
        const Result r = run("shade " + path(c.gbuffer).string() + " -s " + path(c.style).string() + " -o " +
                             path("out.png").string());
        EXPECT_EQ(r.code, 1) << c.style << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(path("out.png")));
    }
    // What the G-buffer does give works: depth from P (the covered pixels' range), facing.
    for (const char* style : {"depth.json", "facing.json"}) {
        const Result r = run("shade " + path("persp").string() + " -q -s " + path(style).string() + " -o " +
                             path("ok.pfm").string());
        EXPECT_EQ(r.code, 0) << style << "\n" << r.err;
    }
    // The facing-driven opacity follows n.v: the image has many levels.
    const image::ImageF img = image::readPfm(path("ok.pfm"));
    std::set<float> levels(img.data.begin(), img.data.end());
    EXPECT_GT(levels.size(), 10u);
}

TEST_F(Cli, AFailedCommandDoesNotClobberAnExistingOutput) {
    write("keep.png", "precious");
    write("zero.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 0]}}]})");
    const Result r = run("shade builtin:shapes -s " + path("zero.json").string() + " -o " + path("keep.png").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(slurp(path("keep.png")), "precious");
}

TEST_F(Cli, ValidatePrintsOkOrEveryErrorOnItsOwnLine) {
    write("s.json", kGoodStyle);
    const Result ok = run("validate " + path("s.json").string());
    EXPECT_EQ(ok.code, 0);
    EXPECT_EQ(ok.out, path("s.json").string() + ": ok\n");
    write("bad.json", R"({"primshade_style": 1, "layers": [
        {"light": {"direction": [0, 0, 1]}, "cutoff": 200, "falloff": -1, "blend": "overlay", "cutof": 1}]})");
    const Result bad = run("validate " + path("bad.json").string());
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(bad.out, "");
    EXPECT_EQ(lineCount(bad.err), 4) << bad.err;
    EXPECT_NE(bad.err.find("layers[0].cutoff"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("layers[0].falloff"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("overlay"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("did you mean"), std::string::npos) << bad.err;
}

TEST_F(Cli, EveryPresetValidatesAndShades) {
    const Result list = run("presets");
    ASSERT_EQ(list.code, 0);
    std::istringstream lines(list.out);
    std::string line;
    int count = 0;
    while (std::getline(lines, line)) {
        ++count;
        const std::string name = line.substr(0, line.find(' '));  // builtin:NAME  description
        EXPECT_TRUE(name.starts_with("builtin:")) << line;
        EXPECT_GT(line.size(), name.size() + 10) << "no description: " << line;
        EXPECT_EQ(run("validate " + name).code, 0) << name;
        const fs::path out = path("preset.png");
        const Result r = run("shade builtin:shapes --size 96x54 -q -s " + name + " -o " + out.string());
        EXPECT_EQ(r.code, 0) << name << r.err;
        EXPECT_TRUE(fs::exists(out));
        EXPECT_EQ(r.out, "");
    }
    EXPECT_GE(count, 12);
}

TEST_F(Cli, PngIsRgbaOnlyWithATransparentBackground) {
    write("opaque.json", kGoodStyle);
    std::string transparent = kGoodStyle;
    transparent.insert(1, R"("background": "transparent", )");
    write("transparent.json", transparent);
    ASSERT_EQ(
        run("shade builtin:shapes --size 64x36 -s " + path("opaque.json").string() + " -o " + path("o.png").string())
            .code,
        0);
    ASSERT_EQ(run("shade builtin:shapes --size 64x36 -s " + path("transparent.json").string() + " -o " +
                  path("t.png").string())
                  .code,
              0);
    EXPECT_EQ(pngColorType(path("o.png")), 2);
    EXPECT_EQ(pngColorType(path("t.png")), 6);
}

// The end-to-end check: a G-buffer the test writes (EXR and PFM folder), a random style,
// `primshade shade` to PFM and EXR with AOVs, compared with the SPEC oracle.
TEST_F(Cli, ShadeMatchesTheOracleEndToEnd) {
    for (std::uint32_t seed : {3u, 4u, 5u}) {
        image::GBuffer g = test::randomGBuffer(47, 29, seed);
        Style style = test::randomStyle(500 + seed, 5);
        style.layers[1].enabled = false;  // AOV names keep the style's indices
        saveStyle(style, path("style.json"));
        image::writeGBufferExr(path("g.exr"), g);
        image::writeGBufferPfm(path("gpfm"), g);
        for (const std::string& input : {path("g.exr").string(), path("gpfm").string()}) {
            fs::remove_all(path("aovs"));
            // The oracle is the exact model: --no-smooth (SPEC §4b smoothing is on by default).
            const Result r = run("shade " + input + " --no-smooth -s " + path("style.json").string() + " -o " +
                                 path("out.pfm").string() + " --aov-dir " + path("aovs").string());
            ASSERT_EQ(r.code, 0) << r.err;
            ASSERT_EQ(run("shade " + input + " -q --no-smooth -s " + path("style.json").string() + " -o " +
                          path("out.exr").string())
                          .code,
                      0);
            const image::ImageF out = image::readPfm(path("out.pfm"));
            ASSERT_EQ(out.width, 47);
            ASSERT_EQ(out.channels, 3);
            EXPECT_FALSE(fs::exists(path("aovs") / "layer1.u.pfm"));
            std::size_t over = 0, total = 0;
            for (std::size_t layer = 0, enabled = 0; layer < style.layers.size(); ++layer) {
                if (!style.layers[layer].enabled) {
                    continue;
                }
                const image::ImageF u = image::readPfm(path("aovs") / ("layer" + std::to_string(layer) + ".u.pfm"));
                const image::ImageF I = image::readPfm(path("aovs") / ("layer" + std::to_string(layer) + ".I.pfm"));
                for (std::size_t i = 0; i < g.pixelCount(); ++i) {
                    const auto px = oracle::shadePixel(style, {g.nx[i], g.ny[i], g.nz[i]},
                                                       oracle::norm({-g.px[i], -g.py[i], -g.pz[i]}),
                                                       {g.tx[i], g.ty[i], g.tz[i]}, g.k[i], g.a[i]);
                    if (g.a[i] > 0) {
                        over += std::abs(u.data[i] - px.layers[enabled].u) > 1e-3 ? 1 : 0;
                        over += std::abs(I.data[i] - px.layers[enabled].I) > 1e-3 ? 1 : 0;
                        total += 2;
                    } else {
                        EXPECT_FLOAT_EQ(u.data[i], static_cast<float>(std::numbers::pi));
                        EXPECT_EQ(I.data[i], 0.0f);
                    }
                    if (layer == 0) {
                        for (int c = 0; c < 3; ++c) {
                            over += std::abs(out.data[3 * i + static_cast<std::size_t>(c)] -
                                             px.linearRgba[static_cast<std::size_t>(c)]) > 2e-3
                                        ? 1
                                        : 0;
                            ++total;
                        }
                    }
                }
                ++enabled;
            }
            EXPECT_LE(static_cast<double>(over), 0.005 * static_cast<double>(total)) << input;
        }
    }
}

TEST_F(Cli, SameCommandTwiceGivesIdenticalBytes) {
    for (const char* ext : {".png", ".exr", ".pfm"}) {
        const std::string a = path(std::string("a") + ext).string(), b = path(std::string("b") + ext).string();
        ASSERT_EQ(run("shade builtin:shapes --size 160x90 -q -s builtin:default -o " + a).code, 0);
        ASSERT_EQ(run("shade builtin:shapes --size 160x90 -q -s builtin:default -o " + b).code, 0);
        EXPECT_EQ(slurp(a), slurp(b)) << ext;
    }
}

// Output files (README.md, "Output files"): two outputs naming one file are misuse.
TEST_F(Cli, TwoOutputsNamingOneFileAreMisuse) {
    const std::string g = path("g.exr").string();
    fs::create_directories(path("aov"));
    fs::create_symlink(path("g.exr"), path("link.exr"));
    for (const std::string& args :
         {"render -o " + g + " --gbuffer-out " + g, "render -o " + g + " --gbuffer-out " + dir_.string() + "/./g.exr",
          "render -o " + path("link.exr").string() + " --gbuffer-out " + g,
          "shade builtin:shapes --size 8x8 --aov-dir " + path("aov").string() + " -o " +
              (path("aov") / "layer0.u.pfm").string(),
          "render --aov-dir " + path("aov").string() + " --gbuffer-out " + (path("aov") / "layer12.I.pfm").string() +
              " -o " + path("x.png").string()}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    EXPECT_FALSE(fs::exists(path("g.exr")));
    EXPECT_TRUE(fs::is_empty(path("aov")));
}

TEST_F(Cli, ReplacingAFileKeepsItsModeAndOwner) {
    write("out.png", "old");
    ASSERT_EQ(::chmod(path("out.png").c_str(), 0640), 0);
    const bool root = ::geteuid() == 0;
    if (root) {
        ASSERT_EQ(::chown(path("out.png").c_str(), 4321, 4322), 0);
    }
    const Result r = run("shade builtin:shapes --size 16x8 -q -o " + path("out.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    struct stat st {};
    ASSERT_EQ(::stat(path("out.png").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    if (root) {
        EXPECT_EQ(st.st_uid, 4321u);
        EXPECT_EQ(st.st_gid, 4322u);
    }
    EXPECT_EQ(pngColorType(path("out.png")), 2);
    // A new file gets the usual mode (0666 less the umask), not the temporary's.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ASSERT_EQ(run("shade builtin:shapes --size 16x8 -q -o " + path("new.png").string()).code, 0);
    ASSERT_EQ(::stat(path("new.png").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0666u & ~mask);
}

// A file without write permission is not replaced; for root (whom the kernel lets write
// anything) "no write bit at all" is the rule, so this test means the same as any user.
TEST_F(Cli, AReadOnlyFileIsNotReplaced) {
    write("out.png", "keep me");
    ASSERT_EQ(::chmod(path("out.png").c_str(), 0444), 0);
    const Result r = run("shade builtin:shapes --size 16x8 -o " + path("out.png").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(path("out.png").string() + ": the file is read-only"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(path("out.png")), "keep me");
    EXPECT_EQ(listing(), std::vector<std::string>{"out.png"});
}

TEST_F(Cli, AnOutputThatIsALinkWritesItsTargetAndKeepsTheLink) {
    fs::create_directories(path("real"));
    write("real/target.png", "old");
    fs::create_symlink("real/target.png", path("link.png"));  // relative, as users make them
    fs::create_symlink(path("real") / "new.png", path("dangling.png"));
    ASSERT_EQ(run("shade builtin:shapes --size 16x8 -q -o " + path("link.png").string()).code, 0);
    ASSERT_EQ(run("shade builtin:shapes --size 16x8 -q -o " + path("dangling.png").string()).code, 0);
    EXPECT_TRUE(fs::is_symlink(path("link.png")));
    EXPECT_TRUE(fs::is_symlink(path("dangling.png")));
    EXPECT_EQ(pngColorType(path("real") / "target.png"), 2);
    EXPECT_EQ(pngColorType(path("real") / "new.png"), 2);
    EXPECT_EQ(fs::read_symlink(path("link.png")), fs::path("real/target.png"));
    std::vector<std::string> names;  // no temporary left beside the targets
    for (const auto& e : fs::directory_iterator(path("real"))) {
        names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"new.png", "target.png"}));
}

// A write that fails half way (here: the file size limit, as a full disk would) names the
// user's file, never the temporary, and leaves nothing behind.
TEST_F(Cli, WriteErrorsNameTheUsersPathNotTheTemporary) {
    const fs::path out = path("big.pfm"), err = path("err.txt");
    const std::string cmd = "sh -c \"trap '' XFSZ; ulimit -f 8; " + std::string(PRIMSHADE_CLI) +
                            " shade builtin:shapes --size 256x256 -o " + out.string() + "\" 2>" + err.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    const std::string text = slurp(err);
    EXPECT_EQ(lineCount(text), 1) << text;
    EXPECT_NE(text.find(out.string() + ":"), std::string::npos) << text;
    EXPECT_EQ(text.find(".tmp"), std::string::npos) << text;
    fs::remove(err);
    EXPECT_TRUE(listing().empty());
}

TEST_F(Cli, AFailedCommandLeavesNoAovFolderItCreated) {
    const Result r = run("shade builtin:shapes --size 16x8 --aov-dir " + path("aovs/deep").string() + " -o " +
                         path("missing/x.png").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_TRUE(listing().empty());
    // A folder that was there stays.
    fs::create_directories(path("kept"));
    EXPECT_EQ(run("shade builtin:shapes --size 16x8 --aov-dir " + path("kept").string() + " -o " +
                  path("missing/x.png").string())
                  .code,
              1);
    EXPECT_EQ(listing(), std::vector<std::string>{"kept"});
}

// PFM has no alpha: a transparent style still writes (SPEC: premultiplied RGB) with one
// warning line that says so.
TEST_F(Cli, ATransparentStyleToPfmWarns) {
    write("t.json", R"({"primshade_style": 1, "background": "transparent", "layers": []})");
    const Result r =
        run("shade builtin:shapes --size 16x8 -q -s " + path("t.json").string() + " -o " + path("t.pfm").string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("warning: " + path("t.pfm").string() + ": PFM has no alpha channel"), std::string::npos)
        << r.err;
    const Result e =
        run("shade builtin:shapes --size 16x8 -q -s " + path("t.json").string() + " -o " + path("t.exr").string());
    EXPECT_EQ(e.code, 0);
    EXPECT_TRUE(e.err.empty()) << e.err;
}

// Issue 9, "Messages and small things".
TEST_F(Cli, ValidatePrintsOneOkPerFileAndClearMessages) {
    write("a.json", kGoodStyle);
    write("float.json", R"({"primshade_style": 1.0, "layers": []})");
    write("empty.json", "");
    write("cutoff.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}, "cutoff": 200}]})");
    Result r = run("validate " + path("a.json").string() + " builtin:comic");
    EXPECT_EQ(r.code, 0);
    EXPECT_EQ(r.out, path("a.json").string() + ": ok\nbuiltin:comic: ok\n");
    r = run("validate " + path("float.json").string() + " " + path("empty.json").string() + " " +
            path("cutoff.json").string() + " " + path("a.json").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.out, path("a.json").string() + ": ok\n");
    EXPECT_NE(r.err.find(path("float.json").string() + ": primshade_style: 1.0 must be the integer 1"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(path("empty.json").string() + ": $: empty file"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(path("cutoff.json").string() + ": layers[0].cutoff: 200 is outside [0.01, 180]"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.find(".000000"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 3) << r.err;
}

TEST_F(Cli, HelpUsageAndPresets) {
    const Result help = run("help");
    const Result dashHelp = run("--help");
    EXPECT_EQ(help.code, 0);
    EXPECT_EQ(help.out, dashHelp.out);
    EXPECT_EQ(help.out.find(PRIMSHADE_CLI), std::string::npos) << "the usage line says primshade, not the path";
    EXPECT_NE(help.out.find("Usage: primshade"), std::string::npos) << help.out;
    const Result shadeHelp = run("help shade");
    EXPECT_EQ(shadeHelp.code, 0);
    EXPECT_EQ(shadeHelp.out, run("shade --help").out);
    EXPECT_NE(shadeHelp.out.find("--no-smooth"), std::string::npos);

    const Result show = run("presets --show comic");
    EXPECT_EQ(show.code, 0);
    write("comic.json", show.out);
    EXPECT_EQ(run("validate " + path("comic.json").string()).code, 0);
    EXPECT_EQ(show.out, slurp(fs::path(PRIMSHADE_SOURCE_DIR) / "styles/comic.json"));
    EXPECT_EQ(run("presets --show builtin:comic").out, show.out);
    const Result unknown = run("presets --show nothing");
    EXPECT_EQ(unknown.code, 2);
    EXPECT_EQ(lineCount(unknown.err), 1);
}

TEST_F(Cli, ShadeSizeOnAFileIsMisuseAndTheDefaultStyleIsUsed) {
    image::writeGBufferExr(path("g.exr"), test::randomGBuffer(16, 8, 2));
    const Result r = run("shade " + path("g.exr").string() + " --size 64x64 -o " + path("x.png").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("a G-buffer file has its own size"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("x.png")));
    ASSERT_EQ(run("shade " + path("g.exr").string() + " -q -o " + path("a.png").string()).code, 0);
    ASSERT_EQ(run("shade " + path("g.exr").string() + " -q -s builtin:default -o " + path("b.png").string()).code, 0);
    EXPECT_EQ(slurp(path("a.png")), slurp(path("b.png")));
    const Result one =
        run("shade builtin:shapes --size 8x8 -s " + path("one.json").string() + " -o " + path("c.png").string());
    EXPECT_EQ(one.code, 1);  // missing style file
    write("one.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}}]})");
    EXPECT_NE(run("shade builtin:shapes --size 8x8 -s " + path("one.json").string() + " -o " + path("c.png").string())
                  .out.find("(8x8, 1 layer, "),
              std::string::npos);
}

// `cmake --install` puts the preset files and the documentation where users look.
TEST_F(Cli, InstallPutsThePresetsAndTheDocs) {
    const fs::path build = fs::path(PRIMSHADE_CLI).parent_path().parent_path().parent_path();
    const std::string cmd = "cmake --install " + build.string() + " --prefix " + path("prefix").string() + " >" +
                            path("log.txt").string() + " 2>&1";
    if (std::system(cmd.c_str()) != 0) {
        const std::string log = slurp(path("log.txt"));
        if (log.find("file INSTALL cannot find") != std::string::npos) {
            GTEST_SKIP() << "the build is partial (a target's file to install is not built yet): " << log;
        }
        FAIL() << log;
    }
    const fs::path share = path("prefix") / "share";
    for (const char* name : {"default.json", "comic.json"}) {
        EXPECT_EQ(slurp(share / "primshade/styles" / name), slurp(fs::path(PRIMSHADE_SOURCE_DIR) / "styles" / name));
    }
    EXPECT_TRUE(fs::exists(share / "doc/primshade/README.md"));
    EXPECT_TRUE(fs::exists(share / "doc/primshade/STYLE_FORMAT.md"));
    EXPECT_TRUE(fs::exists(share / "doc/primshade/GBUFFER.md"));
    EXPECT_TRUE(fs::exists(path("prefix") / "bin/primshade"));
}

}  // namespace
}  // namespace primshade
