// The profile tab (panels.hpp): the profile plot with its f and c handles, and a slider
// and a key button per numeric parameter of the layer.
#include <imgui.h>

#include <algorithm>
#include <string>
#include <vector>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/profile_plot.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

using editor::ParamId;

void drawProfilePlot(EditorContext& ed, const Layer& layer) {
    editor::Document& doc = ed.doc;
    const float width = std::max(ImGui::GetContentRegionAvail().x, 100.0f);
    const float height = 150.0f;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 p1(p0.x + width, p0.y + height);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    ImGui::InvisibleButton("profile plot", ImVec2(width, height + 14));
    ImGui::SetItemAllowOverlap();  // the f and c handles, submitted after it, take the clicks
    // The shared plot geometry (core/profile_plot.hpp, as `primshade plot` draws it).
    ProfilePlot plot;
    try {
        plot = buildProfilePlot(doc.layerStyle(), static_cast<std::size_t>(doc.selected()), ed.frame,
                                static_cast<int>(width));
    } catch (const Error& e) {
        dl->AddRectFilled(p0, p1, IM_COL32(40, 40, 40, 255));
        dl->AddText(ImVec2(p0.x + 6, p0.y + 6), IM_COL32(255, 120, 100, 255), e.what());
        return;
    }
    const auto X = [&](float x) { return p0.x + x * width; };
    const auto Y = [&](float y) { return p1.y - 2 - y * (height - 4); };
    const auto color = [](const PlotColor& c) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a)); };
    // Checkers under the colours, so that ramp alpha shows.
    for (int cx = 0; cx * 10 < static_cast<int>(width); ++cx) {
        for (int cy = 0; cy * 10 < static_cast<int>(height); ++cy) {
            const ImVec2 a(p0.x + static_cast<float>(cx * 10), p0.y + static_cast<float>(cy * 10));
            const ImVec2 b(std::min(a.x + 10, p1.x), std::min(a.y + 10, p1.y));
            dl->AddRectFilled(a, b, ((cx + cy) & 1) ? IM_COL32(150, 150, 150, 255) : IM_COL32(200, 200, 200, 255));
        }
    }
    for (const PlotRect& r : plot.bands) {
        dl->AddRectFilled(ImVec2(X(r.x0), p0.y), ImVec2(std::max(X(r.x1), X(r.x0) + 1), p1.y), color(r.color));
    }
    std::vector<ImVec2> curve;
    curve.reserve(plot.curve.size());
    for (const PlotPoint& q : plot.curve) {
        curve.emplace_back(X(q.x), Y(q.y));
    }
    dl->AddPolyline(curve.data(), static_cast<int>(curve.size()), IM_COL32(0, 0, 0, 255), 0, 3.0f);
    dl->AddPolyline(curve.data(), static_cast<int>(curve.size()), IM_COL32(255, 255, 255, 255), 0, 1.5f);
    for (const PlotTick& t : plot.uTicks) {
        const float x = X(t.at);
        dl->AddLine(ImVec2(x, p1.y), ImVec2(x, p1.y + 4), IM_COL32(200, 200, 200, 255));
        dl->AddText(ImVec2(std::min(x + 2, p1.x - 28), p1.y), IM_COL32(200, 200, 200, 255), t.label.c_str());
    }

    // Handles: f (I = 1/2) and c (I = 0), dragged along u.
    const bool constF = layer.falloff.isConstant() && layer.cutoff.isConstant();
    const ImGuiIO& io = ImGui::GetIO();
    const auto handle = [&](const char* id, const PlotMarker& m, ImU32 fill, ParamId param) {
        const float x = X(m.x), y = Y(m.y);
        dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p1.y), fill, 1.5f);
        dl->AddCircleFilled(ImVec2(x, y), 6.0f, fill);
        dl->AddCircle(ImVec2(x, y), 6.0f, IM_COL32(0, 0, 0, 255));
        if (!constF) {
            return;
        }
        ImGui::SetCursorScreenPos(ImVec2(x - 7, y - 7));
        ImGui::InvisibleButton(id, ImVec2(14, 14));
        if (ImGui::IsItemHovered() || ImGui::IsItemActive()) {
            ImGui::SetTooltip("%s: drag along u", m.label.c_str());
        }
        trackInteraction(
            doc, param == ParamId::Cutoff ? "drag c" : "drag f", ImGui::IsItemActive() && io.MouseDelta.x != 0.0f, [&] {
                const double v = std::clamp(static_cast<double>(io.MousePos.x - p0.x) / width * 180.0, 0.0, 180.0);
                doc.setParam(param, v, ed.modify.all, ed.modify.mode);
            });
    };
    const ImVec2 after = ImGui::GetCursorScreenPos();
    handle("c", plot.cutoff, IM_COL32(230, 60, 60, 255), ParamId::Cutoff);
    handle("f", plot.falloff, IM_COL32(60, 130, 240, 255), ParamId::Falloff);
    ImGui::SetCursorScreenPos(after);
    ImGui::TextDisabled("I(u) on K(u); drag c (red) and f (blue)");
}

void drawProfileTab(EditorContext& ed, const Layer& layer) {
    editor::Document& doc = ed.doc;
    drawProfilePlot(ed, layer);
    for (const editor::ParamInfo& info : editor::paramInfos()) {
        ImGui::PushID(info.key);
        const Param& p = editor::layerParam(layer, info.id);
        const std::string label = std::string(info.symbol) + (info.symbol[0] != '\0' ? "  " : "") + info.label;
        drawKeyButton(doc, ed.anim, doc.selected(), info.id, ed.frame);  // timeline.cpp
        ImGui::SameLine();
        if (p.isConstant()) {
            double v = p.constant();
            const std::string format = std::string(info.id == ParamId::Transition ? "%.2f" : "%.3f") + info.unit;
            ImGui::SetNextItemWidth(230);
            const ImGuiSliderFlags flags = info.id == ParamId::Transition ? ImGuiSliderFlags_Logarithmic : 0;
            const std::string undoLabel = std::string("set ") + info.label;
            editSlider(doc, undoLabel.c_str(), label.c_str(), &v, info.min, info.max, format.c_str(), flags,
                       [&](double value) { doc.setParam(info.id, value, ed.modify.all, ed.modify.mode); });
            if (ImGui::IsItemHovered()) {
                ImGui::SetTooltip("%s (%s, from %g%s to %g%s)\n%s\n%s", info.label, info.key, info.min, info.unit,
                                  info.max, info.unit, info.help, kSliderHint);
            }
        } else {
            drawKeyedSlider(doc, ed.anim, doc.selected(), info.id, label.c_str(), ed.frame, 230);  // timeline.cpp
        }
        ImGui::PopID();
    }
}

}  // namespace primshade::editor_ui
