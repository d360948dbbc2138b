// importMesh: real files of every accepted format from Debian's assimp-testmodels, the
// package's invalid files, header checks and bad content written by the tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "primshade/core/error.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "test_util.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::at;
using test::dot3;
using test::len3;

const fs::path kModels = PRIMSHADE_ASSIMP_MODELS;

// assimp-testmodels is a test dependency (scripts/install-deps.sh): a missing file fails
// the test with the install command rather than skipping it silently.
::testing::AssertionResult testModelInstalled(const fs::path& path) {
    if (fs::exists(path)) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << path << " is missing: install the test models with "
                                         << "`apt-get install assimp-testmodels` (or scripts/install-deps.sh)";
}

// Expects importMesh to throw Error with one line naming the file and containing `fragment`.
std::string expectImportError(const fs::path& file, const std::string& fragment = "") {
    try {
        geometry::importMesh(file);
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        if (!fragment.empty()) {
            EXPECT_NE(what.find(fragment), std::string::npos) << what;
        }
        return what;
    }
    ADD_FAILURE() << "no Error for " << file;
    return {};
}

void expectPrepared(const geometry::Mesh& m) {
    ASSERT_GT(m.triangleCount(), 0u);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    ASSERT_EQ(m.curvature.size(), m.vertexCount());
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        ASSERT_NEAR(len3(at(m.normals, i)), 1.0, 1e-4) << i;
        ASSERT_NEAR(len3(at(m.tangents, i)), 1.0, 1e-4) << i;
        ASSERT_NEAR(dot3(at(m.normals, i), at(m.tangents, i)), 0.0, 1e-4) << i;
        ASSERT_TRUE(std::isfinite(m.curvature[i])) << i;
    }
}

struct Sample {
    const char* file;
    std::size_t minTriangles;
};

class RealFiles : public ::testing::TestWithParam<Sample> {};

TEST_P(RealFiles, LoadPrepared) {
    const fs::path file = kModels / GetParam().file;
    ASSERT_TRUE(testModelInstalled(file));
    const geometry::Mesh m = geometry::importMesh(file);
    expectPrepared(m);
    EXPECT_GE(m.triangleCount(), GetParam().minTriangles);
    std::printf("[   info   ] %s: %zu vertices, %zu triangles, uvs %s\n", GetParam().file, m.vertexCount(),
                m.triangleCount(), m.uvs.empty() ? "no" : "yes");
}

INSTANTIATE_TEST_SUITE_P(EachFormat, RealFiles,
                         ::testing::Values(Sample{"OBJ/spider.obj", 1000}, Sample{"OBJ/box.obj", 12},
                                           Sample{"PLY/Wuson.ply", 1000}, Sample{"PLY/cube_binary.ply", 12},
                                           Sample{"STL/Spider_binary.stl", 1000}, Sample{"STL/Spider_ascii.stl", 1000},
                                           Sample{"OFF/Wuson.off", 1000}, Sample{"OFF/Cube.off", 12},
                                           Sample{"glTF2/BoxTextured-glTF/BoxTextured.gltf", 12},
                                           Sample{"glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", 12},
                                           Sample{"FBX/spider.fbx", 1000}, Sample{"FBX/box.fbx", 12},
                                           Sample{"Collada/duck.dae", 1000}, Sample{"3DS/fels.3ds", 100},
                                           Sample{"BLEND/Suzanne_248.blend", 500}, Sample{"BLEND/box.blend", 12}),
                         [](const ::testing::TestParamInfo<Sample>& param) {
                             std::string name = param.param.file;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c)))
                                     c = '_';
                             return name;
                         });

TEST(Import, EveryInvalidTestModelIsACleanError) {
    const fs::path dir = kModels / "invalid";
    ASSERT_TRUE(testModelInstalled(dir));
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_regular_file() && entry.path().filename() != "readme.txt")
            files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    ASSERT_GE(files.size(), 10u);
    for (const fs::path& file : files) {
        SCOPED_TRACE(file.string());
        if (file.filename() == "malformed2.obj") {
            // References a material that does not exist; the geometry is fine (one empty face).
            const geometry::Mesh m = geometry::importMesh(file);
            expectPrepared(m);
            continue;
        }
        const std::string what = expectImportError(file);
        std::printf("[   info   ] %s\n", what.c_str());
    }
}

TEST(Import, OutOfMemoryOffIsRejectedFromItsHeader) {
    const fs::path file = kModels / "invalid" / "OutOfMemory.off";
    ASSERT_TRUE(testModelInstalled(file));
    expectImportError(file, "353535235358 vertices");
}

TEST(Import, UnknownExtensionListsTheAcceptedOnes) {
    test::TempDir dir;
    const std::string what = expectImportError(dir.write("model.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                                               "unsupported mesh format \".xyz\"");
    for (const std::string& ext : geometry::supportedMeshExtensions())
        EXPECT_NE(what.find(ext), std::string::npos) << ext;
    expectImportError(dir.write("noext", "v 0 0 0\n"), "(no extension)");
    // A valid OFF body under an accepted but wrong extension goes to that format's loader
    // only (no content sniffing): the OBJ loader finds no faces in it.
    expectImportError(dir.write("really_off.obj", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    // Upper-case extensions are accepted.
    const geometry::Mesh m = geometry::importMesh(dir.write("TRI.OFF", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(m.triangleCount(), 1u);
}

TEST(Import, MissingAndEmptyFiles) {
    test::TempDir dir;
    expectImportError(dir.path() / "absent.obj", "no such file");
    expectImportError(dir.write("empty.ply", ""), "file is empty");
}

// Found by fuzz_mesh: a binary PLY whose loader output has a face without indices made
// Debian's Assimp abort in its triangulation; faces are now checked first.
TEST(Import, MalformedPlyFaceIsACleanError) {
    expectImportError(fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/meshes/malformed_face.ply", "has no vertices");
}

// Found by fuzz_mesh: a binary PLY with control bytes in its header made Debian's Assimp
// crash in its PLY parser; such headers are refused before Assimp reads them.
TEST(Import, MalformedPlyHeaderIsACleanError) {
    expectImportError(fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/meshes/malformed_header.ply", "is malformed");
}

TEST(Import, OffHeaderClaimingTooManyFaces) {
    test::TempDir dir;
    std::string body = "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    body.resize(50, '\n');
    const fs::path file = dir.write("huge.off", body);
    ASSERT_EQ(fs::file_size(file), 50u);
    expectImportError(file, "1000000000000 faces");
    // Within the limits but not within the file: 10^6 faces need at least 2 MB.
    expectImportError(dir.write("short.off", "OFF\n3 1000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "but the file holds");
}

std::string binaryPlyTriangle(std::uint64_t declaredVertices) {
    std::string s = "ply\nformat binary_little_endian 1.0\ncomment written by primshade tests\nelement vertex " +
                    std::to_string(declaredVertices) +
                    "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n";
    const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    s.append(reinterpret_cast<const char*>(v), sizeof v);
    s.push_back(3);
    const std::int32_t f[3] = {0, 1, 2};
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    return s;
}

TEST(Import, PlyHeaderChecks) {
    test::TempDir dir;
    // The honest file loads.
    const geometry::Mesh m = geometry::importMesh(dir.write("tri.ply", binaryPlyTriangle(3)));
    EXPECT_EQ(m.triangleCount(), 1u);
    // 10^6 vertices of 12 bytes cannot fit in ~200 bytes.
    expectImportError(dir.write("binary.ply", binaryPlyTriangle(1000000)), "1000000 elements \"vertex\"");
    // Over the vertex limit.
    expectImportError(dir.write("limit.ply", binaryPlyTriangle(std::uint64_t{1} << 40)), "more than the limit");
    // ASCII: at least 2 bytes per property.
    expectImportError(dir.write("ascii.ply",
                                "ply\nformat ascii 1.0\nelement vertex 100\nproperty float x\n"
                                "property float y\nproperty float z\nelement face 1\n"
                                "property list uchar int vertex_indices\nend_header\n0 0 0\n"),
                      "elements \"vertex\"");
    expectImportError(dir.write("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n"), "end_header");
    expectImportError(dir.write("notply.ply", "solid x\n"), "not a PLY file");
}

TEST(Import, TruncatedRealPlyIsRejectedFromItsHeader) {
    // assimp-testmodels' pond.0.ply declares 70051 vertices of 31 bytes (2,171,581 bytes)
    // but holds 2,171,512 after its header.
    const fs::path file = kModels / "PLY" / "pond.0.ply";
    ASSERT_TRUE(testModelInstalled(file));
    expectImportError(file, "70051 elements \"vertex\" (31 bytes or more each)");
}

TEST(Import, BinaryStlHeaderCheck) {
    test::TempDir dir;
    std::string s(84, '\0');
    const std::uint32_t count = 1000000;
    std::memcpy(&s[80], &count, 4);
    expectImportError(dir.write("short.stl", s), "1000000 triangles");
}

TEST(Import, NanPositionIsRejected) {
    test::TempDir dir;
    const std::string what = expectImportError(dir.write("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n"));
    EXPECT_NE(what.find("non-finite"), std::string::npos) << what;
    expectImportError(dir.write("inf.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 inf 0\n3 0 1 2\n"), "non-finite");
}

TEST(Import, OutOfRangeIndexIsRejected) {
    test::TempDir dir;
    expectImportError(dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"));
    // Assimp's OFF loader does not reject an out-of-range index: it clamps it to the last
    // vertex (and only logs an error). The result is still a valid mesh.
    const geometry::Mesh m =
        geometry::importMesh(dir.write("range.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 7\n"));
    ASSERT_EQ(m.triangleCount(), 1u);
    EXPECT_NO_THROW(geometry::validateMesh(m, "range.off"));
}

TEST(Import, NoTrianglesIsAnError) {
    test::TempDir dir;
    expectImportError(dir.write("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\nl 1 2\n"));
}

TEST(Import, HardEdgesFromObjNormalsAreKept) {
    // A cube with one normal per face (vn) keeps its face normals: 24 vertices.
    std::string obj =
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
        "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
        "f 1//1 4//1 3//1 2//1\nf 5//2 6//2 7//2 8//2\nf 1//3 2//3 6//3 5//3\n"
        "f 4//4 8//4 7//4 3//4\nf 1//5 5//5 8//5 4//5\nf 2//6 3//6 7//6 6//6\n";
    test::TempDir dir;
    const geometry::Mesh m = geometry::importMesh(dir.write("cube.obj", obj));
    EXPECT_EQ(m.triangleCount(), 12u);
    EXPECT_EQ(m.vertexCount(), 24u);
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const auto p0 = at(m.positions, m.indices[3 * t]), p1 = at(m.positions, m.indices[3 * t + 1]),
                   p2 = at(m.positions, m.indices[3 * t + 2]);
        const auto fn = test::unit3(test::cross3(test::sub3(p1, p0), test::sub3(p2, p0)));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(dot3(at(m.normals, m.indices[3 * t + k]), fn), 1.0, 1e-6);
    }
}

std::string stlFacet(test::V a, test::V b, test::V c) {
    auto v = [](test::V p) {
        return "vertex " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    };
    return "facet normal 0 0 0\nouter loop\n" + v(a) + v(b) + v(c) + "endloop\nendfacet\n";
}

TEST(Import, StlIsWeldedAndKeepsCreases) {
    test::TempDir dir;
    // Icosahedron: 20 facets meeting at 41.8° (< 60°): one smooth vertex per corner.
    const double g = (1 + std::sqrt(5.0)) / 2;
    const std::vector<test::V> v = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
    const int f[20][3] = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    std::string ico = "solid ico\n";
    for (const auto& t : f)
        ico += stlFacet(v[t[0]], v[t[1]], v[t[2]]);
    ico += "endsolid ico\n";
    const geometry::Mesh m = geometry::importMesh(dir.write("ico.stl", ico));
    EXPECT_EQ(m.triangleCount(), 20u);
    EXPECT_EQ(m.vertexCount(), 12u);
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        EXPECT_NEAR(dot3(at(m.normals, i), test::unit3(at(m.positions, i))), 1.0, 1e-5);
    for (float k : m.curvature)
        EXPECT_GT(k, 0.0f);
    // A real binary STL: corners shared (far fewer vertices than 3 per triangle).
    const fs::path spider = kModels / "STL" / "Spider_binary.stl";
    if (fs::exists(spider)) {
        const geometry::Mesh s = geometry::importMesh(spider);
        EXPECT_LT(s.vertexCount(), 2 * s.triangleCount());
    }
}

// Minimal base64 for the glTF data URI.
std::string base64(const std::string& in) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
        std::uint32_t n = static_cast<std::uint8_t>(in[i]) << 16;
        if (i + 1 < in.size())
            n |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(in[i + 1])) << 8;
        if (i + 2 < in.size())
            n |= static_cast<std::uint8_t>(in[i + 2]);
        out += t[(n >> 18) & 63];
        out += t[(n >> 12) & 63];
        out += i + 1 < in.size() ? t[(n >> 6) & 63] : '=';
        out += i + 2 < in.size() ? t[n & 63] : '=';
    }
    return out;
}

TEST(Import, NodeTransformsAreAppliedAndMirroringKeepsFrontFaces) {
    // One triangle (z = 0, counter-clockwise seen from +z), instanced by two nodes: one
    // translated by (10, 0, 0) and scaled 2, one mirrored in x (scale -1, 1, 1).
    std::string bin;
    const float pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    bin.append(reinterpret_cast<const char*>(pos), sizeof pos);
    const std::uint16_t idx[4] = {0, 1, 2, 0};
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
"nodes":[{"mesh":0,"translation":[10,0,0],"scale":[2,2,2]},{"mesh":0,"scale":[-1,1,1]}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
"accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
"buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,)" +
                             base64(bin) + R"("}]})";
    test::TempDir dir;
    const geometry::Mesh m = geometry::importMesh(dir.write("two.gltf", gltf));
    ASSERT_EQ(m.triangleCount(), 2u);
    float maxX = -1e9f, minX = 1e9f;
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        maxX = std::max(maxX, m.positions[3 * i]);
        minX = std::min(minX, m.positions[3 * i]);
    }
    EXPECT_FLOAT_EQ(maxX, 12.0f);
    EXPECT_FLOAT_EQ(minX, -1.0f);
    for (std::size_t t = 0; t < 2; ++t) {
        const auto p0 = at(m.positions, m.indices[3 * t]), p1 = at(m.positions, m.indices[3 * t + 1]),
                   p2 = at(m.positions, m.indices[3 * t + 2]);
        const auto fn = test::cross3(test::sub3(p1, p0), test::sub3(p2, p0));
        EXPECT_GT(fn[2], 0.0) << "triangle " << t << " faces +z";
        EXPECT_GT(at(m.normals, m.indices[3 * t])[2], 0.99);
    }
}

// Issue 9, "Geometry as users bring it".

// Every normal of a mesh is one of the six axis directions.
bool axisAlignedNormals(const geometry::Mesh& m) {
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        const auto n = at(m.normals, i);
        const double big = std::max({std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
        if (std::abs(big - 1.0) > 1e-5)
            return false;
    }
    return true;
}

TEST(Import, MeshesWithoutNormalsKeepTheirCreases) {
    for (const char* file : {"OBJ/box.obj", "PLY/cube.ply", "OFF/Cube.off"}) {
        const fs::path path = kModels / file;
        if (!fs::exists(path))
            GTEST_SKIP() << path << " is not installed (package assimp-testmodels)";
        const geometry::Mesh m = geometry::importMesh(path);
        expectPrepared(m);
        EXPECT_TRUE(axisAlignedNormals(m)) << file << ": a cube's faces are flat";
        for (std::size_t i = 0; i < m.vertexCount(); ++i) {
            // κ and the tangents respect the creases: flat faces, κ = 0, tangents in the face.
            EXPECT_NEAR(m.curvature[i], 0.0f, 1e-5) << file << " vertex " << i;
        }
        // Smooth everywhere on request: the pillow (no normal is axis-aligned).
        geometry::ImportOptions smooth;
        smooth.creaseAngleDeg = 180;
        const geometry::Mesh p = geometry::importMesh(path, smooth);
        EXPECT_EQ(p.vertexCount(), 8u) << file;
        EXPECT_FALSE(axisAlignedNormals(p)) << file;
        EXPECT_GT(p.curvature[0], 0.1f) << file;
    }
}

// A sphere written without normals comes back smooth by default and faceted with --flat
// (crease angle 0); normals in the file are kept as they are.
TEST(Import, CreaseAngleKeepsASphereSmoothAndFlatFacetsIt) {
    const geometry::Mesh sphere = geometry::makeSphere(1.0, 24, 12);
    std::string obj, objWithNormals;
    for (std::size_t i = 0; i < sphere.vertexCount(); ++i) {
        const auto p = at(sphere.positions, i);
        obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
    objWithNormals = obj + "vn 0 0 1\n";
    for (std::size_t t = 0; t < sphere.triangleCount(); ++t) {
        std::string f = "f", fn = "f";
        for (int k = 0; k < 3; ++k) {
            const std::string idx = std::to_string(sphere.indices[3 * t + static_cast<std::size_t>(k)] + 1);
            f += " " + idx;
            fn += " " + idx + "//1";
        }
        obj += f + "\n";
        objWithNormals += fn + "\n";
    }
    test::TempDir dir;
    const fs::path file = dir.write("sphere.obj", obj);
    const geometry::Mesh m = geometry::importMesh(file);
    expectPrepared(m);
    double worst = 1;
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        worst = std::min(worst, dot3(test::unit3(at(m.positions, i)), at(m.normals, i)));
    EXPECT_GT(worst, 0.99) << "smooth: vertex normals follow the sphere";
    EXPECT_EQ(m.vertexCount(), test::distinctPositions(m)) << "no crease split on a sphere";

    geometry::ImportOptions flat;
    flat.creaseAngleDeg = 0;
    const geometry::Mesh f = geometry::importMesh(file, flat);
    expectPrepared(f);
    EXPECT_GT(f.vertexCount(), 2 * test::distinctPositions(f)) << "flat: split per face";
    for (std::size_t t = 0; t < f.triangleCount(); ++t) {
        const auto a = at(f.positions, f.indices[3 * t]), b = at(f.positions, f.indices[3 * t + 1]),
                   c = at(f.positions, f.indices[3 * t + 2]);
        const auto fn = test::unit3(test::cross3(test::sub3(b, a), test::sub3(c, a)));
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(dot3(fn, at(f.normals, f.indices[3 * t + static_cast<std::size_t>(k)])), 1.0, 1e-5);
    }

    const geometry::Mesh kept = geometry::importMesh(dir.write("sphere_n.obj", objWithNormals));
    for (std::size_t i = 0; i < kept.vertexCount(); ++i)
        EXPECT_NEAR(at(kept.normals, i)[2], 1.0, 1e-6) << "the file's normal (0, 0, 1) is kept";
}

TEST(Import, NothingToRenderHasOnePrimshadeMessage) {
    test::TempDir dir;
    const std::string expected = "no triangles to render (the file has no faces, or only points and lines)";
    for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
             {"vertices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
             {"lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n"},
             {"nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"},
             {"nofaces.ply",
              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
              "0 0 0\n1 0 0\n0 1 0\n"},
             {"empty.stl", "solid x\nendsolid x\n"},
             {"empty.gltf", R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[]}],"scene":0})"}}) {
        const fs::path file = dir.write(name, text);
        EXPECT_EQ(expectImportError(file), file.string() + ": " + expected) << name;
    }
    const fs::path degenerate = dir.write("line.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n");
    EXPECT_EQ(expectImportError(degenerate),
              degenerate.string() + ": no renderable triangles (all its 2 triangles have no area)");
    fs::create_directories(dir.path() / "model.obj");
    EXPECT_EQ(expectImportError(dir.path() / "model.obj"),
              (dir.path() / "model.obj").string() + ": is a folder, expected a mesh file");
    expectImportError(dir.path(), "is a folder");
}

TEST(Import, AFaceWithAVertexOutOfRangeIsAWarning) {
    test::TempDir dir;
    geometry::ImportReport report;
    const fs::path file = dir.write("drop.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n3 0 1 2\n3 1 3 9\n");
    const geometry::Mesh m = geometry::importMesh(file, {}, &report);
    EXPECT_GE(m.triangleCount(), 1u);
    ASSERT_EQ(report.warnings.size(), 1u);
    EXPECT_EQ(report.warnings[0].rfind(file.string() + ": faces with a vertex index out of range", 0), 0u)
        << report.warnings[0];
    geometry::ImportReport clean;
    geometry::importMesh(dir.write("fine.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), {}, &clean);
    EXPECT_TRUE(clean.warnings.empty());
}

TEST(Import, TheFilesOwnUpAxis) {
    geometry::ImportReport obj, blend, fbx, fbxZ;
    test::TempDir dir;
    geometry::importMesh(dir.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), {}, &obj);
    EXPECT_EQ(obj.up, geometry::FileUpAxis::Unknown);
    const fs::path blendFile = kModels / "BLEND/box.blend", fbxFile = kModels / "FBX/cubes_with_names.fbx";
    if (!fs::exists(blendFile) || !fs::exists(fbxFile))
        GTEST_SKIP() << "assimp-testmodels is not installed";
    geometry::importMesh(blendFile, {}, &blend);
    EXPECT_EQ(blend.up, geometry::FileUpAxis::Z);
    geometry::importMesh(fbxFile, {}, &fbx);
    EXPECT_EQ(fbx.up, geometry::FileUpAxis::Y);
    // The same ASCII FBX saying Z up.
    std::ifstream in(fbxFile, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "\"UpAxis\", \"int\", \"Integer\", \"\",1";
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos);
    text.replace(pos, from.size(), "\"UpAxis\", \"int\", \"Integer\", \"\",2");
    geometry::importMesh(dir.write("z.fbx", text), {}, &fbxZ);
    EXPECT_EQ(fbxZ.up, geometry::FileUpAxis::Z);
}

}  // namespace
}  // namespace primshade
