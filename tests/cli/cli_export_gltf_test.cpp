// `primshade export gltf`: the prepared scene as GLB (geometry/gltf.hpp), its messages and
// its bad input (a wrong extension is misuse, a missing mesh an error; neither leaves a file).
#include <string>

#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

// A unit cube as OBJ: 8 positions, 12 triangles (the importer splits its hard edges).
const char* kCube =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 4 7 3\nf 4 8 7\nf 1 5 8\nf 1 8 4\n"
    "f 2 3 7\nf 2 7 6\n";

using ExportGltf = Cli;

TEST_F(ExportGltf, WritesAGlbWithCurvatureAndFraming) {
    write("cube.obj", kCube);
    const Result r = run("export gltf " + path("cube.obj").string() + " -o " + path("cube.glb").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + path("cube.glb").string() + " ("), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("12 triangles"), std::string::npos) << r.out;
    const std::string glb = slurp(path("cube.glb"));
    ASSERT_GT(glb.size(), 20u);
    EXPECT_EQ(glb.substr(0, 4), "glTF");
    EXPECT_NE(glb.find("\"_CURVATURE\""), std::string::npos);
    EXPECT_NE(glb.find("\"TANGENT\""), std::string::npos);
    // render's framing of the cube: centre 0, radius sqrt(3).
    EXPECT_NE(glb.find("\"framing\":{\"center\":[0,0,0],\"radius\":1.7320508"), std::string::npos);
    EXPECT_NE(glb.find("\"up\":\"y\""), std::string::npos);
    EXPECT_EQ(listing(), (std::vector<std::string>{"cube.glb", "cube.obj"}));
}

TEST_F(ExportGltf, UpZIsTheNodeMatrix) {
    write("cube.obj", kCube);
    const Result r = run("export gltf " + path("cube.obj").string() + " --up z -q -o " + path("cube.glb").string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    const std::string glb = slurp(path("cube.glb"));
    EXPECT_NE(glb.find("\"up\":\"z\""), std::string::npos);
    EXPECT_NE(glb.find("\"matrix\":[1,0,0,0,0,0,-1,0,0,1,0,0,0,0,0,1]"), std::string::npos);
}

TEST_F(ExportGltf, WrongExtensionIsMisuse) {
    write("cube.obj", kCube);
    const Result r = run("export gltf " + path("cube.obj").string() + " -o " + path("cube.gltf").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("give a .glb name"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1);
    EXPECT_EQ(listing(), (std::vector<std::string>{"cube.obj"}));
}

TEST_F(ExportGltf, MissingMeshIsAnErrorAndWritesNothing) {
    const Result r = run("export gltf " + path("none.obj").string() + " -o " + path("out.glb").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("none.obj"), std::string::npos) << r.err;
    EXPECT_EQ(lineCount(r.err), 1);
    EXPECT_TRUE(listing().empty());
}

TEST_F(ExportGltf, NeedsAMesh) {
    const Result r = run("export gltf -o " + path("out.glb").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(listing().empty());
}

}  // namespace
}  // namespace primshade::clitest
