// The editor's line-set commands (include/primshade/editor/lines.hpp).
#include "primshade/editor/lines.hpp"

#include <algorithm>
#include <string>

#include "primshade/core/line_schema.hpp"

namespace primshade::editor {

std::size_t addLineSet(Document& doc) {
    const std::size_t index = doc.style().lines.size();
    doc.editWhole("add line set", [&](Style& s) {
        LineSet set;
        set.name = "lines " + std::to_string(index + 1);
        set.kinds = {LineKind::Silhouette, LineKind::Crease, LineKind::Border};
        s.lines.push_back(std::move(set));
    });
    return index;
}

bool removeLineSet(Document& doc, std::size_t index) {
    if (index >= doc.style().lines.size()) {
        return false;
    }
    doc.editWhole("remove line set",
                  [&](Style& s) { s.lines.erase(s.lines.begin() + static_cast<std::ptrdiff_t>(index)); });
    return true;
}

bool setLineKind(Document& doc, std::size_t index, LineKind kind, bool on) {
    if (index >= doc.style().lines.size()) {
        return false;
    }
    const LineSet& set = doc.style().lines[index];
    if (set.has(kind) == on) {
        return true;
    }
    if (!on && set.kinds.size() == 1) {
        return false;
    }
    doc.editWhole(std::string(on ? "draw " : "no ") + enumName(kind) + " lines", [&](Style& s) {
        std::vector<LineKind> kinds;
        for (const auto& entry : enumNames<LineKind>()) {
            const bool keep = entry.value == kind ? on : s.lines[index].has(entry.value);
            if (keep) {
                kinds.push_back(entry.value);
            }
        }
        s.lines[index].kinds = std::move(kinds);
    });
    return true;
}

}  // namespace primshade::editor
