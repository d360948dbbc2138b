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
#include <memory>
#include <string>
#include <vector>

#include <png.h>  // brings setjmp
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

void appendBytes(png_structp png, png_bytep data, png_size_t size) {
    auto* out = static_cast<std::string*>(png_get_io_ptr(png));
    try {
        out->append(reinterpret_cast<const char*>(data), size);
    } catch (...) {
        png_error(png, "out of memory");  // longjmps to encodeRows' setjmp
    }
}

void flushNothing(png_structp /*png*/) {}

// The header both writers write (the same settings, so a streamed file is byte for byte
// the whole-image writer's). libpng may longjmp out of it: call it under the caller's
// setjmp, with no object with a destructor in between.
void writeHeader(png_structp png, png_infop info, int width, int height, int channels) {
    const int colorType = channels == 4   ? PNG_COLOR_TYPE_RGB_ALPHA
                          : channels == 3 ? PNG_COLOR_TYPE_RGB
                                          : PNG_COLOR_TYPE_GRAY;
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, colorType,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 2);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_write_info(png, info);
}

// The libpng calls, C style: on a libpng error control returns here through longjmp, so
// this function holds no object with a destructor (`out` belongs to the caller).
bool encodeRows(png_structp png, png_infop info, const std::uint8_t* bytes, int width, int height, int channels,
                std::string* out) {
    if (setjmp(png_jmpbuf(png)) != 0) {
        return false;
    }
    png_set_write_fn(png, out, appendBytes, flushNothing);
    writeHeader(png, info, width, height, channels);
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

// The streaming writer's libpng calls, C style as encodeRows (no object with a destructor
// here): the header, rows, and the end. Each returns false on a libpng error.
bool startFile(png_structp png, png_infop info, std::FILE* file, int width, int height, int channels) {
    if (setjmp(png_jmpbuf(png)) != 0) {
        return false;
    }
    png_init_io(png, file);
    writeHeader(png, info, width, height, channels);
    return true;
}

bool writeRows(png_structp png, const std::uint8_t* bytes, std::size_t stride, int rows) {
    if (setjmp(png_jmpbuf(png)) != 0) {
        return false;
    }
    for (int y = 0; y < rows; ++y) {
        png_write_row(png, bytes + stride * static_cast<std::size_t>(y));
    }
    return true;
}

bool endFile(png_structp png) {
    if (setjmp(png_jmpbuf(png)) != 0) {
        return false;
    }
    png_write_end(png, nullptr);
    return true;
}

// floor(255 clamp(x) + 0.5) of rows [first, first + count) of `image`, in parallel.
void quantize(const ImageF& image, int first, int count, std::uint8_t* bytes) {
    const std::size_t rowValues = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 8), [&](const tbb::blocked_range<int>& r) {
        for (int y = r.begin(); y < r.end(); ++y) {
            const float* src = image.row(first + y);
            std::uint8_t* dst = bytes + rowValues * static_cast<std::size_t>(y);
            for (std::size_t i = 0; i < rowValues; ++i) {
                dst[i] = detail::toByte(src[i]);
            }
        }
    });
}

class PngRowWriter final : public RowWriter {
public:
    PngRowWriter(const fs::path& path, int width, int height, int channels)
        : name_(path.string()), width_(width), height_(height), channels_(channels) {
        if (channels != 1 && channels != 3 && channels != 4) {
            throw Error(name_ + ": PNG output holds 1, 3 or 4 channels, not " + std::to_string(channels));
        }
        if (width <= 0 || height <= 0) {
            throw Error(name_ + ": cannot write an empty " + std::to_string(width) + "x" + std::to_string(height) +
                        " image");
        }
        file_ = std::fopen(path.c_str(), "wb");
        if (file_ == nullptr) {
            throw Error(name_ + ": cannot write: " + std::strerror(errno));
        }
        png_ = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
        info_ = png_ != nullptr ? png_create_info_struct(png_) : nullptr;
        if (info_ == nullptr || !startFile(png_, info_, file_, width, height, channels)) {
            release();
            throw Error(name_ + ": cannot encode PNG (libpng error)");
        }
    }
    ~PngRowWriter() override { release(); }
    PngRowWriter(const PngRowWriter&) = delete;
    PngRowWriter& operator=(const PngRowWriter&) = delete;

    void write(const ImageF& band, int first, int count) override {
        if (band.width != width_ || band.channels != channels_ || first < 0 || count < 0 ||
            first + count > band.height || next_ + count > height_ || png_ == nullptr) {
            throw Error(name_ + ": rows that do not fit the " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " PNG image");
        }
        const std::size_t stride = static_cast<std::size_t>(width_) * static_cast<std::size_t>(channels_);
        bytes_.resize(stride * static_cast<std::size_t>(count));  // kept from band to band
        quantize(band, first, count, bytes_.data());
        if (!writeRows(png_, bytes_.data(), stride, count)) {
            throw Error(name_ + ": write error (libpng): " + std::strerror(errno));
        }
        next_ += count;
    }

    void finish() override {
        if (next_ != height_) {
            throw Error(name_ + ": " + std::to_string(next_) + " of " + std::to_string(height_) + " rows written");
        }
        const bool ended = png_ != nullptr && endFile(png_);
        png_destroy_write_struct(&png_, &info_);
        std::FILE* f = file_;
        file_ = nullptr;
        const bool closed = std::fclose(f) == 0;
        if (!ended || !closed) {
            throw Error(name_ + ": write error: " + std::strerror(errno));
        }
    }

private:
    void release() {
        if (png_ != nullptr) {
            png_destroy_write_struct(&png_, &info_);
        }
        if (file_ != nullptr) {
            std::fclose(file_);
            file_ = nullptr;
        }
    }
    std::string name_;
    int width_, height_, channels_;
    std::FILE* file_ = nullptr;
    png_structp png_ = nullptr;
    png_infop info_ = nullptr;
    std::vector<std::uint8_t> bytes_;
    int next_ = 0;
};

}  // namespace

std::unique_ptr<RowWriter> openPngRows(const fs::path& path, int width, int height, int channels) {
    return std::make_unique<PngRowWriter>(path, width, height, channels);
}

void writePng(const fs::path& path, const ImageF& image) {
    const std::string name = path.string();
    detail::checkWritable(image, name, "PNG", {1, 3, 4});
    std::vector<std::uint8_t> bytes(image.data.size());
    quantize(image, 0, image.height, bytes.data());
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

}  // namespace primshade::image
