// primshade::editor_ui: drawing a frame's Dear ImGui draw data into the window, with the
// panels kept as pixels while only the 3D view changes (an orbit, a drag of the camera,
// the timeline playing). On a software rasteriser the panels' text and widgets cost about
// as much again as drawing the view's picture into the window.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "primshade/gl/window.hpp"

struct ImDrawData;

namespace primshade::editor_ui {

class WindowPainter {
public:
    // Draws `data` into the window's framebuffer (width x height pixels) over the colour
    // `clear`: the pixels of gl::beginWindowFrame and ImGui_ImplOpenGL3_RenderDrawData (but
    // for a few anti-aliased edge pixels of kept panels, one level apart on llvmpipe:
    // gl::WindowLayer). The draw lists of the windows other than the view ("view" and its
    // children) are the panels. When they are the same as the last frame's for the second
    // frame running, they are drawn once into a gl::WindowLayer and that layer is copied
    // into the window in the frames after, while they stay the same, before the view's lists
    // are drawn over it. That needs the panels and the view not to overlap (a menu or a
    // tooltip over the view does), the panels to draw with the font atlas only (a texture's
    // contents could change under the same draw list) and without draw callbacks; otherwise
    // the frame is drawn whole. `redrawPanels` turns the reuse off.
    // `opaque`: a box (x0, y0, x1, y1, ImGui's screen pixels) that the view's lists cover
    // with opaque pixels this frame (Editor::viewPictureBox), which a frame presented in
    // part (below) need not clear.
    void paint(ImDrawData& data, int width, int height, std::array<float, 3> clear,
               std::optional<std::array<float, 4>> opaque = std::nullopt);

    bool redrawPanels = false;
    // The frames so far that copied the panels from the layer.
    std::size_t framesReused() const { return reused_; }

    // With presentRegions (set where gl::canPresentRegion), a frame whose panels are those
    // the window already shows draws only what the view may have changed: the view's
    // picture (`opaque`) and the boxes of the view's lists, this frame's and the last's
    // (cleared around the picture, then the lists drawn: their pixels of a whole frame).
    // presentBoxes() names those boxes (x, y from the window's bottom left, GL's rows; width
    // x height): the host presents them alone (gl::presentRegion), the panels staying on
    // screen as they are. That needs the host to present every painted frame, whole where
    // presentBoxes() is empty, and no panel to reach into a box it clears. The screen's
    // pixels are those of a whole frame; the back buffer's elsewhere are not (read it after
    // a whole frame only).
    bool presentRegions = false;
    const std::optional<std::vector<std::array<int, 4>>>& presentBoxes() const { return presentBoxes_; }
    // The window's pixels on screen were lost (an expose): the next frame is presented whole.
    void invalidatePresented() { shown_ = false; }
    // The frames so far that were presented in part (presentBoxes()).
    std::size_t framesPresentedInPart() const { return partial_; }

private:
    std::vector<unsigned char> panels_;  // the last frame's panel draw lists, as bytes
    std::vector<unsigned char> bytes_;   // this frame's (the memory kept between frames)
    bool layerHoldsPanels_ = false;      // layer_ holds panels_' pixels
    gl::WindowLayer layer_;
    std::size_t reused_ = 0;
    // presentRegions: whether the window shows panels_ (the last frame was presented), the
    // boxes of the pixels the view's lists of the last frame may touch (x0, y0, x1, y1 from
    // the top left), this frame's boxes to present.
    bool shown_ = false;
    std::vector<std::array<float, 4>> lastViewLists_;
    std::optional<std::vector<std::array<int, 4>>> presentBoxes_;
    std::size_t partial_ = 0;
};

}  // namespace primshade::editor_ui
