// PNG writing: the exact quantisation of SPEC §4, channels, alpha.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <stb_image.h>

#include "image_test_util.hpp"
#include "primshade/image/image.hpp"

namespace primshade {
namespace {

using test::TempDir;

// floor(255 clamp(x, 0, 1) + 0.5) in long double, NaN -> 0 (SPEC §4).
int expectedByte(float x) {
    if (std::isnan(x)) {
        return 0;
    }
    const long double c = std::min(1.0L, std::max(0.0L, static_cast<long double>(x)));
    return static_cast<int>(std::floor(255.0L * c + 0.5L));
}

struct Decoded {
    int w = 0, h = 0, c = 0;
    std::vector<std::uint8_t> bytes;
};

Decoded decode(const std::filesystem::path& p) {
    Decoded d;
    stbi_uc* data = stbi_load(p.c_str(), &d.w, &d.h, &d.c, 0);
    EXPECT_NE(data, nullptr) << p;
    if (data != nullptr) {
        d.bytes.assign(
            data, data + static_cast<std::size_t>(d.w) * static_cast<std::size_t>(d.h) * static_cast<std::size_t>(d.c));
        stbi_image_free(data);
    }
    return d;
}

// Values around every rounding boundary (k + 0.5) / 255, plus the special cases.
std::vector<float> testValues() {
    std::vector<float> v = {0.0f,
                            -0.0f,
                            -1.0f,
                            1.0f,
                            1.0001f,
                            2.0f,
                            1e30f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::denorm_min()};
    for (int k = 0; k < 255; ++k) {
        const float b = static_cast<float>((k + 0.5) / 255.0);
        v.push_back(std::nextafter(b, 0.0f));
        v.push_back(b);
        v.push_back(std::nextafter(b, 1.0f));
        v.push_back(static_cast<float>(k) / 255.0f);
    }
    while (v.size() % 3 != 0) {
        v.push_back(0.5f);
    }
    return v;
}

TEST(Png, BytesAreExactlyFloor255XPlusHalf) {
    TempDir dir;
    const std::vector<float> values = testValues();
    image::ImageF img(static_cast<int>(values.size() / 3), 1, 3);
    img.data = values;
    image::writePng(dir / "q.png", img);
    const Decoded d = decode(dir / "q.png");
    ASSERT_EQ(d.w, img.width);
    ASSERT_EQ(d.h, 1);
    ASSERT_EQ(d.c, 3);
    for (std::size_t i = 0; i < values.size(); ++i) {
        ASSERT_EQ(static_cast<int>(d.bytes[i]), expectedByte(values[i])) << "x = " << values[i] << " at " << i;
    }
}

TEST(Png, RgbaKeepsStraightAlphaAndRowOrder) {
    TempDir dir;
    image::ImageF img(3, 2, 4);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 3; ++x) {
            float* p = img.row(y) + x * 4;
            p[0] = 1.0f;
            p[1] = 0.5f;
            p[2] = static_cast<float>(y);
            p[3] = static_cast<float>(x) / 2.0f;  // 0, 0.5, 1
        }
    }
    image::writePng(dir / "a.png", img);
    const Decoded d = decode(dir / "a.png");
    ASSERT_EQ(d.c, 4);
    ASSERT_EQ(d.w, 3);
    ASSERT_EQ(d.h, 2);
    // Row 0 at the top; colour is not premultiplied.
    EXPECT_EQ(d.bytes[0], 255);
    EXPECT_EQ(d.bytes[1], 128);
    EXPECT_EQ(d.bytes[2], 0);
    EXPECT_EQ(d.bytes[3], 0);
    EXPECT_EQ(d.bytes[4 + 3], 128);
    EXPECT_EQ(d.bytes[(3 + 2) * 4 + 2], 255);
    EXPECT_EQ(d.bytes[(3 + 2) * 4 + 3], 255);
}

TEST(Png, GreyAndLargerImage) {
    TempDir dir;
    image::ImageF img(300, 70, 1);
    for (std::size_t i = 0; i < img.data.size(); ++i) {
        img.data[i] = static_cast<float>(i % 511) / 510.0f;
    }
    image::writePng(dir / "g.png", img);
    const Decoded d = decode(dir / "g.png");
    ASSERT_EQ(d.c, 1);
    ASSERT_EQ(d.bytes.size(), img.data.size());
    for (std::size_t i = 0; i < img.data.size(); ++i) {
        ASSERT_EQ(static_cast<int>(d.bytes[i]), expectedByte(img.data[i]));
    }
}

TEST(Png, WriteErrors) {
    TempDir dir;
    EXPECT_ERROR_CONTAINS(image::writePng(dir / "a.png", image::ImageF(2, 2, 2)), "1, 3 or 4 channels, not 2");
    EXPECT_ERROR_CONTAINS(image::writePng(dir / "a.png", image::ImageF(0, 0, 3)), "empty");
    EXPECT_ERROR_CONTAINS(image::writePng(dir / "no/such/a.png", image::ImageF(2, 2, 3)), "a.png: cannot write");
}

}  // namespace
}  // namespace primshade
