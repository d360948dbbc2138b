#include "primshade/core/presets.hpp"

#include <filesystem>
#include <system_error>

#include "primshade/core/style_io.hpp"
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

Style loadStyleOrPreset(const std::string& arg) {
    if (arg.starts_with(kPresetPrefix)) {
        const std::string name = arg.substr(kPresetPrefix.size());
        const auto json = presetStyleJson(name);
        if (!json) {
            std::string names;
            for (const auto& n : presetStyleNames()) {
                names += (names.empty() ? "" : ", ") + n;
            }
            throw UnknownPresetError("unknown preset \"" + name + "\" (presets: " + names + ")");
        }
        return parseStyle(*json, arg);
    }
    std::error_code ec;
    if (!arg.empty() && !std::filesystem::exists(arg, ec) && presetStyleJson(arg)) {
        throw Error(arg + ": no such file (did you mean builtin:" + arg + "?)");
    }
    return loadStyle(arg);
}

}  // namespace primshade
