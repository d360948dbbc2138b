// Small widgets the editor's panels share (widgets.hpp).
#include "widgets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace primshade::editor_ui {

namespace {

// Where `v` lies in [lo, hi], 0 to 1 (logarithmic: on |v|'s log scale, for ranges that
// are symmetric about 0 as χ's is: the middle is 0).
float fraction(double v, double lo, double hi, bool logarithmic) {
    if (!(hi > lo)) {
        return 0.0f;
    }
    if (logarithmic && lo < 0 && hi > 0) {
        const double m = std::max(-lo, hi);
        const double eps = 1e-3;  // |v| under it reads as 0
        const double t = std::log(std::max(std::abs(v), eps) / eps) / std::log(m / eps);
        return static_cast<float>(0.5 + (v < 0 ? -0.5 : 0.5) * std::clamp(t, 0.0, 1.0));
    }
    return static_cast<float>(std::clamp((v - lo) / (hi - lo), 0.0, 1.0));
}

}  // namespace

bool valueSlider(const char* label, double* value, double lo, double hi, const char* format, ImGuiSliderFlags flags) {
    const float width = std::max(ImGui::CalcItemWidth(), 40.0f);
    // Logarithmic drags are in the range's parametric space (ImGui divides by hi - lo).
    const float speed = static_cast<float>((hi - lo) / static_cast<double>(width));
    const bool changed = ImGui::DragScalar(label, ImGuiDataType_Double, value, speed, &lo, &hi, format,
                                           flags | ImGuiSliderFlags_AlwaysClamp);
    if (!ImGui::IsItemActive() || !ImGui::GetIO().WantTextInput) {
        const ImVec2 min = ImGui::GetItemRectMin();
        const float h = ImGui::GetFrameHeight();
        const float f = fraction(*value, lo, hi, (flags & ImGuiSliderFlags_Logarithmic) != 0);
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImU32 colour = ImGui::GetColorU32(ImGuiCol_SliderGrab);
        dl->AddRectFilled(ImVec2(min.x + 1, min.y + h - 3), ImVec2(min.x + 1 + (width - 2) * f, min.y + h - 1), colour);
    }
    return changed;
}

void sliderTooltip(const char* text) {
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("%s\n%s", text, kSliderHint);
    }
}

bool drawFileList(editor::FileBrowser& browser, std::array<char, 1024>& field, float height) {
    ImGui::TextDisabled("in %s", browser.folder().string().c_str());
    if (!browser.error().empty()) {
        ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", browser.error().c_str());
    }
    bool confirmed = false;
    std::string go;  // the folder to go to once the list is drawn
    ImGui::BeginChild("files", ImVec2(520, height), true);
    if (ImGui::Selectable("..  (the folder above)")) {
        go = "..";
    }
    for (const editor::FolderEntry& e : browser.entries()) {
        const std::string label = e.folder ? e.name + "/" : e.name;
        const bool current = !e.folder && e.name == field.data();
        if (ImGui::Selectable(label.c_str(), current, ImGuiSelectableFlags_AllowDoubleClick)) {
            if (e.folder) {
                go = e.name;
            } else {
                std::snprintf(field.data(), field.size(), "%s", e.name.c_str());
                confirmed = ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left);
            }
        }
    }
    if (browser.entries().empty() && browser.error().empty()) {
        ImGui::TextDisabled("(no files of this kind here)");
    }
    ImGui::EndChild();
    if (go == "..") {
        browser.up();
    } else if (!go.empty()) {
        browser.enter(go);
    }
    return confirmed;
}

}  // namespace primshade::editor_ui
