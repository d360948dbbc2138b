// Style files (SPEC §8), pass 2: the top-level "lines" array (SPEC §6b), whose parameters
// are line_schema.hpp's rows. docs/STYLE_FORMAT.md documents every key.
#include <algorithm>
#include <string>
#include <vector>

#include "primshade/core/limits.hpp"
#include "primshade/core/line_schema.hpp"
#include "src/core/style_reader.hpp"

namespace primshade::style_json {

void StyleReader::readLineSets(const json& value, const std::string& path, std::vector<LineSet>& out) {
    if (!value.is_array()) {
        typeError(value, path, "an array of line sets");
        return;
    }
    if (value.size() > limits::kMaxLineSets) {
        error(path, "has " + std::to_string(value.size()) + " line sets, more than the limit of " +
                        std::to_string(limits::kMaxLineSets));
        return;
    }
    out.resize(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
        readLineSet(value[i], elementPath(path, i), out[i]);
    }
}

void StyleReader::readLineSet(const json& value, const std::string& path, LineSet& set) {
    if (!checkObject(value, path, SchemaObject::LineSet)) {
        return;
    }
    if (const json* v = optionalMember(value, "name")) {
        readName(*v, memberPath(path, "name"), set.name);
    }
    if (const json* v = optionalMember(value, "enabled")) {
        set.enabled = readBool(*v, memberPath(path, "enabled")).value_or(true);
    }
    if (const json* v = optionalMember(value, "kinds")) {
        const std::string kindsPath = memberPath(path, "kinds");
        if (!v->is_array()) {
            typeError(*v, kindsPath, "an array of edge kinds (\"silhouette\", \"crease\", ...)");
        } else if (v->empty()) {
            error(kindsPath,
                  "needs at least one edge kind (silhouette, crease, border, material, intersection, contour)");
        } else {
            std::vector<LineKind> kinds;
            for (std::size_t k = 0; k < v->size(); ++k) {
                const std::string kindPath = elementPath(kindsPath, k);
                if (auto kind = readEnum<LineKind>((*v)[k], kindPath)) {
                    if (std::find(kinds.begin(), kinds.end(), *kind) != kinds.end()) {
                        error(kindPath, jsonQuoted(enumName(*kind)) + " is listed twice");
                    } else {
                        kinds.push_back(*kind);
                    }
                }
            }
            set.kinds = std::move(kinds);
        }
    }
    for (const LineParamInfo& p : kLineParams) {
        const json* v = optionalMember(value, p.key);
        if (v == nullptr) {
            continue;
        }
        const std::string paramPath = memberPath(path, p.key);
        if (auto param = readParam(*v, paramPath, {p.min, p.max})) {
            if (const Curve* curve = param->curve(); curve != nullptr && curve->driver == Driver::LightFacing) {
                error(memberPath(paramPath, "driver"),
                      "\"light_facing\" needs a light, and a line set has none (use depth, facing, time or distance)");
            } else {
                set.*p.member = std::move(*param);
            }
        }
    }
    if (const json* v = optionalMember(value, "width_space")) {
        if (auto e = readEnum<WidthSpace>(*v, memberPath(path, "width_space"))) {
            set.widthSpace = *e;
        }
    }
    if (const json* v = optionalMember(value, "color")) {
        if (auto c = readColor(*v, memberPath(path, "color"))) {
            set.color = *c;
        }
    }
    if (const json* v = optionalMember(value, "blend")) {
        set.blend = readEnum<BlendMode>(*v, memberPath(path, "blend")).value_or(BlendMode::Over);
    }
}

}  // namespace primshade::style_json
