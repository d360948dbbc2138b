// PFM reading and writing: round trips, byte orders, row order, hostile headers.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "image_test_util.hpp"
#include "primshade/image/image.hpp"

namespace primshade {
namespace {

using test::readBytes;
using test::TempDir;
using test::writeBytes;

image::ImageF gradient(int w, int h, int c) {
    image::ImageF img(w, h, c);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < c; ++k) {
                img.row(y)[x * c + k] = static_cast<float>(y) * 1000.0f + static_cast<float>(x) + 0.25f * k;
            }
        }
    }
    return img;
}

std::string floatBytes(float v, bool bigEndian) {
    std::uint32_t u = std::bit_cast<std::uint32_t>(v);
    if (bigEndian) {
        u = __builtin_bswap32(u);
    }
    std::string s(4, '\0');
    std::memcpy(s.data(), &u, 4);
    return s;
}

// A PFM written by hand: rows of `img` from the bottom up, in the given byte order.
std::string handWritten(const image::ImageF& img, bool bigEndian, const std::string& header) {
    std::string s = header;
    for (int y = img.height - 1; y >= 0; --y) {
        for (int i = 0; i < img.width * img.channels; ++i) {
            s += floatBytes(img.row(y)[i], bigEndian);
        }
    }
    return s;
}

TEST(Pfm, RoundTripThreeChannels) {
    TempDir dir;
    const image::ImageF img = gradient(37, 21, 3);
    image::writePfm(dir / "a.pfm", img);
    EXPECT_EQ(readBytes(dir / "a.pfm").substr(0, 12), "PF\n37 21\n-1\n");
    const image::ImageF back = image::readPfm(dir / "a.pfm");
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 21);
    EXPECT_EQ(back.channels, 3);
    EXPECT_EQ(back.data, img.data);
}

TEST(Pfm, RoundTripOneChannel) {
    TempDir dir;
    const image::ImageF img = gradient(5, 300, 1);  // taller than one read block
    image::writePfm(dir / "a.pfm", img);
    EXPECT_EQ(readBytes(dir / "a.pfm").substr(0, 11), "Pf\n5 300\n-1");
    const image::ImageF back = image::readPfm(dir / "a.pfm");
    EXPECT_EQ(back.channels, 1);
    EXPECT_EQ(back.data, img.data);
}

TEST(Pfm, RowOrderTopRowIsLastInFile) {
    TempDir dir;
    const image::ImageF img = gradient(4, 3, 1);
    image::writePfm(dir / "a.pfm", img);
    const std::string bytes = readBytes(dir / "a.pfm");
    const std::size_t header = std::string("Pf\n4 3\n-1\n").size();
    ASSERT_EQ(bytes.size(), header + 4 * 3 * 4);
    float firstInFile = 0;
    float lastInFile = 0;
    std::memcpy(&firstInFile, bytes.data() + header, 4);
    std::memcpy(&lastInFile, bytes.data() + bytes.size() - 4, 4);
    EXPECT_EQ(firstInFile, img.row(2)[0]);  // bottom row first
    EXPECT_EQ(lastInFile, img.row(0)[3]);   // top row last
}

TEST(Pfm, ReadsBigEndianHandWritten) {
    TempDir dir;
    for (int c : {1, 3}) {
        const image::ImageF img = gradient(6, 40, c);
        const std::string sig = c == 3 ? "PF" : "Pf";
        writeBytes(dir / "be.pfm", handWritten(img, true, sig + "\n6 40\n1.0\n"));
        const image::ImageF back = image::readPfm(dir / "be.pfm");
        EXPECT_EQ(back.channels, c);
        EXPECT_EQ(back.data, img.data) << c << " channels";
        const image::PlanarImageF planar = image::readPfmPlanar(dir / "be.pfm");
        ASSERT_EQ(planar.planes.size(), static_cast<std::size_t>(c));
        for (int k = 0; k < c; ++k) {
            EXPECT_EQ(planar.planes[static_cast<std::size_t>(k)][6 * 2 + 5], img.row(2)[5 * c + k]);
        }
    }
}

TEST(Pfm, ReadsLittleEndianWithLiberalWhitespace) {
    TempDir dir;
    const image::ImageF img = gradient(3, 2, 3);
    writeBytes(dir / "le.pfm", handWritten(img, false, "PF \t 3\r\n\n2  -0.5\n"));
    EXPECT_EQ(image::readPfm(dir / "le.pfm").data, img.data);
    // Exactly one whitespace byte ends the header, any of them (here '\r'); what follows
    // is data, even a '\n'.
    writeBytes(dir / "cr.pfm", "Pf\n1 1\n-1\r" + floatBytes(2.5f, false));
    EXPECT_EQ(image::readPfm(dir / "cr.pfm").data, std::vector<float>{2.5f});
    writeBytes(dir / "crlf.pfm", "Pf\n1 1\n-1\r\n" + floatBytes(2.5f, false));
    EXPECT_NE(image::readPfm(dir / "crlf.pfm").data, std::vector<float>{2.5f});
}

TEST(Pfm, PlanarMatchesInterleaved) {
    TempDir dir;
    const image::ImageF img = gradient(9, 33, 3);
    image::writePfm(dir / "a.pfm", img);
    const image::PlanarImageF planar = image::readPfmPlanar(dir / "a.pfm");
    ASSERT_EQ(planar.planes.size(), 3u);
    for (int y = 0; y < 33; ++y) {
        for (int x = 0; x < 9; ++x) {
            for (int k = 0; k < 3; ++k) {
                ASSERT_EQ(planar.planes[static_cast<std::size_t>(k)][static_cast<std::size_t>(y * 9 + x)],
                          img.row(y)[x * 3 + k]);
            }
        }
    }
}

TEST(Pfm, ExtraTrailingBytesAreIgnored) {
    TempDir dir;
    const image::ImageF img = gradient(2, 2, 1);
    writeBytes(dir / "a.pfm", handWritten(img, false, "Pf\n2 2\n-1\n") + "trailing garbage");
    EXPECT_EQ(image::readPfm(dir / "a.pfm").data, img.data);
}

TEST(Pfm, TruncatedFileNamesSizes) {
    TempDir dir;
    writeBytes(dir / "t.pfm", "PF\n1920 1080\n-1\n" + std::string(1000, '\0'));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "t.pfm"),
                          "t.pfm: truncated: header claims 1920x1080x3 floats (24883200 bytes), file holds 1000");
    writeBytes(dir / "t1.pfm", "Pf\n4 4\n-1\n" + std::string(63, '\0'));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "t1.pfm"), "4x4x1 floats (64 bytes), file holds 63");
    EXPECT_ERROR_CONTAINS(image::readPfmPlanar(dir / "t1.pfm"), "truncated");
}

TEST(Pfm, AbsurdSizesFailBeforeAllocating) {
    TempDir dir;
    // Each file is a few bytes; allocating what the header claims would take gigabytes to
    // terabytes, so passing quickly shows the check comes first.
    writeBytes(dir / "a.pfm", "PF\n100000 100000\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "a.pfm"), "100000x100000 pixels, more than the limit of 16384 a side");
    writeBytes(dir / "b.pfm", "PF\n1048576 1048576\n-1\n");  // 2^40 pixels
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "b.pfm"), "more than the limit of 16384 a side");
    writeBytes(dir / "c.pfm", "PF\n16384 16384\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "c.pfm"), "268435456 pixels, more than the limit of 67108864");
    writeBytes(dir / "d.pfm", "PF\n99999999999999999999999 2\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "d.pfm"), "width \"99999999999999999999999\" is not a whole number");
    writeBytes(dir / "e.pfm", "Pf\n0 10\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "e.pfm"), "0x10 is empty");
    writeBytes(dir / "f.pfm", "Pf\n-3 10\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfmPlanar(dir / "f.pfm"), "is not a whole number");
}

TEST(Pfm, GarbageAndEmptyFiles) {
    TempDir dir;
    writeBytes(dir / "empty.pfm", "");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "empty.pfm"), "empty.pfm: empty file");
    writeBytes(dir / "g.pfm", "\x89PNG\r\n\x1a\n garbage");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "g.pfm"), "not a PFM file");
    writeBytes(dir / "p6.pfm", "P6\n2 2\n255\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "p6.pfm"), "not a PFM file");
    writeBytes(dir / "short.pfm", "PF\n2 2");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "short.pfm"), "header is incomplete");
    writeBytes(dir / "noscale.pfm", "PF\n2 2\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "noscale.pfm"), "header is incomplete");
    writeBytes(dir / "zero.pfm", "PF\n1 1\n0\n" + std::string(12, '\0'));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "zero.pfm"), "gives no byte order");
    writeBytes(dir / "nan.pfm", "PF\n1 1\nnan\n" + std::string(12, '\0'));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "nan.pfm"), "gives no byte order");
    writeBytes(dir / "word.pfm", "PF\n1 1\nminus\n" + std::string(12, '\0'));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "word.pfm"), "scale \"minus\" is not a number");
    writeBytes(dir / "comma.pfm", "PF\n1,1\n-1\n");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "comma.pfm"), "is not a whole number");
    writeBytes(dir / "long.pfm", "PF" + std::string(1000, ' '));
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "long.pfm"), "header is incomplete");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir / "missing.pfm"), "missing.pfm: no such file");
    EXPECT_ERROR_CONTAINS(image::readPfm(dir.path()), "is a folder");
}

TEST(Pfm, WriteRejectsBadImages) {
    TempDir dir;
    EXPECT_ERROR_CONTAINS(image::writePfm(dir / "a.pfm", image::ImageF(2, 2, 4)), "1 or 3 channels, not 4");
    EXPECT_ERROR_CONTAINS(image::writePfm(dir / "a.pfm", image::ImageF(0, 0, 3)), "empty");
    EXPECT_ERROR_CONTAINS(image::writePfm(dir / "no/such/folder/a.pfm", image::ImageF(1, 1, 1)), "cannot write");
}

TEST(Pfm, SpecialValuesSurvive) {
    TempDir dir;
    image::ImageF img(3, 1, 1);
    img.data = {std::nanf(""), INFINITY, -0.0f};
    image::writePfm(dir / "a.pfm", img);
    const image::ImageF back = image::readPfm(dir / "a.pfm");
    EXPECT_TRUE(std::isnan(back.data[0]));
    EXPECT_EQ(back.data[1], INFINITY);
    EXPECT_TRUE(std::signbit(back.data[2]));
}

}  // namespace
}  // namespace primshade
