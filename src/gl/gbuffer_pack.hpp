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

// The inverse for a read-back: the textures t0, t1, P and (when not null) albedo, W x H in
// GL rows, into g's planes (allocated; covered pixels only, in parallel by rows). Returns the
// covered pixels' view-depth range [max(0, min -P.z), max -P.z], nullopt where none is covered.
std::optional<std::array<double, 2>> unpackGBuffer(const std::vector<float>& t0, const std::vector<float>& t1,
                                                   const std::vector<float>& tp, const std::vector<float>* albedo,
                                                   int W, int H, image::GBuffer& g);

}  // namespace primshade::gl::detail
