// View > Camera (panels.hpp): the view's camera (azimuth, elevation, distance, pan), which
// can be typed or dragged, and the `primshade render` command line that renders the view
// (editor/command_line.hpp), copied to the clipboard.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "panels.hpp"
#include "primshade/editor/command_line.hpp"
#include "widgets.hpp"

namespace primshade::editor_ui {

namespace {

// The camera's distance in bounding-sphere radii as the view has it (also while it fits).
double viewDistanceRadii(const EditorContext& ed) {
    const double radius = std::max(ed.view.objectSphere().radius, 1e-9);
    return ed.doc.viewport().camera.distanceRadii.value_or(ed.view.camera().distance / radius);
}

// The output name of the command: the export dialog's, else the style's name as PNG.
std::string commandOutput(const EditorContext& ed) {
    if (ed.dialogs.exportPath[0] != '\0') {
        return ed.dialogs.exportPath.data();
    }
    return (ed.doc.untitled() ? std::string("render") : ed.doc.stylePath().stem().string()) + ".png";
}

}  // namespace

std::string cameraSummary(const EditorContext& ed) {
    const OrbitParams& cam = ed.doc.viewport().camera;
    const Vec3d& pan = ed.doc.viewport().pan;
    char buf[160];
    std::snprintf(buf, sizeof buf, "camera %.1f°, %.1f°, %.2f R%s, pan %.3g, %.3g, %.3g", cam.azimuthDeg,
                  cam.elevationDeg, viewDistanceRadii(ed), cam.distanceRadii ? "" : " (fit)", pan[0], pan[1], pan[2]);
    return buf;
}

std::string renderCommand(const EditorContext& ed, std::string* warning) {
    return editor::renderCommandLine(editor::renderCommandFor(ed.doc, ed.dialogs.exportSize[0],
                                                              ed.dialogs.exportSize[1], commandOutput(ed), warning));
}

void copyRenderCommand(EditorContext& ed) {
    std::string warning;
    const std::string command = renderCommand(ed, &warning);
    ImGui::SetClipboardText(command.c_str());
    if (warning.empty()) {
        ed.status.info("copied: " + command);
    } else {
        ed.status.error("copied the render command, but " + warning);
    }
}

void drawCameraWindow(EditorContext& ed) {
    editor::Document& doc = ed.doc;
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + kPanelWidth + 20, vp->WorkPos.y + 60), ImGuiCond_Appearing);
    ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
    if (!ImGui::Begin("camera", &ed.windows.camera)) {
        ImGui::End();
        return;
    }
    editor::ViewportSettings view = doc.viewport();  // the edits below, set at the end
    OrbitParams& cam = view.camera;
    bool moved = false;
    ImGui::SetNextItemWidth(200);
    moved |= valueSlider("azimuth", &cam.azimuthDeg, -180.0, 180.0, "%.2f°");
    sliderTooltip("The camera's turn around the up axis (0°: in front, 90°: from the right).");
    ImGui::SetNextItemWidth(200);
    moved |= valueSlider("elevation", &cam.elevationDeg, -89.0, 89.0, "%.2f°");
    sliderTooltip("The camera's height above (positive) or below the horizon.");
    double d = viewDistanceRadii(ed);
    ImGui::SetNextItemWidth(200);
    if (valueSlider("distance", &d, 1.05, 1000.0, "%.3f R", ImGuiSliderFlags_Logarithmic)) {
        cam.distanceRadii = d;
        moved = true;
    }
    sliderTooltip("From the camera to the scene's centre, in bounding-sphere radii R (the wheel zooms).");
    if (!cam.distanceRadii) {
        ImGui::SameLine();
        ImGui::TextDisabled("(fits the scene, as F does)");
    }
    float pan[3] = {static_cast<float>(view.pan[0]), static_cast<float>(view.pan[1]), static_cast<float>(view.pan[2])};
    ImGui::SetNextItemWidth(300);
    const float step = static_cast<float>(std::max(ed.view.objectSphere().radius, 1e-6) / 200.0);
    if (ImGui::DragFloat3("pan", pan, step, 0.0f, 0.0f, "%.3f")) {
        view.pan = {pan[0], pan[1], pan[2]};
        moved = true;
    }
    sliderTooltip("World units added to the orbit centre (right drag in the view pans).");
    if (moved) {
        doc.setViewport(view);
    }
    ImGui::Separator();
    std::string warning;
    const std::string command = renderCommand(ed, &warning);
    ImGui::TextDisabled("renders this view at the export size (%dx%d) and time:", ed.dialogs.exportSize[0],
                        ed.dialogs.exportSize[1]);
    ImGui::PushTextWrapPos(ImGui::GetContentRegionAvail().x);
    ImGui::TextUnformatted(command.c_str());
    if (!warning.empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.3f, 1.0f), "%s", warning.c_str());
    }
    ImGui::PopTextWrapPos();
    if (ImGui::Button("Copy command line")) {
        copyRenderCommand(ed);
    }
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("Copies the primshade render command to the clipboard (View > Copy render command).");
    }
    ImGui::End();
}

}  // namespace primshade::editor_ui
