// 8-bit PNG writing through stb_image_write (display values, SPEC §4):
// byte = floor(255 clamp(x, 0, 1) + 0.5), NaN -> 0, no dithering. The quantisation runs in
// parallel; stb's deflate (its default level) is serial and dominates the time.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <stb_image_write.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"

namespace primshade {

namespace fs = std::filesystem;

namespace {

std::uint8_t toByte(float x) {
    // !(x > 0) also catches NaN.
    if (!(x > 0.0f)) {
        return 0;
    }
    if (x >= 1.0f) {
        return 255;
    }
    // In double, 255 x + 0.5 is exact for every float x, so the floor is the exact one.
    return static_cast<std::uint8_t>(std::floor(255.0 * static_cast<double>(x) + 0.5));
}

void appendBytes(void* context, void* data, int size) {
    auto* out = static_cast<std::string*>(context);
    out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

void writePng(const fs::path& path, const ImageF& image) {
    const std::string name = path.string();
    if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
        throw Error(name + ": PNG output holds 1, 3 or 4 channels, not " + std::to_string(image.channels));
    }
    if (image.width <= 0 || image.height <= 0 ||
        image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
        throw Error(name + ": cannot write an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    }
    std::vector<std::uint8_t> bytes(image.data.size());
    const std::size_t rowValues = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
    tbb::parallel_for(tbb::blocked_range<int>(0, image.height, 8), [&](const tbb::blocked_range<int>& r) {
        for (int y = r.begin(); y < r.end(); ++y) {
            const float* src = image.row(y);
            std::uint8_t* dst = bytes.data() + rowValues * static_cast<std::size_t>(y);
            for (std::size_t i = 0; i < rowValues; ++i) {
                dst[i] = toByte(src[i]);
            }
        }
    });
    std::string encoded;
    encoded.reserve(bytes.size() / 2);
    const int stride = static_cast<int>(rowValues);
    if (stbi_write_png_to_func(appendBytes, &encoded, image.width, image.height, image.channels, bytes.data(),
                               stride) == 0) {
        throw Error(name + ": cannot encode PNG");
    }
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) {
        throw Error(name + ": cannot write: " + std::strerror(errno));
    }
    const bool ok = std::fwrite(encoded.data(), 1, encoded.size(), f) == encoded.size();
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
        std::error_code ec;
        fs::remove(path, ec);
        throw Error(name + ": write error: " + std::strerror(errno));
    }
}

}  // namespace primshade
