// The colour tab (panels.hpp): the ramp's key button and the ramp editor (stops, colour
// and alpha, interpolation, domain, offset and slope).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "panels.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/core/shading.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

using editor::ParamId;
using namespace primshade::shading;  // NOLINT(google-build-using-namespace): the reference model's small functions

namespace {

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
    // One edit of the ramp; a drag's edits are previews of its interaction (trackInteraction).
    const auto edit = [&](const char* label, const std::function<void(Ramp&)>& change) {
        if (keyed != nullptr) {  // every key keeps the same stops (keys.hpp)
            editor::editRampKey(doc, sel, rampKey, label, change);
            return;
        }
        doc.edit(label, [&](Style& s) { change(std::get<Ramp>(s.layers[static_cast<std::size_t>(sel)].ramp)); });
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
        trackInteraction(doc, "move ramp stop", ImGui::IsItemActive() && ImGui::GetIO().MouseDelta.x != 0.0f, [&] {
            const double pos =
                std::clamp(static_cast<double>(ImGui::GetIO().MousePos.x - p0.x) / (width - 1), 0.0, 1.0);
            edit("move ramp stop", [&](Ramp& r) { moveStop(r, static_cast<std::size_t>(i), pos); });
        });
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
        selectedStop = std::max(0, at - 1);
    }
    ImGui::EndDisabled();
    float rgba[4] = {static_cast<float>(stop.color.r), static_cast<float>(stop.color.g),
                     static_cast<float>(stop.color.b), static_cast<float>(stop.alpha)};
    const bool recoloured =
        ImGui::ColorEdit4("colour", rgba, ImGuiColorEditFlags_AlphaBar | ImGuiColorEditFlags_AlphaPreviewHalf);
    trackInteraction(doc, "stop colour", recoloured, [&] {
        const int at = selectedStop;
        edit("stop colour", [&](Ramp& r) {
            RampStop& s = r.stops[static_cast<std::size_t>(at)];
            s.color = pickedColor(rgba[0], rgba[1], rgba[2]);  // "#rrggbb" stays so
            s.alpha = std::clamp(pickedChannel(rgba[3]), 0.0, 1.0);
        });
    });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("The stop's colour (sRGB, as picked) and alpha (how much it covers what is below).");
    }
    double pos = stop.pos;
    const int at = selectedStop;
    editSlider(doc, "move ramp stop", "position", &pos, 0.0, 1.0, "%.3f", 0, [&](double v) {
        edit("move ramp stop", [&](Ramp& r) { moveStop(r, static_cast<std::size_t>(at), v); });
    });
    sliderTooltip("Where the stop sits on the ramp, from 0 (the centre) to 1.");
    int interp = static_cast<int>(ramp->interpolation);
    static constexpr auto kInterpolations = enumLabels<Interpolation>();  // layer_schema.hpp
    if (ImGui::Combo("interpolation", &interp, kInterpolations.data(), static_cast<int>(kInterpolations.size()))) {
        edit("ramp interpolation", [&](Ramp& r) { r.interpolation = static_cast<Interpolation>(interp); });
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Between stops: a linear blend, a smooth (eased) blend, or flat bands (toon steps).");
    }
    int domain = static_cast<int>(ramp->domain);
    static constexpr auto kDomains = enumLabels<RampDomain>();
    if (ImGui::Combo("domain", &domain, kDomains.data(), static_cast<int>(kDomains.size()))) {
        edit("ramp domain", [&](Ramp& r) { r.domain = static_cast<RampDomain>(domain); });
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("What the ramp spans: from the primitive's centre to its cut-off c, or to 180°.");
    }
    double offset = ramp->offset, slope = ramp->slope;
    editSlider(doc, "ramp offset", "Offset", &offset, -10.0, 10.0, "%.3f", 0,
               [&](double v) { edit("ramp offset", [&](Ramp& r) { r.offset = v; }); });
    sliderTooltip("p = Offset + Slope * u / c: shifts where the ramp starts (positive: later colours at the centre).");
    editSlider(doc, "ramp slope", "Slope", &slope, -10.0, 10.0, "%.3f", 0,
               [&](double v) { edit("ramp slope", [&](Ramp& r) { r.slope = v; }); });
    sliderTooltip(
        "p = Offset + Slope * u / c: stretches (below 1) or squeezes (above 1) the ramp; negative reverses it.");
}

void drawColorTab(EditorContext& ed, int& selectedStop) {
    // The key button of the ramp (timeline.cpp); a keyed ramp is edited at the key there.
    const int key = drawRampKeyButton(ed.doc, ed.anim, ed.doc.selected(), ed.frame);
    // A copy read again: the key button may have changed the layer, the editor changes it.
    const Layer layer = ed.doc.layerStyle().layers[static_cast<std::size_t>(ed.doc.selected())];
    drawRampEditor(ed.doc, layer, selectedStop, key);
}

}  // namespace primshade::editor_ui
