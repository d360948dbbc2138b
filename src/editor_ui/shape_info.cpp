// The shape info window (panels.hpp): the mesh's source, size, bounds, bounding radius,
// curvature range and histogram, and where its tangents come from.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <string>

#include "panels.hpp"
#include "primshade/core/text.hpp"

namespace primshade::editor_ui {

namespace {

// The curvature histogram: bars over the panel's width (ImGui 1.86's PlotHistogram takes
// a width of -1 literally: the bars were not drawn), the range's ends and a mark where
// κ = 0 below it, with a tooltip.
void drawCurvatureHistogram(const editor::ShapeInfo& info) {
    const float width = std::max(ImGui::GetContentRegionAvail().x, 120.0f);
    const float height = 90;
    const ImVec2 top = ImGui::GetCursorScreenPos();
    // Labels under the bars first, then the bars as the last item (the caller's tooltip).
    ImDrawList* dl = ImGui::GetWindowDrawList();
    const double lo = info.histogramMin, hi = info.histogramMax;
    char left[32], right[32];
    std::snprintf(left, sizeof left, "%.3g", lo);
    std::snprintf(right, sizeof right, "%.3g", hi);
    const float labelY = top.y + height + 2;
    const ImU32 grey = IM_COL32(180, 180, 180, 255);
    dl->AddText(ImVec2(top.x, labelY), grey, left);
    dl->AddText(ImVec2(top.x + width - ImGui::CalcTextSize(right).x, labelY), grey, right);
    if (hi > lo && lo < 0.0 && hi > 0.0) {
        const float zx = top.x + width * static_cast<float>(-lo / (hi - lo));
        dl->AddLine(ImVec2(zx, top.y), ImVec2(zx, top.y + height + 4), IM_COL32(255, 210, 90, 200), 1.0f);
        dl->AddText(ImVec2(zx - 3, labelY), IM_COL32(255, 210, 90, 255), "0");
    }
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "κ × R, %zu bins", info.histogram.size());
    ImGui::PlotHistogram("##curvature", info.histogram.data(), static_cast<int>(info.histogram.size()), 0, overlay,
                         0.0f, FLT_MAX, ImVec2(width, height));
    const bool hovered = ImGui::IsItemHovered();
    ImGui::Dummy(ImVec2(width, ImGui::GetTextLineHeight()));
    if (hovered) {
        ImGui::SetTooltip(
            "Vertices per curvature value κ × R, from concave (left) to convex (right); the range\n"
            "is the 1st to the 99th percentile, widened to include 0 (the mark), the rest in the end bars.\n"
            "μ moves edges where |κ| is large; χ sets how much κ it takes (κ·χ near 1 saturates).");
    }
}
}  // namespace

void drawShapeInfo(EditorContext& ed, ShapeInfoUi& ui) {
    editor::Document& doc = ed.doc;
    if (doc.mesh() == nullptr) {
        return;
    }
    if (ui.mesh != doc.meshRevision()) {
        ui.shape = editor::shapeInfo(*doc.mesh(), 40);
        ui.mesh = doc.meshRevision();
    }
    const editor::ShapeInfo& info = *ui.shape;
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + kPanelWidth + 20, vp->WorkPos.y + 20), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(420, 0), ImGuiCond_Appearing);
    ImGui::Begin("shape info", &ed.windows.shapeInfo);
    const std::string source = doc.meshSources().empty() ? std::string("builtin:scene") : doc.meshSources().front();
    ImGui::TextWrapped("%s", source.c_str());
    ImGui::TextUnformatted(
        (plural(info.vertices, "vertex", "vertices") + ", " + plural(info.triangles, "triangle", "triangles")).c_str());
    ImGui::Text("bounds (%.3g, %.3g, %.3g) to (%.3g, %.3g, %.3g)", info.boundsMin[0], info.boundsMin[1],
                info.boundsMin[2], info.boundsMax[0], info.boundsMax[1], info.boundsMax[2]);
    ImGui::Text("bounding radius R = %.4g", info.radius);
    ImGui::Text("curvature κ (× R): %.3g to %.3g", info.curvatureMin, info.curvatureMax);
    drawCurvatureHistogram(info);
    ImGui::Text("tangents: from %s", info.tangentSource.c_str());
    ImGui::End();
}

}  // namespace primshade::editor_ui
