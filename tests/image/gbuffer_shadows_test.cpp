// G-buffer files with SPEC §3b's shadow channels (S<i> in OpenEXR, shadow<i>.pfm in a PFM
// folder): round trips (also through the band writer of render --gbuffer-out), stale files,
// the [0, 1] check in covered pixels, and names that are not shadow channels.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "image_test_util.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/row_writer.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::errorOf;
using test::TempDir;

// w x h, every pixel covered but the last, shadows of layers 0 and 3 (exact in half too).
image::GBuffer shadowGBuffer(int w, int h) {
    image::GBuffer g;
    g.allocate(w, h);
    g.px.clear(), g.py.clear(), g.pz.clear();  // orthographic
    const std::size_t n = g.pixelCount();
    std::vector<float>& s0 = g.shadows[0];
    std::vector<float>& s3 = g.shadows[3];
    s0.assign(n, 0.0f), s3.assign(n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        g.nz[i] = 1.0f;
        g.a[i] = i + 1 == n ? 0.0f : 1.0f;
        s0[i] = static_cast<float>(i % 5) * 0.25f > 1.0f ? 1.0f : static_cast<float>(i % 5) * 0.25f;
        s3[i] = (i / static_cast<std::size_t>(w)) % 2 == 0 ? 1.0f : 0.0f;
    }
    s0[n - 1] = std::numeric_limits<float>::quiet_NaN();  // uncovered: anything goes
    return g;
}

void expectSameShadows(const image::GBuffer& a, const image::GBuffer& b) {
    ASSERT_EQ(a.shadows.size(), b.shadows.size());
    for (const auto& [layer, plane] : a.shadows) {
        const std::vector<float>* other = b.shadow(layer);
        ASSERT_NE(other, nullptr) << "layer " << layer;
        ASSERT_EQ(other->size(), plane.size());
        for (std::size_t i = 0; i < plane.size(); ++i) {
            if (std::isnan(plane[i])) {
                EXPECT_TRUE(std::isnan((*other)[i]));
            } else {
                EXPECT_EQ((*other)[i], plane[i]) << "layer " << layer << " pixel " << i;
            }
        }
    }
}

TEST(GBufferShadows, ChannelNames) {
    image::GBuffer g = shadowGBuffer(4, 3);
    EXPECT_EQ(g.shadow(1), nullptr);
    ASSERT_NE(g.shadow(3), nullptr);
    EXPECT_EQ(g.shadow(3)->size(), 12u);
}

TEST(GBufferShadows, ExrRoundTripAndBands) {
    TempDir dir;
    const image::GBuffer g = shadowGBuffer(7, 5);
    image::writeGBufferExr(dir / "g.exr", g);
    expectSameShadows(g, image::readGBuffer(dir / "g.exr"));

    // The band writer of render --gbuffer-out: rows 0-1, then 2-4.
    auto rows = image::openGBufferExrRows(dir / "bands.exr", 7, 5, g, {});
    for (const auto& [first, count] : {std::pair{0, 2}, std::pair{2, 3}}) {
        image::GBuffer band = g;
        for (auto* plane : band.planes()) {
            if (!plane->empty()) {
                plane->assign(plane->begin() + first * 7, plane->begin() + (first + count) * 7);
            }
        }
        for (auto& [layer, plane] : band.shadows) {
            plane.assign(plane.begin() + first * 7, plane.begin() + (first + count) * 7);
        }
        band.height = count;
        rows->write(band, 0, count);
    }
    rows->finish();
    expectSameShadows(g, image::readGBuffer(dir / "bands.exr"));
}

TEST(GBufferShadows, PfmRoundTripAndStaleFiles) {
    TempDir dir;
    const fs::path folder = dir / "g";
    image::GBuffer g = shadowGBuffer(6, 4);
    image::writeGBufferPfm(folder, g);
    EXPECT_TRUE(fs::exists(folder / "shadow0.pfm"));
    EXPECT_TRUE(fs::exists(folder / "shadow3.pfm"));
    expectSameShadows(g, image::readGBuffer(folder));
    g.shadows.erase(3);
    image::writeGBufferPfm(folder, g);
    EXPECT_FALSE(fs::exists(folder / "shadow3.pfm"));
    expectSameShadows(g, image::readGBuffer(folder));
}

TEST(GBufferShadows, OutOfRangeInCoveredPixelIsAnError) {
    TempDir dir;
    image::GBuffer g = shadowGBuffer(4, 4);
    g.shadows[3][5] = 1.5f;
    const std::string message = errorOf([&] { image::validateGBuffer(g, "mem"); });
    EXPECT_NE(message.find("pixel (1, 1)"), std::string::npos) << message;
    EXPECT_NE(message.find("S3"), std::string::npos) << message;
    g.shadows[3][5] = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(errorOf([&] { image::validateGBuffer(g, "mem"); }).find("S3 = nan"), std::string::npos);
    // Read from a file: the same check.
    image::writeGBufferExr(dir / "bad.exr", g);
    EXPECT_NE(errorOf([&] { (void)image::readGBuffer(dir / "bad.exr"); }).find("outside [0, 1]"), std::string::npos);
}

TEST(GBufferShadows, WrongSizesAndNamesThatAreNotShadows) {
    TempDir dir;
    image::GBuffer g = shadowGBuffer(4, 4);
    g.shadows[0].pop_back();
    EXPECT_NE(errorOf([&] { image::writeGBufferExr(dir / "g.exr", g); }).find("S0"), std::string::npos);
    g = shadowGBuffer(4, 4);
    const fs::path folder = dir / "g";
    image::writeGBufferPfm(folder, g);
    // Not shadow files: ignored (a leading zero, a sign, a layer beyond the limit).
    for (const char* name : {"shadow01.pfm", "shadow-1.pfm", "shadow64.pfm", "shadowx.pfm"}) {
        fs::copy_file(folder / "shadow0.pfm", folder / name);
    }
    EXPECT_EQ(image::readGBuffer(folder).shadows.size(), 2u);
    // A three-channel shadow file is an error naming it.
    fs::copy_file(folder / "normal.pfm", folder / "shadow7.pfm");
    EXPECT_NE(errorOf([&] { (void)image::readGBuffer(folder); }).find("shadow7.pfm"), std::string::npos);
}

}  // namespace
}  // namespace primshade
