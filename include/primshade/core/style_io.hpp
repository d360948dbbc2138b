// Style files (SPEC §8): strict JSON (RFC 8259, no comments, no duplicate keys), UTF-8,
// versioned. Unknown keys and out-of-domain values are errors that name the JSON path and
// the allowed range; unknown keys also suggest the closest known one ("did you mean").
//
// Round trip: parseStyle(serializeStyle(s)) == s for every valid Style; serializeStyle
// writes every key, defaults included (but "materials" only when there are some, and a
// material style file as its path: read from the same folder, it gives the same value).
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "primshade/core/style.hpp"

namespace primshade {

// Parses a style. Throws StyleError listing every problem found (each prefixed with its
// JSON path, e.g. "layers[2].cutoff: 200 is outside [0.01, 180]"). `sourceName` names
// the file in messages.
// A "materials" entry naming a file (SPEC §4c) is read relative to the current folder here,
// relative to `folder` in the second form; such a file may not have "materials" itself.
// Problems in it are reported at the entry's path ("materials.Skin: in \"skin.json\": ...").
Style parseStyle(std::string_view text, const std::string& sourceName = "<style>");
Style parseStyle(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder);

// Reads (at most limits::kMaxStyleFileBytes) and parses a style file; material style files
// are relative to its folder.
Style loadStyle(const std::filesystem::path& path);

// Pretty-printed JSON with every key, ending in a newline.
std::string serializeStyle(const Style& style);

// Writes serializeStyle(style) atomically (temporary file + rename).
void saveStyle(const Style& style, const std::filesystem::path& path);

// The objects of the style schema (SPEC §8) and the keys each accepts. The parser checks
// every object it reads against one of these (unknown keys are errors), so that a test can
// walk them all: tests/core/schema_test.cpp gives every object an unknown key and every key
// a wrong type. A new object of the format is a new enumerator here.
enum class SchemaObject {
    Style,          // the root
    Curvature,      // "curvature"
    Layer,          // an element of "layers"
    Light,          // a layer's "light"
    Anchor,         // a light's "anchor"
    Curve,          // a parameter given as a curve (SPEC §6)
    Ramp,           // a layer's "ramp" with "stops", or a keyed ramp's key value
    KeyedRamp,      // a layer's "ramp" with "driver" and "keys"
    Stop,           // an element of a ramp's "stops"
    MaterialStyle,  // an inline style of "materials" (SPEC §4c)
    Shadows,        // a light's "shadows" (SPEC §3b)
};
inline constexpr std::size_t kSchemaObjectCount = 11;

// A short name ("layer", "keyed ramp") and the accepted keys, in the writer's order.
std::string_view schemaObjectName(SchemaObject object);
std::span<const std::string_view> schemaKeys(SchemaObject object);

}  // namespace primshade
