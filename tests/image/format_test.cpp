// The one output-format dispatch (format.hpp): names to formats, what each stores, the
// no-alpha warning, the JPEG writers (whole image and rows), OpenEXR with named channels,
// and the AOV names.
#include <gtest/gtest.h>

#include <stb_image.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include "image_test_util.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"

namespace primshade {
namespace {

TEST(ImageFormat, ExtensionsInAnyCase) {
    EXPECT_EQ(image::imageFormatFor("a.png"), image::ImageFormat::Png);
    EXPECT_EQ(image::imageFormatFor("dir.x/A.JPG"), image::ImageFormat::Jpeg);
    EXPECT_EQ(image::imageFormatFor("a.jpeg"), image::ImageFormat::Jpeg);
    EXPECT_EQ(image::imageFormatFor("a.Exr"), image::ImageFormat::Exr);
    EXPECT_EQ(image::imageFormatFor("out_####.pfm"), image::ImageFormat::Pfm);
    EXPECT_FALSE(image::imageFormatFor("a.tif"));
    EXPECT_FALSE(image::imageFormatFor("a"));
    EXPECT_FALSE(image::imageFormatFor("a.png/"));
    EXPECT_FALSE(image::imageFormatFor("a.mp4"));
    EXPECT_EQ(toLower("Out.PNG"), "out.png");
}

TEST(ImageFormat, NamesThatAreNoImageSayWhy) {
    test::TempDir dir;
    EXPECT_EQ(image::notAnImageFileMessage("a.tif"),
              "a.tif: unknown image extension \".tif\" (use .png, .jpg, .exr or .pfm)");
    EXPECT_EQ(image::notAnImageFileMessage("out"),
              "out: unknown image extension (none) (use .png, .jpg, .exr or .pfm)");
    EXPECT_EQ(image::notAnImageFileMessage("some/folder/"),
              "some/folder/: is a folder; give an image file name in it, e.g. "
              "some/folder/out.png");
    const std::string folder = (dir.path() / "sub").string();
    std::filesystem::create_directories(folder);
    EXPECT_NE(image::notAnImageFileMessage(folder).find("is a folder"), std::string::npos);
    EXPECT_NE(test::errorOf([] { (void)image::formatFor("x.webp"); }).find("unknown image extension \".webp\""),
              std::string::npos);
    EXPECT_NE(test::errorOf([] { (void)image::formatFor("x/"); }).find("is a folder"), std::string::npos);
    EXPECT_EQ(image::formatFor("x.jpg"), image::ImageFormat::Jpeg);
}

TEST(ImageFormat, WhatEachFormatStores) {
    EXPECT_TRUE(image::storesDisplayValues(image::ImageFormat::Png));
    EXPECT_TRUE(image::storesDisplayValues(image::ImageFormat::Jpeg));
    EXPECT_FALSE(image::storesDisplayValues(image::ImageFormat::Exr));
    EXPECT_FALSE(image::storesDisplayValues(image::ImageFormat::Pfm));
    EXPECT_TRUE(image::storesAlpha(image::ImageFormat::Png));
    EXPECT_TRUE(image::storesAlpha(image::ImageFormat::Exr));
    EXPECT_FALSE(image::storesAlpha(image::ImageFormat::Jpeg));
    EXPECT_FALSE(image::storesAlpha(image::ImageFormat::Pfm));
    EXPECT_EQ(image::fileChannels(image::ImageFormat::Png, true), 4);
    EXPECT_EQ(image::fileChannels(image::ImageFormat::Png, false), 3);
    EXPECT_EQ(image::fileChannels(image::ImageFormat::Exr, false), 4);
    EXPECT_EQ(image::fileChannels(image::ImageFormat::Pfm, true), 3);
    EXPECT_EQ(image::fileChannels(image::ImageFormat::Jpeg, true), 3);
    EXPECT_EQ(image::noAlphaWarning("a.png"), "");
    EXPECT_EQ(image::noAlphaWarning("a.exr"), "");
    EXPECT_EQ(image::noAlphaWarning("a.pfm"),
              "a.pfm: PFM has no alpha channel; the transparent background is written as premultiplied RGB (black "
              "where uncovered); use .png or .exr to keep alpha");
    EXPECT_NE(
        image::noAlphaWarning("a.jpg").find("JPEG has no alpha channel; the transparent background is composited over "
                                            "black"),
        std::string::npos);
    EXPECT_NE(image::noAlphaWarning("v.mp4").find("videos have no alpha channel"), std::string::npos);
}

TEST(ImageFormat, AovNames) {
    EXPECT_EQ(image::aovChannelName(3, image::AovPlane::U), "layer3.u");
    EXPECT_EQ(image::aovChannelName(0, image::AovPlane::Intensity), "layer0.I");
    EXPECT_EQ(image::aovPfmFileName(12, image::AovPlane::Intensity), "layer12.I.pfm");
    EXPECT_TRUE(image::isAovFileName("layer12.I.pfm", image::AovFormat::Pfm));
    EXPECT_TRUE(image::isAovFileName("layer0.u.pfm", image::AovFormat::Pfm));
    EXPECT_FALSE(image::isAovFileName("layer.u.pfm", image::AovFormat::Pfm));
    EXPECT_FALSE(image::isAovFileName("layer0.x.pfm", image::AovFormat::Pfm));
    EXPECT_FALSE(image::isAovFileName("aovs.exr", image::AovFormat::Pfm));
    EXPECT_TRUE(image::isAovFileName("aovs.exr", image::AovFormat::Exr));
    EXPECT_FALSE(image::isAovFileName("layer0.u.pfm", image::AovFormat::Exr));
}

// A gradient with every byte value and a flat region (JPEG's error is small there).
image::ImageF gradient(int w, int h, int c) {
    image::ImageF image(w, h, c);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int k = 0; k < c; ++k) {
                image.row(y)[x * c + k] = k == 3 ? 1.0f : static_cast<float>(x) / static_cast<float>(w - 1);
            }
        }
    }
    return image;
}

struct Rgb8 {
    int width = 0, height = 0;
    std::vector<unsigned char> bytes;
};

Rgb8 decode(const std::filesystem::path& file) {
    Rgb8 out;
    int channels = 0;
    unsigned char* p = stbi_load(file.c_str(), &out.width, &out.height, &channels, 3);
    if (p != nullptr) {
        out.bytes.assign(p, p + static_cast<std::size_t>(out.width) * out.height * 3);
        stbi_image_free(p);
    }
    return out;
}

TEST(ImageFormat, JpegWholeAndByRowsAreTheSameFile) {
    test::TempDir dir;
    const image::ImageF image = gradient(64, 40, 3);
    image::writeImage(dir.path() / "whole.jpg", image, image::ImageFormat::Jpeg);
    auto rows = image::openImageRows(dir.path() / "rows.jpg", image::ImageFormat::Jpeg, 64, 40, 3);
    rows->write(image, 0, 17);
    rows->write(image, 17, 23);
    rows->finish();
    EXPECT_TRUE(test::readBytes(dir.path() / "whole.jpg") == test::readBytes(dir.path() / "rows.jpg"));
    const Rgb8 d = decode(dir.path() / "whole.jpg");
    ASSERT_EQ(d.width, 64);
    ASSERT_EQ(d.height, 40);
    // Quantised as PNG is, then JPEG's loss: the gradient's bytes within a few levels.
    for (int x = 0; x < 64; x += 9) {
        const int expected = static_cast<int>(std::floor(255.0 * x / 63.0 + 0.5));
        EXPECT_NEAR(d.bytes[static_cast<std::size_t>(20 * 64 + x) * 3], expected, 6) << x;
    }
    // Lower quality, smaller file.
    image::ImageWriteOptions low;
    low.jpegQuality = 5;
    image::writeImage(dir.path() / "low.jpg", image, image::ImageFormat::Jpeg, low);
    EXPECT_LT(std::filesystem::file_size(dir.path() / "low.jpg"), std::filesystem::file_size(dir.path() / "whole.jpg"));
}

TEST(ImageFormat, JpegCompositesAlphaOverBlackAndRefusesBadInput) {
    test::TempDir dir;
    image::ImageF rgba = gradient(16, 16, 4);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            float* px = rgba.row(y) + x * 4;
            px[0] = px[1] = px[2] = 1.0f;
            px[3] = x < 8 ? 0.0f : 1.0f;
        }
    }
    image::writeImage(dir.path() / "a.jpg", rgba, image::ImageFormat::Jpeg);
    const Rgb8 d = decode(dir.path() / "a.jpg");
    ASSERT_EQ(d.width, 16);
    EXPECT_LT(d.bytes[static_cast<std::size_t>(8 * 16 + 1) * 3], 20);    // transparent: black
    EXPECT_GT(d.bytes[static_cast<std::size_t>(8 * 16 + 14) * 3], 235);  // opaque: white
    image::ImageWriteOptions bad;
    bad.jpegQuality = 0;
    EXPECT_NE(test::errorOf([&] {
                  image::writeImage(dir.path() / "q.jpg", rgba, image::ImageFormat::Jpeg, bad);
              }).find("quality"),
              std::string::npos);
    EXPECT_NE(
        test::errorOf([&] { (void)image::openJpegRows(dir.path() / "c.jpg", 4, 4, 2); }).find("1, 3 or 4 channels"),
        std::string::npos);
    EXPECT_NE(test::errorOf([&] { image::writeJpeg(dir.path() / "no/such/folder/x.jpg", rgba); }).find("cannot write"),
              std::string::npos);
    auto rows = image::openJpegRows(dir.path() / "short.jpg", 16, 16, 4);
    rows->write(rgba, 0, 8);
    EXPECT_NE(test::errorOf([&] { rows->finish(); }).find("8 of 16 rows"), std::string::npos);
}

// PFM through writeImage drops an RGBA image's alpha (it holds RGB).
TEST(ImageFormat, PfmDropsAlpha) {
    test::TempDir dir;
    const image::ImageF rgba = gradient(5, 3, 4);
    image::writeImage(dir.path() / "a.pfm", rgba, image::ImageFormat::Pfm);
    const image::ImageF back = image::readPfm(dir.path() / "a.pfm");
    ASSERT_EQ(back.channels, 3);
    for (std::size_t i = 0; i < 15; ++i) {
        EXPECT_EQ(back.data[3 * i], rgba.data[4 * i]);
    }
}

// openExrRows with names: one FLOAT channel per name (a multilayer file), values exact.
TEST(ImageFormat, ExrWithNamedChannels) {
    test::TempDir dir;
    image::ImageF band(6, 4, 2);
    for (std::size_t i = 0; i < band.data.size(); ++i) {
        band.data[i] = static_cast<float>(i) * 0.25f - 1.0f;
    }
    const auto path = dir.path() / "aovs.exr";
    auto w = image::openExrRows(path, 6, 4, std::vector<std::string>{"layer0.u", "layer0.I"});
    w->write(band, 0, 1);
    w->write(band, 1, 3);
    w->finish();
    Imf::InputFile in(path.c_str());
    std::vector<float> u(24), intensity(24);
    Imf::FrameBuffer fb;
    fb.insert("layer0.u", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(u.data()), sizeof(float), 6 * sizeof(float)));
    fb.insert("layer0.I",
              Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(intensity.data()), sizeof(float), 6 * sizeof(float)));
    in.setFrameBuffer(fb);
    in.readPixels(0, 3);
    for (std::size_t i = 0; i < 24; ++i) {
        EXPECT_EQ(u[i], band.data[2 * i]);
        EXPECT_EQ(intensity[i], band.data[2 * i + 1]);
    }
    EXPECT_NE(test::errorOf([&] {
                  (void)image::openExrRows(dir.path() / "d.exr", 2, 2, std::vector<std::string>{"a", "a"});
              }).find("distinct"),
              std::string::npos);
}

}  // namespace
}  // namespace primshade
