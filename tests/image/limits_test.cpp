// The image limits of limits.hpp (kMaxImageSide, kMaxImagePixels) for every reader: PFM,
// PFM G-buffer folders and OpenEXR G-buffers. Each header claims a size over (or at) a
// limit while the file holds almost nothing: the error must come from the header, before
// pixel memory exists (docs/LIMITS.md).
#include <gtest/gtest.h>

#include <string>

#include <ImfChannelList.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include "image_test_util.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade {
namespace {

using test::TempDir;
using test::writeBytes;

#define EXPECT_ERROR_CONTAINS(statement, substring)                                        \
    do {                                                                                   \
        const std::string message_ = ::primshade::test::errorOf([&] { statement; });       \
        EXPECT_NE(message_.find(substring), std::string::npos) << "message: " << message_; \
    } while (false)

std::string pfmHeader(const char* sig, long long w, long long h) {
    return std::string(sig) + "\n" + std::to_string(w) + " " + std::to_string(h) + "\n-1\n";
}

void writeExrHeaderOnly(const std::filesystem::path& path, int w, int h) {
    Imf::Header header(Imath::Box2i({0, 0}, {w - 1, h - 1}), Imath::Box2i({0, 0}, {w - 1, h - 1}));
    for (const char* c : {"N.X", "N.Y", "N.Z"}) {
        header.channels().insert(c, Imf::Channel(Imf::HALF));
    }
    Imf::OutputFile out(path.c_str(), header);  // no pixels written
}

TEST(ImageLimits, PfmSide) {
    TempDir dir;
    writeBytes(dir / "wide.pfm", pfmHeader("PF", limits::kMaxImageSide + 1, 1));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "wide.pfm"), "16385x1 pixels, more than the limit of 16384 a side");
    writeBytes(dir / "tall.pfm", pfmHeader("Pf", 1, limits::kMaxImageSide + 1));
    EXPECT_ERROR_CONTAINS(image::readPfmPlanar(dir / "tall.pfm"),
                          "1x16385 pixels, more than the limit of 16384 a side");
}

TEST(ImageLimits, PfmPixels) {
    TempDir dir;
    // Both sides within the side limit, the product over the pixel limit.
    writeBytes(dir / "big.pfm", pfmHeader("PF", 16384, 4097));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "big.pfm"), "more than the limit of 67108864");
    // Exactly at the pixel limit passes the limit check and fails on the missing data,
    // still before allocating 768 MiB.
    writeBytes(dir / "at.pfm", pfmHeader("PF", 16384, 4096));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "at.pfm"), "truncated");
}

TEST(ImageLimits, PfmAbsurdDigits) {
    TempDir dir;
    writeBytes(dir / "digits.pfm", pfmHeader("PF", 99999999999LL, 99999999999LL));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "digits.pfm"), "digits.pfm: ");
    writeBytes(dir / "many.pfm", "PF\n1234567890123456789012 1\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "many.pfm"), "many.pfm: ");
}

TEST(ImageLimits, PfmGBufferFolder) {
    TempDir dir;
    writeBytes(dir / "normal.pfm", pfmHeader("PF", 100000, 100000));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir.path()), "more than the limit of 16384 a side");
}

TEST(ImageLimits, ExrSide) {
    TempDir dir;
    writeExrHeaderOnly(dir / "wide.exr", limits::kMaxImageSide + 1, 2);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "wide.exr"), "16385x2 pixels, more than the limit of 16384 a side");
}

TEST(ImageLimits, ExrPixels) {
    TempDir dir;
    writeExrHeaderOnly(dir / "big.exr", 10000, 10000);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "big.exr"), "more than the limit of 67108864");
}

}  // namespace
}  // namespace primshade
