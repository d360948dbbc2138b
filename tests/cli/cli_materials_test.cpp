// `primshade shade` on G-buffers with SPEC §4c's albedo and materials: "base": "material",
// per-material styles picked by M and the names, the one warning without an albedo, and
// errors in a material's style file.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

// 8 x 4, every pixel covered facing the camera (orthographic); columns 0-3 material 0
// ("Skin"), 4-5 material 1 ("Cloth.001"), 6-7 material 5 (no name); the albedo a ramp.
image::GBuffer twoMaterials() {
    image::GBuffer g;
    g.allocate(8, 4);
    g.px.clear(), g.py.clear(), g.pz.clear(), g.tx.clear(), g.ty.clear(), g.tz.clear();
    const std::size_t n = g.pixelCount();
    g.cr.resize(n), g.cg.resize(n), g.cb.resize(n), g.m.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t x = i % 8;
        g.nz[i] = 1.0f;
        g.a[i] = 1.0f;
        g.cr[i] = 0.1f * static_cast<float>(x + 1);
        g.cg[i] = 0.25f;
        g.cb[i] = 0.05f * static_cast<float>(i / 8);
        g.m[i] = x < 4 ? 0.0f : x < 6 ? 1.0f : 5.0f;
    }
    g.materials = {"Skin", "Cloth.001"};
    return g;
}

TEST_F(Cli, ShadeAppliesTheAlbedoAndEachMaterialsStyle) {
    const image::GBuffer g = twoMaterials();
    image::writeGBufferPfm(path("gb"), g);
    write("cloth.json", R"({"primshade_style": 1, "base": "#0000ff", "background": "#ff0000", "layers": []})");
    write("style.json", R"({"primshade_style": 1, "base": "material", "layers": [],
        "materials": {"Cloth*": "cloth.json", "Skin": {"base": "material", "layers": []}}})");
    const Result r = run("shade " + path("gb").string() + " -q -s " + path("style.json").string() + " -o " +
                         path("out.pfm").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const image::PlanarImageF out = image::readPfmPlanar(path("out.pfm"));
    ASSERT_EQ(out.planes.size(), 3u);
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const bool cloth = g.m[i] == 1.0f;
        // Linear light: the albedo itself (encoded to sRGB for the blend and decoded back),
        // or the cloth's blue.
        const float want[3] = {cloth ? 0.0f : g.cr[i], cloth ? 0.0f : g.cg[i], cloth ? 1.0f : g.cb[i]};
        for (std::size_t c = 0; c < 3; ++c) {
            EXPECT_NEAR(out.planes[c][i], want[c], 2e-5f) << "pixel " << i << " channel " << c;
        }
    }
}

TEST_F(Cli, ShadeWarnsOnceWithoutAnAlbedoAndNamesABadMaterialFile) {
    write("m.json", R"({"primshade_style": 1, "base": "material", "layers": [
        {"light": {"direction": [0, 0, 1]}, "tint": 0.5}]})");
    const Result r =
        run("shade builtin:shapes --size 16x8 -q -s " + path("m.json").string() + " -o " + path("m.png").string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("primshade: warning: builtin:shapes has no albedo (C.R C.G C.B)"), std::string::npos) << r.err;
    // A material's style file that is broken: exit 1, one line naming the entry, no output.
    write("bad.json", R"({"primshade_style": 1, "layers": [], "materials": {"Skin": "broken.json"}})");
    write("broken.json", R"({"primshade_style": 1, "layers": [{"light": {"direction": [0, 0, 1]}, "tint": 3}]})");
    const Result e =
        run("shade builtin:shapes --size 16x8 -q -s " + path("bad.json").string() + " -o " + path("bad.png").string());
    EXPECT_EQ(e.code, 1);
    EXPECT_EQ(lineCount(e.err), 1) << e.err;
    EXPECT_NE(e.err.find("materials.Skin: in \"broken.json\": layers[0].tint: 3 is outside [0, 1]"), std::string::npos)
        << e.err;
    EXPECT_FALSE(fs::exists(path("bad.png")));
    // --channel takes albedo and material keys (on a file of primshade's own channels, an error).
    const Result c = run("shade builtin:shapes --channel albedo=DiffCol -o " + path("c.png").string());
    EXPECT_EQ(c.code, 2) << c.err;
    EXPECT_EQ(c.err.find("expected KEY=NAME"), std::string::npos) << c.err;
}

}  // namespace
}  // namespace primshade::clitest
