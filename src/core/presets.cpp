#include "primshade/core/presets.hpp"

#include "src/core/preset_table.hpp"

namespace primshade {

std::optional<std::string_view> presetStyleJson(std::string_view name) {
    for (const auto& entry : detail::presetTable()) {
        if (entry.name == name) {
            return entry.json;
        }
    }
    return std::nullopt;
}

std::vector<std::string> presetStyleNames() {
    std::vector<std::string> names;
    for (const auto& entry : detail::presetTable()) {
        names.emplace_back(entry.name);
    }
    return names;
}

}  // namespace primshade
