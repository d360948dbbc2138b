// The scene's materials and their styles in the editor (include/primshade/editor/materials.hpp)
// and the Document's material members (document.hpp, "materials").
#include "primshade/editor/materials.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

namespace {

std::array<float, 3> materialAlbedo(const geometry::Mesh& mesh, std::size_t index) {
    const geometry::MeshMaterial& m = mesh.materials[index];
    std::array<double, 3> mean{1, 1, 1};
    const std::int32_t t = m.baseColorTexture;
    if (t >= 0 && static_cast<std::size_t>(t) < mesh.textures.size()) {
        const geometry::MeshTexture& tex = mesh.textures[static_cast<std::size_t>(t)];
        std::array<double, 256> decode{};
        for (int v = 0; v < 256; ++v) {
            decode[static_cast<std::size_t>(v)] = srgbToLinear(static_cast<double>(v) / 255.0);
        }
        std::array<double, 3> sum{0, 0, 0};
        const std::size_t n = tex.rgba.size() / 4;
        for (std::size_t p = 0; p < n; ++p) {
            for (std::size_t c = 0; c < 3; ++c) {
                sum[c] += decode[tex.rgba[4 * p + c]];
            }
        }
        if (n > 0) {
            for (std::size_t c = 0; c < 3; ++c) {
                mean[c] = sum[c] / static_cast<double>(n);
            }
        }
    }
    return {static_cast<float>(mean[0] * m.baseColor[0]), static_cast<float>(mean[1] * m.baseColor[1]),
            static_cast<float>(mean[2] * m.baseColor[2])};
}

}  // namespace

std::vector<std::array<float, 3>> materialSwatches(const geometry::Mesh& mesh) {
    std::vector<std::array<float, 3>> out;
    out.reserve(mesh.materials.size());
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
        out.push_back(materialAlbedo(mesh, i));
    }
    return out;
}

std::vector<MaterialRow> materialRows(const Style& style, const geometry::Mesh& mesh,
                                      const std::vector<std::array<float, 3>>& swatches) {
    std::vector<MaterialRow> rows;
    rows.reserve(mesh.materials.size());
    for (std::size_t i = 0; i < mesh.materials.size(); ++i) {
        const std::string& name = mesh.materials[i].name;
        if (std::any_of(rows.begin(), rows.end(), [&](const MaterialRow& r) { return r.name == name; })) {
            continue;  // styles match names: one row a name (a file may repeat one)
        }
        MaterialRow row;
        row.name = name;
        if (i < swatches.size()) {
            row.albedo = swatches[i];
        }
        row.textured = mesh.materials[i].baseColorTexture >= 0;
        if (const MaterialStyle* m = materialStyleFor(style, row.name)) {
            row.entry = static_cast<int>(m - style.materials.data());
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

std::string materialStyleLabel(const Style& style, int entry) {
    if (entry < 0 || entry >= static_cast<int>(style.materials.size())) {
        return "uses the default";
    }
    const MaterialStyle& m = style.materials[static_cast<std::size_t>(entry)];
    return m.pattern + (m.path.empty() ? " (in this style)" : " (" + m.path + ")");
}

// --- Document's materials --------------------------------------------------------------------

void Document::editMaterialStyle(int entry) {
    if (entry < -1 || entry >= static_cast<int>(style_.materials.size())) {
        throw Error("edit material style: no entry " + std::to_string(entry) + " (the style has " +
                    std::to_string(style_.materials.size()) + ")");
    }
    if (entry == material_) {
        return;
    }
    commit();
    material_ = entry;
    selected_ = -1;
    selectedSet_.clear();
    solo_ = -1;
    clampSelection();
    ++viewRevision_;
}

void Document::selectMaterial(const std::string& name) {
    selectedMaterial_ = name;
    const MaterialStyle* m = name.empty() ? nullptr : materialStyleFor(style_, name);
    editMaterialStyle(m == nullptr ? -1 : static_cast<int>(m - style_.materials.data()));
    ++viewRevision_;
}

bool Document::selectedMaterialUsesDefault() const {
    return !selectedMaterial_.empty() && materialStyleFor(style_, selectedMaterial_) == nullptr;
}

void Document::giveMaterialItsOwnStyle() {
    if (selectedMaterial_.empty()) {
        throw Error("own style: no material is selected");
    }
    if (materialStyleFor(style_, selectedMaterial_) != nullptr) {
        throw Error("own style: " + selectedMaterial_ + " has a style already (" +
                    materialStyleFor(style_, selectedMaterial_)->pattern + ")");
    }
    commit();
    // The top level's look, matched by the material's exact name (a name with * or ? in it
    // matches other names too: a glob has no escape), after the entries there are (none
    // of them matches it, so the order changes nothing for the others).
    editWhole("own style for " + selectedMaterial_, [&](Style& s) {
        MaterialStyle entry;
        entry.pattern = selectedMaterial_;
        entry.style = s;
        entry.style.materials.clear();
        entry.style.name.clear();
        entry.style.description.clear();
        s.materials.push_back(std::move(entry));
    });
    editMaterialStyle(static_cast<int>(style_.materials.size()) - 1);
}

void Document::useDefaultStyle() {
    const MaterialStyle* m = selectedMaterial_.empty() ? nullptr : materialStyleFor(style_, selectedMaterial_);
    if (m == nullptr) {
        throw Error("use the default: " + (selectedMaterial_.empty()
                                               ? std::string("no material is selected")
                                               : selectedMaterial_ + " uses the default style already"));
    }
    const auto index = static_cast<std::ptrdiff_t>(m - style_.materials.data());
    const std::string pattern = m->pattern;
    commit();
    editMaterialStyle(-1);
    editWhole("default style for " + pattern, [&](Style& s) { s.materials.erase(s.materials.begin() + index); });
    // Another entry may match it now.
    selectMaterial(selectedMaterial_);
}

void addMaterialCommands(Commands& r) {
    r.add({.id = "material.edit_default",
           .label = "Edit the default style",
           .help = "the layer panel edits the top-level style (the one materials without their own use)",
           .poll = [](const Document& doc) { return doc.editedMaterial() >= 0; },
           .run = [](Document& doc) { doc.selectMaterial(""); }});
    r.add({.id = "material.own_style",
           .label = "Give the material its own style",
           .help = "the selected material gets a copy of the default style to edit",
           .poll = [](const Document& doc) { return doc.selectedMaterialUsesDefault(); },
           .run = [](Document& doc) { doc.giveMaterialItsOwnStyle(); }});
    r.add(
        {.id = "material.use_default",
         .label = "Use the default style",
         .help = "removes the style the selected material uses (every material it matched)",
         .poll =
             [](const Document& doc) { return !doc.selectedMaterial().empty() && !doc.selectedMaterialUsesDefault(); },
         .run = [](Document& doc) { doc.useDefaultStyle(); }});
}

}  // namespace primshade::editor
