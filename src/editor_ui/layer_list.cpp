// The "shading layers" window (panels.hpp): the layer list (add, duplicate, delete, copy
// and paste the colours, edit all selected; per layer: enabled, solo, name, blend mode,
// opacity) and the selected layer's tabs. Plain labels; the prototype's names ("copy col",
// "modif all", "S") are in the tooltips.
#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/layer_schema.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

using editor::ModifyMode;
using editor::ParamId;

namespace {

constexpr auto kBlendNames = enumLabels<BlendMode>();  // layer_schema.hpp

void drawLayerList(EditorContext& ed, LayerPanelUi& ui) {
    editor::Document& doc = ed.doc;
    const auto& layers = doc.layerStyle().layers;
    if (ImGui::Button("add")) {
        try {
            doc.addLayer();
            ed.status.info("added " + doc.layerStyle().layers[static_cast<std::size_t>(doc.selected())].name + ": " +
                           editor::newLayerDescription());
        } catch (const Error& e) {
            ed.status.error(e.what());
        }
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "A new layer above the selected one: a white light from where the camera looks now\n"
            "(fixed in the scene). Over other layers it is blended with screen at opacity 0.5,\n"
            "so the layers below still show through.");
    }
    ImGui::SameLine();
    if (ImGui::Button("duplicate") && doc.selected() >= 0) {
        try {
            doc.duplicateLayer(doc.selected());
        } catch (const Error& e) {
            ed.status.error(e.what());
        }
    }
    ImGui::SameLine();
    if (ImGui::Button("delete") && doc.selected() >= 0) {
        doc.deleteLayer(doc.selected());
    }
    ImGui::SameLine();
    if (ImGui::Button("copy colours") && doc.selected() >= 0) {
        doc.copyRamp();
        ed.status.info("copied the colour profile of " +
                       doc.layerStyle().layers[static_cast<std::size_t>(doc.selected())].name);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Copy the selected layer's colour profile (ramp, offset, slope): \"copy col\".");
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(!doc.hasCopiedRamp());
    if (ImGui::Button("paste colours")) {
        doc.pasteRamp();
    }
    ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
        ImGui::SetTooltip("Paste the copied colour profile onto every selected layer (Ctrl+click to select several).");
    }
    ImGui::Checkbox("Edit all selected", &ed.modify.all);
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(ed.modify.mode == ModifyMode::Set
                              ? "\"modif all\": while on, a parameter edited on the selected layer is SET to the\n"
                                "same value on every selected layer (Ctrl+click layers to select several)."
                              : "\"modif all\": while on, a parameter edited on the selected layer changes every\n"
                                "selected layer by the same amount: the change is ADDED to each layer's own value.");
    }
    ImGui::SameLine();
    int mode = ed.modify.mode == ModifyMode::Set ? 0 : 1;
    ImGui::SetNextItemWidth(120);
    if (ImGui::Combo("##modifymode", &mode, "set value\0add change\0")) {
        ed.modify.mode = mode == 0 ? ModifyMode::Set : ModifyMode::Add;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "set value: the other selected layers get the same value.\n"
            "add change: they get the same change, added to their own value.");
    }

    ImGui::BeginChild("layer list", ImVec2(0, std::min(34.0f * static_cast<float>(layers.size()) + 8.0f, 250.0f)),
                      true);
    // Top of the list = top of the stack (the last layer).
    for (int row = 0; row < static_cast<int>(layers.size()); ++row) {
        const int i = static_cast<int>(layers.size()) - 1 - row;
        const Layer& L = layers[static_cast<std::size_t>(i)];
        ImGui::PushID(i);
        bool enabled = L.enabled;
        if (ImGui::Checkbox("##enabled", &enabled)) {
            doc.setLayerEnabled(i, enabled);
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Show or hide this layer.");
        }
        ImGui::SameLine();
        bool withView = doc.movesWithView(i);
        if (ImGui::Checkbox("##view", &withView)) {
            doc.setMovesWithView(i, withView);
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Moves with the view (specularity 1: a highlight) or, off, with the light (0).%s%s",
                              L.description.empty() ? "" : "\n", L.description.c_str());
        }
        ImGui::SameLine();
        const bool solo = doc.solo() == i;
        if (solo) {
            ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.8f, 0.55f, 0.1f, 1.0f));
        }
        if (ImGui::SmallButton("solo")) {
            doc.setSolo(i);
        }
        if (solo) {
            ImGui::PopStyleColor();
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Solo (\"S\"): show only this layer in the view (not saved).");
        }
        ImGui::SameLine();
        if (ui.renaming == i) {
            ImGui::SetNextItemWidth(130);
            ImGui::SetKeyboardFocusHere();
            if (ImGui::InputText("##rename", ui.renameBuf.data(), ui.renameBuf.size(),
                                 ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll)) {
                doc.renameLayer(i, ui.renameBuf.data());  // one undo step
                ui.renaming = -1;
            } else if (ImGui::IsItemDeactivated()) {
                ui.renaming = -1;
            }
        } else {
            const std::string label = (L.name.empty() ? std::string("(unnamed)") : L.name) + "##name";
            if (ImGui::Selectable(label.c_str(), doc.isSelected(i), ImGuiSelectableFlags_AllowDoubleClick,
                                  ImVec2(130, 0))) {
                doc.select(i, ImGui::GetIO().KeyCtrl);
                if (ImGui::IsMouseDoubleClicked(0)) {
                    ui.renaming = i;
                    std::snprintf(ui.renameBuf.data(), ui.renameBuf.size(), "%s", L.name.c_str());
                }
            }
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip(
                    "Click to select, Ctrl+click to add to the selection, double-click to rename,\n"
                    "drag to reorder (top of the list = drawn last).");
            }
            if (ImGui::BeginDragDropSource()) {
                ImGui::SetDragDropPayload("PRIMSHADE_LAYER", &i, sizeof i);
                ImGui::Text("move %s", L.name.c_str());
                ImGui::EndDragDropSource();
            }
            if (ImGui::BeginDragDropTarget()) {
                if (const ImGuiPayload* p = ImGui::AcceptDragDropPayload("PRIMSHADE_LAYER")) {
                    int from = 0;
                    std::memcpy(&from, p->Data, sizeof from);
                    doc.moveLayer(from, i);
                }
                ImGui::EndDragDropTarget();
            }
        }
        ImGui::SameLine();
        int blend = static_cast<int>(L.blend);
        ImGui::SetNextItemWidth(82);
        if (ImGui::Combo("##blend", &blend, kBlendNames.data(), static_cast<int>(kBlendNames.size()))) {
            doc.edit("blend mode",
                     [&](Style& s) { s.layers[static_cast<std::size_t>(i)].blend = static_cast<BlendMode>(blend); });
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("How this layer's colour combines with the layers below.");
        }
        ImGui::SameLine();
        if (L.opacity.isConstant()) {
            double op = L.opacity.constant();
            ImGui::SetNextItemWidth(-1);
            const bool changed = valueSlider("##opacity", &op, 0.0, 1.0, "%.2f");
            if (ImGui::IsItemActivated() || (changed && doc.selected() != i)) {
                // The row's layer is the one edited (with "Edit all selected": the others too).
                if (ed.modify.all && doc.isSelected(i)) {
                    doc.activate(i);  // the selection stays: every selected layer changes
                } else {
                    doc.select(i);
                }
            }
            trackInteraction(doc, "set opacity", changed,
                             [&] { doc.setParam(ParamId::Opacity, op, ed.modify.all, ed.modify.mode); });
            sliderTooltip(editor::paramInfo(ParamId::Opacity).help);
        } else {
            ImGui::TextDisabled("opacity: curve");
        }
        ImGui::PopID();
    }
    ImGui::EndChild();
}

}  // namespace

void drawLayerPanel(EditorContext& ed, LayerPanelUi& ui) {
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(vp->WorkPos);
    ImGui::SetNextWindowSize(ImVec2(kPanelWidth, vp->WorkSize.y));
    ImGui::Begin("shading layers", nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    drawMaterialList(ed, ui.materials);
    drawLayerList(ed, ui);
    ImGui::Separator();
    const int sel = ed.doc.selected();
    if (sel >= 0 && sel < static_cast<int>(ed.doc.layerStyle().layers.size())) {
        // A copy: the tabs' edits change the document while they draw.
        const Layer layer = ed.doc.layerStyle().layers[static_cast<std::size_t>(sel)];
        if (ImGui::BeginTabBar("layer tabs")) {
            const auto tab = [&](const char* name) {
                const bool select = ui.selectTab == name;
                return ImGui::BeginTabItem(name, nullptr, select ? ImGuiTabItemFlags_SetSelected : 0);
            };
            if (tab("profile")) {
                drawProfileTab(ed, layer);
                ImGui::EndTabItem();
            }
            if (tab("color")) {
                drawColorTab(ed, ui.selectedStop);
                ImGui::EndTabItem();
            }
            if (tab("light")) {
                drawLightTab(ed, layer);
                ImGui::EndTabItem();
            }
            if (tab("style")) {
                drawStyleTab(ed);
                ImGui::EndTabItem();
            }
            ui.selectTab.clear();
            ImGui::EndTabBar();
        }
    } else {
        ImGui::TextWrapped("No layer: press \"add\" to make one.");
        drawStyleTab(ed);
    }
    ImGui::End();
}

}  // namespace primshade::editor_ui
