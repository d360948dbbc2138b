// Style files (SPEC §8): strict JSON (RFC 8259, no comments, no duplicate keys), UTF-8,
// versioned. Unknown keys and out-of-domain values are errors that name the JSON path and
// the allowed range; unknown keys also suggest the closest known one ("did you mean").
//
// Round trip: parseStyle(serializeStyle(s)) == s for every valid Style; serializeStyle
// writes every key, defaults included.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "primshade/core/style.hpp"

namespace primshade {

// Parses a style. Throws StyleError listing every problem found (each prefixed with its
// JSON path, e.g. "layers[2].cutoff: 200 is outside [0.01, 180]"). `sourceName` names
// the file in messages.
Style parseStyle(std::string_view text, const std::string& sourceName = "<style>");

// Reads (at most limits::kMaxStyleFileBytes) and parses a style file.
Style loadStyle(const std::filesystem::path& path);

// Pretty-printed JSON with every key, ending in a newline.
std::string serializeStyle(const Style& style);

// Writes serializeStyle(style) atomically (temporary file + rename).
void saveStyle(const Style& style, const std::filesystem::path& path);

}  // namespace primshade
