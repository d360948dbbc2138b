// The pieces of `primshade export glsl` (internal to primshade::gl): the source text and its
// preprocessor branches, the usage comment and the JSON of the generic variant.
#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>

#include "primshade/gl/export.hpp"

namespace primshade::gl::detail {

// What the host must give for a style (the usage comment's list).
struct ExportNeeds {
    bool time = false, distance = false, depthRange = false, kappa = false, tangents = false;
    bool viewFromWorld = false, viewFromObject = false;
};

// export.glsl with shading.glsl expanded (embedded) and the prelude in place.
std::string exportSource();

// `text` with the conditionals on the names of `managed` resolved (a name is defined when
// in `defined`) and their directive lines removed; conditionals on other names stay as they
// are. Forms: #ifdef X, #ifndef X, #if defined(X), #elif defined(X), #else, #endif. A line
// of an active branch that is exactly a key of `lines` (trimmed) is replaced by its value.
std::string resolveBranches(std::string_view text, const std::set<std::string>& managed,
                            const std::set<std::string>& defined, const std::map<std::string, std::string>& lines);

// `layout(std140, binding = N)` as `layout(std140)` (GLSL ES 3.00 has no binding qualifier).
std::string withoutBindings(std::string_view text);

// `#undef NAME` for every `#define NAME` of `text`, so that the pasted code leaves no macro.
std::string undefines(std::string_view text);

// The comment at the top: entry point, inputs, spaces, units, what the host gives, the
// cost per layer, the warnings.
std::string usageComment(const Style& style, const GlslExportOptions& options, const GlslExport& out,
                         const ExportNeeds& needs);

// The JSON of the generic variant (export.hpp: GlslExport::json).
std::string uniformsJson(const Style& style, const GlslExportOptions& options);

}  // namespace primshade::gl::detail
