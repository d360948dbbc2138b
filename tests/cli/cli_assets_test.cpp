// `primshade render` of assets (SPEC §4c): a missing texture is one warning naming the file
// and the render goes on (exit 0, the picture written); --no-normal-maps changes a
// normal-mapped model's picture and nothing else's; --gbuffer-out carries the albedo and
// material channels of a textured model and none of an untextured one.
#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include "tests/cli/cli_harness.hpp"
#include "tests/support/test_assets.hpp"

namespace primshade::clitest {
namespace {

std::vector<std::string> exrChannels(const fs::path& p) {
    Imf::InputFile file(p.string().c_str());
    std::vector<std::string> names;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
        names.emplace_back(it.name());
    }
    return names;
}

bool has(const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
}

TEST_F(Cli, RenderMissingTextureIsOneWarningAndGoesOn) {
    test::GltfQuad q;
    q.baseColorImage = "gone.png";
    test::writeGltfQuad(path("quad.gltf"), q);
    const Result r = run("render " + path("quad.gltf").string() + " --size 64x48 -o " + path("out.png").string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("gone.png"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(path("out.png")));
}

TEST_F(Cli, RenderNoNormalMapsAndGBufferChannels) {
    test::writePng(path("normal.png"), test::halfTiltedNormalMap(32, 40));
    test::writePng(path("checker.png"), test::asymmetricChecker(32));
    test::GltfQuad q;
    q.normalImage = "normal.png";
    q.baseColorImage = "checker.png";
    test::writeGltfQuad(path("quad.gltf"), q);
    const std::string common = "render " + path("quad.gltf").string() + " --size 64x48 --camera 0,0 -q ";
    ASSERT_EQ(run(common + "-o " + path("mapped.png").string() + " --gbuffer-out " + path("g.exr").string()).code, 0);
    ASSERT_EQ(run(common + "--no-normal-maps -o " + path("flat.png").string()).code, 0);
    EXPECT_NE(slurp(path("mapped.png")), slurp(path("flat.png")));  // the map moves the bands
    const std::vector<std::string> channels = exrChannels(path("g.exr"));
    for (const char* c : {"C.R", "C.G", "C.B", "M"}) {
        EXPECT_TRUE(has(channels, c)) << c;
    }
    // A mesh without an appearance: the flag changes nothing, and no albedo channels.
    ASSERT_EQ(
        run("render --size 64x48 -q -o " + path("a.png").string() + " --gbuffer-out " + path("plain.exr").string())
            .code,
        0);
    ASSERT_EQ(run("render --size 64x48 -q --no-normal-maps -o " + path("b.png").string()).code, 0);
    EXPECT_EQ(slurp(path("a.png")), slurp(path("b.png")));
    EXPECT_FALSE(has(exrChannels(path("plain.exr")), "C.R"));
}

}  // namespace
}  // namespace primshade::clitest
