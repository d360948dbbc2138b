// The preset styles shipped in styles/*.json, embedded at build time, so that
// `-s builtin:<name>` works without the source tree.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/style.hpp"

namespace primshade {

// "builtin:" + a preset name: how every front-end names a preset instead of a file.
inline constexpr std::string_view kPresetPrefix = "builtin:";

// The JSON text of preset `name` (the file name without .json), or nullopt.
std::optional<std::string_view> presetStyleJson(std::string_view name);

// Every preset name, sorted.
std::vector<std::string> presetStyleNames();

// "builtin:<name>" that names no preset (a front-end's misuse: the CLI's exit 2). The
// message lists the presets.
class UnknownPresetError : public Error {
public:
    using Error::Error;
};

// The style an argument names, as the CLI's `-s`, Python's Style.load and the editor's
// open take it: "builtin:<preset>" (parsed with that name as its source), else a style
// file (loadStyle). A file that does not exist but is a preset's name says so ("did you
// mean builtin:comic?"). Throws UnknownPresetError, StyleError or Error.
Style loadStyleOrPreset(const std::string& arg);

}  // namespace primshade
