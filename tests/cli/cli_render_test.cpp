// `primshade render` as a user runs it (headless GL: label "render").
#include <gtest/gtest.h>

#include <cmath>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using namespace clitest;

TEST_F(Cli, RenderWritesTheDefaultSceneAndIsRepeatable) {
    const std::string a = path("a.png").string(), b = path("b.png").string();
    const Result r = run("render --size 160x90 -o " + a);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + a), std::string::npos) << r.out;
    ASSERT_EQ(run("render --size 160x90 -q -o " + b).code, 0);
    EXPECT_EQ(slurp(path("a.png")), slurp(path("b.png")));
    EXPECT_EQ(pngColorType(path("a.png")), 2);
}

// The GL-versus-C++ parity bar: mean difference at most 1/255, over 8/255 on at most 0.5%
// of the values.
void expectWithinParityBar(const image::ImageF& r, const image::ImageF& s) {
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

TEST_F(Cli, RenderGBufferOutThenShadeReproducesTheRender) {
    const std::string g = path("g.exr").string();
    ASSERT_EQ(run("render --size 200x120 -q --shading cpu -o " + path("r.pfm").string() + " --gbuffer-out " + g +
                  " --aov-dir " + path("aov").string())
                  .code,
              0);
    EXPECT_TRUE(fs::exists(path("aov") / "layer0.u.pfm"));
    ASSERT_EQ(run("shade " + g + " -q -s builtin:default -o " + path("s.pfm").string()).code, 0);
    const image::ImageF r = image::readPfm(path("r.pfm"));
    const image::ImageF s = image::readPfm(path("s.pfm"));
    expectWithinParityBar(r, s);
}

// SPEC §4b: smoothing is on by default in render and shade, so the round trip through
// --gbuffer-out gives the render's pixels: byte for byte with the C++ engine, within the
// GL-versus-C++ parity bar with the GLSL pass. --no-smooth turns it off in both.
TEST_F(Cli, RoundTripReproducesTheRenderWithDefaultsAndNoSmooth) {
    // comic's shading without its ink lines, which only render draws (shade has no mesh).
    const std::string comic = slurp(fs::path(PRIMSHADE_SOURCE_DIR) / "styles/comic.json");
    ASSERT_NE(comic.find(",\n  \"lines\""), std::string::npos);
    write("comic.json", comic.substr(0, comic.find(",\n  \"lines\"")) + "\n}\n");
    const std::string g = path("g.exr").string(), style = " -s " + path("comic.json").string();
    ASSERT_EQ(
        run("render --size 160x96 -q --shading cpu" + style + " -o " + path("r.png").string() + " --gbuffer-out " + g)
            .code,
        0);
    ASSERT_EQ(run("shade " + g + " -q" + style + " -o " + path("s.png").string()).code, 0);
    EXPECT_EQ(slurp(path("r.png")), slurp(path("s.png")));
    // --smooth is an accepted no-op alias.
    ASSERT_EQ(run("shade " + g + " -q --smooth" + style + " -o " + path("s2.png").string()).code, 0);
    EXPECT_EQ(slurp(path("s.png")), slurp(path("s2.png")));

    ASSERT_EQ(run("render --size 160x96 -q --shading cpu --no-smooth" + style + " -o " + path("rn.png").string() +
                  " --gbuffer-out " + path("gn.exr").string())
                  .code,
              0);
    ASSERT_EQ(
        run("shade " + path("gn.exr").string() + " -q --no-smooth" + style + " -o " + path("sn.png").string()).code, 0);
    EXPECT_EQ(slurp(path("rn.png")), slurp(path("sn.png")));
    EXPECT_NE(slurp(path("r.png")), slurp(path("rn.png")));  // comic has hard steps: smoothing shows

    // The GLSL pass on the same G-buffer: within the parity bar (1/255 mean, 8/255 on 0.5%).
    ASSERT_EQ(run("render --size 160x96 -q --shading gl" + style + " -o " + path("rg.pfm").string()).code, 0);
    ASSERT_EQ(run("shade " + g + " -q" + style + " -o " + path("sg.pfm").string()).code, 0);
    const image::ImageF r = image::readPfm(path("rg.pfm"));
    const image::ImageF s = image::readPfm(path("sg.pfm"));
    expectWithinParityBar(r, s);
    // --smooth with --no-smooth is misuse.
    EXPECT_EQ(run("shade " + g + " --smooth --no-smooth" + style + " -o " + path("x.png").string()).code, 2);
}

// Issue 9: anti-aliased silhouettes by default (coverage A from 4 samples, shading at one
// sample), --coverage-samples 1 for hard edges; --gbuffer-out writes the A the render used.
TEST_F(Cli, RenderAntiAliasesSilhouettesByDefaultAndCoverageSamplesOneIsHard) {
    const std::string size = "render --size 160x96 -q --shading cpu";
    ASSERT_EQ(run(size + " -o " + path("aa.pfm").string() + " --gbuffer-out " + path("aa.exr").string()).code, 0);
    ASSERT_EQ(run(size + " --coverage-samples 1 -o " + path("hard.pfm").string() + " --gbuffer-out " +
                  path("hard.exr").string())
                  .code,
              0);
    const image::GBuffer aa = image::readGBuffer(path("aa.exr"));
    const image::GBuffer hard = image::readGBuffer(path("hard.exr"));
    std::size_t fractional = 0, hardFractional = 0;
    for (std::size_t i = 0; i < aa.pixelCount(); ++i) {
        fractional += aa.a[i] > 0 && aa.a[i] < 1 ? 1 : 0;
        hardFractional += hard.a[i] > 0 && hard.a[i] < 1 ? 1 : 0;
    }
    EXPECT_GT(fractional, 120u);  // measured 234
    EXPECT_EQ(hardFractional, 0u);
    // The pictures differ on the silhouette only (a few percent of the pixels).
    const image::ImageF a = image::readPfm(path("aa.pfm")), h = image::readPfm(path("hard.pfm"));
    ASSERT_EQ(a.data.size(), h.data.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.data.size(); i += 3) {
        differ += a.data[i] != h.data[i] || a.data[i + 1] != h.data[i + 1] || a.data[i + 2] != h.data[i + 2] ? 1 : 0;
    }
    EXPECT_GT(differ, fractional / 2);
    EXPECT_LT(differ, a.data.size() / 3 / 10);
    EXPECT_NE(run("render --help").out.find("--coverage-samples"), std::string::npos);
    // Misuse is exit 2; more samples than this OpenGL has is one line and exit 1 (llvmpipe has 4).
    for (const char* n : {"0", "2", "3", "16", "x"}) {
        const Result r = run(size + " --coverage-samples " + n + " -o " + path("x.png").string());
        EXPECT_EQ(r.code, 2) << n << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    const Result eight = run(size + " --coverage-samples 8 -o " + path("x.png").string());
    if (eight.code != 0) {
        EXPECT_EQ(eight.code, 1) << eight.err;
        EXPECT_EQ(lineCount(eight.err), 1) << eight.err;
        EXPECT_NE(eight.err.find("coverage samples 8: this OpenGL"), std::string::npos) << eight.err;
        EXPECT_FALSE(fs::exists(path("x.png")));
    }
}

TEST_F(Cli, RenderBadInputAndMisuse) {
    write("broken.obj", "v 0 0 0\nv 1 0 0\nf 1 2 99\n");
    write("model.xyz", "not a mesh format");
    write("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const std::string out = " -o " + path("out.png").string();
    for (const std::string& args :
         {"render " + path("broken.obj").string() + out, "render " + path("model.xyz").string() + out,
          "render " + path("nan.obj").string() + out, "render " + path("missing.obj").string() + out,
          std::string("render /usr/share/assimp/models/invalid/OutOfMemory.off") + out,
          // Debian's Assimp dereferences NULL on it (docs/KNOWN_ISSUES.md): contained in its child process.
          "render " PRIMSHADE_SOURCE_DIR "/tests/data/meshes/collada_segv.dae" + out}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    }
    for (const std::string& args :
         {"render --camera 1" + out, "render --camera 1,2,3,4" + out, "render --camera 0,95,auto" + out,
          "render --camera 0,20,0" + out, "render --camera 0,20,0.5 --ortho" + out, "render --pan 1,2" + out,
          "render --samples 3" + out, "render --size 100000x2" + out, "render --shading vulkan" + out,
          "render --fov 30 --ortho" + out, "render --gbuffer-out " + path("g.png").string() + out}) {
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

// Issue 9: meshes as users bring them, through the CLI.
TEST_F(Cli, RenderMeshProblemsAndNormalOptions) {
    write("drop.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 1 3 9\n");
    write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    fs::create_directories(path("folder.obj"));
    const std::string out = " --size 48x32 -o " + path("out.png").string();
    Result r = run("render " + path("drop.off").string() + out);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(
        r.err.find("primshade: warning: " + path("drop.off").string() + ": faces with a vertex index out of range"),
        std::string::npos)
        << r.err;
    r = run("render " + path("tri.obj").string() + out);
    EXPECT_NE(r.out.find("(48x32, 1 triangle, 4 layers,"), std::string::npos) << r.out;
    r = run("render " + path("line.obj").string() + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err,
              "primshade: " + path("line.obj").string() + ": no renderable triangles (its one triangle has no area)\n");
    r = run("render " + path("folder.obj").string() + out);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err, "primshade: " + path("folder.obj").string() + ": is a folder, expected a mesh file\n");
    for (const std::string& bad :
         {"--flat --crease-angle 30", "--crease-angle 200", "--crease-angle -1", "--fov 0.5", "--fov 171", "--up x"}) {
        r = run("render " + path("tri.obj").string() + " " + bad + out);
        EXPECT_EQ(r.code, 2) << bad << "\n" << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << bad << "\n" << r.err;
    }
    r = run("render --fov 200" + out);
    EXPECT_NE(r.err.find("--fov 200: the field of view must be 1 to 170 degrees"), std::string::npos) << r.err;
}

TEST_F(Cli, RenderFlatAndCreaseAngleChangeTheShading) {
    const std::string box = "/usr/share/assimp/models/OBJ/box.obj";
    if (!fs::exists(box)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    const std::string out = " --size 64x48 -q --shading cpu -o ";
    ASSERT_EQ(run("render " + box + out + path("default.png").string()).code, 0);
    ASSERT_EQ(run("render " + box + " --flat" + out + path("flat.png").string()).code, 0);
    ASSERT_EQ(run("render " + box + " --crease-angle 179" + out + path("smooth.png").string()).code, 0);
    EXPECT_EQ(slurp(path("default.png")), slurp(path("flat.png")));  // a cube is flat by default
    EXPECT_NE(slurp(path("default.png")), slurp(path("smooth.png")));
}

// A Blender file is Z up: --up auto (the default) reads it as --up z does.
TEST_F(Cli, RenderUsesTheFilesUpAxis) {
    const std::string blend = "/usr/share/assimp/models/BLEND/Suzanne_248.blend";
    if (!fs::exists(blend)) {
        GTEST_SKIP() << "assimp-testmodels is not installed";
    }
    const std::string out = " --size 64x48 -q --shading cpu -o ";
    ASSERT_EQ(run("render " + blend + out + path("auto.png").string()).code, 0);
    ASSERT_EQ(run("render " + blend + " --up z" + out + path("z.png").string()).code, 0);
    ASSERT_EQ(run("render " + blend + " --up y" + out + path("y.png").string()).code, 0);
    EXPECT_EQ(slurp(path("auto.png")), slurp(path("z.png")));
    EXPECT_NE(slurp(path("auto.png")), slurp(path("y.png")));
    // Two files, one scene: the second turned to the first's up axis (docs: README "Use").
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const Result two =
        run("render " + blend + " " + path("tri.obj").string() + " --size 64x48 -o " + path("two.png").string());
    EXPECT_EQ(two.code, 0) << two.err;
}

}  // namespace
}  // namespace primshade

namespace primshade {
namespace {

using namespace clitest;

// SPEC §6 and §3 in `shade` end to end: a style with depth and facing curves, a keyed ramp
// and an anchored light, rendered with --gbuffer-out and shaded from that file, gives the
// same bytes (the file carries the depth range and the matrices); what `shade` cannot
// evaluate is one clear line.
TEST_F(Cli, DynamicStyleRoundTripsThroughTheGBuffer) {
    write("dyn.json", R"({"primshade_style": 1, "base": "#202040", "layers": [
      {"light": {"direction": [0.3, 0.6, 0.7], "anchor": {"point": [0.1, 0.4, 0.2], "normal": [0.2, 1, 0.3], "tangent": [1, 0, 0]}},
       "specularity": 0.4, "anisotropy": 0.3,
       "cutoff": {"driver": "facing", "keys": [[0, 30], [1, 100]], "interpolation": "smooth"},
       "opacity": {"driver": "depth", "keys": [[0, 1], [1, 0.3]]},
       "ramp": {"driver": "depth", "keys": [[0, {"stops": [{"pos": 0, "color": "#ffcc88"}]}],
                                             [1, {"stops": [{"pos": 0, "color": "#4466ff"}]}]]}}]})");
    const std::string g = path("g.exr").string(), style = " -s " + path("dyn.json").string();
    ASSERT_EQ(
        run("render --size 160x96 -q --shading cpu" + style + " -o " + path("r.pfm").string() + " --gbuffer-out " + g)
            .code,
        0);
    const Result s = run("shade " + g + " -q" + style + " -o " + path("s.pfm").string());
    ASSERT_EQ(s.code, 0) << s.err;
    // The file's matrices and depth range are M44f and V2f: equal up to float rounding.
    const image::ImageF r = image::readPfm(path("r.pfm")), sh = image::readPfm(path("s.pfm"));
    ASSERT_EQ(r.data.size(), sh.data.size());
    float worst = 0;
    for (std::size_t i = 0; i < r.data.size(); ++i) {
        worst = std::max(worst, std::abs(r.data[i] - sh.data[i]));
    }
    EXPECT_LE(worst, 1e-5f);

    // The same anchor without its normal: shade takes the G-buffer pixel at the point, which
    // must be on the visible surface; a point in empty space is an error.
    write("nonormal.json", R"({"primshade_style": 1, "layers": [
      {"light": {"direction": [0, 0, 1], "anchor": {"point": [50, 50, 50]}}, "specularity": 0.5}]})");
    const Result far = run("shade " + g + " -q -s " + path("nonormal.json").string() + " -o " + path("f.png").string());
    EXPECT_EQ(far.code, 1);
    EXPECT_NE(far.err.find("layers[0].light.anchor: no surface at the point"), std::string::npos) << far.err;
    EXPECT_FALSE(fs::exists(path("f.png")));
}

}  // namespace
}  // namespace primshade
