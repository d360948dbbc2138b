// Internal helpers shared by the image writers and the OpenEXR code.
#pragma once

#include <ImfCompression.h>

#include <algorithm>
#include <initializer_list>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/image/image.hpp"

namespace primshade::detail {

// The first line of an exception message (OpenEXR's can span several).
inline std::string firstLine(const char* what) {
    std::string s(what != nullptr ? what : "unknown error");
    const auto nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl);
}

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

}  // namespace primshade::detail
