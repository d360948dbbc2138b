// Layered OpenEXR G-buffers (Blender's multilayer EXR, docs/blender.md "Blender's passes"): world-space
// passes brought into view space with OpenEXR's worldToCamera, filtered normals and AOVs at a
// silhouette, positions Blender left empty, view layers and the channel mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMatrixAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStandardAttributes.h>

#include "image_test_util.hpp"
#include "primshade/core/error.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

constexpr int kW = 4;
constexpr int kH = 3;

// Blender's camera at (0, -5, 0) looking toward +Y with +Z up (Blender's front view), as
// OpenEXR's worldToCamera: row vectors, camera axes x = +X, y = +Z, forward (+Z) = +Y.
Mat4d frontCamera() {
    Mat4d m{};
    m[0] = {1, 0, 0, 0};
    m[1] = {0, 0, 1, 0};
    m[2] = {0, 1, 0, 0};
    m[3] = {0, 0, 5, 1};
    return m;
}

using Planes = std::map<std::string, std::vector<float>>;

void writeLayered(const fs::path& p, const Planes& planes, const std::optional<Mat4d>& camera) {
    Imf::Header header(kW, kH);
    Imf::FrameBuffer fb;
    for (const auto& [name, values] : planes) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        fb.insert(name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(values.data())),
                                   sizeof(float), sizeof(float) * kW));
    }
    if (camera) {
        Imath::M44f m;
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) {
                m[r][c] = static_cast<float>((*camera)[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
            }
        }
        Imf::addWorldToCamera(header, m);
    }
    Imf::OutputFile out(p.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(kH);
}

// Pixels (row 0 top): (1,1) interior facing the camera at world (0.5, 0, 1); (2,1) a
// silhouette pixel, half covered, whose first sample missed (no position); (0,0) covered
// by a quarter with no position and no covered neighbour that has one... it has (1,1), so
// (3,0) is the isolated one: covered, no position, neighbours (2,1) missing too and (3,1)
// uncovered; within 2 pixels lies (1,1) though, so it takes (1,1)'s position. The rest is
// background (Blender: N = 0, P = 0, A = 0).
Planes blenderPlanes(const std::string& layer) {
    Planes p;
    for (const char* pass : {"Normal.X", "Normal.Y", "Normal.Z", "Position.X", "Position.Y", "Position.Z", "Combined.A",
                             "Curvature.X", "Tangent.R", "Tangent.G", "Tangent.B", "Tangent.A", "Pointiness.X"}) {
        p[layer + "." + pass].assign(kW * kH, 0.0f);
    }
    const auto set = [&](int x, int y, const char* pass, float v) { p[layer + "." + pass][y * kW + x] = v; };
    // Interior pixel: normal toward the camera (-Y), tilted to +X by a 3-4-5 triangle.
    set(1, 1, "Normal.X", 0.6f);
    set(1, 1, "Normal.Y", -0.8f);
    set(1, 1, "Position.X", 0.5f);
    set(1, 1, "Position.Z", 1.0f);
    set(1, 1, "Combined.A", 1.0f);
    set(1, 1, "Curvature.X", 0.75f);
    set(1, 1, "Tangent.R", 2.0f);  // world +X
    set(1, 1, "Pointiness.X", 0.5f);
    // Silhouette pixel: the filtered normal is premultiplied by A = 0.5, so is the AOV.
    set(2, 1, "Normal.Y", -0.5f);
    set(2, 1, "Combined.A", 0.5f);
    set(2, 1, "Curvature.X", 0.25f);
    set(2, 1, "Pointiness.X", 0.3f);
    // Covered by a tenth, no position: the nearest covered pixel with one within 2 px is (1,1).
    set(3, 0, "Normal.Z", 0.1f);
    set(3, 0, "Combined.A", 0.1f);
    return p;
}

std::size_t at(int x, int y) { return (static_cast<std::size_t>(y) * kW) + static_cast<std::size_t>(x); }

TEST(LayeredGBuffer, BlenderPassesComeIntoViewSpace) {
    TempDir dir;
    const fs::path file = dir / "blender.exr";
    writeLayered(file, blenderPlanes("View Layer.001"), frontCamera());
    const image::GBuffer g = image::readGBuffer(file);
    ASSERT_EQ(g.width, kW);
    ASSERT_EQ(g.height, kH);
    ASSERT_TRUE(g.hasPosition() && g.hasCoverage() && g.hasCurvature() && g.hasTangent());
    // World (0.6, -0.8, 0): camera x = +X, y = +Z, toward the eye = -Y -> view (0.6, 0, 0.8).
    EXPECT_NEAR(g.nx[at(1, 1)], 0.6f, 1e-6f);
    EXPECT_NEAR(g.ny[at(1, 1)], 0.0f, 1e-6f);
    EXPECT_NEAR(g.nz[at(1, 1)], 0.8f, 1e-6f);
    // World (0.5, 0, 1), 5 in front of the camera: view (0.5, 1, -5).
    EXPECT_NEAR(g.px[at(1, 1)], 0.5f, 1e-6f);
    EXPECT_NEAR(g.py[at(1, 1)], 1.0f, 1e-6f);
    EXPECT_NEAR(g.pz[at(1, 1)], -5.0f, 1e-6f);
    EXPECT_NEAR(g.tx[at(1, 1)], 2.0f, 1e-6f);
    EXPECT_NEAR(g.ty[at(1, 1)], 0.0f, 1e-6f);
    EXPECT_NEAR(g.tz[at(1, 1)], 0.0f, 1e-6f);
    EXPECT_FLOAT_EQ(g.k[at(1, 1)], 0.75f);
    // Silhouette: the normal renormalised, the AOV divided by coverage, the position taken
    // from the covered neighbour (1,1).
    EXPECT_FLOAT_EQ(g.a[at(2, 1)], 0.5f);
    EXPECT_NEAR(g.nz[at(2, 1)], 1.0f, 1e-6f);
    EXPECT_FLOAT_EQ(g.k[at(2, 1)], 0.5f);
    EXPECT_FLOAT_EQ(g.pz[at(2, 1)], g.pz[at(1, 1)]);
    EXPECT_FLOAT_EQ(g.px[at(2, 1)], g.px[at(1, 1)]);
    // Two pixels away, still (1,1)'s.
    EXPECT_FLOAT_EQ(g.a[at(3, 0)], 0.1f);
    EXPECT_FLOAT_EQ(g.pz[at(3, 0)], g.pz[at(1, 1)]);
    // World (0, 0, 1) facing +Z is view +Y.
    EXPECT_NEAR(g.ny[at(3, 0)], 1.0f, 1e-6f);
    // Background stays uncovered.
    EXPECT_EQ(g.a[at(0, 2)], 0.0f);
    EXPECT_FALSE(image::isCovered(g, at(0, 2)));
    // Header: primshade's world is +Y up (Blender's +Z up turned as `render --up z`), and
    // object -> world -> view is the camera.
    ASSERT_TRUE(g.worldToCamera && g.objectToWorld);
    const Mat4d objectToView = multiply(*g.objectToWorld, *g.worldToCamera);
    const Vec3d p = transformPoint({0.5, 0, 1}, objectToView);
    EXPECT_NEAR(p[0], 0.5, 1e-9);
    EXPECT_NEAR(p[1], 1.0, 1e-9);
    EXPECT_NEAR(p[2], -5.0, 1e-9);
    const Vec3d up = transformDirection({0, 0, 1}, *g.objectToWorld);  // Blender +Z is world +Y
    EXPECT_NEAR(up[1], 1.0, 1e-12);
}

TEST(LayeredGBuffer, PixelWithoutAnyPositionNearbyIsLeftUncovered) {
    TempDir dir;
    Planes p;
    for (const char* pass :
         {"Normal.X", "Normal.Y", "Normal.Z", "Position.X", "Position.Y", "Position.Z", "Combined.A"}) {
        p[std::string("ViewLayer.") + pass].assign(kW * kH, 0.0f);
    }
    p["ViewLayer.Normal.Y"][at(3, 2)] = -0.2f;
    p["ViewLayer.Combined.A"][at(3, 2)] = 0.2f;
    writeLayered(dir / "b.exr", p, frontCamera());
    const image::GBuffer g = image::readGBuffer(dir / "b.exr");
    EXPECT_EQ(g.a[at(3, 2)], 0.0f);
}

std::string readError(const fs::path& p, const image::GBufferReadOptions& options = {}) {
    try {
        (void)image::readGBuffer(p, options);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}

TEST(LayeredGBuffer, NoCameraSaysHowToGiveOne) {
    TempDir dir;
    const fs::path file = dir / "nocam.exr";
    writeLayered(file, blenderPlanes("ViewLayer"), std::nullopt);
    const std::string e = readError(file);
    EXPECT_NE(e.find("no worldToCamera attribute"), std::string::npos) << e;
    EXPECT_NE(e.find("--world-to-camera"), std::string::npos) << e;
    image::GBufferReadOptions options;
    options.worldToCamera = frontCamera();
    const image::GBuffer g = image::readGBuffer(file, options);
    EXPECT_NEAR(g.nz[at(1, 1)], 0.8f, 1e-6f);
    options.worldToCamera = Mat4d{};  // singular
    EXPECT_NE(readError(file, options).find("not an invertible affine"), std::string::npos);
}

TEST(LayeredGBuffer, ViewLayersAndChannelMapping) {
    TempDir dir;
    Planes p = blenderPlanes("A");
    p.merge(blenderPlanes("B"));
    p["B.Normal.Z"][at(0, 0)] = 1.0f;  // only B covers (0,0)... with A = 0: still uncovered
    const fs::path file = dir / "two.exr";
    writeLayered(file, p, frontCamera());
    const std::string e = readError(file);
    EXPECT_NE(e.find("\"A\", \"B\""), std::string::npos) << e;
    EXPECT_NE(e.find("--channel layer=NAME"), std::string::npos) << e;

    image::GBufferReadOptions options;
    options.channels = {{"layer", "B"}, {"curvature", "B.Pointiness"}, {"tangent", "B.Tangent"}};
    const image::GBuffer g = image::readGBuffer(file, options);
    EXPECT_FLOAT_EQ(g.k[at(1, 1)], 0.5f);
    EXPECT_FLOAT_EQ(g.k[at(2, 1)], 0.6f);  // 0.3 / A
    EXPECT_NEAR(g.tx[at(1, 1)], 2.0f, 1e-6f);

    options.channels = {{"layer", "C"}};
    EXPECT_NE(readError(file, options).find("no view layer \"C\""), std::string::npos);
    options.channels = {{"layer", "A"}, {"curvature", "A.Nothing"}};
    EXPECT_NE(readError(file, options).find("no curvature channel A.Nothing"), std::string::npos);
    options.channels = {{"layer", "A"}, {"curvature", "A.Tangent"}};  // four channels: name one
    EXPECT_NE(readError(file, options).find("name one"), std::string::npos) << readError(file, options);
    options.channels = {{"layer", "A"}, {"normal", "A.Missing"}};
    EXPECT_NE(readError(file, options).find("no normal channels A.Missing.X .Y .Z"), std::string::npos);
}

TEST(LayeredGBuffer, OptionsOnPrimshadeChannelsAreRefused) {
    TempDir dir;
    image::GBuffer g;
    g.width = kW;
    g.height = kH;
    g.nx.assign(kW * kH, 0.0f);
    g.ny.assign(kW * kH, 0.0f);
    g.nz.assign(kW * kH, 1.0f);
    image::writeGBufferExr(dir / "native.exr", g);
    image::GBufferReadOptions options;
    options.channels = {{"curvature", "K"}};
    EXPECT_NE(readError(dir / "native.exr", options).find("primshade's own channels"), std::string::npos);
    EXPECT_EQ(image::readGBuffer(dir / "native.exr").nz, g.nz);
}

}  // namespace
}  // namespace primshade
