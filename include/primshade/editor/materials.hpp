// SPEC §4c in the editor: the scene's materials, the style each one uses, and the commands
// that give a material its own style or send it back to the default. Which style the layer
// panel edits is the Document's (layerStyle, editedMaterial); selecting a material in the
// list (editor_ui/material_list.cpp) makes it the style that material uses.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "primshade/core/style.hpp"
#include "primshade/editor/commands.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::editor {

struct MaterialRow {
    std::string name;                      // the mesh's material name
    std::array<float, 3> albedo{1, 1, 1};  // linear RGB: its swatch (materialSwatches)
    bool textured = false;                 // it has a base-colour texture
    int entry = -1;                        // the style.materials entry it uses (materialStyleFor); -1: the default
};

// A swatch of each material of `mesh`: its base-colour factor times the mean of its
// base-colour texture (sRGB-decoded; 1 without one), linear RGB. Vertex colours are per
// point and not in it. Reads every texel: the list computes it once per mesh.
std::vector<std::array<float, 3>> materialSwatches(const geometry::Mesh& mesh);

// The mesh's materials in its order, one row a name (a name the file repeats: its first
// material; empty: the mesh has no named material), each with the
// style entry of `style` whose glob matches its name first and its swatch (`swatches` from
// materialSwatches; white where it has none).
std::vector<MaterialRow> materialRows(const Style& style, const geometry::Mesh& mesh,
                                      const std::vector<std::array<float, 3>>& swatches);

// What the list says of a material's style: "uses the default", "Hair* (in this style)",
// "Skin* (skin.json)".
std::string materialStyleLabel(const Style& style, int entry);

// The material commands (documentCommands registers them): material.edit_default (the
// layer panel edits the top-level style), material.own_style (Document::giveMaterialItsOwnStyle),
// material.use_default (Document::useDefaultStyle).
void addMaterialCommands(Commands& r);

}  // namespace primshade::editor
