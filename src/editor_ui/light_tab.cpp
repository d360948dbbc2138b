// The light tab (panels.hpp): the light's colour and space, fixed light, its direction
// as azimuth and elevation, snap and auto snap (the next click in the view, view_panel.cpp),
// and its cast shadows (SPEC §3b: the "casts shadows" command, softness and strength).
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "panels.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/layer_schema.hpp"
#include "primshade/editor/snap.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace {

constexpr auto kSpaceNames = enumLabels<LightSpace>();  // layer_schema.hpp

}  // namespace

void drawLightTab(EditorContext& ed, const Layer& layer) {
    editor::Document& doc = ed.doc;
    const int sel = doc.selected();
    float col[3] = {static_cast<float>(layer.light.color.r), static_cast<float>(layer.light.color.g),
                    static_cast<float>(layer.light.color.b)};
    const bool recoloured = ImGui::ColorEdit3("light colour", col);
    trackInteraction(doc, "light colour", recoloured, [&] {
        doc.edit("light colour", [&](Style& s) {
            s.layers[static_cast<std::size_t>(sel)].light.color = pickedColor(col[0], col[1], col[2]);
        });
    });
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("\"light col\": the colour of this layer's light; it tints the whole colour profile.");
    }
    int space = static_cast<int>(layer.light.space);
    ImGui::TextUnformatted("light space:");
    ImGui::SameLine();
    ImGui::TextUnformatted(kSpaceNames[space]);
    const bool fixed = layer.light.space == LightSpace::View;
    if (ImGui::Button(fixed ? "fixed light: on (follows the camera)" : "fixed light: off (stays in the scene)")) {
        doc.toggleFixedLight(sel, ed.view.camera().worldToCamera, ed.view.objectToWorld());
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "On: the light turns with the camera, so the lit side stays the same on screen.\n"
            "Off: the light stays put in the scene while you orbit.\n"
            "Switching keeps the direction the light has on screen now.");
    }
    if (ImGui::Combo("space", &space, kSpaceNames.data(), static_cast<int>(kSpaceNames.size()))) {
        doc.edit("light space", [&](Style& s) {
            s.layers[static_cast<std::size_t>(sel)].light.space = static_cast<LightSpace>(space);
        });
    }
    // Direction as azimuth and elevation (the file keeps them as angles once edited here).
    double az = 0, el = 0;
    bool constant = true;
    if (const auto* v = std::get_if<Vec3d>(&layer.light.direction)) {
        const Vec3d d = normalized(*v);
        el = std::asin(std::clamp(d[1], -1.0, 1.0)) * 180.0 / std::numbers::pi;
        az = std::atan2(d[0], d[2]) * 180.0 / std::numbers::pi;
    } else {
        const auto& ae = std::get<AzimuthElevation>(layer.light.direction);
        constant = ae.azimuth.isConstant() && ae.elevation.isConstant();
        if (constant) {
            az = ae.azimuth.constant();
            el = ae.elevation.constant();
        }
    }
    if (constant) {
        const auto turn = [&](double) {
            doc.preview([&](Style& s) {
                Light& l = s.layers[static_cast<std::size_t>(sel)].light;
                l.direction = directionFromAngles(az, el);
                l.anchor.reset();
            });
        };
        editSlider(doc, "light direction", "azimuth", &az, -180.0, 180.0, "%.1f°", 0, turn);
        sliderTooltip("Turns the light around the up axis (0°: from the front, 90°: from the right).");
        editSlider(doc, "light direction", "elevation", &el, -90.0, 90.0, "%.1f°", 0, turn);
        sliderTooltip("Raises the light above (positive) or below (negative) the horizon.");
    } else {
        ImGui::TextDisabled("direction: driven by curves (edit them in the style file)");
    }
    ImGui::Separator();
    if (ImGui::Button(ed.snap == SnapArm::Once ? "snap: click on the model..." : "snap")) {
        ed.snap = ed.snap == SnapArm::Once ? SnapArm::Off : SnapArm::Once;
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "Then click on the model: the light turns so that this primitive's centre\n"
            "(its highlight, or the middle of its lit area) sits on the point you clicked.");
    }
    ImGui::SameLine();
    bool autoSnap = layer.light.anchor.has_value() || ed.snap == SnapArm::Auto;
    if (ImGui::Checkbox("auto snap", &autoSnap)) {
        if (autoSnap) {
            ed.snap = SnapArm::Auto;
        } else {
            ed.snap = SnapArm::Off;
            try {
                const render::RenderSettings settings =
                    editor::renderSettingsFor(doc, ed.view.width(), ed.view.height());
                editor::releaseAnchor(doc, sel, render::sceneFrameContext(ed.view.camera(), settings));
            } catch (const Error& e) {
                ed.status.error(e.what());
            }
        }
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "Click on the model: the primitive stays on that surface point while the camera\n"
            "or the object moves (the style file keeps light.anchor).");
    }
    if (layer.light.anchor) {
        ImGui::Text("anchored at (%.3f, %.3f, %.3f)", layer.light.anchor->point[0], layer.light.anchor->point[1],
                    layer.light.anchor->point[2]);
    }
    drawShadowControls(ed, layer);
}

void drawShadowControls(EditorContext& ed, const Layer& layer) {
    editor::Document& doc = ed.doc;
    const int sel = doc.selected();
    ImGui::Separator();
    bool casts = layer.light.shadows.has_value();
    if (ImGui::Checkbox("casts shadows", &casts)) {
        if (const editor::Command* c = ed.commands.find("layer.casts-shadows")) {
            runCommand(ed, *c);
        }
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "The model casts shadows from this layer's light: in shadow the layer turns\n"
            "toward its own unlit end, with the edge its profile gives (crisp or soft).");
    }
    if (!layer.light.shadows) {
        return;
    }
    double softness = layer.light.shadows->softness, strength = layer.light.shadows->strength;
    const auto set = [&](double) {
        doc.preview([&](Style& s) {
            s.layers[static_cast<std::size_t>(sel)].light.shadows = LightShadows{softness, strength};
        });
    };
    editSlider(doc, "shadow softness", "softness", &softness, 0.0, 45.0, "%.1f°", 0, set);
    sliderTooltip("The light's size: 0° gives hard shadows, larger values soft edges that widen away from the caster.");
    editSlider(doc, "shadow strength", "strength", &strength, 0.0, 1.0, "%.2f", 0, set);
    sliderTooltip("How dark the shadow is: 1 turns the layer to its unlit end, 0.5 only halfway.");
}

}  // namespace primshade::editor_ui
