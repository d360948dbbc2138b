// The curve editor and the pins of anchored lights (panels.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "panels.hpp"
#include "primshade/core/layer_schema.hpp"

namespace primshade::editor_ui {

using editor::ParamId;

namespace {

constexpr auto kDriverNames = enumLabels<Driver>();  // layer_schema.hpp
constexpr auto kInterpolationNames = enumLabels<Interpolation>();

}  // namespace

void drawCurveEditor(editor::Document& doc, AnimationUi& ui, const FrameContext& ctx) {
    if (!ui.showCurves) {
        return;
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + 450, vp->WorkPos.y + vp->WorkSize.y - 360), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(720, 290), ImGuiCond_Appearing);
    if (!ImGui::Begin("curve editor", &ui.showCurves)) {
        ImGui::End();
        return;
    }
    const int layer = doc.selected();
    if (layer < 0 || layer >= static_cast<int>(doc.layerStyle().layers.size())) {
        ImGui::TextDisabled("No layer selected.");
        ImGui::End();
        return;
    }
    // Copies: the edits below replace the document's style.
    const Layer L = doc.layerStyle().layers[static_cast<std::size_t>(layer)];
    const ParamId id = ui.curveParam;
    const editor::ParamInfo& info = editor::paramInfo(id);
    Param p = editor::layerParam(L, id);
    const Curve* c = p.curve();

    // The parameter, its driver and interpolation.
    int which = static_cast<int>(id);
    ImGui::SetNextItemWidth(130);
    if (ImGui::BeginCombo("##param", info.label)) {
        for (const editor::ParamInfo& i : editor::paramInfos()) {
            const bool keyed = !editor::layerParam(L, i.id).isConstant();
            const std::string name = std::string(i.label) + (keyed ? "  (keyed)" : "");
            if (ImGui::Selectable(name.c_str(), i.id == id)) {
                which = static_cast<int>(i.id);
            }
        }
        ImGui::EndCombo();
    }
    if (which != static_cast<int>(id)) {
        ui.curveParam = static_cast<ParamId>(which);
        ui.selectedKey = -1;
        ImGui::End();
        return;
    }
    ImGui::SameLine();
    const Driver driver = c != nullptr ? c->driver : Driver::Time;
    int d = static_cast<int>(driver);
    ImGui::SetNextItemWidth(150);
    if (ImGui::Combo("driver", &d, kDriverNames.data(), static_cast<int>(kDriverNames.size())) &&
        d != static_cast<int>(driver)) {
        const auto next = static_cast<Driver>(d);
        editor::setDriver(doc, layer, id, next, editor::driverDomain(driver, doc.timeline(), ctx, c),
                          editor::driverDomain(next, doc.timeline(), ctx, nullptr));
        ui.selectedKey = -1;
        ImGui::End();  // the next frame plots the new driver
        return;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "What the curve is keyed on: time, the depth or the facing (n·v) of each pixel, the\n"
            "layer's light facing the camera (l·v), or the camera's distance. The keys move along.");
    }
    if (c != nullptr) {
        ImGui::SameLine();
        int interp = static_cast<int>(c->interpolation);
        ImGui::SetNextItemWidth(100);
        if (ImGui::Combo("##interp", &interp, kInterpolationNames.data(),
                         static_cast<int>(kInterpolationNames.size()))) {
            editor::setKeyInterpolation(doc, layer, id, static_cast<Interpolation>(interp));
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("Between keys: linear, smooth (eased) or constant (steps).");
        }
    }
    const editor::DriverPositions positions = driverPositions(doc, ui);
    const std::optional<double> at = editor::driverPosition(doc.layerStyle(), layer, driver, positions, ctx);
    const std::pair<double, double> domain = editor::driverDomain(driver, doc.timeline(), ctx, c);
    const double tolerance = editor::keyTolerance(driver, doc.timeline(), domain);
    ImGui::SameLine();
    ImGui::BeginDisabled(!at);
    if (ImGui::Button("key")) {
        editor::addKey(doc, layer, id, *at, driver, tolerance);
    }
    ImGui::EndDisabled();
    if (c != nullptr) {
        ImGui::SameLine();
        ImGui::BeginDisabled(ui.selectedKey < 0 || ui.selectedKey >= static_cast<int>(c->keys.size()));
        if (ImGui::Button("delete key")) {
            editor::deleteKey(doc, layer, id, ui.selectedKey);
            ui.selectedKey = -1;
        }
        ImGui::EndDisabled();
        ImGui::SameLine();
        if (ImGui::Button("remove keys")) {
            editor::removeAnimation(doc, layer, id, at.value_or(c->keys.front().x));
            ui.selectedKey = -1;
        }
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("The parameter becomes constant at its value at the current %s.",
                              editor::driverName(driver));
        }
    }
    p = editor::layerParam(doc.layerStyle().layers[static_cast<std::size_t>(layer)], id);  // after the edits
    c = p.curve();

    // The plot: the curve over the driver's domain, the keys, the current driver value.
    const ImVec2 avail = ImGui::GetContentRegionAvail();
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    const ImVec2 size(std::max(avail.x, 200.0f), std::max(avail.y - ImGui::GetTextLineHeightWithSpacing(), 100.0f));
    const ImVec2 p1(p0.x + size.x, p0.y + size.y);
    ImGui::InvisibleButton("plot", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(p0, p1, IM_COL32(30, 30, 34, 255));
    double yLo = info.min, yHi = info.max;
    if (id == ParamId::Transition) {  // ±1000: the keys' own scale
        double m = 10;
        if (c != nullptr) {
            for (const CurveKey& k : c->keys) {
                m = std::max(m, 1.25 * std::abs(k.y));
            }
        }
        yLo = -std::min(m, info.max);
        yHi = std::min(m, info.max);
    }
    const float pad = 8;
    const auto X = [&](double x) {
        return p0.x + pad +
               static_cast<float>((x - domain.first) / (domain.second - domain.first)) * (size.x - 2 * pad);
    };
    const auto Y = [&](double y) {
        return p1.y - pad - static_cast<float>((y - yLo) / (yHi - yLo)) * (size.y - 2 * pad);
    };
    const auto xAt = [&](float sx) {
        return domain.first + (sx - p0.x - pad) / (size.x - 2 * pad) * (domain.second - domain.first);
    };
    const auto yAt = [&](float sy) { return yLo + (p1.y - pad - sy) / (size.y - 2 * pad) * (yHi - yLo); };
    for (int i = 0; i <= 4; ++i) {
        const float gx = X(domain.first + (domain.second - domain.first) * i / 4.0);
        const float gy = Y(yLo + (yHi - yLo) * i / 4.0);
        dl->AddLine(ImVec2(gx, p0.y), ImVec2(gx, p1.y), IM_COL32(60, 60, 66, 255));
        dl->AddLine(ImVec2(p0.x, gy), ImVec2(p1.x, gy), IM_COL32(60, 60, 66, 255));
    }
    char text[96];
    std::snprintf(text, sizeof text, "%.3g%s", yHi, info.unit);
    dl->AddText(ImVec2(p0.x + 4, p0.y + 2), IM_COL32(150, 150, 150, 255), text);
    std::snprintf(text, sizeof text, "%.3g%s", yLo, info.unit);
    dl->AddText(ImVec2(p0.x + 4, p1.y - 16), IM_COL32(150, 150, 150, 255), text);
    std::vector<ImVec2> line;
    const int n = std::max(static_cast<int>(size.x / 2), 2);
    line.reserve(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i <= n; ++i) {
        const double x = domain.first + (domain.second - domain.first) * i / n;
        line.emplace_back(X(x), Y(std::clamp(p.evaluate(x), yLo, yHi)));
    }
    dl->AddPolyline(line.data(), static_cast<int>(line.size()), IM_COL32(230, 230, 230, 255), 0, 2.0f);
    if (at) {
        const float x = X(*at);
        dl->AddLine(ImVec2(x, p0.y), ImVec2(x, p1.y), IM_COL32(230, 70, 60, 255), 1.5f);
    }

    // Keys: click to select, drag to move (time keys snap to frames; Shift: free), right
    // click to delete, double-click the plot to add one at the mouse.
    const ImGuiIO& io = ImGui::GetIO();
    int hoveredKey = -1;
    if (c != nullptr) {
        float best = 9.0f * 9.0f;
        for (std::size_t i = 0; i < c->keys.size(); ++i) {
            const float dx = X(c->keys[i].x) - io.MousePos.x, dy = Y(c->keys[i].y) - io.MousePos.y;
            if (dx * dx + dy * dy < best) {
                best = dx * dx + dy * dy;
                hoveredKey = static_cast<int>(i);
            }
        }
        if (!ImGui::IsItemHovered() && !ui.dragging) {
            hoveredKey = -1;
        }
    }
    if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        ui.selectedKey = hoveredKey;
        ui.dragging = hoveredKey >= 0;
    }
    // A key's drag is one interaction (one undo step; Escape puts the key back).
    const bool moved = ui.dragging && ImGui::IsItemActive() && c != nullptr && ui.selectedKey >= 0 &&
                       (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f);
    const std::string undoLabel = std::string("move key of ") + info.label;
    trackInteraction(doc, ui.dragging ? undoLabel.c_str() : nullptr, moved, [&] {
        double x = xAt(io.MousePos.x);
        if (driver == Driver::Time && !io.KeyShift) {
            x = std::round(x * doc.timeline().fps()) / doc.timeline().fps();
        }
        editor::moveKey(doc, layer, id, ui.selectedKey, x, yAt(io.MousePos.y));
    });
    if (ImGui::IsItemDeactivated()) {
        ui.dragging = false;
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right) && hoveredKey >= 0) {
        editor::deleteKey(doc, layer, id, hoveredKey);
        ui.selectedKey = -1;
        hoveredKey = -1;
    } else if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && hoveredKey < 0) {
        double x = xAt(io.MousePos.x);
        if (driver == Driver::Time && !io.KeyShift) {
            x = std::round(x * doc.timeline().fps()) / doc.timeline().fps();
        }
        editor::setKeyValue(doc, layer, id, x, yAt(io.MousePos.y), tolerance, driver);
    }
    p = editor::layerParam(doc.layerStyle().layers[static_cast<std::size_t>(layer)], id);
    c = p.curve();
    if (c != nullptr) {
        for (std::size_t i = 0; i < c->keys.size(); ++i) {
            const ImVec2 k(X(c->keys[i].x), Y(std::clamp(c->keys[i].y, yLo, yHi)));
            const bool selected = static_cast<int>(i) == ui.selectedKey;
            dl->AddCircleFilled(k, selected ? 6.0f : 5.0f,
                                selected ? IM_COL32(255, 230, 120, 255) : IM_COL32(240, 200, 60, 255));
            if (static_cast<int>(i) == hoveredKey) {
                dl->AddCircle(k, 8.0f, IM_COL32(255, 255, 255, 200), 0, 1.5f);
            }
        }
    }
    if (hoveredKey >= 0 && c != nullptr && hoveredKey < static_cast<int>(c->keys.size())) {
        const CurveKey& k = c->keys[static_cast<std::size_t>(hoveredKey)];
        ImGui::SetTooltip("%s = %.4g, %s = %.4g%s\ndrag: move, right click: delete", editor::driverName(driver), k.x,
                          info.label, k.y, info.unit);
    }
    // The axis below: the domain's ends and the current driver value.
    std::snprintf(text, sizeof text, "%s from %.3g to %.3g", editor::driverName(driver), domain.first, domain.second);
    ImGui::TextDisabled("%s", text);
    ImGui::SameLine();
    if (at) {
        ImGui::TextDisabled("| now %.3f (red line)", *at);
    } else {
        ImGui::TextDisabled("| hover the model to pick a %s", editor::driverName(driver));
    }
    ImGui::SameLine();
    ImGui::TextDisabled(c == nullptr ? "| constant: double-click to add a key" : "| double-click: add a key");
    ImGui::End();
}

void drawAnchorPins(const Style& style, const Camera& camera, const Mat4d& objectToWorld, const image::GBuffer* g,
                    int width, int height, ImVec2 origin, float scale, int selectedLayer) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    for (std::size_t li = 0; li < style.layers.size(); ++li) {
        const Layer& L = style.layers[li];
        if (!L.enabled || !L.light.anchor) {
            continue;
        }
        const std::optional<editor::ViewPoint> at =
            editor::projectToView(L.light.anchor->point, camera, objectToWorld, width, height);
        if (!at) {
            continue;  // behind the camera or off the view
        }
        const bool hidden =
            g != nullptr && g->width == width && g->height == height && editor::hiddenBySurface(*g, *at);
        const auto sx = static_cast<float>(at->x), sy = static_cast<float>(at->y);
        const ImVec2 tip(origin.x + sx * scale, origin.y + sy * scale);
        const ImVec2 head(tip.x, tip.y - 18.0f);
        const bool selected = static_cast<int>(li) == selectedLayer;
        const ImU32 color = ImGui::ColorConvertFloat4ToU32(ImVec4(static_cast<float>(L.light.color.r),
                                                                  static_cast<float>(L.light.color.g),
                                                                  static_cast<float>(L.light.color.b), 1.0f));
        dl->AddLine(tip, head, IM_COL32(0, 0, 0, 255), 3.0f);
        dl->AddLine(tip, head, IM_COL32(255, 255, 255, 255), 1.5f);
        if (hidden) {
            dl->AddCircle(head, 6.0f, IM_COL32(255, 255, 255, 255), 0, 2.0f);
        } else {
            dl->AddCircleFilled(head, 6.0f, color);
            dl->AddCircle(head, 6.0f, IM_COL32(0, 0, 0, 255), 0, 1.5f);
        }
        if (selected) {
            dl->AddCircle(head, 9.0f, IM_COL32(240, 200, 60, 255), 0, 2.0f);
        }
        dl->AddCircleFilled(tip, 2.5f, IM_COL32(255, 255, 255, 255));
        const std::string label = L.name + (hidden ? " (behind)" : "");
        dl->AddText(ImVec2(head.x + 10, head.y - 8), IM_COL32(0, 0, 0, 255), label.c_str());
        dl->AddText(ImVec2(head.x + 9, head.y - 9), IM_COL32(255, 255, 255, 255), label.c_str());
    }
}

}  // namespace primshade::editor_ui
