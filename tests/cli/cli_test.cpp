// The CLI as a test harness: runs the primshade binary, checks exit codes, stderr and
// output files, and compares `shade` outputs with the SPEC oracle.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "primshade/core/style_io.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/support/oracle.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

struct Result {
    int code = -1;
    std::string out;
    std::string err;
};

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("primshade_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    Result run(const std::string& args) const {
        const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
        const std::string cmd = std::string(PRIMSHADE_CLI) + " " + args + " >" + out.string() + " 2>" + err.string();
        const int status = std::system(cmd.c_str());
        Result r;
        r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        r.out = slurp(out);
        r.err = slurp(err);
        fs::remove(out);
        fs::remove(err);
        return r;
    }

    fs::path path(const std::string& name) const { return dir_ / name; }

    void write(const std::string& name, const std::string& text) const {
        std::ofstream(path(name), std::ios::binary) << text;
    }

    // Files in the test folder other than the given ones (leftover temporaries, outputs).
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : fs::recursive_directory_iterator(dir_)) {
            names.push_back(fs::relative(e.path(), dir_).string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path dir_;
};

int lineCount(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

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
    for (const std::string args : {std::string(""), std::string("shade builtin:shapes -o x.png"),
                                   "shade builtin:shapes -s " + path("s.json").string(),
                                   "shade builtin:shapes -s " + path("s.json").string() + " -o " + path("x.tiff").string(),
                                   std::string("frobnicate"), "shade builtin:shapes --size 0x5 -s builtin:default -o " +
                                                                  path("y.png").string(),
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
    GBuffer small = test::randomGBuffer(8, 8, 1, false, false);
    small.k.clear();
    small.a.clear();
    writeGBufferPfm(path("mismatch"), small);
    ImageF cov(9, 8, 1);
    writePfm(path("mismatch") / "coverage.pfm", cov);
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
            const Result r = run(c.args + " -o " + path(std::string("out") + ext).string() + " --aov-dir " +
                                 path("aovs").string());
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
    EXPECT_EQ(ok.out, "ok\n");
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
    std::string name;
    int count = 0;
    while (std::getline(lines, name)) {
        ++count;
        EXPECT_EQ(run("validate " + name).code, 0) << name;
        const fs::path out = path("preset.png");
        const Result r = run("shade builtin:shapes --size 96x54 -q -s " + name + " -o " + out.string());
        EXPECT_EQ(r.code, 0) << name << r.err;
        EXPECT_TRUE(fs::exists(out));
        EXPECT_EQ(r.out, "");
    }
    EXPECT_GE(count, 3);
}

// PNG colour type: byte 25 of the file (2 = RGB, 6 = RGBA).
int pngColorType(const fs::path& p) { return static_cast<unsigned char>(slurp(p).at(25)); }

TEST_F(Cli, PngIsRgbaOnlyWithATransparentBackground) {
    write("opaque.json", kGoodStyle);
    std::string transparent = kGoodStyle;
    transparent.insert(1, R"("background": "transparent", )");
    write("transparent.json", transparent);
    ASSERT_EQ(run("shade builtin:shapes --size 64x36 -s " + path("opaque.json").string() + " -o " +
                  path("o.png").string())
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
        GBuffer g = test::randomGBuffer(47, 29, seed);
        Style style = test::randomStyle(500 + seed, 5);
        style.layers[1].enabled = false;  // AOV names keep the style's indices
        saveStyle(style, path("style.json"));
        writeGBufferExr(path("g.exr"), g);
        writeGBufferPfm(path("gpfm"), g);
        for (const std::string input : {path("g.exr").string(), path("gpfm").string()}) {
            fs::remove_all(path("aovs"));
            const Result r = run("shade " + input + " -s " + path("style.json").string() + " -o " +
                                 path("out.pfm").string() + " --aov-dir " + path("aovs").string());
            ASSERT_EQ(r.code, 0) << r.err;
            ASSERT_EQ(run("shade " + input + " -q -s " + path("style.json").string() + " -o " + path("out.exr").string())
                          .code,
                      0);
            const ImageF out = readPfm(path("out.pfm"));
            ASSERT_EQ(out.width, 47);
            ASSERT_EQ(out.channels, 3);
            EXPECT_FALSE(fs::exists(path("aovs") / "layer1.u.pfm"));
            std::size_t over = 0, total = 0;
            for (std::size_t layer = 0, enabled = 0; layer < style.layers.size(); ++layer) {
                if (!style.layers[layer].enabled) {
                    continue;
                }
                const ImageF u = readPfm(path("aovs") / ("layer" + std::to_string(layer) + ".u.pfm"));
                const ImageF I = readPfm(path("aovs") / ("layer" + std::to_string(layer) + ".I.pfm"));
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

}  // namespace
}  // namespace primshade

namespace primshade {
namespace {

TEST_F(Cli, RenderWritesTheDefaultSceneAndIsRepeatable) {
    const std::string a = path("a.png").string(), b = path("b.png").string();
    const Result r = run("render --size 160x90 -o " + a);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + a), std::string::npos) << r.out;
    ASSERT_EQ(run("render --size 160x90 -q -o " + b).code, 0);
    EXPECT_EQ(slurp(path("a.png")), slurp(path("b.png")));
    EXPECT_EQ(pngColorType(path("a.png")), 2);
}

TEST_F(Cli, RenderGBufferOutThenShadeReproducesTheRender) {
    const std::string g = path("g.exr").string();
    ASSERT_EQ(run("render --size 200x120 -q --shading cpu -o " + path("r.pfm").string() + " --gbuffer-out " + g +
                  " --aov-dir " + path("aov").string())
                  .code,
              0);
    EXPECT_TRUE(fs::exists(path("aov") / "layer0.u.pfm"));
    ASSERT_EQ(run("shade " + g + " -q --smooth -s builtin:default -o " + path("s.pfm").string()).code, 0);
    const ImageF r = readPfm(path("r.pfm"));
    const ImageF s = readPfm(path("s.pfm"));
    ASSERT_EQ(r.data.size(), s.data.size());
    std::size_t over = 0;
    double sum = 0;
    for (std::size_t i = 0; i < r.data.size(); ++i) {
        const double d = std::abs(r.data[i] - s.data[i]);
        sum += d;
        over += d > 8.0 / 255 ? 1 : 0;
    }
    EXPECT_LE(sum / static_cast<double>(r.data.size()), 1.0 / 255);
    EXPECT_LE(static_cast<double>(over), 0.005 * static_cast<double>(r.data.size()));
}

TEST_F(Cli, RenderBadInputAndMisuse) {
    write("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 99\n");
    write("model.xyz", "not a mesh format");
    write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string out = " -o " + path("out.png").string();
    for (const std::string args : {"render " + path("broken.obj").string() + out,
                                   "render " + path("model.xyz").string() + out,
                                   "render " + path("nan.obj").string() + out,
                                   "render " + path("missing.obj").string() + out,
                                   std::string("render /usr/share/assimp/models/invalid/OutOfMemory.off") + out}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    for (const std::string args : {"render --camera 1,2" + out, "render --camera 0,95,auto" + out,
                                   "render --samples 3" + out, "render --size 100000x2" + out,
                                   "render --shading vulkan" + out, "render --fov 30 --ortho" + out,
                                   "render --gbuffer-out " + path("g.png").string() + out}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    EXPECT_FALSE(fs::exists(path("out.png")));
}

TEST_F(Cli, RenderCameraOptionsChangeThePicture) {
    ASSERT_EQ(run("render --size 96x54 -q -o " + path("a.png").string()).code, 0);
    ASSERT_EQ(run("render --size 96x54 -q --camera 120,40,3 -o " + path("b.png").string()).code, 0);
    ASSERT_EQ(run("render --size 96x54 -q --ortho -o " + path("c.png").string()).code, 0);
    ASSERT_EQ(run("render --size 96x54 -q --up z --samples 4 -o " + path("d.png").string()).code, 0);
    EXPECT_NE(slurp(path("a.png")), slurp(path("b.png")));
    EXPECT_NE(slurp(path("a.png")), slurp(path("c.png")));
    EXPECT_NE(slurp(path("a.png")), slurp(path("d.png")));
}

}  // namespace
}  // namespace primshade
