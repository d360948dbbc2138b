// Internal helpers shared by the image writers and the OpenEXR code.
#pragma once

#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"

namespace primshade::image::detail {

// The first line of an exception message (OpenEXR's can span several).
inline std::string firstLine(const char* what) {
    std::string s(what != nullptr ? what : "unknown error");
    const auto nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl);
}

// The 8-bit value of a display value (PNG, JPEG): floor(255 clamp(x, 0, 1) + 0.5), NaN -> 0.
inline std::uint8_t toByte(float x) {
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

// The scanline OpenEXR file of a streaming writer (openExrRows, the G-buffer's row
// writer), filled top to bottom; errors name the user's file.
class ExrScanlines {
public:
    ExrScanlines(const std::filesystem::path& path, const Imf::Header& header, int threads)
        : name_(path.string()), height_(header.dataWindow().max.y - header.dataWindow().min.y + 1) {
        try {
            file_ = std::make_unique<Imf::OutputFile>(path.c_str(), header, threads);
        } catch (const std::exception& e) {
            throw Error(name_ + ": cannot write OpenEXR: " + firstLine(e.what()));
        }
    }

    // The file's next row: the slices of `rows` address it as their first row.
    int next() const { return next_; }
    // Room for `count` more rows before finish().
    bool fits(int count) const { return file_ != nullptr && count >= 0 && next_ + count <= height_; }

    void write(const Imf::FrameBuffer& rows, int count) {
        try {
            file_->setFrameBuffer(rows);
            file_->writePixels(count);
        } catch (const std::exception& e) {
            throw Error(name_ + ": cannot write OpenEXR: " + firstLine(e.what()));
        }
        next_ += count;
    }

    void finish() {
        if (next_ != height_) {
            throw Error(name_ + ": " + std::to_string(next_) + " of " + std::to_string(height_) + " rows written");
        }
        file_.reset();  // writes the offset table and closes the file
    }

private:
    std::string name_;
    int height_;
    std::unique_ptr<Imf::OutputFile> file_;
    int next_ = 0;
};

inline Imf::Compression toImf(ExrCompression c) {
    switch (c) {
        case ExrCompression::None: return Imf::NO_COMPRESSION;
        case ExrCompression::Zips: return Imf::ZIPS_COMPRESSION;
        case ExrCompression::Zip: return Imf::ZIP_COMPRESSION;
        case ExrCompression::Piz: return Imf::PIZ_COMPRESSION;
    }
    return Imf::NO_COMPRESSION;
}

// Throws Error unless `image` is non-empty, consistent and has one of `channels`.
inline void checkWritable(const ImageF& image, const std::string& name, const char* format,
                          std::initializer_list<int> channels) {
    if (std::find(channels.begin(), channels.end(), image.channels) == channels.end()) {
        std::string allowed;  // "1, 3 or 4"
        std::size_t i = 0;
        for (const int c : channels) {
            allowed += (i == 0 ? "" : (i + 1 == channels.size() ? " or " : ", ")) + std::to_string(c);
            ++i;
        }
        throw Error(name + ": " + format + " output holds " + allowed + " channels, not " +
                    std::to_string(image.channels));
    }
    if (image.width <= 0 || image.height <= 0 ||
        image.data.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
        throw Error(name + ": cannot write an empty or inconsistent " + std::to_string(image.width) + "x" +
                    std::to_string(image.height) + " image");
    }
}

}  // namespace primshade::image::detail
