// Internal to primshade::image: a walk over the header(s) of an OpenEXR file, run before
// OpenEXR sees the file, so that a header whose sizes or counts cannot be true is an Error
// and never an allocation (docs/LIMITS.md, "OpenEXR header checks"). OpenEXR 3.1 trusts
// them: a 938-byte file whose string attribute declared 1.87 GB made it allocate that much
// before it noticed the end of the file.
#pragma once

#include <filesystem>
#include <string>

namespace primshade::image::detail {

// Walks the file at `path` per the OpenEXR file layout and throws Error("<what>: ...") when
//  - the file ends inside a header, an attribute name or type name is not NUL-terminated
//    within 255 bytes, or an attribute's size is negative or runs past the end of the file;
//  - an attribute's size contradicts its type (a fixed-size type such as box2i or v3f, a
//    channel list that does not end where its size says, a preview image whose pixels do
//    not fill it, a string vector whose strings overrun it): OpenEXR 3.1 reads such values
//    by their type, not their size, and would read the rest of the header out of step;
//  - a part's dataWindow is empty or over kMaxImageSide / kMaxImagePixels (OpenEXR's default
//    header, 64x64, where it has none);
//  - the chunk offset tables (8 bytes a chunk; chunks from the data window, compression and
//    tiles, or chunkCount) do not fit in the bytes after the headers.
// Returns without a word where the file cannot be opened, is under 8 bytes, has no OpenEXR
// magic number or a version OpenEXR refuses: OpenEXR gives its own error before it reads a
// header.
void checkExrHeader(const std::filesystem::path& path, const std::string& what);

}  // namespace primshade::image::detail
