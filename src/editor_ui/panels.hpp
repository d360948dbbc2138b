// Panels of primshade::editor_ui drawn from the document alone (internal).
#pragma once

#include "primshade/core/frame.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor_ui {

// The profile plot: I(u) over u in [0°, 180°] on the ramp's colours K(u), with the
// fall-off f and the cut-off c as handles that can be dragged.
void drawProfilePlot(editor::Document& doc, const Layer& layer, const FrameContext& ctx, bool modifyAll,
                     editor::ModifyMode mode);

// The colour tab: the ramp editor (stops, colour and alpha, interpolation, domain,
// Offset and Slope). `selectedStop` is the stop being edited. A keyed ramp is edited at
// key `rampKey` (editor::editRampKey keeps the keys' stop counts equal); -1: not editable.
void drawRampEditor(editor::Document& doc, const Layer& layer, int& selectedStop, int rampKey = -1);

}  // namespace primshade::editor_ui
