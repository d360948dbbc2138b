// OpenEXR image writing (linear light, FLOAT channels) and the OpenEXR thread pool.
//
// Compression defaults to none: at 1080p a FLOAT RGB file is ~25 MB either way within a
// factor of ~2, and NO_COMPRESSION writes in milliseconds where ZIP/PIZ take 100+ ms on
// two cores (docs/PERFORMANCE.md). Callers that want small files pass ExrWriteOptions.
#include <algorithm>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfThreading.h>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"

namespace primshade {

namespace fs = std::filesystem;

namespace {

// The one-time sizing of OpenEXR's global pool; setExrThreadCount consumes it too so an
// explicit choice is never overridden.
std::once_flag& exrPoolInit() {
    static std::once_flag flag;
    return flag;
}

std::string firstLine(const char* what) {
    std::string s(what != nullptr ? what : "unknown error");
    const auto nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl);
}

Imf::Compression toImf(ExrCompression c) {
    switch (c) {
        case ExrCompression::None: return Imf::NO_COMPRESSION;
        case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
        case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
        case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    }
    return Imf::NO_COMPRESSION;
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
    if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
        throw Error(name + ": OpenEXR output holds 1, 3 or 4 channels, not " + std::to_string(image.channels));
    }
    if (image.width <= 0 || image.height <= 0 ||
        image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
        throw Error(name + ": cannot write an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    }
    static constexpr const char* kRgba[] = {"R", "G", "B", "A"};
    const int threads = exrThreadCount();
    try {
        Imf::Header header(image.width, image.height);
        header.compression() = toImf(options.compression);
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
        throw Error(name + ": cannot write OpenEXR: " + firstLine(e.what()));
    }
}

}  // namespace primshade
