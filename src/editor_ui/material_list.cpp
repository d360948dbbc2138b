// The material list (panels.hpp; SPEC §4c): the scene's materials, each with a swatch of its
// albedo, its name and the style it uses ("uses the default" or its "materials" entry).
// Selecting a material makes the layer panel edit the style that material uses; the buttons
// run the editor/materials.hpp commands.
#include <imgui.h>

#include <string>

#include "panels.hpp"
#include "primshade/core/color.hpp"
#include "primshade/editor/materials.hpp"

namespace primshade::editor_ui {

void drawMaterialList(EditorContext& ed, MaterialListUi& ui) {
    editor::Document& doc = ed.doc;
    const geometry::Mesh* mesh = doc.mesh();
    if (mesh == nullptr || mesh->materials.empty()) {
        return;
    }
    // One plain material (no textures, colours or factors) and no per-material styles: the
    // list would say nothing the layers do not (and the panel keeps its layout).
    if (mesh->materials.size() == 1 && !mesh->hasAppearance() && doc.style().materials.empty()) {
        return;
    }
    if (ui.mesh != doc.meshRevision()) {
        ui.swatches = editor::materialSwatches(*mesh);
        ui.mesh = doc.meshRevision();
    }
    const std::vector<editor::MaterialRow> rows = editor::materialRows(doc.style(), *mesh, ui.swatches);
    const std::string header = "materials (" + std::to_string(rows.size()) + ")###materials";
    if (!ImGui::CollapsingHeader(header.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        return;
    }
    const int edited = doc.editedMaterial();
    if (ImGui::BeginTable("materials", 3, ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_RowBg,
                          ImVec2(0, std::min(6.0f, static_cast<float>(rows.size())) * ImGui::GetFrameHeight() + 4))) {
        ImGui::TableSetupColumn("swatch", ImGuiTableColumnFlags_WidthFixed, ImGui::GetFrameHeight());
        ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_WidthStretch, 1.0f);
        ImGui::TableSetupColumn("style", ImGuiTableColumnFlags_WidthStretch, 1.2f);
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const editor::MaterialRow& row = rows[i];
            ImGui::PushID(static_cast<int>(i));
            ImGui::TableNextRow();
            ImGui::TableSetColumnIndex(0);
            const ImVec4 swatch(linearToSrgb(row.albedo[0]), linearToSrgb(row.albedo[1]), linearToSrgb(row.albedo[2]),
                                1.0f);
            ImGui::ColorButton("##swatch", swatch, ImGuiColorEditFlags_NoTooltip | ImGuiColorEditFlags_NoPicker);
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip(row.textured ? "its base colour times the mean of its texture" : "its base colour");
            }
            ImGui::TableSetColumnIndex(1);
            const bool selected = doc.selectedMaterial() == row.name;
            if (ImGui::Selectable(row.name.empty() ? "(unnamed)" : row.name.c_str(), selected,
                                  ImGuiSelectableFlags_SpanAllColumns)) {
                doc.selectMaterial(selected ? std::string() : row.name);
            }
            ImGui::TableSetColumnIndex(2);
            const std::string label = editor::materialStyleLabel(doc.style(), row.entry);
            if (row.entry >= 0 && row.entry == edited) {
                ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "%s", label.c_str());
            } else {
                ImGui::TextDisabled("%s", label.c_str());
            }
            ImGui::PopID();
        }
        ImGui::EndTable();
    }
    // What the layer list below edits, and the commands.
    if (edited < 0) {
        ImGui::TextUnformatted("The layers below: the default style.");
    } else {
        ImGui::TextColored(ImVec4(1.0f, 0.85f, 0.4f, 1.0f), "The layers below: the style of %s.",
                           doc.style().materials[static_cast<std::size_t>(edited)].pattern.c_str());
    }
    const auto button = [&](const char* id, const char* text) {
        const editor::Command* c = ed.commands.find(id);
        if (c == nullptr) {
            return;
        }
        ImGui::BeginDisabled(!editor::Commands::enabled(*c, doc));
        if (ImGui::SmallButton(text)) {
            runCommand(ed, *c);
        }
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
            ImGui::SetTooltip("%s", c->help.c_str());
        }
    };
    button("material.own_style", "own style");
    ImGui::SameLine();
    button("material.use_default", "use the default");
    ImGui::SameLine();
    button("material.edit_default", "edit the default");
    ImGui::Separator();
}

}  // namespace primshade::editor_ui
