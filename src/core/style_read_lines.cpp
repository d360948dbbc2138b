// Style files (SPEC §8), pass 2: the top-level "lines" array (SPEC §6b), whose parameters
// are line_schema.hpp's rows. docs/STYLE_FORMAT.md documents every key.
#include <algorithm>
#include <string>
#include <vector>

#include "primshade/core/limits.hpp"
#include "primshade/core/line_schema.hpp"
#include "src/core/style_read_values.hpp"

namespace primshade::style_read {

namespace {

void readLineSet(ValueReader& r, const json& value, const std::string& path, LineSet& set);

}  // namespace

void readLineSets(ValueReader& r, const json& value, const std::string& path, std::vector<LineSet>& out) {
    if (!value.is_array()) {
        r.typeError(value, path, "an array of line sets");
        return;
    }
    if (value.size() > limits::kMaxLineSets) {
        r.error(path, "has " + std::to_string(value.size()) + " line sets, more than the limit of " +
                          std::to_string(limits::kMaxLineSets));
        return;
    }
    out.resize(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) {
        readLineSet(r, value[i], elementPath(path, i), out[i]);
    }
}

namespace {

void readLineSet(ValueReader& r, const json& value, const std::string& path, LineSet& set) {
    if (!r.checkObject(value, path, SchemaObject::LineSet)) {
        return;
    }
    if (const json* v = ValueReader::optionalMember(value, "name")) {
        if (!v->is_string()) {
            r.typeError(*v, memberPath(path, "name"), "a string");
        } else if (v->get_ref<const std::string&>().size() > limits::kMaxNameLength) {
            r.error(memberPath(path, "name"), "the name is " + std::to_string(v->get_ref<const std::string&>().size()) +
                                                  " bytes long, more than the limit of " +
                                                  std::to_string(limits::kMaxNameLength));
        } else {
            set.name = v->get_ref<const std::string&>();
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "enabled")) {
        set.enabled = r.readBool(*v, memberPath(path, "enabled")).value_or(true);
    }
    if (const json* v = ValueReader::optionalMember(value, "kinds")) {
        const std::string kindsPath = memberPath(path, "kinds");
        if (!v->is_array()) {
            r.typeError(*v, kindsPath, "an array of edge kinds (\"silhouette\", \"crease\", ...)");
        } else if (v->empty()) {
            r.error(kindsPath,
                    "needs at least one edge kind (silhouette, crease, border, material, intersection, contour)");
        } else {
            std::vector<LineKind> kinds;
            for (std::size_t k = 0; k < v->size(); ++k) {
                const std::string kindPath = elementPath(kindsPath, k);
                if (auto kind = r.readEnum<LineKind>((*v)[k], kindPath)) {
                    if (std::find(kinds.begin(), kinds.end(), *kind) != kinds.end()) {
                        r.error(kindPath, jsonQuoted(enumName(*kind)) + " is listed twice");
                    } else {
                        kinds.push_back(*kind);
                    }
                }
            }
            set.kinds = std::move(kinds);
        }
    }
    for (const LineParamInfo& p : kLineParams) {
        const json* v = ValueReader::optionalMember(value, p.key);
        if (v == nullptr) {
            continue;
        }
        const std::string paramPath = memberPath(path, p.key);
        if (auto param = r.readParam(*v, paramPath, {p.min, p.max})) {
            if (const Curve* curve = param->curve(); curve != nullptr && curve->driver == Driver::LightFacing) {
                r.error(
                    memberPath(paramPath, "driver"),
                    "\"light_facing\" needs a light, and a line set has none (use depth, facing, time or distance)");
            } else {
                set.*p.member = std::move(*param);
            }
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "width_space")) {
        if (auto e = r.readEnum<WidthSpace>(*v, memberPath(path, "width_space"))) {
            set.widthSpace = *e;
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "color")) {
        if (auto c = r.readColor(*v, memberPath(path, "color"))) {
            set.color = *c;
        }
    }
    if (const json* v = ValueReader::optionalMember(value, "blend")) {
        set.blend = r.readEnum<BlendMode>(*v, memberPath(path, "blend")).value_or(BlendMode::Over);
    }
}

}  // namespace

}  // namespace primshade::style_read
