// Small widgets the editor's panels share (internal to primshade::editor_ui).
#pragma once

#include <imgui.h>

#include <array>

#include "primshade/editor/folder.hpp"

namespace primshade::editor_ui {

// How a value slider is used, for the end of its tooltip.
inline constexpr const char* kSliderHint = "Drag to change; Ctrl+click or double-click to type an exact value.";

// A value slider: dragging moves the value by the drag's length (the full width spans
// [lo, hi]), so a plain click never jumps to where it lands, as ImGui's SliderScalar
// does; Ctrl+click or a double-click types an exact value (clamped to [lo, hi]). A bar
// along the bottom of the frame shows where the value lies in [lo, hi]. `flags`: ImGui's
// slider flags (ImGuiSliderFlags_Logarithmic). Returns true when the value changed.
bool valueSlider(const char* label, double* value, double lo, double hi, const char* format,
                 ImGuiSliderFlags flags = 0);

// The tooltip of the item just drawn, when it is hovered: `text`, then kSliderHint.
void sliderTooltip(const char* text);

// A file dialog's list of the folder it shows (editor::FileBrowser), under its path
// field: the folder, "..", its sub-folders (a click goes in) and its files (a click puts
// the name in `field`). Returns true when a file was double-clicked (the dialog's OK).
bool drawFileList(editor::FileBrowser& browser, std::array<char, 1024>& field, float height = 220.0f);

}  // namespace primshade::editor_ui
