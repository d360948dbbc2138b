// Shading only the mesh's rectangle of a frame (crop.hpp).
#include "crop.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>

namespace primshade::render::detail {

std::array<float, 4> uncoveredColor(const FrameUniforms& frame) {
    return frame.transparent != 0
               ? std::array<float, 4>{0, 0, 0, 0}
               : std::array<float, 4>{frame.background[0], frame.background[1], frame.background[2], 1};
}

void composeCropped(const image::ImageF& crop, const std::array<int, 4>& rect, const std::array<float, 4>& background,
                    int width, int height, image::ImageF& out) {
    out.width = width, out.height = height, out.channels = 4;
    out.data.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
    const bool any = rect[2] > 0 && rect[3] > 0;
    tbb::parallel_for(0, height, [&](int y) {
        float* row = out.row(y);
        const int glRow = height - 1 - y;
        const bool inside = any && glRow >= rect[1] && glRow < rect[1] + rect[3];
        const int x0 = inside ? rect[0] : width, x1 = inside ? rect[0] + rect[2] : width;
        const auto fill = [&](int from, int to) {
            for (int x = from; x < to; ++x) {
                std::copy(background.begin(), background.end(), row + 4 * static_cast<std::ptrdiff_t>(x));
            }
        };
        fill(0, x0);
        if (inside) {
            const float* from = crop.row(rect[1] + rect[3] - 1 - glRow);
            std::copy(from, from + 4 * static_cast<std::ptrdiff_t>(rect[2]), row + 4 * static_cast<std::ptrdiff_t>(x0));
        }
        fill(x1, width);
    });
}

}  // namespace primshade::render::detail
