// The OpenEXR header checks run before OpenEXR sees a G-buffer file (docs/LIMITS.md,
// "OpenEXR header checks"), and the pixel-data plausibility check after it read the header:
// files written by OpenEXR still read, in every compression, scanline and tiled, one level
// or mipmapped; files whose header lies (a size past the end of the file, a data window over
// the limits, an offset table that is not there) are one-line Errors naming the cause,
// before OpenEXR allocates what the header claims.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/resource.h>

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfMultiPartOutputFile.h>
#include <ImfOutputFile.h>
#include <ImfOutputPart.h>
#include <ImfPartType.h>
#include <ImfPreviewImageAttribute.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfTiledOutputFile.h>

#include "image_test_util.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;
using test::readBytes;
using test::TempDir;
using test::writeBytes;
using test::writeTwoPartExr;

// A w x h G-buffer with N, K and A; every pixel covered, values exact in half precision.
image::GBuffer smallGBuffer(int w, int h) {
    image::GBuffer g;
    g.width = w;
    g.height = h;
    const std::size_t n = g.pixelCount();
    g.nx.assign(n, 0.0f);
    g.ny.assign(n, 0.0f);
    g.nz.assign(n, 1.0f);
    g.k.assign(n, 0.0f);
    g.a.assign(n, 1.0f);
    for (std::size_t i = 0; i < n; ++i) {
        g.nx[i] = static_cast<float>(i % 7) * 0.125f;
        g.ny[i] = static_cast<float>(i % 3) * -0.25f;
        g.k[i] = static_cast<float>(i % 5) - 2.0f;
    }
    return g;
}

// N.X N.Y N.Z of `g` as FLOAT channels of `header` and slices of `fb`.
void addNormals(Imf::Header& header, Imf::FrameBuffer& fb, const image::GBuffer& g) {
    const std::array<std::pair<const char*, const std::vector<float>*>, 3> planes{
        {{"N.X", &g.nx}, {"N.Y", &g.ny}, {"N.Z", &g.nz}}};
    for (const auto& [name, plane] : planes) {
        header.channels().insert(name, Imf::Channel(Imf::FLOAT));
        // OpenEXR's Slice takes a non-const pointer but only reads it when writing.
        fb.insert(name, Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(plane->data())),
                                   sizeof(float), sizeof(float) * static_cast<std::size_t>(g.width)));
    }
}

// Where each attribute of a single-part file's header lies.
struct Attribute {
    std::string name;
    std::string type;
    std::size_t sizeAt = 0;  // offset of its int32 size; the value follows
    std::int32_t size = 0;
};

struct Layout {
    std::vector<Attribute> attributes;
    std::size_t headerEnd = 0;  // offset just past the header's closing NUL

    const Attribute& operator[](const std::string& name) const {
        for (const Attribute& a : attributes) {
            if (a.name == name) {
                return a;
            }
        }
        ADD_FAILURE() << "no attribute " << name;
        return attributes.front();
    }
};

std::int32_t getI32(const std::string& b, std::size_t at) {
    std::int32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);  // little endian host, as the tests run on x86-64/arm64
    return v;
}

void putI32(std::string& b, std::size_t at, std::int32_t v) { std::memcpy(b.data() + at, &v, 4); }

// `headers` headers from offset 8 (a multi-part file: its parts, without the closing NUL).
Layout layoutOf(const std::string& b, int headers = 1) {
    Layout out;
    std::size_t p = 8;
    for (int h = 0; h < headers; ++h) {
        for (;;) {
            const std::size_t nameEnd = b.find('\0', p);
            if (nameEnd == p) {
                p += 1;
                break;
            }
            Attribute a;
            a.name = b.substr(p, nameEnd - p);
            const std::size_t typeEnd = b.find('\0', nameEnd + 1);
            a.type = b.substr(nameEnd + 1, typeEnd - nameEnd - 1);
            a.sizeAt = typeEnd + 1;
            a.size = getI32(b, a.sizeAt);
            p = a.sizeAt + 4 + static_cast<std::size_t>(a.size);
            out.attributes.push_back(a);
        }
    }
    out.headerEnd = p;
    return out;
}

std::string messageOf(const fs::path& p) {
    return test::errorOf([&] { image::readGBuffer(p); });
}

// ---- files that must still read -------------------------------------------------------

TEST(ExrHeaderCheck, ScanlineFilesInEveryCompressionRead) {
    TempDir dir;
    const image::GBuffer g = smallGBuffer(37, 70);  // 70 rows: several ZIP (16) and PIZ (32) blocks
    for (image::ExrCompression c : {image::ExrCompression::None, image::ExrCompression::Zips,
                                    image::ExrCompression::Zip, image::ExrCompression::Piz}) {
        image::writeGBufferExr(dir / "g.exr", g, image::ExrWriteOptions{c});
        const image::GBuffer back = image::readGBuffer(dir / "g.exr");
        EXPECT_EQ(back.nx, g.nx) << static_cast<int>(c);
        EXPECT_EQ(back.k, g.k) << static_cast<int>(c);
        EXPECT_EQ(back.a, g.a) << static_cast<int>(c);
    }
}

// Every OpenEXR compression in a scanline file written by OpenEXR itself, HALF normals.
TEST(ExrHeaderCheck, EveryOpenExrCompressionReads) {
    TempDir dir;
    const int w = 19, h = 300;  // 300 rows: 2 DWAB blocks of 256
    std::vector<half> ones(static_cast<std::size_t>(w) * h, half(1.0f));
    std::vector<half> zeros(ones.size(), half(0.0f));
    for (int c = 0; c < Imf::NUM_COMPRESSION_METHODS; ++c) {
        Imf::Header header(w, h);
        header.compression() = static_cast<Imf::Compression>(c);
        Imf::FrameBuffer fb;
        for (const char* name : {"N.X", "N.Y", "N.Z"}) {
            header.channels().insert(name, Imf::Channel(Imf::HALF));
            std::vector<half>& plane = std::string(name) == "N.Z" ? ones : zeros;
            fb.insert(name, Imf::Slice(Imf::HALF, reinterpret_cast<char*>(plane.data()), sizeof(half),
                                       sizeof(half) * static_cast<std::size_t>(w)));
        }
        {
            Imf::OutputFile out((dir / "c.exr").c_str(), header);
            out.setFrameBuffer(fb);
            out.writePixels(h);
        }
        const image::GBuffer back = image::readGBuffer(dir / "c.exr");
        EXPECT_EQ(back.height, h) << "compression " << c;
        EXPECT_EQ(back.nz.at(5), 1.0f) << "compression " << c;
    }
}

// Tiled files: one level, mipmaps and ripmaps, rounding down and up, with and without
// compression. The reader takes level 0; the check counts the tiles of every level.
TEST(ExrHeaderCheck, TiledFilesRead) {
    TempDir dir;
    const image::GBuffer g = smallGBuffer(23, 13);
    for (Imf::LevelMode mode : {Imf::ONE_LEVEL, Imf::MIPMAP_LEVELS, Imf::RIPMAP_LEVELS}) {
        for (Imf::LevelRoundingMode rounding : {Imf::ROUND_DOWN, Imf::ROUND_UP}) {
            for (Imf::Compression c : {Imf::NO_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION}) {
                Imf::Header header(g.width, g.height);
                header.compression() = c;
                header.setTileDescription(Imf::TileDescription(5, 4, mode, rounding));
                Imf::FrameBuffer fb;
                addNormals(header, fb, g);
                {
                    // Lower levels are smaller than level 0 and start at (0, 0): level 0's
                    // frame buffer covers them.
                    Imf::TiledOutputFile out((dir / "t.exr").c_str(), header);
                    out.setFrameBuffer(fb);
                    for (int ly = 0; ly < out.numYLevels(); ++ly) {
                        for (int lx = 0; lx < out.numXLevels(); ++lx) {
                            if (mode != Imf::RIPMAP_LEVELS && lx != ly) {
                                continue;
                            }
                            out.writeTiles(0, out.numXTiles(lx) - 1, 0, out.numYTiles(ly) - 1, lx, ly);
                        }
                    }
                }
                const image::GBuffer back = image::readGBuffer(dir / "t.exr");
                EXPECT_EQ(back.nx, g.nx) << mode << " " << rounding << " " << c;
                EXPECT_EQ(back.nz, g.nz) << mode << " " << rounding << " " << c;
            }
        }
    }
}

// Long attribute names (the long-names flag), a preview image and a string vector: the
// variable-size attributes the check walks through.
TEST(ExrHeaderCheck, HeaderWithLongNamesPreviewAndStringVectorReads) {
    TempDir dir;
    const image::GBuffer g = smallGBuffer(8, 6);
    Imf::Header header(g.width, g.height);
    header.insert(std::string(200, 'n'), Imf::StringAttribute("a long name"));
    header.insert("comments", Imf::StringAttribute(std::string(5000, 'c')));
    header.insert("views", Imf::StringVectorAttribute({"left", "", "right"}));
    Imf::PreviewImage preview(3, 2);
    header.setPreviewImage(preview);
    Imf::FrameBuffer fb;
    addNormals(header, fb, g);
    {
        Imf::OutputFile out((dir / "l.exr").c_str(), header);
        out.setFrameBuffer(fb);
        out.writePixels(g.height);
    }
    const std::string bytes = readBytes(dir / "l.exr");
    ASSERT_NE(getI32(bytes, 4) & 0x400, 0) << "OpenEXR did not set the long-names flag";
    EXPECT_EQ(image::readGBuffer(dir / "l.exr").nx, g.nx);
}

// ---- files that must not ----------------------------------------------------------------

// The fuzz_exr find: a 938-byte file whose v3f attribute declares 8 bytes. OpenEXR 3.1 reads
// 12, and so takes the next bytes for a string attribute of 1,868,759,051 bytes, which it
// allocated (1.8 GB of RSS) before failing with "Early end of file".
TEST(ExrHeaderCheck, FuzzedHugeAttributeFailsWithoutAllocating) {
    const fs::path file = fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/gbuffers/huge_attribute.exr";
    ASSERT_EQ(fs::file_size(file), 938u);
    const std::string message = messageOf(file);
    EXPECT_NE(message.find("huge_attribute.exr: OpenEXR header: attribute \"\\x80?primshade:depthRange\" (v3f) "
                           "has size 8, but a v3f value is 12 bytes"),
              std::string::npos)
        << message;
    rusage usage{};
    ASSERT_EQ(getrusage(RUSAGE_SELF, &usage), 0);
    EXPECT_LT(usage.ru_maxrss, 1L << 20) << "peak RSS " << usage.ru_maxrss << " KiB";  // 1 GiB, in KiB
}

TEST(ExrHeaderCheck, TruncatedInsideTheHeader) {
    TempDir dir;
    image::writeGBufferExr(dir / "full.exr", smallGBuffer(16, 12));
    const std::string bytes = readBytes(dir / "full.exr");
    const Layout layout = layoutOf(bytes);
    ASSERT_GT(layout.headerEnd, 100u);
    for (std::size_t len = 8; len < layout.headerEnd; ++len) {
        writeBytes(dir / "cut.exr", bytes.substr(0, len));
        const std::string message = messageOf(dir / "cut.exr");
        EXPECT_NE(message.find("cut.exr: OpenEXR header: "), std::string::npos) << len << ": " << message;
        EXPECT_NE(message.find("truncated"), std::string::npos) << len << ": " << message;
    }
    writeBytes(dir / "cut.exr", bytes.substr(0, layout["compression"].sizeAt + 2));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "cut.exr"),
                          "cut.exr: OpenEXR header: the file (" + std::to_string(layout["compression"].sizeAt + 2) +
                              " bytes) ends inside the size of attribute \"compression\"; it is truncated");
}

TEST(ExrHeaderCheck, AttributeSizeBeyondTheFile) {
    TempDir dir;
    image::writeGBufferExr(dir / "full.exr", smallGBuffer(16, 12));
    const std::string bytes = readBytes(dir / "full.exr");
    const Layout layout = layoutOf(bytes);
    for (const char* name : {"channels", "screenWindowWidth", "dataWindow"}) {
        std::string patched = bytes;
        putI32(patched, layout[name].sizeAt, 0x7fffffff);
        writeBytes(dir / "big.exr", patched);
        EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "big.exr"),
                              std::string("big.exr: OpenEXR header: attribute \"") + name + "\" (" + layout[name].type +
                                  ") declares a value of 2147483647 bytes, but only ");
        putI32(patched, layout[name].sizeAt, -1);
        writeBytes(dir / "neg.exr", patched);
        EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "neg.exr"),
                              std::string("neg.exr: OpenEXR header: attribute \"") + name + "\" (" + layout[name].type +
                                  ") declares a negative size (-1)");
    }
}

TEST(ExrHeaderCheck, AttributeSizeThatContradictsItsType) {
    TempDir dir;
    image::writeGBufferExr(dir / "full.exr", smallGBuffer(16, 12));
    const std::string bytes = readBytes(dir / "full.exr");
    const Layout layout = layoutOf(bytes);
    std::string patched = bytes;
    putI32(patched, layout["compression"].sizeAt, 2);
    writeBytes(dir / "c.exr", patched);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "c.exr"),
                          "attribute \"compression\" (compression) has size 2, but a compression value is 1 byte");
    // A channel list is read to its empty name: it must end where its size says.
    for (const int delta : {-1, 1}) {
        patched = bytes;
        putI32(patched, layout["channels"].sizeAt, layout["channels"].size + delta);
        writeBytes(dir / "l.exr", patched);
        EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "l.exr"), "attribute \"channels\" (chlist): the channel list ");
    }
    // Names: NUL-terminated within 255 bytes.
    writeBytes(dir / "n.exr", bytes.substr(0, 8) + std::string(300, 'a'));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "n.exr"), "n.exr: OpenEXR header: attribute name \"aaaa");
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "n.exr"), "is not NUL-terminated within 255 bytes");
}

TEST(ExrHeaderCheck, DataWindowBeyondTheLimits) {
    TempDir dir;
    image::writeGBufferExr(dir / "full.exr", smallGBuffer(16, 12));
    const std::string bytes = readBytes(dir / "full.exr");
    const std::size_t dw = layoutOf(bytes)["dataWindow"].sizeAt + 4;  // xMin yMin xMax yMax
    const auto patch = [&](std::int32_t xMin, std::int32_t yMin, std::int32_t xMax, std::int32_t yMax) {
        std::string patched = bytes;
        putI32(patched, dw, xMin);
        putI32(patched, dw + 4, yMin);
        putI32(patched, dw + 8, xMax);
        putI32(patched, dw + 12, yMax);
        writeBytes(dir / "dw.exr", patched);
        return messageOf(dir / "dw.exr");
    };
    EXPECT_NE(patch(0, 0, 20000, 11)
                  .find("dw.exr: OpenEXR header: dataWindow is 20001x12 pixels, more than the limit "
                        "of 16384 a side (docs/LIMITS.md)"),
              std::string::npos);
    EXPECT_NE(patch(-2147483647 - 1, 0, 2147483647, 0).find("dataWindow is 4294967296x1 pixels"), std::string::npos);
    EXPECT_NE(patch(0, 0, 16383, 16383)
                  .find("dataWindow is 16384x16384 = 268435456 pixels, more than the limit of 67108864 "
                        "(docs/LIMITS.md)"),
              std::string::npos);
    EXPECT_NE(patch(5, 0, 4, 11).find("dataWindow (5, 0)-(4, 11) is empty"), std::string::npos);
}

TEST(ExrHeaderCheck, OffsetTableMissing) {
    TempDir dir;
    const image::GBuffer g = smallGBuffer(16, 40);
    image::writeGBufferExr(dir / "none.exr", g);
    std::string bytes = readBytes(dir / "none.exr");
    std::size_t end = layoutOf(bytes).headerEnd;
    writeBytes(dir / "cut.exr", bytes.substr(0, end));
    EXPECT_ERROR_CONTAINS(
        image::readGBuffer(dir / "cut.exr"),
        "cut.exr: OpenEXR header: the chunk offset table of 40 chunks (40 blocks of 1 scanline "
        "(compression NONE) for 16x40) needs 320 bytes, 8 a chunk, but only 0 bytes follow the header");
    writeBytes(dir / "cut.exr", bytes.substr(0, end + 319));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "cut.exr"), "but only 319 bytes follow the header");

    image::writeGBufferExr(dir / "zip.exr", g, image::ExrWriteOptions{image::ExrCompression::Zip});
    bytes = readBytes(dir / "zip.exr");
    end = layoutOf(bytes).headerEnd;
    writeBytes(dir / "cut.exr", bytes.substr(0, end + 4));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "cut.exr"),
                          "of 3 chunks (3 blocks of 16 scanlines (compression ZIP) for 16x40) needs 24 bytes");

    // Tiled: 16x40 in 5x4 tiles is 4 x 10 tiles at level 0; mipmaps 8x20, 4x10, 2x5, 1x2 and
    // 1x1 add 2 x 5, 1 x 3, 1 x 2, 1 and 1.
    Imf::Header header(16, 40);
    header.channels().insert("N.X", Imf::Channel(Imf::HALF));
    header.setTileDescription(Imf::TileDescription(5, 4, Imf::MIPMAP_LEVELS));
    { Imf::TiledOutputFile out((dir / "tiled.exr").c_str(), header); }  // header and table, no tiles
    bytes = readBytes(dir / "tiled.exr");
    end = layoutOf(bytes).headerEnd;
    writeBytes(dir / "cut.exr", bytes.substr(0, end + 8));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "cut.exr"),
                          "of 57 chunks (57 tiles of 5x4 over all mipmap levels for 16x40) needs 456 bytes");
}

TEST(ExrHeaderCheck, MultiPartChunkCount) {
    TempDir dir;
    writeTwoPartExr(dir / "m.exr");
    const std::string bytes = readBytes(dir / "m.exr");
    const Layout layout = layoutOf(bytes, 2);
    ASSERT_EQ(bytes[layout.headerEnd], '\0');  // the empty header after the last part
    // Valid: the header checks pass and the part count is the error.
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "m.exr"),
                          "m.exr: OpenEXR file has 2 parts, a G-buffer has exactly one");
    std::string patched = bytes;
    putI32(patched, layout["chunkCount"].sizeAt + 4, 1 << 28);  // part 0's
    writeBytes(dir / "c.exr", patched);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "c.exr"),
                          "c.exr: OpenEXR header: the chunk offset tables of 268435457 chunks (part 0: chunkCount "
                          "268435456, part 1: 1 block of 16 scanlines (compression ZIP) for 4x4) need 2147483656 "
                          "bytes, 8 a chunk, but only 72 bytes follow the header");
    putI32(patched, layout["chunkCount"].sizeAt + 4, -3);
    writeBytes(dir / "c.exr", patched);
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "c.exr"),
                          "c.exr: OpenEXR header: part 0: chunkCount is negative (-3)");
    writeBytes(dir / "c.exr", bytes.substr(0, layout.headerEnd));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "c.exr"),
                          "ends before the empty header that ends a multi-part file's headers; it is truncated");
}

// After the header checks: a NO_COMPRESSION file whose pixel data was cut off holds fewer
// bytes than its data window's pixels need (checkPlausibleSize in gbuffer_io.cpp).
TEST(ExrHeaderCheck, PixelDataCutOff) {
    TempDir dir;
    const image::GBuffer g = smallGBuffer(64, 48);  // 5 float planes: 61440 bytes of pixels
    image::writeGBufferExr(dir / "full.exr", g);
    const std::string bytes = readBytes(dir / "full.exr");
    const std::size_t keep = layoutOf(bytes).headerEnd + 48 * 8 + 1000;  // header, table, some pixels
    writeBytes(dir / "cut.exr", bytes.substr(0, keep));
    EXPECT_ERROR_CONTAINS(image::readGBuffer(dir / "cut.exr"),
                          "cut.exr: header claims 64x48 pixels (61440 bytes of pixel data), more than a " +
                              std::to_string(keep) +
                              "-byte file holds at its compression's best ratio (1:1); the file is truncated or "
                              "corrupt (docs/LIMITS.md)");
}

}  // namespace
}  // namespace primshade
