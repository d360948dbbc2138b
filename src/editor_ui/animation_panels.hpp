// The editor's animation panels (internal): the timeline strip, the key buttons, the curve
// editor and the pins of anchored lights. They drive editor::Document through the key
// commands of editor/animation.hpp.
#pragma once

#include <imgui.h>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/editor/animation.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor_ui {

// What the animation panels remember between frames.
struct AnimationUi {
    bool showCurves = false;
    editor::ParamId curveParam = editor::ParamId::Cutoff;  // the curve editor's parameter
    int selectedKey = -1;
    bool dragging = false;
    std::optional<editor::CursorSample> cursor;  // the depth and facing last under the cursor
};

// The driver values the key buttons key at now.
editor::DriverPositions driverPositions(const editor::Document& doc, const AnimationUi& ui);

// The timeline strip (play and pause, the frame slider, the range, fps, the curve editor
// toggle), `width` wide at the cursor. Marks the selected layer's time keys on the slider
// (parameters, light angles, the keyed ramp).
void drawTimeline(editor::Document& doc, AnimationUi& ui, float width);
inline constexpr float kTimelineHeight = 34.0f;

// The key button of parameter `id` of layer `layer`: a diamond, filled when the parameter
// has a key at the current driver value (the time, or the depth or facing under the
// cursor), outlined in yellow when it is keyed elsewhere, grey when constant. A click adds
// a key there or deletes it; a right click opens the curve editor on the parameter.
void drawKeyButton(editor::Document& doc, AnimationUi& ui, int layer, editor::ParamId id, const FrameContext& ctx);

// The colour tab's key button for the layer's ramp (as drawKeyButton), with the keys of a
// keyed ramp as buttons that go to them (time). Returns the key at the current driver
// value (the one the ramp editor edits), or -1.
int drawRampKeyButton(editor::Document& doc, AnimationUi& ui, int layer, const FrameContext& ctx);

// A slider for a keyed parameter: its value at the current driver value; a drag keys it
// there. Greyed out when the driver value is not known (hover the model first).
void drawKeyedSlider(editor::Document& doc, AnimationUi& ui, int layer, editor::ParamId id, const char* label,
                     const FrameContext& ctx, float width);

// The curve editor window of the selected layer's ui.curveParam.
void drawCurveEditor(editor::Document& doc, AnimationUi& ui, const FrameContext& ctx);

// Pins on the anchored lights' points of the enabled layers: the object-space point seen
// through `camera` (objectToWorld, then worldToCamera) on the view image at `origin`
// (`scale` image pixels per view pixel, `width` x `height` view pixels). With `g` (the view's
// G-buffer, rows top first) a point behind the surface is drawn hollow.
void drawAnchorPins(const Style& style, const Camera& camera, const Mat4d& objectToWorld, const GBuffer* g, int width,
                    int height, ImVec2 origin, float scale, int selectedLayer);

}  // namespace primshade::editor_ui
