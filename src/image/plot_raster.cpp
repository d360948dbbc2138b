// The profile plot rasteriser (plot_raster.hpp): exact-area rectangles, distance-based
// anti-aliased strokes and discs, and stb_easy_font's segment font for the labels.
#include "primshade/image/plot_raster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <stb_easy_font.h>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"

namespace primshade::image {

namespace {

// A drawing surface: the image and the clip rectangle [cx0, cx1) x [cy0, cy1).
struct Canvas {
    ImageF& image;
    int cx0, cy0, cx1, cy1;

    void blend(int px, int py, const PlotColor& c, float coverage) const {
        if (px < cx0 || py < cy0 || px >= cx1 || py >= cy1 || coverage <= 0.0f) {
            return;
        }
        float* p = image.row(py) + static_cast<std::ptrdiff_t>(px) * 4;
        const float a = std::clamp(c.a * coverage, 0.0f, 1.0f);
        const float outA = a + p[3] * (1.0f - a);
        if (outA <= 0.0f) {
            return;
        }
        p[0] = (c.r * a + p[0] * p[3] * (1.0f - a)) / outA;
        p[1] = (c.g * a + p[1] * p[3] * (1.0f - a)) / outA;
        p[2] = (c.b * a + p[2] * p[3] * (1.0f - a)) / outA;
        p[3] = outA;
    }

    // An axis-aligned rectangle in pixel coordinates, edges anti-aliased by area.
    void fillRect(float x0, float y0, float x1, float y1, const PlotColor& c) const {
        if (x1 < x0) {
            std::swap(x0, x1);
        }
        if (y1 < y0) {
            std::swap(y0, y1);
        }
        const int ix0 = std::max(cx0, static_cast<int>(std::floor(x0)));
        const int ix1 = std::min(cx1, static_cast<int>(std::ceil(x1)));
        const int iy0 = std::max(cy0, static_cast<int>(std::floor(y0)));
        const int iy1 = std::min(cy1, static_cast<int>(std::ceil(y1)));
        for (int py = iy0; py < iy1; ++py) {
            const float cy = std::min(y1, static_cast<float>(py + 1)) - std::max(y0, static_cast<float>(py));
            for (int px = ix0; px < ix1; ++px) {
                const float cx = std::min(x1, static_cast<float>(px + 1)) - std::max(x0, static_cast<float>(px));
                blend(px, py, c, cx * cy);
            }
        }
    }

    // A polyline of width `width` pixels: the coverage of the whole line is the maximum
    // over its segments, so joints are not drawn twice.
    void strokePolyline(const std::vector<PlotPoint>& pts, float width, const PlotColor& c) const {
        if (pts.empty()) {
            return;
        }
        const float hw = 0.5f * width;
        float minX = pts[0].x, maxX = pts[0].x, minY = pts[0].y, maxY = pts[0].y;
        for (const PlotPoint& p : pts) {
            minX = std::min(minX, p.x);
            maxX = std::max(maxX, p.x);
            minY = std::min(minY, p.y);
            maxY = std::max(maxY, p.y);
        }
        const int bx0 = std::max(cx0, static_cast<int>(std::floor(minX - hw - 1)));
        const int by0 = std::max(cy0, static_cast<int>(std::floor(minY - hw - 1)));
        const int bx1 = std::min(cx1, static_cast<int>(std::ceil(maxX + hw + 1)));
        const int by1 = std::min(cy1, static_cast<int>(std::ceil(maxY + hw + 1)));
        if (bx1 <= bx0 || by1 <= by0) {
            return;
        }
        const int bw = bx1 - bx0;
        std::vector<float> cov(static_cast<std::size_t>(bw) * static_cast<std::size_t>(by1 - by0), 0.0f);
        const auto segment = [&](PlotPoint a, PlotPoint b) {
            const int sx0 = std::max(bx0, static_cast<int>(std::floor(std::min(a.x, b.x) - hw - 1)));
            const int sx1 = std::min(bx1, static_cast<int>(std::ceil(std::max(a.x, b.x) + hw + 1)));
            const int sy0 = std::max(by0, static_cast<int>(std::floor(std::min(a.y, b.y) - hw - 1)));
            const int sy1 = std::min(by1, static_cast<int>(std::ceil(std::max(a.y, b.y) + hw + 1)));
            const float dx = b.x - a.x, dy = b.y - a.y;
            const float len2 = dx * dx + dy * dy;
            for (int py = sy0; py < sy1; ++py) {
                for (int px = sx0; px < sx1; ++px) {
                    const float qx = static_cast<float>(px) + 0.5f - a.x;
                    const float qy = static_cast<float>(py) + 0.5f - a.y;
                    const float t = len2 > 0 ? std::clamp((qx * dx + qy * dy) / len2, 0.0f, 1.0f) : 0.0f;
                    const float ex = qx - t * dx, ey = qy - t * dy;
                    const float k = std::clamp(hw + 0.5f - std::sqrt(ex * ex + ey * ey), 0.0f, 1.0f);
                    float& slot = cov[static_cast<std::size_t>(py - by0) * static_cast<std::size_t>(bw) +
                                      static_cast<std::size_t>(px - bx0)];
                    slot = std::max(slot, k);
                }
            }
        };
        if (pts.size() == 1) {
            segment(pts[0], pts[0]);
        }
        for (std::size_t i = 1; i < pts.size(); ++i) {
            segment(pts[i - 1], pts[i]);
        }
        for (int py = by0; py < by1; ++py) {
            for (int px = bx0; px < bx1; ++px) {
                blend(px, py, c,
                      cov[static_cast<std::size_t>(py - by0) * static_cast<std::size_t>(bw) +
                          static_cast<std::size_t>(px - bx0)]);
            }
        }
    }

    void fillDisc(float x, float y, float r, const PlotColor& c) const {
        const int x0 = static_cast<int>(std::floor(x - r - 1)), x1 = static_cast<int>(std::ceil(x + r + 1));
        const int y0 = static_cast<int>(std::floor(y - r - 1)), y1 = static_cast<int>(std::ceil(y + r + 1));
        for (int py = y0; py < y1; ++py) {
            for (int px = x0; px < x1; ++px) {
                const float d = std::hypot(static_cast<float>(px) + 0.5f - x, static_cast<float>(py) + 0.5f - y);
                blend(px, py, c, std::clamp(r + 0.5f - d, 0.0f, 1.0f));
            }
        }
    }
};

constexpr std::string_view kDegree = "\u00b0";
constexpr float kGlyphHeight = 7.0f;  // stb_easy_font's capital height, font units

// Width of `text` in font units (the degree sign is 4 units wide).
float textWidth(std::string_view text) {
    float w = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t deg = text.find(kDegree, start);
        std::string part(text.substr(start, deg == std::string_view::npos ? std::string_view::npos : deg - start));
        w += static_cast<float>(stb_easy_font_width(part.data()));
        if (deg == std::string_view::npos) {
            break;
        }
        w += 4;
        start = deg + kDegree.size();
    }
    return w;
}

// `text` with its top-left corner at (x, y), `scale` pixels per font unit.
void drawText(const Canvas& canvas, float x, float y, std::string_view text, float scale, const PlotColor& c) {
    std::vector<unsigned char> buffer(text.size() * 300 + 64);
    float pen = 0;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t deg = text.find(kDegree, start);
        std::string part(text.substr(start, deg == std::string_view::npos ? std::string_view::npos : deg - start));
        const int quads =
            stb_easy_font_print(0, 0, part.data(), nullptr, buffer.data(), static_cast<int>(buffer.size()));
        for (int q = 0; q < quads; ++q) {
            float v[8];  // x, y of the first and third vertex of quad q (16 bytes per vertex)
            const unsigned char* base = buffer.data() + static_cast<std::size_t>(q) * 64;
            std::memcpy(&v[0], base, sizeof(float) * 2);
            std::memcpy(&v[2], base + 32, sizeof(float) * 2);
            canvas.fillRect(x + (pen + v[0]) * scale, y + v[1] * scale, x + (pen + v[2]) * scale, y + v[3] * scale, c);
        }
        pen += static_cast<float>(stb_easy_font_width(part.data()));
        if (deg == std::string_view::npos) {
            break;
        }
        // The degree sign: a small ring at the top of the line.
        const auto unit = [&](float ux0, float uy0, float ux1, float uy1) {
            canvas.fillRect(x + (pen + ux0) * scale, y + uy0 * scale, x + (pen + ux1) * scale, y + uy1 * scale, c);
        };
        unit(0, 0, 3, 1);
        unit(0, 2, 3, 3);
        unit(0, 1, 1, 2);
        unit(2, 1, 3, 2);
        pen += 4;
        start = deg + kDegree.size();
    }
}

}  // namespace

PlotArea profilePlotArea(int x, int y, int width, int height) {
    PlotArea a;
    a.scale = std::max(1.0f, std::floor(static_cast<float>(std::min(width / 2, height)) / 150.0f));
    const float s = a.scale;
    const float line = kGlyphHeight * s;
    a.left = static_cast<float>(x) + 6 * s + textWidth("0.5") * s;
    a.right = static_cast<float>(x + width) - 10 * s;
    a.top = static_cast<float>(y) + 2 * line + 12 * s;  // the title row, then the f and c labels
    a.bottom = static_cast<float>(y + height) - line - 7 * s;
    return a;
}

void drawProfilePlot(ImageF& image, const ProfilePlot& plot, int x, int y, int width, int height) {
    if (image.channels != 4) {
        throw Error("drawProfilePlot: the image must have 4 channels");
    }
    const Canvas frame{image, std::max(0, x), std::max(0, y), std::min(image.width, x + width),
                       std::min(image.height, y + height)};
    const PlotColor paper{0.98f, 0.98f, 0.97f, 1.0f};
    const PlotColor ink{0.15f, 0.15f, 0.17f, 1.0f};
    const PlotColor grid{0.0f, 0.0f, 0.0f, 0.18f};
    frame.fillRect(static_cast<float>(x), static_cast<float>(y), static_cast<float>(x + width),
                   static_cast<float>(y + height), paper);

    const PlotArea pa = profilePlotArea(x, y, width, height);
    const float s = pa.scale;
    const float line = kGlyphHeight * s;
    const float left = pa.left, right = pa.right, top = pa.top, bottom = pa.bottom;
    if (right - left < 8 || bottom - top < 8) {
        return;
    }
    const auto px = [&](float u) { return left + u * (right - left); };
    const auto py = [&](float i) { return bottom - i * (bottom - top); };

    drawText(frame, static_cast<float>(x) + 4 * s, static_cast<float>(y) + 3 * s, plot.title, s, ink);

    // The plot area: checkerboard, ramp bands, the wash beyond c, grid.
    const Canvas area{image, std::max(frame.cx0, static_cast<int>(std::floor(left))),
                      std::max(frame.cy0, static_cast<int>(std::floor(top))),
                      std::min(frame.cx1, static_cast<int>(std::ceil(right))),
                      std::min(frame.cy1, static_cast<int>(std::ceil(bottom)))};
    const float cell = 6 * s;
    const int rows = static_cast<int>(std::ceil((bottom - top) / cell));
    const int cols = static_cast<int>(std::ceil((right - left) / cell));
    for (int r = 0; r < rows; ++r) {
        for (int k = 0; k < cols; ++k) {
            const float g = (r + k) % 2 == 1 ? 0.78f : 0.9f;
            const float cx = left + static_cast<float>(k) * cell, cy = top + static_cast<float>(r) * cell;
            area.fillRect(cx, cy, std::min(cx + cell, right), std::min(cy + cell, bottom), {g, g, g, 1});
        }
    }
    // Band edges on pixel boundaries: bands narrower than a pixel then tile the row
    // instead of blending partial coverages over the checkerboard.
    for (const PlotRect& band : plot.bands) {
        area.fillRect(std::round(px(band.x0)), py(band.y1), std::round(px(band.x1)), py(band.y0), band.color);
    }
    area.fillRect(px(plot.cutoff.x), top, right, bottom, {1, 1, 1, 0.6f});
    for (const PlotTick& t : plot.uTicks) {
        area.fillRect(px(t.at) - 0.5f, top, px(t.at) + 0.5f, bottom, grid);
    }
    for (const PlotTick& t : plot.iTicks) {
        area.fillRect(left, py(t.at) - 0.5f, right, py(t.at) + 0.5f, grid);
    }

    // Markers, then the curve on top (with a light halo so it reads on dark bands).
    const float markerWidth = 2.0f * s;
    for (const PlotMarker* m : {&plot.falloff, &plot.cutoff}) {
        const PlotColor c = m == &plot.falloff ? kPlotFalloffColor : kPlotCutoffColor;
        frame.strokePolyline({{px(m->x), top}, {px(m->x), bottom}}, markerWidth, c);
    }
    std::vector<PlotPoint> curve;
    curve.reserve(plot.curve.size());
    for (const PlotPoint& p : plot.curve) {
        curve.push_back({px(p.x), py(p.y)});
    }
    frame.strokePolyline(curve, 4.0f * s, {1, 1, 1, 0.75f});
    frame.strokePolyline(curve, 2.0f * s, kPlotCurveColor);
    for (const PlotMarker* m : {&plot.falloff, &plot.cutoff}) {
        const PlotColor c = m == &plot.falloff ? kPlotFalloffColor : kPlotCutoffColor;
        frame.fillDisc(px(m->x), py(m->y), 3.5f * s, {1, 1, 1, 1});
        frame.fillDisc(px(m->x), py(m->y), 2.5f * s, c);
    }

    // Labels: f and c in the row above the plot area, right of their line, moved left of
    // it at the right edge or when the two would overlap. A hard step has c only (f >= c).
    const float labelY = top - line - 4 * s;
    const float fW = textWidth(plot.falloff.label) * s;
    const float cW = textWidth(plot.cutoff.label) * s;
    float cX = px(plot.cutoff.x) + 3 * s;
    if (cX + cW > right + 8 * s) {
        cX = px(plot.cutoff.x) - 3 * s - cW;
    }
    drawText(frame, cX, labelY, plot.cutoff.label, s, kPlotCutoffColor);
    if (plot.hardStep) {
        const std::string note = "hard step (f >= c)";
        drawText(frame, right - textWidth(note) * s, static_cast<float>(y) + 3 * s, note, s, ink);
    } else {
        float fX = px(plot.falloff.x) + 3 * s;
        if (fX + fW > cX - 4 * s && fX < cX + cW + 4 * s) {
            fX = px(plot.falloff.x) - 3 * s - fW;  // f left of its line (f < c)
        }
        drawText(frame, std::max(fX, static_cast<float>(x) + 2 * s), labelY, plot.falloff.label, s, kPlotFalloffColor);
    }

    // Axes: tick labels below (u) and left (I).
    for (const PlotTick& t : plot.uTicks) {
        const float w = textWidth(t.label) * s;
        const float tx = std::clamp(px(t.at) - 0.5f * w, left - 4 * s, right + 8 * s - w);
        drawText(frame, tx, bottom + 3 * s, t.label, s, ink);
    }
    for (const PlotTick& t : plot.iTicks) {
        const float w = textWidth(t.label) * s;
        drawText(frame, left - 3 * s - w, py(t.at) - 0.5f * line, t.label, s, ink);
    }
}

ImageF rasterizeProfilePlots(const std::vector<ProfilePlot>& plots, int width, int heightEach) {
    if (width < 64 || heightEach < 48) {
        throw Error("a profile plot must be at least 64x48 pixels");
    }
    const std::int64_t total = static_cast<std::int64_t>(heightEach) * static_cast<std::int64_t>(plots.size());
    if (width > limits::kMaxImageSide || total > limits::kMaxImageSide || total * width > limits::kMaxImagePixels) {
        throw Error("the profile plot image would exceed " + std::to_string(limits::kMaxImageSide) +
                    " pixels a side or " + std::to_string(limits::kMaxImagePixels) + " pixels");
    }
    ImageF image(width, static_cast<int>(std::max<std::int64_t>(total, 1)), 4);
    for (std::size_t i = 0; i < plots.size(); ++i) {
        drawProfilePlot(image, plots[i], 0, static_cast<int>(i) * heightEach, width, heightEach);
    }
    return image;
}

}  // namespace primshade::image
