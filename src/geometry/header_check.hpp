// Internal to primshade::geometry: checks of declared element counts in mesh file headers,
// run before Assimp sees the file, so that a header claiming billions of elements is an
// Error and never an allocation (docs/LIMITS.md, "Meshes").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace primshade::geometry::detail {

// `head`: the first bytes of the file (at most kHeaderScanBytes), `fileSize`: its size in
// bytes, `what`: the file name for messages. Each throws Error("<what>: ...") when the
// declared counts exceed the mesh limits or cannot fit in the file:
// OFF: vertices x 6 + faces x 2 bytes ("0 0 0\n", "0\n") must fit.
// PLY (ascii, binary_little_endian, binary_big_endian): Σ count x minimum bytes per element
//   must fit in the bytes after end_header; minimum per element = Σ property sizes (binary:
//   scalar size, list: its count type's size; ascii: 2 bytes a property), at least 1.
// STL (binary, i.e. not starting with "solid"): 84 + 50 x triangles must fit.
inline constexpr std::size_t kHeaderScanBytes = 1u << 20;
void checkOffHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what);
void checkPlyHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what);
void checkStlHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what);
void checkGlbHeader(std::string_view head, std::uintmax_t fileSize, const std::string& what);

}  // namespace primshade::geometry::detail
