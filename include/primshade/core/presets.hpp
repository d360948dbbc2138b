// The preset styles shipped in styles/*.json, embedded at build time, so that
// `-s builtin:<name>` works without the source tree.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace primshade {

// The JSON text of preset `name` (the file name without .json), or nullopt.
std::optional<std::string_view> presetStyleJson(std::string_view name);

// Every preset name, sorted.
std::vector<std::string> presetStyleNames();

}  // namespace primshade
