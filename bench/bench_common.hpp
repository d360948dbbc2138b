// Shared by the benchmarks: the benchmark styles and the 1080p G-buffer.
#pragma once

#include <algorithm>

#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/image/gbuffer.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade::bench {

// bench/styles/{one,four,eight,sixteen}_layers.json: the mix described in docs/PERFORMANCE.md.
inline const char* styleFile(int layers) {
    switch (layers) {
        case 1: return PRIMSHADE_SOURCE_DIR "/bench/styles/one_layers.json";
        case 4: return PRIMSHADE_SOURCE_DIR "/bench/styles/four_layers.json";
        case 8: return PRIMSHADE_SOURCE_DIR "/bench/styles/eight_layers.json";
        default: return PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_layers.json";
    }
}

// bench/styles/sixteen_anisotropic.json: the worst case of issue 25, 16 layers that are all
// anisotropic highlights (α > 0, λ != 0) with curvature enhancement (μ != 0).
inline const char* worstStyleFile() { return PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_anisotropic.json"; }

inline FrameUniforms benchFrame(int layers) { return resolveFrame(loadStyle(styleFile(layers)), FrameContext{}); }

// A fully covered random 1920x1080 G-buffer (perspective, tangents, curvature).
inline const image::GBuffer& fullHdGBuffer() {
    static const image::GBuffer g = [] {
        image::GBuffer gb = test::randomGBuffer(1920, 1080, 42);
        std::fill(gb.a.begin(), gb.a.end(), 1.0f);  // every pixel shaded
        return gb;
    }();
    return g;
}

}  // namespace primshade::bench
