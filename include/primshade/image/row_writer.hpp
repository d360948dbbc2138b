// Image files written a band of rows at a time, top to bottom, so that a large image is
// never held whole in memory (`primshade render` of an 8K frame: docs/PERFORMANCE.md).
// The files are byte for byte those of writePng, writeExr, writePfm and writeGBufferExr
// for the same pixels.
//
// Writers write exactly the path given (use OutputSet for atomic outputs) and throw Error
// naming it. A writer destroyed before finish() closes its file, incomplete: the caller
// removes it (OutputSet does).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade::image {

class RowWriter {
public:
    virtual ~RowWriter() = default;
    RowWriter() = default;
    RowWriter(const RowWriter&) = delete;
    RowWriter& operator=(const RowWriter&) = delete;

    // The next `count` rows of the file: rows [first, first + count) of `band`, which has
    // the file's width and channels. Throws Error beyond the file's height.
    virtual void write(const ImageF& band, int first, int count) = 0;
    // Completes the file after its last row; throws Error when rows are missing.
    virtual void finish() = 0;
};

// 8-bit PNG of display values (as writePng): 1, 3 or 4 channels.
std::unique_ptr<RowWriter> openPngRows(const std::filesystem::path& path, int width, int height, int channels);
// OpenEXR, FLOAT channels (as writeExr): 1, 3 or 4 channels; a scanline file.
std::unique_ptr<RowWriter> openExrRows(const std::filesystem::path& path, int width, int height, int channels,
                                       const ExrWriteOptions& options = {});
// OpenEXR with one FLOAT channel per name, in the band's channel order (a band has
// channelNames.size() channels): a multilayer file when the names are "layer.channel"
// (the AOVs' layer0.u, layer0.I). Names must be distinct.
std::unique_ptr<RowWriter> openExrRows(const std::filesystem::path& path, int width, int height,
                                       const std::vector<std::string>& channelNames,
                                       const ExrWriteOptions& options = {});
// PFM (as writePfm): 1 or 3 channels. PFM stores rows bottom to top, so each band is
// written at its place in the file.
std::unique_ptr<RowWriter> openPfmRows(const std::filesystem::path& path, int width, int height, int channels);

class GBufferRowWriter {
public:
    virtual ~GBufferRowWriter() = default;
    GBufferRowWriter() = default;
    GBufferRowWriter(const GBufferRowWriter&) = delete;
    GBufferRowWriter& operator=(const GBufferRowWriter&) = delete;

    // Rows [first, first + count) of `band`: the planes and width the writer was opened with.
    virtual void write(const GBuffer& band, int first, int count) = 0;
    virtual void finish() = 0;
};

// An EXR G-buffer (as writeGBufferExr) of width x height with the planes present in
// `layout` and its header attributes; `layout`'s own size does not matter (a band).
std::unique_ptr<GBufferRowWriter> openGBufferExrRows(const std::filesystem::path& path, int width, int height,
                                                     const GBuffer& layout, const ExrWriteOptions& options = {});

}  // namespace primshade::image
