// Style files (SPEC §8), pass 2: the style read from the strict JSON value (pass 1,
// strict_json.cpp), every problem collected as "path: message". docs/STYLE_FORMAT.md
// documents every key; keep the two in step. The layer parameters and enumerations are
// layer_schema.hpp's.
#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/style_io.hpp"
#include "src/core/style_reader.hpp"

namespace primshade {

namespace style_json {

Style parseStyleFrom(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder,
                     bool referenced) {
    ErrorList errors;
    StyleSource source;
    source.folder = folder;
    source.referenced = referenced;
    const json root = readStrictJson(text, sourceName, errors, "materials", &source.materialsOrder);
    StyleReader styleReader(std::move(errors), std::move(source));  // duplicate keys come first
    Style style = styleReader.readStyle(root);
    if (!styleReader.errors().empty()) {
        throw StyleError(sourceName, styleReader.errors().take());
    }
    return style;
}

}  // namespace style_json

Style parseStyle(std::string_view text, const std::string& sourceName) {
    return style_json::parseStyleFrom(text, sourceName, std::filesystem::path("."), false);
}

Style parseStyle(std::string_view text, const std::string& sourceName, const std::filesystem::path& folder) {
    return style_json::parseStyleFrom(text, sourceName, folder, false);
}

Style loadStyle(const std::filesystem::path& path) {
    const std::string bytes = readFileLimited(path, limits::kMaxStyleFileBytes);
    return parseStyle(bytes, path.string(),
                      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
}

}  // namespace primshade
