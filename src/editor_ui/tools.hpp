// The state of the editor's view tools (tools.cpp; internal to primshade::editor_ui).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "primshade/editor/badf.hpp"
#include "primshade/editor/inspect.hpp"
#include "primshade/editor/shape_info.hpp"
#include "primshade/editor_ui/editor_ui.hpp"
#include "primshade/gl/overlay.hpp"

namespace primshade::editor_ui {

// One BADF grid (the whole style, or the selected layer alone) and what it was made from.
struct BadfCache {
    std::unique_ptr<gl::Texture> texture;
    std::uint64_t revision = ~0ull;
    int layer = -2;
    editor::BadfSettings settings;
    editor::BadfGrid grid;
    std::string error;
};

struct Editor::Tools {
    BadfCache whole, layer;
    int badfComputations = 0;
    std::vector<unsigned char> bytes;

    std::unique_ptr<gl::WireframeOverlay> wire;
    std::uint64_t wireMesh = ~0ull;
    Mat4d wireView{}, wireProjection{};
    int wireW = 0, wireH = 0;

    int dragging = -1;  // the layer whose gizmo is being dragged
    bool dragFront = true;

    std::unique_ptr<gl::Texture> inspectTexture;
    editor::Inspection inspection;
    int inspectFrame = -1;
    editor::InspectChannel inspectChannel = editor::InspectChannel::None;
    int inspectLayer = -2;
};
// shape info's curvature histogram: bars over the panel's width (ImGui 1.86's
// PlotHistogram takes a width of -1 literally: the bars were not drawn), the range's ends
// and a mark where κ = 0 below it, with a tooltip.
void drawCurvatureHistogram(const editor::ShapeInfo& info);

}  // namespace primshade::editor_ui
