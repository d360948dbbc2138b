// A G-buffer of SPEC §7 packed into the textures the shading pass reads (internal to
// primshade::gl; packing.glsl): GL rows (row 0 at the bottom), RGBA32F texels.
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <optional>
#include <vector>

#include "primshade/image/gbuffer.hpp"
#include "view_math.hpp"

namespace primshade::gl::detail {

struct PackedGBuffer {
    std::vector<float> t0;        // oct n, oct v
    std::vector<float> t1;        // oct t (or kNoTangent), A, κ
    std::vector<float> position;  // view-space P, w = 1 (0 where uncovered or absent)
    std::vector<float> albedo;    // SPEC §4c: rgb (1 where absent), material index; empty without C and M
};

// Throws Error("setGBuffer: ...") where a plane's size differs from the G-buffer's, a
// perspective G-buffer has no positions, or a covered pixel has |P| < 1e-12 there.
PackedGBuffer packGBuffer(const image::GBuffer& gbuffer);

// The inverse for a read-back, GL rows [glFirst, glFirst + rows) of the window ({x, y, w, h},
// GL rows) of the G-buffer targets t0, t1, P and albedo (null: none), columns [x0, x0 +
// count) of the targets held from their first row (a read-back in chunks of rows of the
// rectangle the G-buffer pass wrote; t1 null: rows of which no texel was read, all
// uncovered), into g's planes (sized w x h, row 0 the window's top; every pixel of every
// plane written, 0 where uncovered or outside the columns, so the planes need no clearing
// first; the albedo planes where g has them; in parallel by rows). The covered pixels' -P.z
// range is accumulated into zMin, zMax; depthRangeOf gives [max(0, zMin), zMax], nullopt
// where no pixel was covered.
struct StagedColumns {
    int x0 = 0, count = 0;
};
void unpackGBufferRows(const float* t0, const float* t1, const float* tp, const float* albedo, const PixelRect& window,
                       int glFirst, int rows, StagedColumns columns, image::GBuffer& g, float& zMin, float& zMax);
std::optional<std::array<double, 2>> depthRangeOf(float zMin, float zMax);

// A read-back of the pixels of `window` ({x, y, w, h}, GL rows) of the G-buffer targets
// `textures` (t0, t1, P and, with staged 4, the albedo) into g's planes (sized w x h),
// reading only the texels of `rect` (GL rows; every pixel outside it uncovered, written
// 0): in chunks of rows of about 1 MB of staging each (`staging`, one vector a target,
// reused from call to call), each unpacked while it is in cache (unpackGBufferRows; zMin,
// zMax accumulated).
void readBackRect(const GLuint* textures, int staged, const PixelRect& rect, const PixelRect& window,
                  std::vector<float>* staging, image::GBuffer& g, float& zMin, float& zMax);

}  // namespace primshade::gl::detail
