// Counts in the CLI's messages are English: "1 triangle", "1 frame", "1 layer" (issue 9).
#include <gtest/gtest.h>

#include <string>

#include "tests/cli/cli_harness.hpp"

namespace primshade {
namespace {

using namespace clitest;

TEST_F(Cli, MessagesSayOneTriangleOneFrameOneLayer) {
    write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    write("one.json",
          R"({"primshade_style": 1, "layers": [{"name": "key", "light": {"direction": [0, 0, 1], "space": "view"}}]})");
    const std::string tri = path("tri.obj").string(), one = path("one.json").string();

    Result r = run("render " + tri + " -s " + one + " --size 32x24 -o " + path("s.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(32x24, 1 triangle, 1 layer, "), std::string::npos) << r.out;

    r = run("render " + tri + " -s " + one + " --size 32x24 --frames 3:3 -o " + path("f_#.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(" (1 frame at 24 fps, 32x24, 1 triangle, "), std::string::npos) << r.out;

    r = run("render " + tri + " --size 32x24 --frames 0:1 -o " + path("g_#.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(" (2 frames at 24 fps, 32x24, 1 triangle, "), std::string::npos) << r.out;

    r = run("shade builtin:shapes --size 32x24 -s " + one + " -o " + path("t.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("(32x24, 1 layer, "), std::string::npos) << r.out;

    r = run("plot " + one + " --layer 2 -o " + path("p.png").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--layer 2 does not exist (the style has 1 layer: 0)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace primshade
