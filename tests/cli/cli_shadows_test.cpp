// SPEC §3b through the CLI: render --gbuffer-out writes the shadow channels S<i> of the
// casting layers, shade reproduces the render from them byte for byte (C++ engine), and
// shade of a G-buffer without them warns once and shades those layers fully lit.
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

TEST_F(Cli, ShadowRoundTripReproducesTheRender) {
    const std::string g = path("g.exr").string(), style = " -s builtin:comic-shadows";
    const Result r =
        run("render --size 160x96 -q --shading cpu" + style + " -o " + path("r.png").string() + " --gbuffer-out " + g);
    ASSERT_EQ(r.code, 0) << r.err;
    const image::GBuffer gb = image::readGBuffer(g);
    // comic-shadows: every layer casts (fill, key, highlight).
    ASSERT_EQ(gb.shadows.size(), 3u);
    double shadowed = 0;
    std::size_t covered = 0;
    for (std::size_t i = 0; i < gb.pixelCount(); ++i) {
        if (image::isCovered(gb, i)) {
            ++covered;
            shadowed += (*gb.shadow(1))[i];
        }
    }
    // The built-in scene shadows itself (the knot on the sphere, the torus on the knot).
    EXPECT_GT(shadowed / static_cast<double>(covered), 0.05);
    const Result s = run("shade " + g + " -q" + style + " -o " + path("s.png").string());
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_EQ(s.err, "");
    EXPECT_EQ(slurp(path("r.png")), slurp(path("s.png")));
}

TEST_F(Cli, ShadeWarnsOfMissingShadowChannels) {
    const std::string g = path("g.exr").string();
    ASSERT_EQ(run("render --size 64x40 -q --shading cpu -s builtin:comic --gbuffer-out " + g + " -o " +
                  path("r.png").string())
                  .code,
              0);
    EXPECT_TRUE(image::readGBuffer(g).shadows.empty());  // no layer of comic casts
    const Result s = run("shade " + g + " -s builtin:comic-shadows -o " + path("s.png").string());
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_EQ(lineCount(s.err), 1) << s.err;
    EXPECT_NE(s.err.find("no shadow channel S0, S1, S2"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace primshade::clitest
