// `primshade render` in bands (the hidden --max-band-pixels; large frames band by default):
// every output written band by band is the one-pass render's, and `shade` of the banded
// --gbuffer-out gives the banded PNG byte for byte.
#include <gtest/gtest.h>

#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cmath>
#include <string>
#include <vector>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

// RGBA of a FLOAT EXR, interleaved, rows top first.
std::vector<float> exrRgba(const fs::path& p) {
    Imf::InputFile in(p.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B", "A"};
    for (std::size_t c = 0; c < 4; ++c) {
        fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, v.data() + c, dw, 4 * sizeof(float), 4 * sizeof(float) * w));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return v;
}

// The share of values that differ by more than `tol` (the rasteriser's rounding in a moved
// viewport: Render.BandsGiveTheWholeFramesPixels).
double shareOff(const std::vector<float>& a, const std::vector<float>& b, float tol) {
    EXPECT_EQ(a.size(), b.size());
    std::size_t off = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
        off += std::abs(a[i] - b[i]) > tol ? 1 : 0;
    }
    return a.empty() ? 1.0 : static_cast<double>(off) / static_cast<double>(a.size());
}

TEST_F(Cli, RenderInBandsWritesEveryOutputAsOnePass) {
    // 161x97 in bands of 10 rows (the top one 9: an odd height), with screen curvature
    // reading across band edges (sculpture's curvature from the screen), AOVs and the G-buffer.
    std::string style = run("presets --show sculpture").out;
    const std::size_t at = style.find("\"source\": \"object\"");
    ASSERT_NE(at, std::string::npos) << style;
    style.replace(at, 18, "\"source\": \"screen\"");
    write("screen.json", style);
    const std::string common = " --size 161x97 -q --shading cpu -s " + path("screen.json").string();
    for (const char* bands : {"0", "1610"}) {
        const std::string tag = bands[0] == '0' ? "one" : "bands";
        const Result r =
            run("render" + common + " --max-band-pixels " + bands + " -o " + path(tag + ".pfm").string() +
                " --aov-dir " + path(tag + "_aov").string() + " --gbuffer-out " + path(tag + "_g.exr").string());
        ASSERT_EQ(r.code, 0) << r.err;
        ASSERT_EQ(run("render" + common + " --max-band-pixels " + bands + " -o " + path(tag + ".exr").string()).code,
                  0);
        ASSERT_EQ(run("render" + common + " --max-band-pixels " + bands + " -o " + path(tag + ".png").string()).code,
                  0);
    }
    EXPECT_LE(shareOff(image::readPfm(path("one.pfm")).data, image::readPfm(path("bands.pfm")).data, 1e-3f), 1e-3);
    EXPECT_LE(shareOff(exrRgba(path("one.exr")), exrRgba(path("bands.exr")), 1e-3f), 1e-3);
    std::vector<std::string> aovs;
    for (const auto& e : fs::directory_iterator(path("one_aov"))) {
        aovs.push_back(e.path().filename().string());
    }
    EXPECT_EQ(aovs.size(), 6u);  // u and I of the style's three layers
    for (const std::string& name : aovs) {
        const image::ImageF a = image::readPfm(path("one_aov") / name), b = image::readPfm(path("bands_aov") / name);
        EXPECT_EQ(b.width, 161);
        EXPECT_EQ(b.height, 97);
        EXPECT_LE(shareOff(a.data, b.data, 1e-3f), 1e-3) << name;
    }
    const image::GBuffer g = image::readGBuffer(path("one_g.exr")), h = image::readGBuffer(path("bands_g.exr"));
    EXPECT_EQ(h.width, 161);
    EXPECT_EQ(h.height, 97);
    EXPECT_LE(shareOff(g.nz, h.nz, 1e-4f), 1e-3);
    EXPECT_LE(shareOff(g.pz, h.pz, 1e-4f), 1e-3);
    EXPECT_LE(shareOff(g.k, h.k, 1e-2f), 1e-3);
    EXPECT_EQ(g.depthRange, h.depthRange);
    EXPECT_EQ(g.worldToCamera, h.worldToCamera);

    // The banded G-buffer shaded whole is the banded render, byte for byte (SPEC §4b quads
    // and the depth range are the frame's in every band).
    ASSERT_EQ(
        run("shade " + path("bands_g.exr").string() + " -q -s builtin:sculpture -o " + path("s.png").string()).code,
        0);  // κ_s is in the G-buffer's K: the object source reads it
    EXPECT_EQ(slurp(path("s.png")), slurp(path("bands.png")));
}

TEST_F(Cli, RenderInBandsWarnsOnceAndFailsWholly) {
    // A transparent style to PFM: one warning for the whole frame, not one per band.
    const Result r =
        run("render --size 64x40 --max-band-pixels 256 --shading cpu -s builtin:wrapped -o " + path("t.pfm").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("PFM has no alpha channel"), std::string::npos) << r.err;

    // A G-buffer into a folder that does not exist, found when the frame's first band is
    // done and the AOV files are already open: one error naming the user's path, and no
    // file or created --aov-dir is left.
    const std::string g = path("nodir").string() + "/g.exr";
    const Result bad = run("render --size 64x40 --max-band-pixels 256 --shading cpu -o " + path("x.png").string() +
                           " --aov-dir " + path("aov").string() + " --gbuffer-out " + g);
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find(g), std::string::npos) << bad.err;
    EXPECT_EQ(listing(), (std::vector<std::string>{"t.pfm"}));
}

}  // namespace
}  // namespace primshade
