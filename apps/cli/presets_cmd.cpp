// `primshade presets` (the built-in styles, or one's file) and `primshade validate`
// (style files checked, every error listed).
#include <algorithm>
#include <iostream>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"

namespace primshade::cli {

int runValidate(const ValidateArgs& args) {
    int failed = 0;
    for (const std::string& file : args.styles) {
        try {
            (void)loadStyleArg(file);
            std::cout << file << ": ok\n";
        } catch (const StyleError& e) {
            for (const std::string& line : e.errors()) {
                std::cerr << e.file() << ": " << line << "\n";
            }
            ++failed;
        } catch (const UsageError&) {
            throw;
        } catch (const Error& e) {
            std::cerr << e.what() << "\n";
            ++failed;
        }
    }
    return failed > 0 ? 1 : 0;
}

int runPresets(const PresetsArgs& args) {
    if (!args.show.empty()) {
        std::string name = args.show;
        if (name.starts_with(kBuiltin)) {
            name = name.substr(kBuiltin.size());
        }
        const auto json = presetStyleJson(name);
        if (!json) {
            (void)loadStyleArg("builtin:" + name);  // the usage error listing the presets
        }
        std::cout << *json;
        if (!json->ends_with("\n")) {
            std::cout << "\n";
        }
        return 0;
    }
    // One line per preset: its builtin: name, padded, then its description.
    const std::vector<std::string> names = presetStyleNames();
    std::size_t width = 0;
    for (const std::string& name : names) {
        width = std::max(width, name.size());
    }
    for (const std::string& name : names) {
        const Style style = loadStyleArg("builtin:" + name);
        std::cout << "builtin:" << name;
        if (!style.description.empty()) {
            std::cout << std::string(width + 2 - name.size(), ' ') << style.description;
        }
        std::cout << "\n";
    }
    return 0;
}

}  // namespace primshade::cli
