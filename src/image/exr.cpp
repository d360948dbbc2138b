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
#include "src/image/detail.hpp"

namespace primshade {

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

}  // namespace primshade
