// Float images and the file formats primshade writes and reads (PFM, OpenEXR, PNG).
//
// Memory layout: interleaved channels, row 0 at the top. Encoding is the caller's: PNG
// takes display (sRGB-encoded) values, EXR and PFM take linear light (SPEC §4).
// Writers write exactly the path given (use OutputSet for atomic outputs) and throw Error.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace primshade {

struct ImageF {
    int width = 0;
    int height = 0;
    int channels = 0;          // 1, 3 or 4
    std::vector<float> data;   // width * height * channels

    ImageF() = default;
    ImageF(int w, int h, int c)
        : width(w), height(h), channels(c),
          data(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(c)) {}
    float* row(int y) { return data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * channels; }
    const float* row(int y) const {
        return data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * channels;
    }
};

// PFM: "PF" (3 channels) or "Pf" (1 channel); rows bottom to top in the file; endianness
// from the sign of the scale. Reading checks the header against the limits and the file
// size before allocating.
ImageF readPfm(const std::filesystem::path& path);
void writePfm(const std::filesystem::path& path, const ImageF& image);  // 1 or 3 channels

// OpenEXR, FLOAT channels R G B (A): 3 or 4 channels.
void writeExr(const std::filesystem::path& path, const ImageF& image);

// 8-bit PNG, 3 (RGB) or 4 (RGBA, straight alpha) channels: byte = floor(255 clamp(x,0,1) + 0.5).
void writePng(const std::filesystem::path& path, const ImageF& image);

}  // namespace primshade
