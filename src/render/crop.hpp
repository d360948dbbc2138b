// Shading only the mesh's rectangle of a frame (internal to primshade::render): every pixel
// outside gl::Renderer::coveredRect() is uncovered, and the C++ engine writes the same value
// at every uncovered pixel, so a frame can read back and shade that rectangle alone and be
// the whole frame's pixels, bit for bit (the SPEC §4b quads kept: the rectangle grown to
// them: image::quadAligned). SceneRenderer's one-band frames and the editor's view
// (ViewRenderer) do.
#pragma once

#include <array>

#include "primshade/core/shading.hpp"
#include "primshade/image/image.hpp"

namespace primshade::render::detail {

// What the engine writes where a pixel is uncovered (cpu::ShadedImage::color): the
// background's colour with alpha 1, or 0 where it is transparent.
std::array<float, 4> uncoveredColor(const FrameUniforms& frame);

// `out` (made width x height x 4, row 0 the top): `background` everywhere but inside
// `rect` (GL rows), which holds `crop` (rect's size, row 0 its top). In parallel by rows.
void composeCropped(const image::ImageF& crop, const std::array<int, 4>& rect, const std::array<float, 4>& background,
                    int width, int height, image::ImageF& out);

}  // namespace primshade::render::detail
