// A G-buffer of SPEC §7 packed into the textures the shading pass reads (internal to
// primshade::gl; packing.glsl): GL rows (row 0 at the bottom), RGBA32F texels.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "primshade/image/gbuffer.hpp"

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

// The inverse for a read-back, GL rows [glFirst, glFirst + rows) of the W x H textures t0,
// t1, P and albedo (null: none), held from their first row (a read-back in chunks of rows),
// into g's planes (sized W x H; every pixel of every plane written, 0 where uncovered, so the
// planes need no clearing first; in parallel by rows). The covered pixels'
// -P.z range is accumulated into zMin, zMax; depthRangeOf gives [max(0, zMin), zMax], nullopt
// where no pixel was covered.
void unpackGBufferRows(const float* t0, const float* t1, const float* tp, const float* albedo, int W, int H,
                       int glFirst, int rows, image::GBuffer& g, float& zMin, float& zMax);
std::optional<std::array<double, 2>> depthRangeOf(float zMin, float zMax);

}  // namespace primshade::gl::detail
