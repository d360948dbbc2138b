// OpenEXR image writing: channels, values, compression, errors.
#include <gtest/gtest.h>

#include <string>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include "image_test_util.hpp"
#include "primshade/image/image.hpp"

namespace primshade {
namespace {

using test::TempDir;

image::ImageF pattern(int w, int h, int c) {
    image::ImageF img(w, h, c);
    for (std::size_t i = 0; i < img.data.size(); ++i) {
        img.data[i] = static_cast<float>(i) * 0.125f - 3.0f;
    }
    return img;
}

// Reads channel `name` of an EXR as floats, row 0 top.
std::vector<float> readChannel(const std::filesystem::path& p, const char* name, int& w, int& h) {
    Imf::InputFile in(p.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    w = dw.max.x - dw.min.x + 1;
    h = dw.max.y - dw.min.y + 1;
    std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    Imf::FrameBuffer fb;
    fb.insert(name, Imf::Slice::Make(Imf::FLOAT, v.data(), dw));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return v;
}

TEST(Exr, WritesRgbAndRgbaFloat) {
    TempDir dir;
    for (int c : {3, 4}) {
        const image::ImageF img = pattern(13, 7, c);
        image::writeExr(dir / "a.exr", img);
        {
            Imf::InputFile in((dir / "a.exr").c_str());
            int count = 0;
            for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it, ++count) {
                EXPECT_EQ(it.channel().type, Imf::FLOAT);
            }
            EXPECT_EQ(count, c);
            EXPECT_EQ(in.header().compression(), Imf::NO_COMPRESSION);
        }
        const char* names[] = {"R", "G", "B", "A"};
        for (int k = 0; k < c; ++k) {
            int w = 0, h = 0;
            const std::vector<float> v = readChannel(dir / "a.exr", names[k], w, h);
            ASSERT_EQ(w, 13);
            ASSERT_EQ(h, 7);
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    ASSERT_EQ(v[static_cast<std::size_t>(y * w + x)], img.row(y)[x * c + k]) << names[k];
                }
            }
        }
    }
}

TEST(Exr, CompressionOptionIsWrittenAndLossless) {
    TempDir dir;
    const image::ImageF img = pattern(40, 33, 3);
    for (auto [option, imf] : {std::pair{image::ExrCompression::Zips, Imf::ZIPS_COMPRESSION},
                               std::pair{image::ExrCompression::Zip, Imf::ZIP_COMPRESSION},
                               std::pair{image::ExrCompression::Piz, Imf::PIZ_COMPRESSION}}) {
        image::writeExr(dir / "c.exr", img, image::ExrWriteOptions{option});
        {
            Imf::InputFile in((dir / "c.exr").c_str());
            EXPECT_EQ(in.header().compression(), imf);
        }
        int w = 0, h = 0;
        const std::vector<float> g = readChannel(dir / "c.exr", "G", w, h);
        EXPECT_EQ(g[5 * 40 + 7], img.row(5)[7 * 3 + 1]);
    }
}

TEST(Exr, OneChannelIsY) {
    TempDir dir;
    const image::ImageF img = pattern(4, 4, 1);
    image::writeExr(dir / "y.exr", img);
    int w = 0, h = 0;
    EXPECT_EQ(readChannel(dir / "y.exr", "Y", w, h), img.data);
}

TEST(Exr, WriteErrors) {
    TempDir dir;
    EXPECT_ERROR_CONTAINS(image::writeExr(dir / "a.exr", image::ImageF(2, 2, 2)), "1, 3 or 4 channels, not 2");
    EXPECT_ERROR_CONTAINS(image::writeExr(dir / "a.exr", image::ImageF(0, 0, 3)), "empty");
    EXPECT_ERROR_CONTAINS(image::writeExr(dir / "no/such/a.exr", image::ImageF(2, 2, 3)),
                          "a.exr: cannot write OpenEXR: ");
}

TEST(Exr, ThreadCountIsExplicit) {
    EXPECT_GE(image::exrThreadCount(), 0);
    const int before = image::exrThreadCount();
    image::setExrThreadCount(0);
    EXPECT_EQ(image::exrThreadCount(), 0);
    TempDir dir;
    image::writeExr(dir / "serial.exr", pattern(8, 8, 3));  // works on the calling thread too
    image::setExrThreadCount(before);
    EXPECT_EQ(image::exrThreadCount(), before);
}

}  // namespace
}  // namespace primshade
