// The style tab (panels.hpp): what belongs to the whole style (its name and description,
// background, base colour, blend space, curvature source and scale). Plain labels; the
// prototype's names ("bg col", "trans bg") are in the tooltips.
#include <imgui.h>

#include <array>
#include <cstdio>

#include "panels.hpp"
#include "primshade/core/layer_schema.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace {
constexpr auto kBlendSpaceNames = enumLabels<BlendSpace>();  // layer_schema.hpp
constexpr auto kCurvatureNames = enumLabels<CurvatureSource>();

// The base: a colour, or the model's own albedo (SPEC §4c "base": "material").
void drawBase(editor::Document& doc, const Style& s) {
    bool fromMaterial = s.baseFromMaterial;
    if (ImGui::Checkbox("base from the model's colours", &fromMaterial)) {
        doc.edit(fromMaterial ? "base from material" : "base colour", [&](Style& st) {
            st.baseFromMaterial = fromMaterial;
            st.base = kBlack;  // what a file with "base": "material" reads back as
        });
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "\"base\": \"material\": the layers are composited over the model's own colours (its textures,\n"
            "vertex colours and base colours) instead of one colour: multiply layers then darken the texture.");
    }
    if (s.baseFromMaterial) {
        return;
    }
    float base[3] = {static_cast<float>(s.base.r), static_cast<float>(s.base.g), static_cast<float>(s.base.b)};
    const bool baseChanged = ImGui::ColorEdit3("base colour", base);
    trackInteraction(doc, "base colour", baseChanged, [&] {
        doc.edit("base colour", [&](Style& st) { st.base = pickedColor(base[0], base[1], base[2]); });
    });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour under the first layer.");
    }
}

}  // namespace

void drawStyleTab(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    if (doc.editedMaterial() >= 0) {
        // A material's style (SPEC §4c): its layers and base; the background, blend space and
        // curvature are the default style's.
        const MaterialStyle& m = doc.style().materials[static_cast<std::size_t>(doc.editedMaterial())];
        ImGui::Text("The style of the materials matching %s", m.pattern.c_str());
        ImGui::TextDisabled("Background, blend space and curvature: the default style's.");
        drawBase(doc, doc.layerStyle());
        return;
    }
    const Style& s = doc.style();
    // The name and description: a run of typing is one undo step (the field's interaction,
    // committed when it loses focus; Escape restores the text).
    std::array<char, 256> name{};
    std::snprintf(name.data(), name.size(), "%s", s.name.c_str());
    const bool renamed = ImGui::InputText("name", name.data(), name.size());
    trackInteraction(doc, "style name", renamed, [&] { doc.setStyleName(name.data()); });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The style's name (\"name\" in the file).");
    }
    std::array<char, 1024> description{};
    std::snprintf(description.data(), description.size(), "%s", s.description.c_str());
    const bool described = ImGui::InputText("description", description.data(), description.size());
    trackInteraction(doc, "style description", described, [&] { doc.setStyleDescription(description.data()); });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("One line about the look, as primshade presets and the galleries show it.");
    }
    float bg[3] = {static_cast<float>(s.background.color.r), static_cast<float>(s.background.color.g),
                   static_cast<float>(s.background.color.b)};
    const bool bgChanged = ImGui::ColorEdit3("background", bg);
    trackInteraction(doc, "background colour", bgChanged, [&] {
        doc.edit("background colour", [&](Style& st) { st.background.color = pickedColor(bg[0], bg[1], bg[2]); });
    });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("\"bg col\": the colour behind the model.");
    }
    bool trans = s.background.transparent;
    if (ImGui::Checkbox("transparent background", &trans)) {
        doc.edit("transparent background", [&](Style& st) { st.background.transparent = trans; });
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("\"trans bg\": a transparent background, checkers in the view, an RGBA PNG when exported.");
    }
    drawBase(doc, s);
    int space = static_cast<int>(s.blendSpace);
    if (ImGui::Combo("blend space", &space, kBlendSpaceNames.data(), static_cast<int>(kBlendSpaceNames.size()))) {
        doc.edit("blend space", [&](Style& st) { st.blendSpace = static_cast<BlendSpace>(space); });
    }
    int source = static_cast<int>(s.curvature.source);
    if (ImGui::Combo("curvature", &source, kCurvatureNames.data(), static_cast<int>(kCurvatureNames.size()))) {
        doc.edit("curvature source", [&](Style& st) { st.curvature.source = static_cast<CurvatureSource>(source); });
    }
    double scale = s.curvature.scale;
    editSlider(doc, "curvature scale", "curvature scale", &scale, 0.0, 10.0, "%.2f", 0,
               [&](double value) { doc.preview([&](Style& st) { st.curvature.scale = value; }); });
    sliderTooltip("Multiplies the curvature κ the layers see (μ and χ act on it).");
}

}  // namespace primshade::editor_ui
