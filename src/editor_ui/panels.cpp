#include "panels.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/profile_plot.hpp"
#include "primshade/core/shading.hpp"

namespace primshade::editor_ui {

using editor::ParamId;
using namespace primshade::shading;  // NOLINT(google-build-using-namespace): the reference model's small functions

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

ImU32 displayColor(const FrameUniforms& f, Rgba c, float alpha = 1.0f) {
    const bool linear = static_cast<BlendSpace>(f.blendSpace) == BlendSpace::Linear;
    const auto enc = [&](float x) {
        return linear ? linearToSrgb(std::clamp(x, 0.0f, 1.0f)) : std::clamp(x, 0.0f, 1.0f);
    };
    return ImGui::ColorConvertFloat4ToU32(ImVec4(enc(c.r), enc(c.g), enc(c.b), alpha * std::clamp(c.a, 0.0f, 1.0f)));
}

// Moves stop i to pos, kept between its neighbours (the stops stay in order).
void moveStop(Ramp& r, std::size_t i, double pos) {
    const double lo = i > 0 ? r.stops[i - 1].pos : 0.0;
    const double hi = i + 1 < r.stops.size() ? r.stops[i + 1].pos : 1.0;
    r.stops[i].pos = std::clamp(pos, lo, hi);
}

const Ramp* plainRamp(const Layer& layer) { return std::get_if<Ramp>(&layer.ramp); }

}  // namespace

void drawProfilePlot(editor::Document& doc, const Layer& layer, const FrameContext& ctx, bool modifyAll,
                     editor::ModifyMode mode) {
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
        plot = buildProfilePlot(doc.style(), static_cast<std::size_t>(doc.selected()), ctx, static_cast<int>(width));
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
        if (ImGui::IsItemActive() && io.MouseDelta.x != 0.0f) {
            const double v = std::clamp(static_cast<double>(io.MousePos.x - p0.x) / width * 180.0, 0.0, 180.0);
            doc.setParam(param, v, modifyAll, mode, std::string("plot:") + id + ":" + std::to_string(doc.selected()));
        }
        if (ImGui::IsItemDeactivated()) {
            doc.endEdit();
        }
    };
    const ImVec2 after = ImGui::GetCursorScreenPos();
    handle("c", plot.cutoff, IM_COL32(230, 60, 60, 255), ParamId::Cutoff);
    handle("f", plot.falloff, IM_COL32(60, 130, 240, 255), ParamId::Falloff);
    ImGui::SetCursorScreenPos(after);
    ImGui::TextDisabled("I(u) on K(u); drag c (red) and f (blue)");
}

void drawRampEditor(editor::Document& doc, const Layer& layer, int& selectedStop, int rampKey) {
    const Ramp* ramp = plainRamp(layer);
    const auto* keyed = std::get_if<RampCurve>(&layer.ramp);
    if (keyed != nullptr && rampKey >= 0 && rampKey < static_cast<int>(keyed->keys.size())) {
        ramp = &keyed->keys[static_cast<std::size_t>(rampKey)].ramp;  // the key being edited
    }
    if (ramp == nullptr) {
        ImGui::TextWrapped(
            "The colour profile is keyed on %s: go to one of its keys (the buttons above) or add a key here "
            "(the diamond) to edit it.",
            editor::driverName(keyed != nullptr ? keyed->driver : Driver::Time));
        return;
    }
    const int sel = doc.selected();
    const auto edit = [&](const char* label, const std::function<void(Ramp&)>& change, const std::string& key = {}) {
        if (keyed != nullptr) {  // every key keeps the same stops (animation.hpp)
            editor::editRampKey(doc, sel, rampKey, label, change,
                                key.empty() ? std::string() : key + ":" + std::to_string(sel));
            return;
        }
        doc.edit(
            label, [&](Style& s) { change(std::get<Ramp>(s.layers[static_cast<std::size_t>(sel)].ramp)); },
            key.empty() ? std::string() : key + ":" + std::to_string(sel));
    };
    selectedStop = std::clamp(selectedStop, 0, static_cast<int>(ramp->stops.size()) - 1);

    // The gradient: K(p) over p in [0, 1] (the ramp itself, before offset and slope).
    Style one;
    one.blendSpace = doc.style().blendSpace;
    Layer l;
    l.ramp = Ramp{ramp->stops, ramp->interpolation, RampDomain::Full, 0, 1};
    one.layers.push_back(l);
    const FrameUniforms F = resolveFrame(one, FrameContext{});
    const float width = std::max(ImGui::GetContentRegionAvail().x, 100.0f);
    const float barH = 36.0f;
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    for (int x = 0; x < static_cast<int>(width); ++x) {
        const float p = static_cast<float>(x) / (width - 1);
        const Rgba K = rampColor(F, F.layers[0], p);
        const bool checker = ((x / 8) & 1) != 0;
        const ImVec2 a(p0.x + static_cast<float>(x), p0.y);
        dl->AddRectFilled(a, ImVec2(a.x + 1, p0.y + barH / 2),
                          checker ? IM_COL32(150, 150, 150, 255) : IM_COL32(210, 210, 210, 255));
        dl->AddRectFilled(ImVec2(a.x, p0.y + barH / 2), ImVec2(a.x + 1, p0.y + barH),
                          checker ? IM_COL32(210, 210, 210, 255) : IM_COL32(150, 150, 150, 255));
        dl->AddRectFilled(a, ImVec2(a.x + 1, p0.y + barH), displayColor(F, K));
    }
    ImGui::InvisibleButton("ramp bar", ImVec2(width, barH));
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Double-click to add a stop here; drag the markers below to move stops.");
    }
    if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(0)) {
        const double pos = std::clamp(static_cast<double>(ImGui::GetIO().MousePos.x - p0.x) / width, 0.0, 1.0);
        const Rgba K = rampColor(F, F.layers[0], static_cast<float>(pos));
        const bool linear = doc.style().blendSpace == BlendSpace::Linear;
        const auto enc = [&](float x) { return static_cast<double>(linear ? linearToSrgb(x) : x); };
        edit("add ramp stop", [&](Ramp& r) {
            RampStop stop{pos, Color{enc(K.r), enc(K.g), enc(K.b)}, K.a};
            auto it = std::upper_bound(r.stops.begin(), r.stops.end(), pos,
                                       [](double v, const RampStop& s) { return v < s.pos; });
            selectedStop = static_cast<int>(it - r.stops.begin());
            r.stops.insert(it, stop);
        });
        doc.endEdit();
    }
    // Stop markers.
    const float my = p0.y + barH + 2;
    for (int i = 0; i < static_cast<int>(ramp->stops.size()); ++i) {
        const RampStop& s = ramp->stops[static_cast<std::size_t>(i)];
        const float x = p0.x + static_cast<float>(s.pos) * (width - 1);
        const ImU32 fill = ImGui::ColorConvertFloat4ToU32(
            ImVec4(static_cast<float>(s.color.r), static_cast<float>(s.color.g), static_cast<float>(s.color.b), 1.0f));
        dl->AddTriangleFilled(ImVec2(x, my), ImVec2(x - 7, my + 12), ImVec2(x + 7, my + 12), fill);
        dl->AddTriangle(ImVec2(x, my), ImVec2(x - 7, my + 12), ImVec2(x + 7, my + 12),
                        i == selectedStop ? IM_COL32(255, 220, 0, 255) : IM_COL32(0, 0, 0, 255),
                        i == selectedStop ? 2.5f : 1.0f);
        ImGui::SetCursorScreenPos(ImVec2(x - 7, my));
        ImGui::PushID(i);
        ImGui::InvisibleButton("stop", ImVec2(14, 14));
        if (ImGui::IsItemActivated()) {
            selectedStop = i;
        }
        if (ImGui::IsItemActive() && ImGui::GetIO().MouseDelta.x != 0.0f) {
            const double pos =
                std::clamp(static_cast<double>(ImGui::GetIO().MousePos.x - p0.x) / (width - 1), 0.0, 1.0);
            edit(
                "move ramp stop", [&](Ramp& r) { moveStop(r, static_cast<std::size_t>(i), pos); },
                "stop" + std::to_string(i));
        }
        if (ImGui::IsItemDeactivated()) {
            doc.endEdit();
        }
        ImGui::PopID();
    }
    ImGui::SetCursorScreenPos(ImVec2(p0.x, my + 18));

    const RampStop& stop = ramp->stops[static_cast<std::size_t>(selectedStop)];
    ImGui::Text("stop %d of %zu", selectedStop + 1, ramp->stops.size());
    ImGui::SameLine();
    ImGui::BeginDisabled(ramp->stops.size() <= 1);
    if (ImGui::SmallButton("delete stop")) {
        const int at = selectedStop;
        edit("delete ramp stop", [&](Ramp& r) { r.stops.erase(r.stops.begin() + at); });
        doc.endEdit();
        selectedStop = std::max(0, at - 1);
    }
    ImGui::EndDisabled();
    float rgba[4] = {static_cast<float>(stop.color.r), static_cast<float>(stop.color.g),
                     static_cast<float>(stop.color.b), static_cast<float>(stop.alpha)};
    if (ImGui::ColorEdit4("colour", rgba, ImGuiColorEditFlags_AlphaBar | ImGuiColorEditFlags_AlphaPreviewHalf)) {
        const int at = selectedStop;
        edit(
            "stop colour",
            [&](Ramp& r) {
                RampStop& s = r.stops[static_cast<std::size_t>(at)];
                s.color = pickedColor(rgba[0], rgba[1], rgba[2]);  // "#rrggbb" stays so
                s.alpha = std::clamp(pickedChannel(rgba[3]), 0.0, 1.0);
            },
            "stopcolor" + std::to_string(at));
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The stop's colour (sRGB, as picked) and alpha (how much it covers what is below).");
    }
    double pos = stop.pos;
    const double zero = 0, one1 = 1;
    if (ImGui::SliderScalar("position", ImGuiDataType_Double, &pos, &zero, &one1, "%.3f")) {
        const int at = selectedStop;
        edit(
            "move ramp stop", [&](Ramp& r) { moveStop(r, static_cast<std::size_t>(at), pos); },
            "stoppos" + std::to_string(at));
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    int interp = static_cast<int>(ramp->interpolation);
    static constexpr auto kInterpolations = enumLabels<Interpolation>();  // layer_schema.hpp
    if (ImGui::Combo("interpolation", &interp, kInterpolations.data(), static_cast<int>(kInterpolations.size()))) {
        edit("ramp interpolation", [&](Ramp& r) { r.interpolation = static_cast<Interpolation>(interp); });
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Between stops: a linear blend, a smooth (eased) blend, or flat bands (toon steps).");
    }
    int domain = static_cast<int>(ramp->domain);
    static constexpr auto kDomains = enumLabels<RampDomain>();
    if (ImGui::Combo("domain", &domain, kDomains.data(), static_cast<int>(kDomains.size()))) {
        edit("ramp domain", [&](Ramp& r) { r.domain = static_cast<RampDomain>(domain); });
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("What the ramp spans: from the primitive's centre to its cut-off c, or to 180°.");
    }
    double offset = ramp->offset, slope = ramp->slope;
    const double oLo = -10, oHi = 10, sLo = -10, sHi = 10;
    if (ImGui::SliderScalar("Offset", ImGuiDataType_Double, &offset, &oLo, &oHi, "%.3f")) {
        edit(
            "ramp offset", [&](Ramp& r) { r.offset = offset; }, "rampoffset");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "p = Offset + Slope * u / c: shifts where the ramp starts (positive: later colours at the centre).");
    }
    if (ImGui::SliderScalar("Slope", ImGuiDataType_Double, &slope, &sLo, &sHi, "%.3f")) {
        edit(
            "ramp slope", [&](Ramp& r) { r.slope = slope; }, "rampslope");
    }
    if (ImGui::IsItemDeactivatedAfterEdit()) {
        doc.endEdit();
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "p = Offset + Slope * u / c: stretches (below 1) or squeezes (above 1) the ramp; negative reverses it.");
    }
}

}  // namespace primshade::editor_ui
