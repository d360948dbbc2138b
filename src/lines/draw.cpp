// Strokes drawn over the composite (SPEC §6b): each segment a capsule whose width and
// opacity interpolate along it; a pixel's coverage is the covered fraction of the pixel's
// extent across the stroke (the 1D overlap of [d - 1/2, d + 1/2] with [-w/2, w/2], d the
// distance from the pixel centre to the stroke's centre line), the largest over a line
// set's segments, so joins and crossings of one set do not darken. Each set composites
// with its blend mode (SPEC §4) in the frame's blend space.
#include <algorithm>
#include <cmath>

#include "primshade/core/assert.hpp"
#include "primshade/core/color.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

float blendChannel(BlendMode mode, float c, float k, float a) {
    switch (mode) {
        case BlendMode::Over: return c * (1 - a) + k * a;
        case BlendMode::Add: return c + k * a;
        case BlendMode::Multiply: return c * (1 - a + a * k);
        case BlendMode::Screen: return c + a * (k - c * k);
        case BlendMode::Lighten: return c + a * (std::max(c, k) - c);
        case BlendMode::Darken: return c + a * (std::min(c, k) - c);
    }
    return c;
}

// The pixel's covered fraction across a stroke of half-width r at distance d.
double coverageAcross(double d, double r) { return std::clamp(std::min(d + 0.5, r) - std::max(d - 0.5, -r), 0.0, 1.0); }

// The largest alpha (coverage x opacity) of a set's strokes per pixel, over the rows
// [row0, row1) of the output; `alpha` is width x (row1 - row0). Returns false when no
// pixel is touched.
bool setAlpha(const std::vector<Stroke>& strokes, std::size_t set, int width, int row0, int row1,
              std::vector<float>& alpha) {
    bool any = false;
    for (const Stroke& stroke : strokes) {
        if (stroke.lineSet != set || stroke.points.size() < 2) {
            continue;
        }
        const std::size_t count = stroke.points.size() + (stroke.closed ? 1 : 0);
        for (std::size_t i = 0; i + 1 < count; ++i) {
            const StrokePoint& p = stroke.points[i];
            const StrokePoint& q = stroke.points[(i + 1) % stroke.points.size()];
            const double r0 = p.width / 2, r1 = q.width / 2;
            const double reach = std::max(r0, r1) + 1;
            const int x0 = std::max(0, static_cast<int>(std::floor(std::min(p.x, q.x) - reach)));
            const int x1 = std::min(width - 1, static_cast<int>(std::ceil(std::max(p.x, q.x) + reach)));
            const int y0 = std::max(row0, static_cast<int>(std::floor(std::min(p.y, q.y) - reach)));
            const int y1 = std::min(row1 - 1, static_cast<int>(std::ceil(std::max(p.y, q.y) + reach)));
            const double dx = q.x - p.x, dy = q.y - p.y, len2 = dx * dx + dy * dy;
            for (int y = y0; y <= y1; ++y) {
                float* row = alpha.data() + static_cast<std::size_t>(y - row0) * static_cast<std::size_t>(width);
                const double cy = y + 0.5;
                for (int x = x0; x <= x1; ++x) {
                    const double cx = x + 0.5;
                    const double t = len2 > 0 ? std::clamp(((cx - p.x) * dx + (cy - p.y) * dy) / len2, 0.0, 1.0) : 0.0;
                    const double d = std::hypot(cx - (p.x + t * dx), cy - (p.y + t * dy));
                    const double r = r0 + t * (r1 - r0);
                    const double cov = coverageAcross(d, r);
                    if (cov <= 0) {
                        continue;
                    }
                    const auto a = static_cast<float>(cov * (p.opacity + t * (q.opacity - p.opacity)));
                    if (a > row[x]) {
                        row[x] = a;
                        any = true;
                    }
                }
            }
        }
    }
    return any;
}

}  // namespace

void drawStrokes(const std::vector<Stroke>& strokes, const Style& style, const FrameUniforms& frame,
                 image::ImageF& color, int rowOffset) {
    PRIMSHADE_EXPECTS(color.channels == 4, "strokes are drawn over RGBA");
    const int width = color.width;
    const int row0 = std::max(0, rowOffset);
    const int row1 = rowOffset + color.height;
    if (strokes.empty() || width <= 0 || row1 <= row0) {
        return;
    }
    const bool linear = static_cast<BlendSpace>(frame.blendSpace) == BlendSpace::Linear;
    const bool transparent = frame.transparent != 0;
    std::vector<float> alpha;
    for (std::size_t s = 0; s < style.lines.size(); ++s) {
        const LineSet& set = style.lines[s];
        if (!set.enabled) {
            continue;
        }
        alpha.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(row1 - row0), 0.0f);
        if (!setAlpha(strokes, s, width, row0, row1, alpha)) {
            continue;
        }
        float k[3] = {static_cast<float>(set.color.r), static_cast<float>(set.color.g),
                      static_cast<float>(set.color.b)};
        if (linear) {
            for (float& c : k) {
                c = srgbToLinear(c);
            }
        }
        for (int y = row0; y < row1; ++y) {
            const float* arow = alpha.data() + static_cast<std::size_t>(y - row0) * static_cast<std::size_t>(width);
            float* px = color.row(y - rowOffset);
            for (int x = 0; x < width; ++x, px += 4) {
                const float a = arow[x];
                if (a <= 0) {
                    continue;
                }
                if (!transparent) {
                    for (int c = 0; c < 3; ++c) {
                        px[c] = blendChannel(set.blend, px[c], k[c], a);
                    }
                    continue;
                }
                // Over a transparent background: the blend over the covered part, the
                // stroke over the empty part; straight colour again.
                const float under = px[3];
                const float out = under + a * (1 - under);
                for (int c = 0; c < 3; ++c) {
                    const float blended = under > 0 ? blendChannel(set.blend, px[c], k[c], a) : 0.0f;
                    px[c] = out > 0 ? (blended * under + k[c] * a * (1 - under)) / out : 0.0f;
                }
                px[3] = out;
            }
        }
    }
}

void lineCoverage(const std::vector<Stroke>& strokes, const Style& style, int width, int height, int rowOffset,
                  image::ImageF& out) {
    out.width = width;
    out.height = height;
    out.channels = 1;
    out.data.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(std::max(height, 0)), 0.0f);
    const int row0 = std::max(0, rowOffset);
    const int row1 = rowOffset + height;
    if (strokes.empty() || width <= 0 || row1 <= row0) {
        return;
    }
    std::vector<float> alpha;
    for (std::size_t s = 0; s < style.lines.size(); ++s) {
        if (!style.lines[s].enabled) {
            continue;
        }
        alpha.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(row1 - row0), 0.0f);
        if (!setAlpha(strokes, s, width, row0, row1, alpha)) {
            continue;
        }
        for (int y = row0; y < row1; ++y) {
            const float* arow = alpha.data() + static_cast<std::size_t>(y - row0) * static_cast<std::size_t>(width);
            float* cov = out.row(y - rowOffset);
            for (int x = 0; x < width; ++x) {
                cov[x] += arow[x] * (1 - cov[x]);
            }
        }
    }
}

}  // namespace primshade::lines
