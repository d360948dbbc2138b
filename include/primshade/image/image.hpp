// Float images and the file formats primshade writes and reads (PFM, OpenEXR, PNG).
//
// Memory layout: interleaved channels, row 0 at the top. Encoding is the caller's: PNG
// takes display (sRGB-encoded) values, EXR and PFM take linear light (SPEC §4).
// Writers write exactly the path given (use OutputSet for atomic outputs) and throw Error.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

namespace primshade::image {

struct ImageF {
    int width = 0;
    int height = 0;
    int channels = 0;         // 1, 3 or 4
    std::vector<float> data;  // width * height * channels

    ImageF() = default;
    ImageF(int w, int h, int c)
        : width(w),
          height(h),
          channels(c),
          data(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * static_cast<std::size_t>(c)) {}
    float* row(int y) { return data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * channels; }
    const float* row(int y) const {
        return data.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(width) * channels;
    }
};

// PFM: "PF" (3 channels) or "Pf" (1 channel); rows bottom to top in the file; endianness
// from the sign of the scale. Reading checks the header against the limits and the file
// size before allocating.
// Extra bytes after the pixel data are accepted and ignored (docs/LIMITS.md).
ImageF readPfm(const std::filesystem::path& path);
// Writes little-endian (scale -1), 1 ("Pf") or 3 ("PF") channels.
void writePfm(const std::filesystem::path& path, const ImageF& image);

// A PFM read as one plane per channel: planes[c] holds channel c, width * height floats,
// row 0 at the top. Same checks as readPfm; used for the G-buffer folders (SPEC §7).
struct PlanarImageF {
    int width = 0;
    int height = 0;
    std::vector<std::vector<float>> planes;  // 1 or 3
};
PlanarImageF readPfmPlanar(const std::filesystem::path& path);

// OpenEXR compression for the writers. None is the default: a 1080p RGB FLOAT file writes
// in a few milliseconds, while ZIP/PIZ take tens to hundreds (docs/PERFORMANCE.md).
enum class ExrCompression { None, Zips, Zip, Piz };
struct ExrWriteOptions {
    ExrCompression compression = ExrCompression::None;
};

// OpenEXR, FLOAT channels R G B (A): 3 or 4 channels (1 channel writes "Y").
void writeExr(const std::filesystem::path& path, const ImageF& image);
void writeExr(const std::filesystem::path& path, const ImageF& image, const ExrWriteOptions& options);

// OpenEXR (de)compresses with its own process-wide thread pool, the one piece of global
// state OpenEXR requires. The first EXR read or write sizes it to the hardware concurrency
// unless setExrThreadCount was called first; 0 = everything on the calling thread.
void setExrThreadCount(int threads);
int exrThreadCount();  // the pool size in use (initialising it as above)

// 8-bit PNG, 3 (RGB) or 4 (RGBA, straight alpha) channels (1 = grey):
// byte = floor(255 clamp(x,0,1) + 0.5), NaN -> 0, no dithering.
void writePng(const std::filesystem::path& path, const ImageF& image);

// A picture read back: always 4 channels (RGBA, straight alpha; 1 where the file has none).
struct LoadedImage {
    ImageF image;
    bool linear = false;  // true: linear light (OpenEXR); false: display values (PNG, sRGB-encoded)
};
// Reads a .png (any bit depth and colour type, as 8-bit sRGB values in [0, 1]) or an .exr
// (the first part's R G B or Y channels and A, HALF/FLOAT/UINT read as float; values are
// not checked: NaN and Inf pass through). Sizes are checked against the limits before
// pixels are allocated. Throws Error naming the file.
LoadedImage readImage(const std::filesystem::path& path);

}  // namespace primshade::image
