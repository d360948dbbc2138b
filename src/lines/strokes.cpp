// Visible strokes (SPEC §6b; the line drawing of mesh edges as in Freestyle and Blender's
// Line Art): candidate edges of each line set for this view, sampled
// along their projection, kept where the G-buffer's depth shows them (a tolerance of one
// pixel's depth footprint), chained at shared vertices, then given their width, opacity
// and taper along the stroke.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "contours.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/line_schema.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

constexpr double kSampleSpacing = 0.5;  // pixels between visibility samples along an edge
constexpr double kMaxSegment = 2.0;     // pixels: strokes are subdivided so width and taper follow them
// Pixels beyond the image's sides where edges are still sampled (what a stroke's width
// can bring into the image); farther, an edge is cut (an edge close to the camera can
// project to millions of pixels).
constexpr double kScreenMargin = 16.0;
// A visible run shorter than this (pixels) that ends inside its edge is the tolerance's
// noise where an edge goes behind a surface at a corner: dropped.
constexpr double kMinPartialRun = 2.0;

// A point of a visible piece before styling.
struct RawPoint {
    double x = 0, y = 0;  // image coordinates
    double depth = 0;     // view depth, scene units
    double facing = 0;    // n.v of the edge's faces there
};

// A visible run of one edge; vertex[k] is the welded vertex at that end, or -1 where the
// run ends inside the edge (hidden beyond).
struct Piece {
    RawPoint a, b;
    std::int64_t vertex[2] = {-1, -1};
    bool used = false;
};

Vec3d lerp(const Vec3d& a, const Vec3d& b, double t) {
    return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
Vec3d unitOr(const Vec3d& v, const Vec3d& fallback) {
    const double l = std::sqrt(dot(v, v));
    return l > 1e-300 ? Vec3d{v[0] / l, v[1] / l, v[2] / l} : fallback;
}

class Projector {
public:
    explicit Projector(const LineView& view)
        : view_(view), m_(view.camera.projectionMatrix()), ortho_(view.camera.projection == Projection::Orthographic) {}

    // Image coordinates of a view-space point in front of the near plane.
    void project(const Vec3d& p, double& x, double& y) const {
        double clip[4];
        toClip(p, clip);
        const double w = clip[3] != 0 ? clip[3] : 1e-300;
        x = (clip[0] / w + 1) * 0.5 * view_.width;
        y = (1 - clip[1] / w) * 0.5 * view_.height;
    }
    void toClip(const Vec3d& p, double clip[4]) const {
        for (int j = 0; j < 4; ++j) {
            clip[j] = p[0] * m_[0][j] + p[1] * m_[1][j] + p[2] * m_[2][j] + m_[3][j];
        }
    }
    // The part [t0, t1] of the segment a-b (view space, in front of the near plane) whose
    // projection lies within kScreenMargin pixels of the image: false if none. The clip
    // coordinates are affine along the segment, so each side of the frustum cuts it at one t.
    bool clipToScreen(const Vec3d& a, const Vec3d& b, double& t0, double& t1) const {
        double ca[4], cb[4];
        toClip(a, ca);
        toClip(b, cb);
        const double mx = 1 + 2 * kScreenMargin / view_.width, my = 1 + 2 * kScreenMargin / view_.height;
        t0 = 0, t1 = 1;
        for (int side = 0; side < 4; ++side) {
            const int axis = side / 2;
            const double sign = side % 2 == 0 ? 1 : -1, m = axis == 0 ? mx : my;
            // Inside where m w - sign c_axis >= 0.
            const double ga = m * ca[3] - sign * ca[axis], gb = m * cb[3] - sign * cb[axis];
            if (ga < 0 && gb < 0) {
                return false;
            }
            if (ga < 0) {
                t0 = std::max(t0, ga / (ga - gb));
            } else if (gb < 0) {
                t1 = std::min(t1, ga / (ga - gb));
            }
        }
        return t0 < t1;
    }
    // The unit vector toward the eye at a view-space point.
    Vec3d toEye(const Vec3d& p) const { return ortho_ ? Vec3d{0, 0, 1} : unitOr({-p[0], -p[1], -p[2]}, {0, 0, 1}); }
    // Pixels per scene unit at view depth d (world widths).
    double pixelsPerUnit(double d) const {
        if (ortho_) {
            return view_.height / view_.camera.orthoHeight;
        }
        return view_.height / (2 * std::tan(view_.camera.fovY / 2) * std::max(d, 1e-12));
    }
    bool orthographic() const { return ortho_; }
    // The depth change over one pixel (|dd/dx| + |dd/dy|, scene units) of the plane with
    // view normal n through view point p, at p: a plane seen edge-on is capped at 5% of
    // the depth.
    double planeFootprint(const Vec3d& n, const Vec3d& p) const {
        const double d = -p[2];
        const double slope = std::fabs(n[0]) + std::fabs(n[1]);
        if (ortho_) {
            const double perPixel = view_.camera.orthoHeight / view_.height;
            return std::fabs(n[2]) > 1e-9 ? std::min(slope / std::fabs(n[2]) * perPixel, 0.05 * d) : 0.05 * d;
        }
        const double c = std::fabs(dot(n, p));
        const double f = pixelsPerUnit(1.0);
        return c > 1e-12 ? std::min(d * d * slope / (f * c), 0.05 * d) : 0.05 * d;
    }

private:
    const LineView& view_;
    Mat4d m_;
    bool ortho_;
};

// SPEC §6b visibility: the sample's depth against the nearest surface in the 3x3 pixels
// around it, with a tolerance of the depth footprint of a pixel there: the larger of the
// largest step between neighbouring covered pixels and the edge's own faces' change over
// 1.5 pixels (`faceFootprint`: a pixel centre is up to that far from the edge), so that a
// silhouette, where the surface turns away and its depth changes fastest, stays whole.
bool visibleAt(const DepthImage& image, double x, double y, double d, double faceFootprint) {
    const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
    if (px < 0 || py < 0 || px >= image.width || py >= image.height) {
        return false;
    }
    float zmin = std::numeric_limits<float>::infinity();
    float step = 0;
    for (int j = std::max(py - 1, 0); j <= std::min(py + 1, image.height - 1); ++j) {
        for (int i = std::max(px - 1, 0); i <= std::min(px + 1, image.width - 1); ++i) {
            const float z = image.at(i, j);
            if (!std::isfinite(z)) {
                continue;
            }
            zmin = std::min(zmin, z);
            if (i + 1 < image.width && i + 1 <= px + 1 && std::isfinite(image.at(i + 1, j))) {
                step = std::max(step, std::fabs(z - image.at(i + 1, j)));
            }
            if (j + 1 < image.height && j + 1 <= py + 1 && std::isfinite(image.at(i, j + 1))) {
                step = std::max(step, std::fabs(z - image.at(i, j + 1)));
            }
        }
    }
    if (!std::isfinite(zmin)) {
        return true;  // nothing drawn around it can hide it
    }
    return d <= zmin + std::max(2.0 * static_cast<double>(step), 1.5 * faceFootprint) + 1e-3 * d;
}

double driverValue(Driver driver, const LineView& view, double depth, double facing, std::size_t set) {
    switch (driver) {
        case Driver::Time: return view.time;
        case Driver::Distance:
            if (!view.distance) {
                throw Error("lines[" + std::to_string(set) +
                            "]: a distance curve needs a camera distance (renders only)");
            }
            return *view.distance;
        case Driver::Depth: {
            const double range = view.depthFar - view.depthNear;
            return range > 1e-6 ? std::clamp((depth - view.depthNear) / range, 0.0, 1.0) : 0.0;
        }
        case Driver::Facing: return facing;
        case Driver::LightFacing: break;
    }
    return 0;
}

double evaluate(const Param& p, const LineView& view, const RawPoint& at, std::size_t set) {
    const Curve* curve = p.curve();
    if (curve == nullptr) {
        return p.constant();
    }
    return curve->evaluate(driverValue(curve->driver, view, at.depth, at.facing, set));
}

}  // namespace

double detail::evaluateParam(const Param& p, const LineView& view, double depth, double facing, std::size_t set) {
    return evaluate(p, view, RawPoint{0, 0, depth, facing}, set);
}

namespace {

// What visiblePieces needs of the frame.
struct ViewMesh {
    const EdgeMesh& mesh;
    const std::vector<Vec3d>& viewPos;     // welded vertices, view space
    const std::vector<Vec3d>& viewNormal;  // per triangle, view space
    const std::vector<signed char>& front;
    const LineView& view;
    const Projector& proj;
    const DepthImage& depth;
    const std::vector<detail::ContourSegment>& contours;  // this view's, when a set draws them
};

// The line a0-b0 (view space, between the faces f0 and f1, the same on a border), clipped
// to the near plane and sampled; its visible runs become pieces. v0, v1: the chaining ids
// of its ends.
void addVisibleRuns(const ViewMesh& m, const Vec3d& a0, const Vec3d& b0, std::int64_t v0, std::int64_t v1,
                    std::size_t f0, std::size_t f1, bool two, const Vec3d& lineNormal, std::vector<Piece>& pieces) {
    const double nearZ = m.view.camera.near;
    // Clip to the near plane (view z = -near), then to the screen.
    Vec3d a = a0, b = b0;
    bool startsAtV0 = true, endsAtV1 = true;  // its ends are v0's and v1's (not cut)
    const bool aIn = -a[2] >= nearZ, bIn = -b[2] >= nearZ;
    if (!aIn && !bIn) {
        return;
    }
    if (!aIn || !bIn) {
        const double t = (-nearZ - a0[2]) / (b0[2] - a0[2]);
        if (!aIn) {
            startsAtV0 = false;
            a = lerp(a0, b0, t);
        } else {
            endsAtV1 = false;
            b = lerp(a0, b0, t);
        }
    }
    double c0 = 0, c1 = 1;
    if (!m.proj.clipToScreen(a, b, c0, c1)) {
        return;
    }
    if (c0 > 0 || c1 < 1) {
        const Vec3d a1 = lerp(a, b, c0), b1 = lerp(a, b, c1);
        a = a1, b = b1;
        startsAtV0 = startsAtV0 && !(c0 > 0);  // an end cut off: no vertex to chain at
        endsAtV1 = endsAtV1 && !(c1 < 1);
    }
    double ax, ay, bx, by;
    m.proj.project(a, ax, ay);
    m.proj.project(b, bx, by);
    const double length = std::hypot(bx - ax, by - ay);
    if (!std::isfinite(length)) {
        return;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(length / kSampleSpacing)));
    std::vector<RawPoint> samples(static_cast<std::size_t>(n) + 1);
    std::vector<char> vis(static_cast<std::size_t>(n) + 1, 0);
    const std::vector<signed char>& front = m.front;
    for (int i = 0; i <= n; ++i) {
        const Vec3d p = lerp(a, b, static_cast<double>(i) / n);
        RawPoint& s = samples[static_cast<std::size_t>(i)];
        m.proj.project(p, s.x, s.y);
        s.depth = -p[2];
        s.facing = dot(lineNormal, m.proj.toEye(p));
        // The footprint of the faces that can be seen (both where neither faces the
        // camera, or a border's one face).
        double footprint = 0;
        for (const std::size_t f : {f0, f1}) {
            if (front[f] > 0 || !two || (front[f0] <= 0 && front[f1] <= 0)) {
                footprint = std::max(footprint, m.proj.planeFootprint(m.viewNormal[f], p));
            }
        }
        vis[static_cast<std::size_t>(i)] = visibleAt(m.depth, s.x, s.y, s.depth, footprint) ? 1 : 0;
    }
    for (int i = 0; i <= n;) {
        if (vis[static_cast<std::size_t>(i)] == 0) {
            ++i;
            continue;
        }
        int j = i;
        while (j + 1 <= n && vis[static_cast<std::size_t>(j) + 1] != 0) {
            ++j;
        }
        if (j > i) {
            Piece piece;
            piece.a = samples[static_cast<std::size_t>(i)];
            piece.b = samples[static_cast<std::size_t>(j)];
            if (i == 0 && startsAtV0) {
                piece.vertex[0] = v0;
            }
            if (j == n && endsAtV1) {
                piece.vertex[1] = v1;
            }
            const bool partial = piece.vertex[0] < 0 || piece.vertex[1] < 0;
            if (!partial || std::hypot(piece.b.x - piece.a.x, piece.b.y - piece.a.y) >= kMinPartialRun) {
                pieces.push_back(piece);
            }
        }
        i = j + 1;
    }
}

Vec3d meanNormal(const std::vector<Vec3d>& viewNormal, std::size_t f0, std::size_t f1) {
    return unitOr({viewNormal[f0][0] + viewNormal[f1][0], viewNormal[f0][1] + viewNormal[f1][1],
                   viewNormal[f0][2] + viewNormal[f1][2]},
                  viewNormal[f0]);
}

// The candidate edges (and intersections) of one line set, sampled; visible runs become
// pieces. Intersection points chain under ids after the welded vertices'.
std::vector<Piece> visiblePieces(const LineSet& set, std::size_t setIndex, const ViewMesh& m) {
    std::vector<Piece> pieces;
    const EdgeMesh& mesh = m.mesh;
    const std::vector<Vec3d>& viewPos = m.viewPos;
    const std::vector<Vec3d>& viewNormal = m.viewNormal;
    const std::vector<signed char>& front = m.front;
    const bool silhouette = set.has(LineKind::Silhouette), crease = set.has(LineKind::Crease),
               border = set.has(LineKind::Border), material = set.has(LineKind::Material) && !mesh.faceMaterial.empty();
    for (const EdgeMesh::Edge& e : mesh.edges) {
        const bool two = e.f[1] >= 0;
        const std::size_t f0 = static_cast<std::size_t>(e.f[0]);
        const std::size_t f1 = two ? static_cast<std::size_t>(e.f[1]) : f0;
        const Vec3d& a0 = viewPos[e.v[0]];
        const Vec3d& b0 = viewPos[e.v[1]];
        const Vec3d edgeNormal = two ? meanNormal(viewNormal, f0, f1) : viewNormal[f0];
        bool take = false;
        if (two && silhouette && front[f0] != 0 && front[f1] != 0 && front[f0] != front[f1]) {
            take = true;
        }
        if (!take && !two && border) {
            take = true;
        }
        if (!take && two && material && mesh.faceMaterial[f0] != mesh.faceMaterial[f1]) {
            take = true;
        }
        if (!take && two && crease) {
            const Vec3d mid = lerp(a0, b0, 0.5);
            RawPoint at{0, 0, -mid[2], dot(edgeNormal, m.proj.toEye(mid))};
            const double threshold = evaluate(set.creaseAngle, m.view, at, setIndex);
            const double c = std::clamp(dot(viewNormal[f0], viewNormal[f1]), -1.0, 1.0);
            take = std::acos(c) * 180.0 / std::numbers::pi > threshold;
        }
        if (take) {
            addVisibleRuns(m, a0, b0, e.v[0], e.v[1], f0, f1, two, edgeNormal, pieces);
        }
    }
    if (set.has(LineKind::Intersection)) {
        std::vector<Vec3d> crossing(mesh.crossings.size());
        for (std::size_t i = 0; i < crossing.size(); ++i) {
            crossing[i] = transformPoint(mesh.crossings[i], m.view.objectToView);
        }
        const auto base = static_cast<std::int64_t>(mesh.positions.size());
        for (const EdgeMesh::Intersection& x : mesh.intersections) {
            const auto f0 = static_cast<std::size_t>(x.f[0]), f1 = static_cast<std::size_t>(x.f[1]);
            addVisibleRuns(m, crossing[x.p[0]], crossing[x.p[1]], base + x.p[0], base + x.p[1], f0, f1, true,
                           meanNormal(viewNormal, f0, f1), pieces);
        }
    }
    if (set.has(LineKind::Contour)) {
        const auto base = static_cast<std::int64_t>(mesh.positions.size() + mesh.crossings.size());
        for (const detail::ContourSegment& c : m.contours) {
            addVisibleRuns(m, transformPoint(c.a, m.view.objectToView), transformPoint(c.b, m.view.objectToView),
                           base + c.id[0], base + c.id[1], c.face, c.face, false, viewNormal[c.face], pieces);
        }
    }
    return pieces;
}

struct Chain {
    std::vector<RawPoint> points;
    bool closed = false;
};

// Pieces joined along shared vertices: at a vertex where several continue, the straightest.
std::vector<Chain> chainPieces(std::vector<Piece>& pieces) {
    std::unordered_map<std::int64_t, std::vector<std::size_t>> atVertex;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        for (const std::int64_t v : pieces[i].vertex) {
            if (v >= 0) {
                atVertex[v].push_back(i);
            }
        }
    }
    // The unused piece at `vertex` continuing direction (dx, dy) best, oriented to start there.
    const auto next = [&](std::int64_t vertex, double dx, double dy) -> std::optional<std::pair<std::size_t, bool>> {
        const auto it = atVertex.find(vertex);
        if (it == atVertex.end()) {
            return std::nullopt;
        }
        std::optional<std::pair<std::size_t, bool>> best;
        double bestDot = -std::numeric_limits<double>::infinity();
        const double dl = std::hypot(dx, dy);
        for (const std::size_t q : it->second) {
            if (pieces[q].used) {
                continue;
            }
            const bool reversed = pieces[q].vertex[0] != vertex;
            const RawPoint& s = reversed ? pieces[q].b : pieces[q].a;
            const RawPoint& t = reversed ? pieces[q].a : pieces[q].b;
            const double ex = t.x - s.x, ey = t.y - s.y, el = std::hypot(ex, ey);
            const double d = dl > 0 && el > 0 ? (dx * ex + dy * ey) / (dl * el) : 0;
            if (d > bestDot) {
                bestDot = d;
                best = std::make_pair(q, reversed);
            }
        }
        return best;
    };
    std::vector<Chain> chains;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        if (pieces[p].used) {
            continue;
        }
        pieces[p].used = true;
        std::vector<RawPoint> forward{pieces[p].a, pieces[p].b};
        const std::int64_t startVertex = pieces[p].vertex[0];
        std::int64_t endVertex = pieces[p].vertex[1];
        bool closed = false;
        while (endVertex >= 0) {
            const RawPoint& last = forward.back();
            const RawPoint& prev = forward[forward.size() - 2];
            const auto n = next(endVertex, last.x - prev.x, last.y - prev.y);
            if (!n) {
                break;
            }
            Piece& q = pieces[n->first];
            q.used = true;
            forward.push_back(n->second ? q.a : q.b);
            endVertex = n->second ? q.vertex[0] : q.vertex[1];
            if (endVertex >= 0 && endVertex == startVertex) {
                closed = true;
                break;
            }
        }
        std::vector<RawPoint> backward;  // before the first piece, nearest first
        std::int64_t beginVertex = startVertex;
        while (!closed && beginVertex >= 0) {
            const RawPoint& first = backward.empty() ? forward.front() : backward.back();
            const RawPoint& second =
                backward.empty() ? forward[1] : (backward.size() > 1 ? backward[backward.size() - 2] : forward.front());
            const auto n = next(beginVertex, first.x - second.x, first.y - second.y);
            if (!n) {
                break;
            }
            Piece& q = pieces[n->first];
            q.used = true;
            backward.push_back(n->second ? q.a : q.b);
            beginVertex = n->second ? q.vertex[0] : q.vertex[1];
        }
        Chain chain;
        chain.closed = closed;
        chain.points.assign(backward.rbegin(), backward.rend());
        chain.points.insert(chain.points.end(), forward.begin(), forward.end());
        if (closed) {
            chain.points.pop_back();  // the first point again
        }
        chains.push_back(std::move(chain));
    }
    return chains;
}

// The chain as a stroke: width and opacity per point from the line set's curves, taper
// along its length, subdivided so that both follow it (kMaxSegment).
Stroke styleChain(const Chain& chain, const LineSet& set, std::size_t setIndex, const LineView& view,
                  const Projector& proj) {
    struct Styled {
        double x, y, width, opacity, s;  // s: arc length from the first point
    };
    std::vector<RawPoint> pts = chain.points;
    if (chain.closed && !pts.empty()) {
        pts.push_back(pts.front());
    }
    std::vector<Styled> styled;
    double s = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        if (i > 0) {
            s += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
        }
        double w = evaluate(set.width, view, pts[i], setIndex);
        if (set.widthSpace == WidthSpace::World) {
            w *= proj.pixelsPerUnit(pts[i].depth);
        }
        styled.push_back(
            {pts[i].x, pts[i].y, w, std::clamp(evaluate(set.opacity, view, pts[i], setIndex), 0.0, 1.0), s});
    }
    const double length = s;
    // Taper: evaluated at the point halfway along the stroke.
    double taper = 0;
    if (!chain.closed && !styled.empty()) {
        std::size_t mid = 0;
        while (mid + 1 < styled.size() && styled[mid + 1].s <= length / 2) {
            ++mid;
        }
        taper = std::clamp(evaluate(set.taper, view, pts[mid], setIndex), 0.0, 1.0);
    }
    const double ramp = taper * length / 2;  // each end narrows over this arc length
    const auto taperAt = [&](double at) {
        if (!(ramp > 0)) {
            return 1.0;
        }
        return std::clamp(std::min(at, length - at) / ramp, 0.0, 1.0);
    };
    Stroke stroke;
    stroke.lineSet = setIndex;
    stroke.closed = chain.closed;
    const auto emit = [&](double x, double y, double w, double o, double at) {
        stroke.points.push_back({x, y, w * taperAt(at), o});
    };
    for (std::size_t i = 0; i + 1 < styled.size(); ++i) {
        const Styled& p = styled[i];
        const Styled& q = styled[i + 1];
        const int n = std::max(1, static_cast<int>(std::ceil((q.s - p.s) / kMaxSegment)));
        for (int k = 0; k < n; ++k) {
            const double t = static_cast<double>(k) / n;
            emit(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y), p.width + t * (q.width - p.width),
                 p.opacity + t * (q.opacity - p.opacity), p.s + t * (q.s - p.s));
        }
    }
    if (!chain.closed && !styled.empty()) {
        const Styled& l = styled.back();
        emit(l.x, l.y, l.width, l.opacity, l.s);
    }
    return stroke;
}

}  // namespace

bool hasLines(const Style& style) {
    return std::any_of(style.lines.begin(), style.lines.end(), [](const LineSet& s) { return s.enabled; });
}

std::vector<std::string> lineWarnings(const Style& style, const EdgeMesh& edges) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < style.lines.size(); ++i) {
        const LineSet& set = style.lines[i];
        if (!set.enabled) {
            continue;
        }
        const std::string at = "lines[" + std::to_string(i) + "]";
        if (set.has(LineKind::Material) && edges.faceMaterial.empty()) {
            out.push_back(at + ": the mesh has no material ids, so it has no material lines");
        }
    }
    return out;
}

std::vector<Stroke> extractStrokes(const Style& style, const EdgeMesh& mesh, const LineView& view,
                                   const DepthImage& depth) {
    std::vector<Stroke> strokes;
    if (!hasLines(style) || mesh.edges.empty()) {
        return strokes;
    }
    const Projector proj(view);
    std::vector<Vec3d> viewPos(mesh.positions.size());
    for (std::size_t i = 0; i < viewPos.size(); ++i) {
        viewPos[i] = transformPoint(mesh.positions[i], view.objectToView);
    }
    const std::size_t tris = mesh.faceNormals.size();
    std::vector<Vec3d> viewNormal(tris);
    std::vector<signed char> front(tris);  // 1 front-facing, -1 back-facing, 0 degenerate
    for (std::size_t t = 0; t < tris; ++t) {
        const Vec3d& n = mesh.faceNormals[t];
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
            continue;
        }
        viewNormal[t] = unitOr(transformDirection(n, view.objectToView), {0, 0, 1});
        // n.v is the same at every point of the face's plane; take a corner.
        const Vec3d& p = viewPos[mesh.triangles[3 * t]];
        const double facing = proj.orthographic() ? viewNormal[t][2] : -dot(viewNormal[t], p);
        front[t] = facing > 0 ? 1 : (facing < 0 ? -1 : 0);
    }
    std::vector<detail::ContourSegment> contours;
    if (needsCurvature(style)) {
        const Mat4d viewToObject = affineInverse(view.objectToView);
        const Vec3d eye = proj.orthographic() ? normalized(transformDirection({0, 0, 1}, viewToObject))
                                              : transformPoint({0, 0, 0}, viewToObject);
        contours = detail::suggestiveContours(mesh, eye, proj.orthographic(), front);
    }
    const ViewMesh viewMesh{mesh, viewPos, viewNormal, front, view, proj, depth, contours};
    for (std::size_t i = 0; i < style.lines.size(); ++i) {
        const LineSet& set = style.lines[i];
        if (!set.enabled) {
            continue;
        }
        std::vector<Piece> pieces = visiblePieces(set, i, viewMesh);
        for (const Chain& chain : chainPieces(pieces)) {
            Stroke stroke = styleChain(chain, set, i, view, proj);
            if (stroke.points.size() >= 2) {
                strokes.push_back(std::move(stroke));
            }
        }
    }
    return strokes;
}

}  // namespace primshade::lines
