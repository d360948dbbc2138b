// Image-space lines of a G-buffer (`shade`, which has no mesh; SPEC §6b "shade on an
// external G-buffer can draw image-space lines from depth and normal discontinuities").
//
// Between every two 4-neighbouring pixels the G-buffer says whether there is a line:
//   silhouette: one is covered and the other not, or the depth jumps by more than the
//     surface's own slope explains (2 x the larger of the two pixels' predicted change,
//     from their normals and the pixel footprint, plus 1% of the depth);
//   crease: no depth jump, and the normals differ by more than crease_angle;
//   material: both covered with different M.
// Those pixel boundaries are joined at the pixel corners into short strokes through their
// midpoints (two boundaries at a corner: one segment between their midpoints, so a
// diagonal edge is a straight line, not a staircase; one or more than two: each to the
// corner), drawn by drawStrokes like the mesh's strokes. Width, opacity and curves are
// evaluated at the boundary's foreground pixel (the nearer, or the covered one).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "contours.hpp"
#include "primshade/core/line_schema.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

struct Pixels {
    const image::GBuffer& g;
    bool hasDepth;
    bool orthographic;
    double footprint;  // scene units per pixel at depth 1 (perspective) or anywhere (orthographic)

    std::size_t at(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(x);
    }
    bool covered(std::size_t i) const {
        const bool normal = g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i] > 1e-12f;
        return normal && (g.a.empty() || g.a[i] > 0.5f);
    }
    double depth(std::size_t i) const { return hasDepth ? -static_cast<double>(g.pz[i]) : 1.0; }
    Vec3d normal(std::size_t i) const {
        const double l = std::sqrt(static_cast<double>(g.nx[i]) * g.nx[i] + static_cast<double>(g.ny[i]) * g.ny[i] +
                                   static_cast<double>(g.nz[i]) * g.nz[i]);
        return {g.nx[i] / l, g.ny[i] / l, g.nz[i] / l};
    }
    double pixelSize(std::size_t i) const { return orthographic ? footprint : footprint * depth(i); }
    double facing(std::size_t i) const {
        const Vec3d n = normal(i);
        if (orthographic || !hasDepth) {
            return n[2];
        }
        const Vec3d p{g.px[i], g.py[i], g.pz[i]};
        const double l = std::sqrt(dot(p, p));
        return l > 0 ? -dot(n, p) / l : n[2];
    }
    // The depth change to the neighbour along `axis` (0: x, 1: y) that the surface's own
    // plane predicts: the footprint times |n_axis / n_z|, at most 20 footprints.
    double predictedStep(std::size_t i, int axis) const {
        const Vec3d n = normal(i);
        const double slope = std::fabs(n[static_cast<std::size_t>(axis)]) / std::max(std::fabs(n[2]), 0.05);
        return pixelSize(i) * slope;
    }
};

// The pixel footprint from the P plane: x / z changes by a constant per pixel in
// perspective, x by a constant in orthographic; the median over covered neighbours.
double estimateFootprint(const image::GBuffer& g, bool orthographic, const Pixels& px) {
    std::vector<double> steps;
    for (int y = 0; y < g.height; y += std::max(1, g.height / 64)) {
        for (int x = 0; x + 1 < g.width; ++x) {
            const std::size_t i = px.at(x, y), j = i + 1;
            if (!px.covered(i) || !px.covered(j)) {
                continue;
            }
            const double a = orthographic ? g.px[i] : g.px[i] / -static_cast<double>(g.pz[i]);
            const double b = orthographic ? g.px[j] : g.px[j] / -static_cast<double>(g.pz[j]);
            if (std::isfinite(a) && std::isfinite(b)) {
                steps.push_back(std::fabs(b - a));
            }
        }
    }
    if (steps.empty()) {
        return 0;
    }
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
    return steps[steps.size() / 2];
}

// A line across the boundary between two pixels, drawn with the foreground pixel's values.
struct Boundary {
    bool on = false;
    std::size_t pixel = 0;
};

}  // namespace

std::string imageLineWarning(const Style& style, const image::GBuffer& g) {
    bool approximated = false, material = false;
    std::vector<LineKind> notDrawn;
    for (const LineSet& set : style.lines) {
        if (!set.enabled) {
            continue;
        }
        approximated = approximated || set.has(LineKind::Silhouette) || set.has(LineKind::Crease);
        material = material || set.has(LineKind::Material);
        for (const LineKind k : {LineKind::Border, LineKind::Intersection, LineKind::Contour}) {
            if (set.has(k) && std::find(notDrawn.begin(), notDrawn.end(), k) == notDrawn.end()) {
                notDrawn.push_back(k);
            }
        }
    }
    if (!approximated && !material && notDrawn.empty()) {
        return {};
    }
    std::string out = "shade draws the style's lines from the G-buffer's pixels (no mesh):";
    if (approximated) {
        out += g.pz.empty() ? " silhouette from coverage edges only (no P), crease from normal jumps;"
                            : " silhouette and crease approximated from depth and normal jumps;";
    }
    if (material) {
        out += g.m.empty() ? " material not drawn (no M);" : " material from M boundaries;";
    }
    if (!notDrawn.empty()) {
        std::string names;
        for (const LineKind k : notDrawn) {
            names += (names.empty() ? "" : ", ") + std::string(enumName(k));
        }
        out += " " + names + " not drawn (render draws them from the mesh);";
    }
    out += " taper is not applied";
    return out;
}

LineView imageLineView(const Style& style, const image::GBuffer& gbuffer, const FrameContext& context) {
    LineView view;
    view.width = gbuffer.width;
    view.height = gbuffer.height;
    view.time = context.time;
    view.distance = context.distance;
    view.camera.projection = context.orthographic ? Projection::Orthographic : Projection::Perspective;
    const auto range = style.depthRange ? std::array<double, 2>{style.depthRange->near, style.depthRange->far}
                                        : context.depthRange.value_or(std::array<double, 2>{0, 1});
    view.depthNear = range[0];
    view.depthFar = range[1];
    return view;
}

std::vector<Stroke> imageStrokes(const Style& style, const image::GBuffer& g, const LineView& view) {
    std::vector<Stroke> strokes;
    const int W = g.width, H = g.height;
    if (!hasLines(style) || W < 1 || H < 1 || g.nx.size() != g.pixelCount()) {
        return strokes;
    }
    const bool orthographic = view.camera.projection == Projection::Orthographic;
    Pixels px{g, g.pz.size() == g.pixelCount() && g.px.size() == g.pixelCount(), orthographic, 0};
    if (px.hasDepth) {
        px.footprint = estimateFootprint(g, orthographic, px);
    }
    const bool hasMaterial = g.m.size() == g.pixelCount();
    // Boundaries: vertical ones (between (x, y) and (x + 1, y)) at index y * W + x, and
    // horizontal ones (between (x, y) and (x, y + 1)) likewise.
    std::vector<Boundary> vertical(g.pixelCount()), horizontal(g.pixelCount());
    for (std::size_t s = 0; s < style.lines.size(); ++s) {
        const LineSet& set = style.lines[s];
        if (!set.enabled) {
            continue;
        }
        const bool silhouette = set.has(LineKind::Silhouette), crease = set.has(LineKind::Crease),
                   material = set.has(LineKind::Material) && hasMaterial;
        if (!silhouette && !crease && !material) {
            continue;
        }
        const auto test = [&](std::size_t i, std::size_t j, int axis) -> Boundary {
            const bool ci = px.covered(i), cj = px.covered(j);
            if (!ci && !cj) {
                return {};
            }
            if (ci != cj) {
                return {silhouette, ci ? i : j};
            }
            const double di = px.depth(i), dj = px.depth(j);
            const std::size_t front = di <= dj ? i : j;
            if (px.hasDepth) {
                const double allowed =
                    2 * std::max(px.predictedStep(i, axis), px.predictedStep(j, axis)) + 0.01 * std::min(di, dj);
                if (std::fabs(di - dj) > allowed) {
                    return {silhouette, front};
                }
            }
            if (material && std::lround(g.m[i]) != std::lround(g.m[j])) {
                return {true, front};
            }
            if (crease) {
                const double threshold =
                    detail::evaluateParam(set.creaseAngle, view, px.depth(front), px.facing(front), s);
                const double c = std::clamp(dot(px.normal(i), px.normal(j)), -1.0, 1.0);
                if (std::acos(c) * 180.0 / std::numbers::pi > threshold) {
                    return {true, front};
                }
            }
            return {};
        };
        for (int y = 0; y < H; ++y) {
            for (int x = 0; x < W; ++x) {
                const std::size_t i = px.at(x, y);
                vertical[i] = x + 1 < W ? test(i, i + 1, 0) : Boundary{};
                horizontal[i] = y + 1 < H ? test(i, i + static_cast<std::size_t>(W), 1) : Boundary{};
            }
        }
        const auto styled = [&](double x, double y, std::size_t pixel) {
            const double d = px.depth(pixel), f = px.facing(pixel);
            double w = detail::evaluateParam(set.width, view, d, f, s);
            if (set.widthSpace == WidthSpace::World) {
                const double size = px.pixelSize(pixel);
                w = size > 0 ? w / size : w;
            }
            return StrokePoint{x, y, w, std::clamp(detail::evaluateParam(set.opacity, view, d, f, s), 0.0, 1.0)};
        };
        // Corners (x, y), x in [1, W - 1], y in [1, H - 1]: the boundaries that end there.
        for (int y = 1; y < H; ++y) {
            for (int x = 1; x < W; ++x) {
                struct End {
                    const Boundary* b;
                    double mx, my;
                };
                std::array<End, 4> ends{};
                int k = 0;
                const Boundary* candidates[4] = {&vertical[px.at(x - 1, y - 1)], &vertical[px.at(x - 1, y)],
                                                 &horizontal[px.at(x - 1, y - 1)], &horizontal[px.at(x, y - 1)]};
                const double fx = x, fy = y;
                const double mids[4][2] = {{fx, fy - 0.5}, {fx, fy + 0.5}, {fx - 0.5, fy}, {fx + 0.5, fy}};
                for (int c = 0; c < 4; ++c) {
                    if (candidates[c]->on) {
                        ends[static_cast<std::size_t>(k++)] = {candidates[c], mids[c][0], mids[c][1]};
                    }
                }
                if (k == 0) {
                    continue;
                }
                const auto add = [&](StrokePoint a, StrokePoint b) {
                    Stroke st;
                    st.lineSet = s;
                    st.points = {a, b};
                    strokes.push_back(std::move(st));
                };
                if (k == 2) {
                    add(styled(ends[0].mx, ends[0].my, ends[0].b->pixel),
                        styled(ends[1].mx, ends[1].my, ends[1].b->pixel));
                    continue;
                }
                for (int e = 0; e < k; ++e) {
                    const StrokePoint mid =
                        styled(ends[static_cast<std::size_t>(e)].mx, ends[static_cast<std::size_t>(e)].my,
                               ends[static_cast<std::size_t>(e)].b->pixel);
                    add(mid, StrokePoint{fx, fy, mid.width, mid.opacity});
                }
            }
        }
        // A boundary on the image's rim has a corner outside: its midpoint to its inner end.
        for (int y = 0; y < H; ++y) {
            for (int x = 0; x < W; ++x) {
                const Boundary& v = vertical[px.at(x, y)];
                if (v.on && (y == 0 || y == H - 1)) {
                    const StrokePoint a = styled(x + 1, y + 0.5, v.pixel);
                    Stroke st;
                    st.lineSet = s;
                    st.points = {a, StrokePoint{x + 1.0, y == 0 ? 0.0 : static_cast<double>(H), a.width, a.opacity}};
                    strokes.push_back(std::move(st));
                }
                const Boundary& h = horizontal[px.at(x, y)];
                if (h.on && (x == 0 || x == W - 1)) {
                    const StrokePoint a = styled(x + 0.5, y + 1, h.pixel);
                    Stroke st;
                    st.lineSet = s;
                    st.points = {a, StrokePoint{x == 0 ? 0.0 : static_cast<double>(W), y + 1.0, a.width, a.opacity}};
                    strokes.push_back(std::move(st));
                }
            }
        }
    }
    return strokes;
}

}  // namespace primshade::lines
