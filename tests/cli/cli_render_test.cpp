// `primshade render` as a user runs it (headless GL: label "render").
#include <gtest/gtest.h>

#include <cmath>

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
         {"render --camera 1,2" + out, "render --camera 0,95,auto" + out, "render --samples 3" + out,
          "render --size 100000x2" + out, "render --shading vulkan" + out, "render --fov 30 --ortho" + out,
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
