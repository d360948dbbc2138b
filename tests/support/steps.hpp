// Which pixels sit on a discontinuity of the shading model, for comparisons between two
// implementations (GL and CPU, float and the double oracle): there, rounding may put the
// two on different sides of a step, so their difference is bounded only by the share of
// such pixels; everywhere else a worst-case bound holds.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/image/image.hpp"

namespace primshade::test {

// True for pixel i when, for some layer l, u[l] lies within `du` (radians) of the layer's
// cut-off (the hard step of γ = 0, or the cusp of I where γ < 1), or when a stop of a
// constant ramp lies between p(u - du) and p(u + du). `u` holds one plane per frame layer
// (the AOVs of cpu::shade with aovs = true).
inline std::vector<bool> stepPixels(const FrameUniforms& frame, const std::vector<image::ImageF>& u, double du = 2e-3) {
    const std::size_t pixels = u.empty() ? 0 : u[0].data.size();
    std::vector<bool> out(pixels, false);
    for (std::size_t l = 0; l < frame.layers.size() && l < u.size(); ++l) {
        const LayerUniforms& L = frame.layers[l];
        const bool constantRamp = static_cast<Interpolation>(L.rampInterpolation) == Interpolation::Constant;
        for (std::size_t i = 0; i < pixels; ++i) {
            const float ui = u[l].data[i];
            if (ui >= static_cast<float>(std::numbers::pi) - 1e-6f) {
                continue;  // not shaded
            }
            if (std::abs(ui - L.cutoff) < du) {
                out[i] = true;
                continue;
            }
            if (constantRamp) {
                const float lo = shading::rampPosition(L, static_cast<float>(ui - du));
                const float hi = shading::rampPosition(L, static_cast<float>(ui + du));
                for (int s = 1; s < L.stopCount; ++s) {
                    const float pos =
                        frame.stops[static_cast<std::size_t>(L.stopOffset) + static_cast<std::size_t>(s)].pos;
                    if (pos >= std::min(lo, hi) && pos <= std::max(lo, hi)) {
                        out[i] = true;
                    }
                }
            }
        }
    }
    return out;
}

}  // namespace primshade::test
