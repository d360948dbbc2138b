// OpenEXR image writing (linear light, FLOAT channels) and the OpenEXR thread pool.
//
// Compression defaults to none: at 1080p a FLOAT RGB file is ~25 MB either way within a
// factor of ~2, and NO_COMPRESSION writes in milliseconds where ZIP/PIZ take 100+ ms on
// two cores (docs/PERFORMANCE.md). Callers that want small files pass ExrWriteOptions.
#include <algorithm>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfPixelType.h>
#include <ImfThreading.h>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/row_writer.hpp"
#include "src/image/detail.hpp"

namespace primshade::image {

namespace fs = std::filesystem;

namespace {

// The one-time sizing of OpenEXR's global pool; setExrThreadCount consumes it too so an
// explicit choice is never overridden.
std::once_flag& exrPoolInit() {
    static std::once_flag flag;
    return flag;
}

}  // namespace

void setExrThreadCount(int threads) {
    std::call_once(exrPoolInit(), [] {});
    Imf::setGlobalThreadCount(std::max(0, threads));
}

int exrThreadCount() {
    std::call_once(exrPoolInit(), [] {
        Imf::setGlobalThreadCount(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
    });
    return Imf::globalThreadCount();
}

void writeExr(const fs::path& path, const ImageF& image) { writeExr(path, image, ExrWriteOptions{}); }

void writeExr(const fs::path& path, const ImageF& image, const ExrWriteOptions& options) {
    const std::string name = path.string();
    detail::checkWritable(image, name, "OpenEXR", {1, 3, 4});
    static constexpr const char* kRgba[] = {"R", "G", "B", "A"};
    const int threads = exrThreadCount();
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = detail::toImf(options.compression);
        Imf::FrameBuffer fb;
        const std::size_t xStride = sizeof(float) * static_cast<std::size_t>(image.channels);
        const std::size_t yStride = xStride * static_cast<std::size_t>(image.width);
        for (int c = 0; c < image.channels; ++c) {
            const char* channel = image.channels == 1 ? "Y" : kRgba[c];
            header.channels().insert(channel, Imf::Channel(Imf::FLOAT));
            // OpenEXR's Slice takes a non-const pointer but only reads it when writing.
            char* base = const_cast<char*>(reinterpret_cast<const char*>(image.data.data() + c));
            fb.insert(channel, Imf::Slice(Imf::FLOAT, base, xStride, yStride));
        }
        Imf::OutputFile out(path.c_str(), header, threads);
        out.setFrameBuffer(fb);
        out.writePixels(image.height);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(path, ec);
        throw Error(name + ": cannot write OpenEXR: " + detail::firstLine(e.what()));
    }
}

namespace {

// The channel names of an image of 1, 3 or 4 channels: Y, or R G B (A).
std::vector<std::string> defaultChannelNames(int channels) {
    static constexpr const char* kRgba[] = {"R", "G", "B", "A"};
    if (channels == 1) {
        return {"Y"};
    }
    return {kRgba, kRgba + std::clamp(channels, 0, 4)};
}

class ExrRowWriter final : public RowWriter {
public:
    ExrRowWriter(const fs::path& path, int width, int height, std::vector<std::string> names,
                 const ExrWriteOptions& options)
        : name_(path.string()),
          width_(width),
          height_(height),
          channels_(static_cast<int>(names.size())),
          names_(std::move(names)) {
        if (width <= 0 || height <= 0) {
            throw Error(name_ + ": cannot write an empty " + std::to_string(width) + "x" + std::to_string(height) +
                        " image");
        }
        Imf::Header header(width, height);
        header.compression() = detail::toImf(options.compression);
        for (const std::string& n : names_) {
            if (n.empty() || header.channels().findChannel(n) != nullptr) {
                throw Error(name_ + ": OpenEXR channel names must be distinct and not empty (\"" + n + "\")");
            }
            header.channels().insert(n, Imf::Channel(Imf::FLOAT));
        }
        file_.emplace(path, header, exrThreadCount());
    }

    void write(const ImageF& band, int first, int count) override {
        if (band.width != width_ || band.channels != channels_ || first < 0 || first + count > band.height ||
            !file_->fits(count)) {
            throw Error(name_ + ": rows that do not fit the " + std::to_string(width_) + "x" + std::to_string(height_) +
                        " OpenEXR image");
        }
        if (count == 0) {
            return;
        }
        Imf::FrameBuffer fb;
        const std::size_t xStride = sizeof(float) * static_cast<std::size_t>(channels_);
        const std::size_t yStride = xStride * static_cast<std::size_t>(width_);
        for (int c = 0; c < channels_; ++c) {
            // Pixel (0, next) of the file is band row `first`.
            fb.insert(names_[static_cast<std::size_t>(c)],
                      Imf::Slice::Make(Imf::FLOAT, band.row(first) + c, Imath::V2i(0, file_->next()), width_, count,
                                       xStride, yStride));
        }
        file_->write(fb, count);
    }

    void finish() override { file_->finish(); }

private:
    std::string name_;
    int width_, height_, channels_;
    std::vector<std::string> names_;
    std::optional<detail::ExrScanlines> file_;
};

}  // namespace

std::unique_ptr<RowWriter> openExrRows(const fs::path& path, int width, int height, int channels,
                                       const ExrWriteOptions& options) {
    if (channels != 1 && channels != 3 && channels != 4) {
        throw Error(path.string() + ": OpenEXR output holds 1, 3 or 4 channels, not " + std::to_string(channels));
    }
    return std::make_unique<ExrRowWriter>(path, width, height, defaultChannelNames(channels), options);
}

std::unique_ptr<RowWriter> openExrRows(const fs::path& path, int width, int height,
                                       const std::vector<std::string>& channelNames, const ExrWriteOptions& options) {
    if (channelNames.empty()) {
        throw Error(path.string() + ": an OpenEXR file needs at least one channel");
    }
    return std::make_unique<ExrRowWriter>(path, width, height, channelNames, options);
}

}  // namespace primshade::image
