// The lines tab (panels.hpp): the style's ink line sets (SPEC §6b; docs/lines.md). A list
// with add and remove (editor/lines.hpp), and for the selected set its kinds, width,
// opacity, taper, crease angle (the rows of core/line_schema.hpp, with their tooltips),
// width space, colour and blend. A parameter given as a curve is shown with its driver and
// left as it is (its keys are edited in the file). The view draws the lines live.
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <string>

#include "panels.hpp"
#include "primshade/core/line_schema.hpp"
#include "primshade/editor/lines.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace {
constexpr auto kBlendNames = enumLabels<BlendMode>();
constexpr auto kWidthSpaceNames = enumLabels<WidthSpace>();

// The slider's range for each row (the file's domain is wider for width).
double sliderMax(const LineParamInfo& p) { return p.id == LineParamId::Width ? 16.0 : p.max; }
}  // namespace

void drawLinesTab(EditorContext& ed, int& selected) {
    editor::Document& doc = ed.doc;
    const std::vector<LineSet>& sets = doc.style().lines;
    if (ImGui::Button("add line set")) {
        selected = static_cast<int>(editor::addLineSet(doc));
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Ink lines over the picture: silhouettes, creases and borders of the mesh.");
    }
    ImGui::SameLine();
    ImGui::BeginDisabled(selected < 0 || selected >= static_cast<int>(sets.size()));
    if (ImGui::Button("remove")) {
        editor::removeLineSet(doc, static_cast<std::size_t>(selected));
        selected = std::min(selected, static_cast<int>(doc.style().lines.size()) - 1);
    }
    ImGui::EndDisabled();
    if (doc.style().lines.empty()) {
        ImGui::TextWrapped("No lines: \"add line set\" draws the model's outline and creases.");
        return;
    }
    for (std::size_t i = 0; i < doc.style().lines.size(); ++i) {
        const LineSet& set = doc.style().lines[i];
        const std::string label = (set.name.empty() ? "(unnamed)" : set.name) + "##lineset" + std::to_string(i);
        if (ImGui::Selectable(label.c_str(), selected == static_cast<int>(i))) {
            selected = static_cast<int>(i);
        }
    }
    if (selected < 0 || selected >= static_cast<int>(doc.style().lines.size())) {
        selected = 0;
    }
    const auto index = static_cast<std::size_t>(selected);
    const LineSet set = doc.style().lines[index];  // a copy: the edits below change the document
    ImGui::Separator();
    std::array<char, 256> name{};
    std::snprintf(name.data(), name.size(), "%s", set.name.c_str());
    const bool renamed = ImGui::InputText("name##lines", name.data(), name.size());
    trackInteraction(doc, "line set name", renamed,
                     [&] { doc.editWhole("line set", [&](Style& s) { s.lines[index].name = name.data(); }); });
    bool enabled = set.enabled;
    if (ImGui::Checkbox("enabled##lines", &enabled)) {
        doc.editWhole(enabled ? "draw line set" : "hide line set", [&](Style& s) { s.lines[index].enabled = enabled; });
    }
    ImGui::TextUnformatted("kinds");
    // The checkboxes wrap onto more rows where the panel is too narrow for all six.
    const ImGuiStyle& look = ImGui::GetStyle();
    const float right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (const auto& entry : enumNames<LineKind>()) {
        bool on = set.has(entry.value);
        const float width = ImGui::GetFrameHeight() + look.ItemInnerSpacing.x + ImGui::CalcTextSize(entry.label).x;
        if (ImGui::GetItemRectMax().x + look.ItemSpacing.x + width <= right) {
            ImGui::SameLine();
        }
        if (ImGui::Checkbox(entry.label, &on)) {
            editor::setLineKind(doc, index, entry.value, on);
        }
    }
    for (const LineParamInfo& p : kLineParams) {
        const Param& param = set.*p.member;
        if (const Curve* curve = param.curve()) {
            ImGui::Text("%s: a curve over %s (%zu keys; edit it in the file)", p.label, enumName(curve->driver),
                        curve->keys.size());
            continue;
        }
        double value = param.constant();
        const std::string format = std::string("%.2f") + (std::string(p.unit).empty() ? "" : " ") + p.unit;
        const std::string label = std::string(p.label) + "##lines";
        editSlider(doc, p.label, label.c_str(), &value, p.min, sliderMax(p), format.c_str(), 0, [&](double v) {
            doc.editWhole("line set", [&](Style& s) { s.lines[index].*p.member = Param(v); });
        });
        sliderTooltip(p.help);
    }
    int space = static_cast<int>(set.widthSpace);
    if (ImGui::Combo("width space", &space, kWidthSpaceNames.data(), static_cast<int>(kWidthSpaceNames.size()))) {
        doc.editWhole("line width space",
                      [&](Style& s) { s.lines[index].widthSpace = static_cast<WidthSpace>(space); });
    }
    float color[3] = {static_cast<float>(set.color.r), static_cast<float>(set.color.g),
                      static_cast<float>(set.color.b)};
    const bool recoloured = ImGui::ColorEdit3("colour##lines", color);
    trackInteraction(doc, "line colour", recoloured, [&] {
        doc.editWhole("line set", [&](Style& s) { s.lines[index].color = pickedColor(color[0], color[1], color[2]); });
    });
    int blend = static_cast<int>(set.blend);
    if (ImGui::Combo("blend##lines", &blend, kBlendNames.data(), static_cast<int>(kBlendNames.size()))) {
        doc.editWhole("line blend", [&](Style& s) { s.lines[index].blend = static_cast<BlendMode>(blend); });
    }
}

}  // namespace primshade::editor_ui
