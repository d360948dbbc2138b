// 8-bit PNG writing through libpng (display values, SPEC §4):
// byte = floor(255 clamp(x, 0, 1) + 0.5), NaN -> 0, no dithering. The quantisation runs in
// parallel; deflate is serial, so it runs at a fast level with the "up" filter, which
// suits flat-shaded illustration well (stb's default level took ~5x longer for files
// about as small).
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <png.h>  // brings setjmp
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"
#include "src/image/detail.hpp"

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

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
    auto* out = static_cast<std::string*>(png_get_io_ptr(png));
    try {
        out->append(reinterpret_cast<const char*>(data), size);
    } catch (...) {
        png_error(png, "out of memory");  // longjmps to encodeRows' setjmp
    }
}

void flushNothing(png_structp /*png*/) {}

// The libpng calls, C style: on a libpng error control returns here through longjmp, so
// this function holds no object with a destructor (`out` belongs to the caller).
bool encodeRows(png_structp png, png_infop info, const std::uint8_t* bytes, int width, int height, int channels,
                std::string* out) {
    if (setjmp(png_jmpbuf(png)) != 0) {
        return false;
    }
    png_set_write_fn(png, out, appendBytes, flushNothing);
    const int colorType = channels == 4   ? PNG_COLOR_TYPE_RGB_ALPHA
                          : channels == 3 ? PNG_COLOR_TYPE_RGB
                                          : PNG_COLOR_TYPE_GRAY;
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, colorType,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 2);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
    const std::size_t stride = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
    for (int y = 0; y < height; ++y) {
        png_write_row(png, bytes + stride * static_cast<std::size_t>(y));
    }
    png_write_end(png, nullptr);
    return true;
}

// Encodes 8-bit rows (row 0 at the top) as a PNG in memory. Throws Error.
std::string encodePng(const std::uint8_t* bytes, int width, int height, int channels) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
    std::string out;
    out.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) / 4);
    const bool ok = info != nullptr && encodeRows(png, info, bytes, width, height, channels, &out);
    png_destroy_write_struct(&png, &info);
    if (!ok) {
        throw Error("cannot encode PNG (libpng error)");
    }
    return out;
}

}  // namespace

void writePng(const fs::path& path, const ImageF& image) {
    const std::string name = path.string();
    detail::checkWritable(image, name, "PNG", {1, 3, 4});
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
    try {
        encoded = encodePng(bytes.data(), image.width, image.height, image.channels);
    } catch (const Error& e) {
        throw Error(name + ": " + e.what());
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
