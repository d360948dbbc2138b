// The style tab (panels.hpp): what belongs to the whole style (background, base colour,
// blend space, curvature source and scale).
#include <imgui.h>

#include "panels.hpp"

namespace primshade::editor_ui {

void drawStyleTab(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    const Style& s = doc.style();
    float bg[3] = {static_cast<float>(s.background.color.r), static_cast<float>(s.background.color.g),
                   static_cast<float>(s.background.color.b)};
    if (ImGui::ColorEdit3("bg col", bg)) {
        doc.edit(
            "background colour",
            [&](Style& st) {
                st.background.color = Color{bg[0], bg[1], bg[2]};
            },
            "bgcol");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour behind the model.");
    }
    bool trans = s.background.transparent;
    if (ImGui::Checkbox("trans bg", &trans)) {
        doc.edit("transparent background", [&](Style& st) { st.background.transparent = trans; });
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("A transparent background: checkers in the view, an RGBA PNG when exported.");
    }
    float base[3] = {static_cast<float>(s.base.r), static_cast<float>(s.base.g), static_cast<float>(s.base.b)};
    if (ImGui::ColorEdit3("base col", base)) {
        doc.edit(
            "base colour",
            [&](Style& st) {
                st.base = Color{base[0], base[1], base[2]};
            },
            "basecol");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The colour under the first layer.");
    }
    int space = static_cast<int>(s.blendSpace);
    if (ImGui::Combo("blend space", &space, "sRGB (as picked)\0linear light\0")) {
        doc.edit("blend space", [&](Style& st) { st.blendSpace = static_cast<BlendSpace>(space); });
        doc.endEdit();
    }
    int source = static_cast<int>(s.curvature.source);
    if (ImGui::Combo("curvature", &source, "object (mesh)\0screen (image)\0")) {
        doc.edit("curvature source", [&](Style& st) { st.curvature.source = static_cast<CurvatureSource>(source); });
        doc.endEdit();
    }
    double scale = s.curvature.scale;
    const double lo = 0, hi = 10;
    if (ImGui::SliderScalar("curvature scale", ImGuiDataType_Double, &scale, &lo, &hi, "%.2f")) {
        doc.edit(
            "curvature scale", [&](Style& st) { st.curvature.scale = scale; }, "curvscale");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
}

}  // namespace primshade::editor_ui
