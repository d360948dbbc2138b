// Internal: the generated table behind presets.hpp.
#pragma once

#include <string_view>
#include <vector>

namespace primshade::detail {

struct PresetEntry {
    std::string_view name;
    std::string_view json;
};

const std::vector<PresetEntry>& presetTable();

}  // namespace primshade::detail
