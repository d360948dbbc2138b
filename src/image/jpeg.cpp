// 8-bit baseline JPEG through stb_image_write (Debian's libstb): display values quantised
// as PNG's are (detail::toByte), 4:2:0 chroma below quality 90 as stb does. JPEG has no
// alpha: RGBA is composited over black, as videos are. stb encodes a whole image, so the
// row writer keeps the 8-bit pixels (3 bytes a pixel) until finish().
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <stb_image_write.h>

#include "primshade/core/error.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

void checkQuality(const std::string& name, int quality) {
    if (quality < 1 || quality > 100) {
        throw Error(name + ": JPEG quality " + std::to_string(quality) + " is outside 1 to 100");
    }
}

// Rows [first, first + count) of `image` (1, 3 or 4 channels) as 8-bit grey or RGB.
void quantizeRows(const ImageF& image, int first, int count, std::uint8_t* out) {
    const int ch = image.channels;
    const int outCh = ch == 1 ? 1 : 3;
    for (int y = 0; y < count; ++y) {
        const float* src = image.row(first + y);
        std::uint8_t* dst = out + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * outCh;
        for (int x = 0; x < image.width; ++x) {
            const float* px = src + static_cast<std::size_t>(x) * ch;
            const float a = ch == 4 ? px[3] : 1.0f;
            for (int c = 0; c < outCh; ++c) {
                dst[static_cast<std::size_t>(x) * outCh + c] = detail::toByte(ch == 4 ? px[c] * a : px[c]);
            }
        }
    }
}

struct FileSink {
    std::FILE* file = nullptr;
    bool failed = false;
};

void writeToFile(void* context, void* data, int size) {
    auto* sink = static_cast<FileSink*>(context);
    if (!sink->failed &&
        std::fwrite(data, 1, static_cast<std::size_t>(size), sink->file) != static_cast<std::size_t>(size)) {
        sink->failed = true;
    }
}

// Encodes the 8-bit pixels into `path`; removes the file on failure.
void encodeFile(const fs::path& path, const std::vector<std::uint8_t>& bytes, int width, int height, int channels,
                int quality) {
    const std::string name = path.string();
    FileSink sink;
    sink.file = std::fopen(path.c_str(), "wb");
    if (sink.file == nullptr) {
        throw Error(name + ": cannot write: " + std::strerror(errno));
    }
    const int ok = stbi_write_jpg_to_func(writeToFile, &sink, width, height, channels, bytes.data(), quality);
    const int writeErrno = errno;
    const bool closed = std::fclose(sink.file) == 0;
    if (ok == 0 || sink.failed || !closed) {
        std::error_code ec;
        fs::remove(path, ec);
        throw Error(name +
                    (ok == 0 ? ": cannot encode JPEG" : ": write error: " + std::string(std::strerror(writeErrno))));
    }
}

class JpegRowWriter final : public RowWriter {
public:
    JpegRowWriter(const fs::path& path, int width, int height, int channels, int quality)
        : path_(path), name_(path.string()), width_(width), height_(height), channels_(channels), quality_(quality) {
        if (channels != 1 && channels != 3 && channels != 4) {
            throw Error(name_ + ": JPEG output holds 1, 3 or 4 channels, not " + std::to_string(channels));
        }
        if (width <= 0 || height <= 0 || width > 65535 || height > 65535) {
            throw Error(name_ + ": a JPEG image is 1 to 65535 pixels a side, not " + std::to_string(width) + "x" +
                        std::to_string(height));
        }
        checkQuality(name_, quality);
        // Created now, as the other writers do, so a folder that cannot be written fails early.
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (f == nullptr) {
            throw Error(name_ + ": cannot write: " + std::strerror(errno));
        }
        std::fclose(f);
        bytes_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) *
                      static_cast<std::size_t>(outChannels()));
    }

    void write(const ImageF& band, int first, int count) override {
        if (band.width != width_ || band.channels != channels_ || first < 0 || count < 0 ||
            first + count > band.height || next_ + count > height_) {
            throw Error(name_ + ": rows that do not fit the " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " JPEG image");
        }
        quantizeRows(
            band, first, count,
            bytes_.data() + static_cast<std::size_t>(next_) * static_cast<std::size_t>(width_) * outChannels());
        next_ += count;
    }

    void finish() override {
        if (next_ != height_) {
            throw Error(name_ + ": " + std::to_string(next_) + " of " + std::to_string(height_) + " rows written");
        }
        encodeFile(path_, bytes_, width_, height_, outChannels(), quality_);
    }

private:
    int outChannels() const { return channels_ == 1 ? 1 : 3; }
    fs::path path_;
    std::string name_;
    int width_, height_, channels_, quality_;
    std::vector<std::uint8_t> bytes_;
    int next_ = 0;
};

}  // namespace

void writeJpeg(const fs::path& path, const ImageF& image, int quality) {
    const std::string name = path.string();
    detail::checkWritable(image, name, "JPEG", {1, 3, 4});
    checkQuality(name, quality);
    if (image.width > 65535 || image.height > 65535) {
        throw Error(name + ": a JPEG image is at most 65535 pixels a side");
    }
    const int outCh = image.channels == 1 ? 1 : 3;
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                    static_cast<std::size_t>(outCh));
    quantizeRows(image, 0, image.height, bytes.data());
    encodeFile(path, bytes, image.width, image.height, outCh, quality);
}

std::unique_ptr<RowWriter> openJpegRows(const fs::path& path, int width, int height, int channels, int quality) {
    return std::make_unique<JpegRowWriter>(path, width, height, channels, quality);
}

}  // namespace primshade::image
