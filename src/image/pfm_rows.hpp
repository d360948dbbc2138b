// Internal: a PFM file opened for reading rows (pfm.cpp), so that a G-buffer folder can be
// read band by band (gbuffer_read.cpp): the header is parsed and checked against the file's
// length when the file opens, the pixel rows are read later, any of them, any number of times.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace primshade::image::detail {

class PfmFileRows {
public:
    // Opens `path` and checks its header: the errors of readPfm (no such file, not a PFM
    // file, a bad header, sizes beyond the limits, fewer data bytes than the header claims).
    explicit PfmFileRows(const std::filesystem::path& path);
    ~PfmFileRows();
    PfmFileRows(const PfmFileRows&) = delete;
    PfmFileRows& operator=(const PfmFileRows&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }

    // Image rows [top, top + count) (row 0 at the top; the file stores them bottom first),
    // channel c into planes[c] + (y - top) * width(), in parallel blocks of rows.
    void readPlanar(int top, int count, const std::array<float*, 3>& planes) const;
    // The same rows interleaved (width() * channels() floats a row) into `out`.
    void readInterleaved(int top, int count, float* out) const;

private:
    template <class RowFn>
    void forRows(int top, int count, RowFn rowFn) const;

    std::filesystem::path path_;
    int fd_ = -1;
    int width_ = 0, height_ = 0, channels_ = 0;
    bool swap_ = false;  // the file's byte order is not the host's
    std::size_t dataOffset_ = 0;
};

// Gives `v` n zeros, asking Linux for transparent huge pages first (pfm.cpp).
void allocatePlane(std::vector<float>& v, std::size_t n);
// Empties `v` and gives it room for n values (not touched), with the same hint.
void reservePlane(std::vector<float>& v, std::size_t n);

}  // namespace primshade::image::detail
