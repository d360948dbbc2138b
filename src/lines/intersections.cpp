// Intersection lines (SPEC §6b `intersection`, as Blender's Line Art draws them): the
// segments where two triangles of the mesh cross, found once per mesh (they do not depend
// on the view). Candidate pairs come from a uniform grid over the triangles' bounding
// boxes (sorted (cell, triangle) pairs, each pair tested in one cell only), so the cost
// follows the number of nearby pairs rather than n². Pairs that share a welded vertex are
// neighbours on the surface and are not tested.
//
// A crossing point is named by what makes it: a vertex of one triangle on the plane of
// the other, or an edge of one piercing the other. The segments that meet at a point name
// it alike (both triangles around a pierced edge see the same edge and the same pierced
// triangle), so they share its index and chain into strokes as mesh edges do.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kMaxCellsPerAxis = 256;

// What a crossing point is: the vertex `a` (b == kNone) or the edge (a, b), a < b, of one
// triangle, on or through the triangle `tri`.
struct PointKey {
    std::uint32_t a, b, tri;
    bool operator==(const PointKey&) const = default;
};
struct PointKeyHash {
    std::size_t operator()(const PointKey& k) const {
        std::uint64_t h = (static_cast<std::uint64_t>(k.a) << 32 | k.b) * 0x9E3779B97F4A7C15ull;
        h ^= k.tri + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
        return static_cast<std::size_t>(h);
    }
};

struct Box {
    Vec3d lo{}, hi{};
};

// A point where a triangle meets a plane, and its name.
struct PlanePoint {
    Vec3d p{};
    std::uint32_t a = kNone, b = kNone;
};

Vec3d along(const Vec3d& p, const Vec3d& q, double t) {
    return {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])};
}

// The two points where triangle (ids) meets the plane n.x = offset: false when it does not
// cross it (all on one side, touching at a vertex) or lies in it. `eps`: distances within
// it are on the plane.
bool planeCrossing(const EdgeMesh& mesh, const std::uint32_t* ids, const Vec3d& n, double offset, double eps,
                   PlanePoint out[2]) {
    double d[3];
    int pos = 0, neg = 0;
    for (int i = 0; i < 3; ++i) {
        d[i] = dot(n, mesh.positions[ids[i]]) - offset;
        if (std::fabs(d[i]) <= eps) {
            d[i] = 0;
        }
        pos += d[i] > 0 ? 1 : 0;
        neg += d[i] < 0 ? 1 : 0;
    }
    if (pos == 3 || neg == 3 || (pos == 0 && neg == 0)) {
        return false;
    }
    int count = 0;
    for (int i = 0; i < 3 && count <= 2; ++i) {
        if (d[i] == 0) {
            if (count < 2) {
                out[count] = {mesh.positions[ids[i]], ids[i], kNone};
            }
            ++count;
        }
    }
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3;
        if (d[i] * d[j] < 0) {
            // The same point from either triangle of the edge: computed from its lower id.
            const bool lowFirst = ids[i] < ids[j];
            const std::uint32_t u = lowFirst ? ids[i] : ids[j], v = lowFirst ? ids[j] : ids[i];
            const double du = lowFirst ? d[i] : d[j], dv = lowFirst ? d[j] : d[i];
            if (count < 2) {
                out[count] = {along(mesh.positions[u], mesh.positions[v], du / (du - dv)), u, v};
            }
            ++count;
        }
    }
    return count == 2;
}

struct Found {
    PlanePoint p[2];
    std::uint32_t pierced[2];  // the triangle each end lies inside
};

// The segment where triangles s and t cross, if they do.
bool crossSegment(const EdgeMesh& mesh, std::uint32_t s, std::uint32_t t, double eps, Found& out) {
    const std::uint32_t* ts = &mesh.triangles[3 * static_cast<std::size_t>(s)];
    const std::uint32_t* tt = &mesh.triangles[3 * static_cast<std::size_t>(t)];
    const Vec3d& ns = mesh.faceNormals[s];
    const Vec3d& nt = mesh.faceNormals[t];
    PlanePoint onT[2], onS[2];  // s against t's plane, t against s's plane
    if (!planeCrossing(mesh, ts, nt, dot(nt, mesh.positions[tt[0]]), eps, onT) ||
        !planeCrossing(mesh, tt, ns, dot(ns, mesh.positions[ts[0]]), eps, onS)) {
        return false;
    }
    const Vec3d dir = cross(ns, nt);
    if (dot(dir, dir) < 1e-18) {
        return false;  // parallel planes
    }
    // Both pairs lie on the planes' common line: the crossing is their intervals' overlap.
    double as[2] = {dot(dir, onT[0].p), dot(dir, onT[1].p)};
    double at[2] = {dot(dir, onS[0].p), dot(dir, onS[1].p)};
    if (as[0] > as[1]) {
        std::swap(as[0], as[1]);
        std::swap(onT[0], onT[1]);
    }
    if (at[0] > at[1]) {
        std::swap(at[0], at[1]);
        std::swap(onS[0], onS[1]);
    }
    const double lo = std::max(as[0], at[0]), hi = std::min(as[1], at[1]);
    if (!(hi - lo > eps * std::sqrt(dot(dir, dir)))) {
        return false;  // apart, or touching at a point
    }
    // An end from s's boundary lies inside t, and the other way round.
    if (as[0] >= at[0]) {
        out.p[0] = onT[0], out.pierced[0] = t;
    } else {
        out.p[0] = onS[0], out.pierced[0] = s;
    }
    if (as[1] <= at[1]) {
        out.p[1] = onT[1], out.pierced[1] = t;
    } else {
        out.p[1] = onS[1], out.pierced[1] = s;
    }
    return true;
}

bool shareVertex(const std::uint32_t* a, const std::uint32_t* b) {
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (a[i] == b[j]) {
                return true;
            }
        }
    }
    return false;
}

// Crossing points within `tol` of each other made one (where an edge of one triangle meets
// an edge of the other, a point has two names), and the segments renamed; segments that
// shrink to a point or repeat another are dropped.
void weldCrossings(EdgeMesh& mesh, double tol) {
    const std::size_t n = mesh.crossings.size();
    std::vector<std::uint32_t> order(n), to(n);
    for (std::size_t i = 0; i < n; ++i) {
        order[i] = static_cast<std::uint32_t>(i);
        to[i] = static_cast<std::uint32_t>(i);
    }
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return mesh.crossings[a][0] < mesh.crossings[b][0]; });
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d& p = mesh.crossings[order[i]];
        for (std::size_t j = i + 1; j < n && mesh.crossings[order[j]][0] - p[0] <= tol; ++j) {
            const Vec3d& q = mesh.crossings[order[j]];
            if (to[order[j]] == order[j] && std::fabs(q[1] - p[1]) <= tol && std::fabs(q[2] - p[2]) <= tol) {
                to[order[j]] = to[order[i]];
            }
        }
    }
    std::vector<std::uint32_t> kept(n, kNone);
    std::vector<Vec3d> points;
    for (std::size_t i = 0; i < n; ++i) {
        if (to[i] == i) {
            kept[i] = static_cast<std::uint32_t>(points.size());
            points.push_back(mesh.crossings[i]);
        }
    }
    std::vector<EdgeMesh::Intersection> segments;
    std::unordered_map<std::uint64_t, char> seen;
    for (EdgeMesh::Intersection s : mesh.intersections) {
        for (std::uint32_t& p : s.p) {
            p = kept[to[p]];
        }
        const std::uint64_t pair =
            static_cast<std::uint64_t>(std::min(s.p[0], s.p[1])) << 32 | std::max(s.p[0], s.p[1]);
        if (s.p[0] != s.p[1] && seen.try_emplace(pair, 1).second) {
            segments.push_back(s);
        }
    }
    mesh.crossings = std::move(points);
    mesh.intersections = std::move(segments);
}

}  // namespace

void findIntersections(EdgeMesh& mesh) {
    mesh.crossings.clear();
    mesh.intersections.clear();
    mesh.intersectionsFound = true;
    const std::size_t tris = mesh.faceNormals.size();
    std::vector<std::uint32_t> live;  // non-degenerate triangles
    std::vector<Box> boxes(tris);
    Box all{{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
             std::numeric_limits<double>::infinity()},
            {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
             -std::numeric_limits<double>::infinity()}};
    double extentSum = 0;
    for (std::size_t t = 0; t < tris; ++t) {
        const Vec3d& n = mesh.faceNormals[t];
        if (n[0] == 0 && n[1] == 0 && n[2] == 0) {
            continue;
        }
        Box& b = boxes[t];
        b.lo = b.hi = mesh.positions[mesh.triangles[3 * t]];
        for (int c = 1; c < 3; ++c) {
            const Vec3d& p = mesh.positions[mesh.triangles[3 * t + static_cast<std::size_t>(c)]];
            for (int k = 0; k < 3; ++k) {
                b.lo[k] = std::min(b.lo[k], p[k]);
                b.hi[k] = std::max(b.hi[k], p[k]);
            }
        }
        for (int k = 0; k < 3; ++k) {
            all.lo[k] = std::min(all.lo[k], b.lo[k]);
            all.hi[k] = std::max(all.hi[k], b.hi[k]);
        }
        extentSum += std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
        live.push_back(static_cast<std::uint32_t>(t));
    }
    if (live.size() < 2) {
        return;
    }
    const double size = std::max({all.hi[0] - all.lo[0], all.hi[1] - all.lo[1], all.hi[2] - all.lo[2]});
    if (!(size > 0)) {
        return;
    }
    const double eps = 1e-9 * size;
    // Cells about the size of a typical triangle, at most kMaxCellsPerAxis a side.
    const double cell = std::max(extentSum / static_cast<double>(live.size()), size / kMaxCellsPerAxis);
    std::array<int, 3> cells{};
    for (int k = 0; k < 3; ++k) {
        cells[static_cast<std::size_t>(k)] =
            std::clamp(static_cast<int>(std::ceil((all.hi[k] - all.lo[k]) / cell)), 1, kMaxCellsPerAxis);
    }
    const auto cellOf = [&](double v, int k) {
        return std::clamp(static_cast<int>((v - all.lo[k]) / cell), 0, cells[static_cast<std::size_t>(k)] - 1);
    };
    const auto key = [&](int x, int y, int z) {
        return (static_cast<std::uint64_t>(x) * static_cast<std::uint64_t>(cells[1]) + static_cast<std::uint64_t>(y)) *
                   static_cast<std::uint64_t>(cells[2]) +
               static_cast<std::uint64_t>(z);
    };
    std::vector<std::pair<std::uint64_t, std::uint32_t>> entries;
    entries.reserve(live.size() * 4);
    for (const std::uint32_t t : live) {
        const Box& b = boxes[t];
        for (int x = cellOf(b.lo[0], 0); x <= cellOf(b.hi[0], 0); ++x) {
            for (int y = cellOf(b.lo[1], 1); y <= cellOf(b.hi[1], 1); ++y) {
                for (int z = cellOf(b.lo[2], 2); z <= cellOf(b.hi[2], 2); ++z) {
                    entries.emplace_back(key(x, y, z), t);
                }
            }
        }
    }
    tbb::parallel_sort(entries.begin(), entries.end());  // (cell, triangle) pairs are unique: one order
    std::unordered_map<PointKey, std::uint32_t, PointKeyHash> pointOf;
    const auto pointIndex = [&](const PlanePoint& p, std::uint32_t tri) {
        const auto [it, inserted] =
            pointOf.try_emplace(PointKey{p.a, p.b, tri}, static_cast<std::uint32_t>(mesh.crossings.size()));
        if (inserted) {
            mesh.crossings.push_back(p.p);
        }
        return it->second;
    };
    // The cells' runs of entries; their pairs are tested on all threads, each run's hits in
    // its own list, then numbered in the runs' order: the same points and segments, in the
    // same order, as one thread finds them.
    std::vector<std::size_t> runs;  // the first entry of each cell's run, and entries.size()
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (i == 0 || entries[i].first != entries[i - 1].first) {
            runs.push_back(i);
        }
    }
    runs.push_back(entries.size());
    struct Hit {
        std::uint32_t s, t;
        Found found;
    };
    std::vector<std::vector<Hit>> hits(runs.size() - 1);
    const auto testRun = [&](std::size_t r) {
        const std::size_t begin = runs[r], end = runs[r + 1];
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t s = entries[i].second;
            const Box& bs = boxes[s];
            for (std::size_t j = i + 1; j < end; ++j) {
                const std::uint32_t t = entries[j].second;
                const Box& bt = boxes[t];
                Vec3d lo{};
                bool overlap = true;
                for (int k = 0; k < 3 && overlap; ++k) {
                    lo[k] = std::max(bs.lo[k], bt.lo[k]);
                    overlap = lo[k] <= std::min(bs.hi[k], bt.hi[k]);
                }
                // Tested in the cell of the boxes' overlap's low corner only.
                if (!overlap || key(cellOf(lo[0], 0), cellOf(lo[1], 1), cellOf(lo[2], 2)) != entries[begin].first ||
                    shareVertex(&mesh.triangles[3 * static_cast<std::size_t>(s)],
                                &mesh.triangles[3 * static_cast<std::size_t>(t)])) {
                    continue;
                }
                Found found;
                if (crossSegment(mesh, s, t, eps, found)) {
                    hits[r].push_back({s, t, found});
                }
            }
        }
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, hits.size(), 64),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t r = range.begin(); r != range.end(); ++r) {
                              testRun(r);
                          }
                      });
    for (const std::vector<Hit>& run : hits) {
        for (const Hit& h : run) {
            EdgeMesh::Intersection seg{};
            for (int e = 0; e < 2; ++e) {
                seg.p[e] = pointIndex(h.found.p[e], h.found.pierced[e]);
            }
            if (seg.p[0] != seg.p[1]) {
                seg.f[0] = static_cast<std::int32_t>(h.s);
                seg.f[1] = static_cast<std::int32_t>(h.t);
                mesh.intersections.push_back(seg);
            }
        }
    }
    weldCrossings(mesh, eps);
}

bool needsIntersections(const Style& style) {
    return std::any_of(style.lines.begin(), style.lines.end(),
                       [](const LineSet& s) { return s.enabled && s.has(LineKind::Intersection); });
}

void prepareEdges(std::optional<EdgeMesh>& edges, const geometry::Mesh& mesh, const Style& style) {
    if (!edges) {
        edges = buildEdgeMesh(mesh);
    }
    if (needsIntersections(style) && !edges->intersectionsFound) {
        findIntersections(*edges);
    }
    if (needsCurvature(style) && !edges->curvatureFound) {
        findCurvature(*edges, mesh);
    }
}

}  // namespace primshade::lines
