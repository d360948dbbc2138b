// G-buffer files with SPEC §4c's albedo (C.R C.G C.B; albedo.pfm) and material index (M;
// material.pfm) and the material names (primshade:materials; materials.json): round trips,
// the checks on their values, and Blender's DiffCol and IndexMA passes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>

#include "image_test_util.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::readBytes;
using test::TempDir;
using test::writeBytes;

// A w x h G-buffer, every pixel covered, with an albedo ramp and materials 0, 1, 2 in
// vertical stripes (values exact in half precision too).
image::GBuffer albedoGBuffer(int w, int h) {
    image::GBuffer g;
    g.allocate(w, h);
    g.px.clear(), g.py.clear(), g.pz.clear();  // orthographic
    const std::size_t n = g.pixelCount();
    g.cr.assign(n, 0.0f), g.cg.assign(n, 0.0f), g.cb.assign(n, 0.0f), g.m.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        const auto x = static_cast<int>(i % static_cast<std::size_t>(w));
        g.nz[i] = 1.0f;
        g.a[i] = 1.0f;
        g.cr[i] = static_cast<float>(x) / 8.0f;
        g.cg[i] = 0.5f;
        g.cb[i] = static_cast<float>(i % 4) * 0.25f;
        g.m[i] = static_cast<float>(x % 3);
    }
    g.materials = {"Skin", "Hair.001", "ü-Cloth \"best\""};
    return g;
}

void expectSameMaterialPlanes(const image::GBuffer& a, const image::GBuffer& b) {
    EXPECT_EQ(a.cr, b.cr);
    EXPECT_EQ(a.cg, b.cg);
    EXPECT_EQ(a.cb, b.cb);
    EXPECT_EQ(a.m, b.m);
    EXPECT_EQ(a.materials, b.materials);
    EXPECT_EQ(a.nz, b.nz);
}

TEST(GBufferAlbedo, AllocateLeavesAlbedoAndMaterialAbsent) {
    image::GBuffer g;
    g.allocate(3, 2);
    EXPECT_EQ(g.nx.size(), 6u);
    EXPECT_FALSE(g.hasAlbedo());
    EXPECT_FALSE(g.hasMaterial());
    EXPECT_EQ(g.planes().size(), 15u);
    EXPECT_EQ(g.planes()[11], &g.cr);
    EXPECT_EQ(g.planes()[14], &g.m);
    EXPECT_EQ(image::materialAt(g, 0), 0);  // absent M: material 0 everywhere
}

TEST(GBufferAlbedo, ExrRoundTrip) {
    TempDir dir;
    const image::GBuffer g = albedoGBuffer(9, 4);
    image::writeGBufferExr(dir / "g.exr", g);
    const image::GBuffer back = image::readGBuffer(dir / "g.exr");
    expectSameMaterialPlanes(back, g);
    EXPECT_EQ(image::materialAt(back, 2), 2);
    EXPECT_EQ(back.materials[1], "Hair.001");

    // Names without an M plane (a one-material mesh) and M without names both stay so.
    image::GBuffer namesOnly = g;
    namesOnly.m.clear();
    image::writeGBufferExr(dir / "names.exr", namesOnly);
    const image::GBuffer namesBack = image::readGBuffer(dir / "names.exr");
    EXPECT_FALSE(namesBack.hasMaterial());
    EXPECT_EQ(namesBack.materials, g.materials);
    image::GBuffer indexOnly = g;
    indexOnly.materials.clear();
    indexOnly.cr.clear(), indexOnly.cg.clear(), indexOnly.cb.clear();
    image::writeGBufferExr(dir / "index.exr", indexOnly);
    const image::GBuffer indexBack = image::readGBuffer(dir / "index.exr");
    EXPECT_TRUE(indexBack.materials.empty());
    EXPECT_FALSE(indexBack.hasAlbedo());
    EXPECT_EQ(indexBack.m, g.m);
}

TEST(GBufferAlbedo, PfmFolderRoundTripAndStaleFiles) {
    TempDir dir;
    const image::GBuffer g = albedoGBuffer(7, 5);
    image::writeGBufferPfm(dir / "gb", g);
    EXPECT_EQ(readBytes(dir / "gb" / "albedo.pfm").substr(0, 2), "PF");
    EXPECT_EQ(readBytes(dir / "gb" / "material.pfm").substr(0, 2), "Pf");
    EXPECT_EQ(readBytes(dir / "gb" / "materials.json"), "[\"Skin\",\"Hair.001\",\"ü-Cloth \\\"best\\\"\"]\n");
    expectSameMaterialPlanes(image::readGBuffer(dir / "gb"), g);

    image::GBuffer plain = g;
    plain.cr.clear(), plain.cg.clear(), plain.cb.clear(), plain.m.clear(), plain.materials.clear();
    image::writeGBufferPfm(dir / "gb", plain);
    for (const char* f : {"albedo.pfm", "material.pfm", "materials.json"}) {
        EXPECT_FALSE(fs::exists(dir / "gb" / f)) << f;
    }
    const image::GBuffer back = image::readGBuffer(dir / "gb");
    EXPECT_FALSE(back.hasAlbedo() || back.hasMaterial() || !back.materials.empty());
}

TEST(GBufferAlbedo, BadValuesInCoveredPixelsAreErrors) {
    TempDir dir;
    image::GBuffer g = albedoGBuffer(6, 3);
    g.m[7] = 1.5f;
    image::writeGBufferPfm(dir / "half", g);
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "half"); }),
              (dir / "half").string() +
                  ": pixel (1, 1): material index M = 1.5 is not an integer (|M| <= 2^24) in a covered pixel");
    g = albedoGBuffer(6, 3);
    g.cg[8] = std::numeric_limits<float>::infinity();
    image::writeGBufferExr(dir / "inf.exr", g);
    EXPECT_EQ(
        errorOf([&] { image::readGBuffer(dir / "inf.exr"); }),
        (dir / "inf.exr").string() + ": pixel (2, 1): albedo C = (0.25, inf, 0) is not finite in a covered pixel");
    // Uncovered pixels may hold anything; materialAt gives -1 for garbage there.
    g = albedoGBuffer(6, 3);
    g.a[8] = 0.0f;
    g.m[8] = std::numeric_limits<float>::quiet_NaN();
    g.cr[8] = std::numeric_limits<float>::quiet_NaN();
    image::writeGBufferExr(dir / "uncovered.exr", g);
    EXPECT_EQ(image::materialAt(image::readGBuffer(dir / "uncovered.exr"), 8), -1);
    // validateGBuffer (Python's arrays) checks the same, and a partial albedo.
    g = albedoGBuffer(6, 3);
    g.cb.clear();
    EXPECT_EQ(errorOf([&] { image::validateGBuffer(g, "arrays"); }),
              "arrays: G-buffer has a partial position, tangent or albedo (all three planes or none)");
}

TEST(GBufferAlbedo, BadFilesAreErrors) {
    TempDir dir;
    const image::GBuffer g = albedoGBuffer(4, 2);
    image::writeGBufferPfm(dir / "gb", g);
    writeBytes(dir / "gb" / "materials.json", "{\"Skin\": 0}");
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "gb"); }),
              (dir / "gb" / "materials.json").string() + ": expected a JSON array of material names (strings)");
    writeBytes(dir / "gb" / "materials.json", "[\"Skin\", 3]");
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "gb"); }),
              (dir / "gb" / "materials.json").string() + ": element 1 is not a string (material names are strings)");
    writeBytes(dir / "gb" / "materials.json", "[\"Skin\",");
    EXPECT_NE(errorOf([&] { image::readGBuffer(dir / "gb"); }).find("materials.json: not JSON: "), std::string::npos);

    // An EXR with only C.R, and one whose primshade:materials is a string.
    Imf::Header header(4, 2);
    std::vector<float> zero(8, 0.0f), one(8, 1.0f);
    Imf::FrameBuffer fb;
    for (const char* c : {"N.X", "N.Y", "N.Z", "C.R"}) {
        header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        std::vector<float>& v = std::string(c) == "N.Z" ? one : zero;
        fb.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), 4 * sizeof(float)));
    }
    {
        Imf::OutputFile out((dir / "partial.exr").c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(2);
    }
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "partial.exr"); }),
              (dir / "partial.exr").string() + ": partial albedo: has C.R, needs C.R C.G C.B or none");
    header.channels() = Imf::ChannelList();
    header.insert("primshade:materials", Imf::StringAttribute("Skin"));
    Imf::FrameBuffer fb2;
    for (const char* c : {"N.X", "N.Y", "N.Z"}) {
        header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        std::vector<float>& v = std::string(c) == "N.Z" ? one : zero;
        fb2.insert(c, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(v.data()), sizeof(float), 4 * sizeof(float)));
    }
    {
        Imf::OutputFile out((dir / "string.exr").c_str(), header);
        out.setFrameBuffer(fb2);
        out.writePixels(2);
    }
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "string.exr"); }),
              (dir / "string.exr").string() + ": attribute primshade:materials has type string, expected stringvector");
}

// Blender's Diffuse Color (filtered: divided by coverage) and Material Index (rounded) passes.
TEST(GBufferAlbedo, BlenderDiffColAndIndexMA) {
    TempDir dir;
    constexpr int W = 2, H = 1;
    std::vector<std::pair<std::string, std::vector<float>>> planes{
        {"ViewLayer.Normal.X", {0, 0}},         {"ViewLayer.Normal.Y", {-1, -0.5f}},
        {"ViewLayer.Normal.Z", {0, 0}},         {"ViewLayer.Combined.A", {1, 0.5f}},
        {"ViewLayer.DiffCol.R", {0.5f, 0.25f}}, {"ViewLayer.DiffCol.G", {0.25f, 0.125f}},
        {"ViewLayer.DiffCol.B", {1, 0.5f}},     {"ViewLayer.IndexMA.X", {2.0f, 0.9999f}},
        {"ViewLayer.Base.R", {0.5f, 0.5f}},     {"ViewLayer.Base.G", {0.75f, 0.375f}},
        {"ViewLayer.Base.B", {0, 0}},           {"ViewLayer.Slot", {3.2f, -1.4f}}};
    Imf::Header header(W, H);
    Imf::FrameBuffer fb;
    for (auto& [name, values] : planes) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        fb.insert(name,
                  Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.data()), sizeof(float), W * sizeof(float)));
    }
    Imath::M44f camera;  // Blender's front view: camera at (0, -5, 0) looking toward +Y, +Z up
    camera = Imath::M44f(1, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 5, 1);
    Imf::addWorldToCamera(header, camera);
    header.insert("primshade:materials", Imf::StringVectorAttribute({"Body", "Eyes", "Teeth"}));
    {
        Imf::OutputFile out((dir / "blender.exr").c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(H);
    }
    const image::GBuffer g = image::readGBuffer(dir / "blender.exr");
    ASSERT_TRUE(g.hasAlbedo());
    EXPECT_EQ(g.cr, (std::vector<float>{0.5f, 0.5f}));
    EXPECT_EQ(g.cg, (std::vector<float>{0.25f, 0.25f}));
    EXPECT_EQ(g.cb, (std::vector<float>{1.0f, 1.0f}));
    EXPECT_EQ(g.m, (std::vector<float>{2.0f, 1.0f}));
    EXPECT_EQ(g.materials, (std::vector<std::string>{"Body", "Eyes", "Teeth"}));

    // --channel albedo=... material=... name other passes; a missing one is an error.
    image::GBufferReadOptions options;
    options.channels = {{"albedo", "ViewLayer.Base"}, {"material", "ViewLayer.Slot"}};
    const image::GBuffer mapped = image::readGBuffer(dir / "blender.exr", options);
    EXPECT_EQ(mapped.cr, (std::vector<float>{0.5f, 1.0f}));  // divided by A
    EXPECT_EQ(mapped.cg, (std::vector<float>{0.75f, 0.75f}));
    EXPECT_EQ(mapped.m, (std::vector<float>{3.0f, -1.0f}));  // the nearest integers
    options.channels = {{"albedo", "ViewLayer.Albedo"}};
    EXPECT_EQ(errorOf([&] { image::readGBuffer(dir / "blender.exr", options); }),
              (dir / "blender.exr").string() + ": no albedo channels ViewLayer.Albedo.X .Y .Z (or .R .G .B)");
}

}  // namespace
}  // namespace primshade
