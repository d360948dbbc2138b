// `primshade shade` reads a G-buffer file's bands while earlier bands shade (apps/cli/shade_cmd.cpp,
// shadeWhileReading, with PRIMSHADE_SHADE_READ=bands): the files are those of the whole read first
// (the default; PRIMSHADE_SHADE_READ=whole here),
// byte for byte, for PFM folders and scanline OpenEXR files of odd, even and one-row heights;
// a bad G-buffer is still one error line, exit 1, no file written and none clobbered.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade::clitest {
namespace {

const std::string kStyles[] = {PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_anisotropic.json",
                               PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_layers.json"};

class ShadeRead : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        ::setenv("PRIMSHADE_SHADE_READ", "bands", 1);
    }
    void TearDown() override {
        ::unsetenv("PRIMSHADE_SHADE_READ");
        Cli::TearDown();
    }
    // Runs `args` with the G-buffer read whole before shading (the path every file took before).
    Result whole(const std::string& args) const {
        ::setenv("PRIMSHADE_SHADE_READ", "whole", 1);
        Result r = run(args);
        ::setenv("PRIMSHADE_SHADE_READ", "bands", 1);
        return r;
    }

    // The G-buffer as a PFM folder, an uncompressed and a ZIP (16-row blocks) OpenEXR file.
    std::vector<fs::path> writeAll(const image::GBuffer& g, const std::string& name) const {
        const fs::path folder = path(name), plain = path(name + ".exr"), zip = path(name + "_zip.exr");
        image::writeGBufferPfm(folder, g);
        image::writeGBufferExr(plain, g);
        image::ExrWriteOptions options;
        options.compression = image::ExrCompression::Zip;
        image::writeGBufferExr(zip, g, options);
        return {folder, plain, zip};
    }
};

TEST_F(ShadeRead, OverlappedReadWritesTheWholeReadsFiles) {
    std::size_t compared = 0;
    for (const auto& [w, h, seed] : {std::tuple{97, 61, 3u}, std::tuple{64, 48, 4u}, std::tuple{33, 17, 5u},
                                     std::tuple{20, 1, 6u}, std::tuple{5, 2, 7u}, std::tuple{1, 1, 8u}}) {
        const std::vector<fs::path> files = writeAll(test::randomGBuffer(w, h, seed), "gb" + std::to_string(seed));
        for (const fs::path& gb : files) {
            for (const std::string& style : kStyles) {
                SCOPED_TRACE(::testing::Message() << w << "x" << h << " " << gb << " " << style);
                const std::string args = "shade " + gb.string() + " -s " + style + " -q -o ";
                const Result a = run(args + path("a.pfm").string());
                const Result b = whole(args + path("b.pfm").string());
                ASSERT_EQ(a.code, 0) << a.err;
                ASSERT_EQ(b.code, 0) << b.err;
                EXPECT_EQ(a.err, b.err);
                const std::string fa = slurp(path("a.pfm")), fb = slurp(path("b.pfm"));
                ASSERT_GT(fa.size(), static_cast<std::size_t>(w * h * 12));
                EXPECT_TRUE(fa == fb);
                compared += fa.size();
            }
        }
    }
    EXPECT_GT(compared, 500000u);
}

TEST_F(ShadeRead, OverlappedReadWritesTheSameAovsAndSplitsItsTimings) {
    const fs::path gb = writeAll(test::randomGBuffer(97, 61, 11), "gb")[0];
    const std::string args = "shade " + gb.string() + " -s " + kStyles[0] + " --timings -o ";
    const Result a = run(args + path("a.png").string() + " --aov-dir " + path("aa").string());
    const Result b = whole(args + path("b.png").string() + " --aov-dir " + path("ab").string());
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_TRUE(slurp(path("a.png")) == slurp(path("b.png")));
    std::size_t aovs = 0;
    for (const auto& e : fs::directory_iterator(path("ab"))) {
        EXPECT_TRUE(slurp(e.path()) == slurp(path("aa") / e.path().filename())) << e.path();
        ++aovs;
    }
    EXPECT_EQ(aovs, 32u);  // u and I of 16 layers
    // The split: the read overlapped with shading, on its own thread, then shading and writing.
    EXPECT_NE(a.err.find("open G-buffer"), std::string::npos) << a.err;
    EXPECT_NE(a.err.find("read + shade + encode + write, overlapped"), std::string::npos) << a.err;
    EXPECT_NE(a.err.find("(reading "), std::string::npos) << a.err;
    EXPECT_NE(a.err.find("shading "), std::string::npos) << a.err;
    EXPECT_NE(a.err.find("encode+write "), std::string::npos) << a.err;
    EXPECT_NE(b.err.find("read G-buffer"), std::string::npos) << b.err;
}

// Styles whose frames need the whole G-buffer (a "depth" driver without a depth_range: the
// covered pixels' depth range) or that draw lines read it whole first: the same files.
TEST_F(ShadeRead, StylesThatNeedTheWholeGBufferGiveTheSameFiles) {
    write("depth.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0.3, 0.6, 0.7]},
        "opacity": {"driver": "depth", "keys": [[0, 1], [1, 0.2]]}}]})");
    write("lines.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0.3, 0.6, 0.7]}}],
        "lines": [{"kinds": ["silhouette", "crease"]}]})");
    for (const fs::path& gb : writeAll(test::randomGBuffer(64, 48, 12), "gb")) {
        for (const char* style : {"depth.json", "lines.json"}) {
            SCOPED_TRACE(::testing::Message() << gb << " " << style);
            const std::string args = "shade " + gb.string() + " -s " + path(style).string() + " --timings -q -o ";
            const Result a = run(args + path("a.pfm").string());
            const Result b = whole(args + path("b.pfm").string());
            ASSERT_EQ(a.code, 0) << a.err;
            ASSERT_EQ(b.code, 0) << b.err;
            EXPECT_TRUE(slurp(path("a.pfm")) == slurp(path("b.pfm")));
            EXPECT_NE(a.err.find("read G-buffer"), std::string::npos) << a.err;  // read whole first
        }
    }
}

// A bad G-buffer: the whole read's one error line, exit 1, and nothing written (an existing
// output keeps its bytes; no temporary is left), wherever the bad rows are.
TEST_F(ShadeRead, ABadGBufferIsOneLineAndNoFileAsBefore) {
    constexpr int kW = 40, kH = 37;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    struct Case {
        const char* name;
        int x, y;    // the bad pixel
        bool range;  // coverage out of [0, 1] instead of a NaN normal
    };
    std::vector<fs::path> inputs;
    for (const Case c :
         {Case{"first", 3, 0, false}, Case{"middle", 7, 20, true}, Case{"last", kW - 1, kH - 1, false}}) {
        image::GBuffer g = test::randomGBuffer(kW, kH, 21);
        const std::size_t i = static_cast<std::size_t>(c.y) * kW + static_cast<std::size_t>(c.x);
        if (c.range) {
            g.a[i] = 1.5f;
        } else {
            g.a[i] = 1;
            g.nx[i] = nan;
        }
        for (const fs::path& p : writeAll(g, c.name)) {
            inputs.push_back(p);
        }
    }
    // A truncated plane file (the folder) and a truncated OpenEXR file.
    const std::vector<fs::path> cut = writeAll(test::randomGBuffer(kW, kH, 22), "cut");
    fs::resize_file(cut[0] / "position.pfm", fs::file_size(cut[0] / "position.pfm") - 100);
    fs::resize_file(cut[1], fs::file_size(cut[1]) - 100);
    inputs.push_back(cut[0]);
    inputs.push_back(cut[1]);
    write("albedo.json",
          R"({"primshade_style": 1, "base": "material", "layers": [{"light": {"direction": [0, 0, 1]}}]})");

    write("out.png", "keep");
    const auto before = listing();
    for (const fs::path& gb : inputs) {
        for (const std::string& style : {kStyles[0], path("albedo.json").string()}) {
            SCOPED_TRACE(::testing::Message() << gb << " " << style);
            const std::string args = "shade " + gb.string() + " -s " + style + " -o " + path("out.png").string();
            const Result a = run(args);
            const Result b = whole(args);
            EXPECT_EQ(a.code, 1);
            EXPECT_EQ(lineCount(a.err), 1) << a.err;  // no warning before the error
            EXPECT_EQ(a.err, b.err);
            EXPECT_EQ(a.out, "");
            EXPECT_EQ(slurp(path("out.png")), "keep");
            EXPECT_EQ(listing(), before);
        }
    }
}

// The warnings of a good G-buffer come once, as they did after the whole read.
TEST_F(ShadeRead, WarningsComeOnceAfterTheRead) {
    write("albedo.json",
          R"({"primshade_style": 1, "base": "material", "layers": [{"light": {"direction": [0, 0, 1]}}]})");
    const fs::path gb = writeAll(test::randomGBuffer(30, 21, 23), "gb")[0];
    const std::string args = "shade " + gb.string() + " -s " + path("albedo.json").string() + " -q -o ";
    const Result a = run(args + path("a.png").string());
    const Result b = whole(args + path("b.png").string());
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(lineCount(a.err), 1) << a.err;
    EXPECT_NE(a.err.find("has no albedo"), std::string::npos) << a.err;
    EXPECT_EQ(a.err, b.err);
    EXPECT_TRUE(slurp(path("a.png")) == slurp(path("b.png")));
}

}  // namespace
}  // namespace primshade::clitest
