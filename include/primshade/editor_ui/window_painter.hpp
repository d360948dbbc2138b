// primshade::editor_ui: drawing a frame's Dear ImGui draw data into the window, with the
// panels kept as pixels while only the 3D view changes (an orbit, a drag of the camera,
// the timeline playing). On a software rasteriser the panels' text and widgets cost about
// as much again as drawing the view's picture into the window.
#pragma once

#include <array>
#include <cstddef>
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
    void paint(ImDrawData& data, int width, int height, std::array<float, 3> clear);

    bool redrawPanels = false;
    // The frames so far that copied the panels from the layer.
    std::size_t framesReused() const { return reused_; }

private:
    std::vector<unsigned char> panels_;  // the last frame's panel draw lists, as bytes
    std::vector<unsigned char> bytes_;   // this frame's (the memory kept between frames)
    bool layerHoldsPanels_ = false;      // layer_ holds panels_' pixels
    gl::WindowLayer layer_;
    std::size_t reused_ = 0;
};

}  // namespace primshade::editor_ui
