// geometry/gltf.hpp: the GLB of `primshade export gltf`, read back byte by byte (header,
// chunks, accessors, the κ and tangent attributes, the framing extras) and through
// primshade's own importer (Assimp), which must see the same triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "primshade/core/error.hpp"
#include "primshade/geometry/gltf.hpp"
#include "primshade/geometry/import.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"

namespace primshade {
namespace {

std::uint32_t u32(const std::string& s, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, s.data() + at, 4);
    return v;
}

struct Glb {
    nlohmann::json json;
    std::string bin;
};

Glb parse(const std::string& bytes) {
    EXPECT_EQ(u32(bytes, 0), 0x46546C67u);  // "glTF"
    EXPECT_EQ(u32(bytes, 4), 2u);
    EXPECT_EQ(u32(bytes, 8), bytes.size());
    const std::uint32_t jsonLength = u32(bytes, 12);
    EXPECT_EQ(u32(bytes, 16), 0x4E4F534Au);  // "JSON"
    EXPECT_EQ(jsonLength % 4, 0u);
    Glb g;
    g.json = nlohmann::json::parse(bytes.substr(20, jsonLength));
    const std::size_t binAt = 20 + jsonLength;
    const std::uint32_t binLength = u32(bytes, binAt);
    EXPECT_EQ(u32(bytes, binAt + 4), 0x004E4942u);  // "BIN\0"
    EXPECT_EQ(binAt + 8 + binLength, bytes.size());
    g.bin = bytes.substr(binAt + 8, binLength);
    return g;
}

// The floats of accessor `index` (tightly packed, as the writer stores them).
std::vector<float> floats(const Glb& g, int index) {
    const auto& a = g.json["accessors"][index];
    const auto& v = g.json["bufferViews"][a["bufferView"].get<int>()];
    std::vector<float> out(v["byteLength"].get<std::size_t>() / 4);
    std::memcpy(out.data(), g.bin.data() + v["byteOffset"].get<std::size_t>(), out.size() * 4);
    return out;
}

geometry::Mesh sphere() {
    geometry::Mesh m = geometry::makeSphere(2.0, 24, 12);
    geometry::prepareMesh(m);
    return m;
}

TEST(Gltf, AttributesAreTheMeshAsPrepared) {
    const geometry::Mesh m = sphere();
    geometry::GltfSceneInfo info;
    info.framing = geometry::boundingSphere(m);
    const Glb g = parse(geometry::encodeGlb(m, info));
    EXPECT_EQ(g.json["asset"]["version"], "2.0");
    const auto& prim = g.json["meshes"][0]["primitives"][0];
    EXPECT_EQ(prim["mode"], 4);
    const auto& attr = prim["attributes"];
    const std::vector<float> pos = floats(g, attr["POSITION"].get<int>());
    const std::vector<float> nrm = floats(g, attr["NORMAL"].get<int>());
    const std::vector<float> tan = floats(g, attr["TANGENT"].get<int>());
    const std::vector<float> kappa = floats(g, attr["_CURVATURE"].get<int>());
    EXPECT_EQ(pos, m.positions);
    EXPECT_EQ(nrm, m.normals);
    EXPECT_EQ(kappa, m.curvature);
    ASSERT_EQ(tan.size(), 4 * m.vertexCount());
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(tan[4 * i + c], m.tangents[3 * i + c]);
        }
        EXPECT_EQ(tan[4 * i + 3], 1.0f);
    }
    // A sphere of any size has κ = 1 (SPEC §5): what the page's curvature layers see.
    for (const float k : kappa) {
        EXPECT_NEAR(k, 1.0f, 0.05f);
    }
    // Indices: uint32, as the mesh's.
    const auto& ia = g.json["accessors"][prim["indices"].get<int>()];
    EXPECT_EQ(ia["componentType"], 5125);
    EXPECT_EQ(ia["count"].get<std::size_t>(), m.indices.size());
    std::vector<std::uint32_t> idx(m.indices.size());
    std::memcpy(idx.data(), g.bin.data(), idx.size() * 4);
    EXPECT_EQ(idx, m.indices);
    // POSITION's bounds (required by glTF).
    const auto& pa = g.json["accessors"][attr["POSITION"].get<int>()];
    EXPECT_NEAR(pa["max"][1].get<double>(), 2.0, 1e-6);
    EXPECT_NEAR(pa["min"][1].get<double>(), -2.0, 1e-6);
}

TEST(Gltf, FramingAndUpAxisInTheScene) {
    const geometry::Mesh m = sphere();
    geometry::GltfSceneInfo info;
    info.framing.center = {1.5, -2.25, 0.125};
    info.framing.radius = 3.5;
    info.zUp = true;
    info.objectToWorld = identityMatrix();
    info.objectToWorld[1][1] = 0;  // render's upAxisTransform(Z): (x, y, z) -> (x, z, -y)
    info.objectToWorld[1][2] = -1;
    info.objectToWorld[2][1] = 1;
    info.objectToWorld[2][2] = 0;
    info.generator = "primshade \"test\"";
    const Glb g = parse(geometry::encodeGlb(m, info));
    const auto& extras = g.json["scenes"][0]["extras"]["primshade"];
    EXPECT_EQ(extras["format"], 1);
    EXPECT_EQ(extras["up"], "z");
    EXPECT_EQ(extras["framing"]["center"][1].get<double>(), -2.25);
    EXPECT_EQ(extras["framing"]["radius"].get<double>(), 3.5);
    EXPECT_EQ(g.json["asset"]["generator"], "primshade \"test\"");
    // glTF's column-major matrix of the column-vector transform = the row-vector matrix row by row.
    const auto& mat = g.json["nodes"][0]["matrix"];
    ASSERT_EQ(mat.size(), 16u);
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            EXPECT_EQ(mat[4 * r + c].get<double>(), info.objectToWorld[r][c]) << r << "," << c;
        }
    }
}

TEST(Gltf, ImporterReadsTheSameTriangles) {
    const geometry::Mesh m = sphere();
    geometry::GltfSceneInfo info;
    info.framing = geometry::boundingSphere(m);
    const auto dir = std::filesystem::temp_directory_path() / ("primshade_gltf_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto file = dir / "sphere.glb";
    {
        const std::string bytes = geometry::encodeGlb(m, info);
        std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    const geometry::Mesh back = geometry::importMesh(file);
    std::filesystem::remove_all(dir);
    EXPECT_EQ(back.triangleCount(), m.triangleCount());
    const BoundingSphere a = geometry::boundingSphere(m), b = geometry::boundingSphere(back);
    EXPECT_NEAR(a.radius, b.radius, 1e-6);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(a.center[c], b.center[c], 1e-6);
    }
}

TEST(Gltf, EmptyMeshIsAnError) {
    EXPECT_THROW(geometry::encodeGlb(geometry::Mesh{}, geometry::GltfSceneInfo{}), Error);
}

}  // namespace
}  // namespace primshade
