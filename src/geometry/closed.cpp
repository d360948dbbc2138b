// Which closed parts of a mesh face outward (include/primshade/geometry/mesh.hpp:
// closedOrientation).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "primshade/geometry/mesh.hpp"
#include "topology.hpp"

namespace primshade::geometry {
namespace {

// A union-find over triangles (path halving, union by index).
struct Parts {
    std::vector<std::uint32_t> parent;
    explicit Parts(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t t) {
        while (parent[t] != t) {
            parent[t] = parent[parent[t]];
            t = parent[t];
        }
        return t;
    }
    void join(std::uint32_t a, std::uint32_t b) {
        a = find(a), b = find(b);
        if (a != b) {
            parent[std::max(a, b)] = std::min(a, b);
        }
    }
};

struct DirectedEdge {
    std::uint32_t from, to, triangle;
};

}  // namespace

std::vector<std::int8_t> closedOrientation(const std::vector<float>& positions,
                                           const std::vector<std::uint32_t>& indices) {
    const std::size_t triangles = indices.size() / 3;
    std::vector<std::int8_t> out(triangles, 0);
    const std::size_t n = positions.size() / 3;
    for (const std::uint32_t i : indices) {
        if (i >= n) {
            return out;  // not a mesh to draw
        }
    }
    Mesh welding;
    welding.positions = positions;
    welding.indices = indices;
    const detail::Topology topo = detail::buildTopology(welding);

    // Every directed edge of the triangles with three distinct welded corners, sorted by its
    // ends: a closed, consistently wound part has each (a, b) once and (b, a) once.
    std::vector<DirectedEdge> edges;
    edges.reserve(3 * triangles);
    std::vector<bool> counted(triangles, false);
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t* w = topo.triangles.data() + 3 * t;
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
            continue;
        }
        counted[t] = true;
        for (int e = 0; e < 3; ++e) {
            edges.push_back({w[e], w[(e + 1) % 3], static_cast<std::uint32_t>(t)});
        }
    }
    const auto byEnds = [](const DirectedEdge& a, const DirectedEdge& b) {
        return a.from != b.from ? a.from < b.from : a.to < b.to;
    };
    std::sort(edges.begin(), edges.end(), byEnds);
    Parts parts(triangles);
    std::vector<bool> open(triangles, false);  // by part root, settled after the joins
    std::vector<std::uint32_t> openTriangles;
    for (std::size_t k = 0; k < edges.size(); ++k) {
        const DirectedEdge& e = edges[k];
        const bool repeated = (k > 0 && edges[k - 1].from == e.from && edges[k - 1].to == e.to) ||
                              (k + 1 < edges.size() && edges[k + 1].from == e.from && edges[k + 1].to == e.to);
        const DirectedEdge reverse{e.to, e.from, 0};
        const auto r = std::lower_bound(edges.begin(), edges.end(), reverse, byEnds);
        const bool paired = r != edges.end() && r->from == e.to && r->to == e.from;
        const bool single = paired && (r + 1 == edges.end() || r[1].from != e.to || r[1].to != e.from);
        if (repeated || !single) {
            openTriangles.push_back(e.triangle);
        }
        if (paired) {
            parts.join(e.triangle, r->triangle);
        }
    }
    for (const std::uint32_t t : openTriangles) {
        open[parts.find(t)] = true;
    }
    // Each part's signed volume: the sum of the tetrahedra (origin, p0, p1, p2), in double
    // about the first corner of the part's first triangle (less cancellation far from 0).
    std::vector<double> volume(triangles, 0.0), magnitude(triangles, 0.0);
    std::vector<detail::V3> origin(triangles);
    std::vector<bool> hasOrigin(triangles, false);
    for (std::size_t t = 0; t < triangles; ++t) {
        if (!counted[t]) {
            continue;
        }
        const std::uint32_t root = parts.find(static_cast<std::uint32_t>(t));
        const detail::V3 p0 = detail::load3(positions, indices[3 * t]);
        if (!hasOrigin[root]) {
            origin[root] = p0, hasOrigin[root] = true;
        }
        const detail::V3 o = origin[root];
        const detail::V3 a = p0 - o;
        const detail::V3 b = detail::load3(positions, indices[3 * t + 1]) - o;
        const detail::V3 c = detail::load3(positions, indices[3 * t + 2]) - o;
        const double v = detail::dot(a, detail::cross(b, c));
        volume[root] += v;
        magnitude[root] += std::fabs(v);
    }
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::uint32_t root = parts.find(static_cast<std::uint32_t>(t));
        // No volume within rounding (a sheet drawn on both sides, say): neither way.
        if (counted[t] && !open[root] && std::fabs(volume[root]) > 1e-9 * magnitude[root]) {
            out[t] = volume[root] > 0.0 ? std::int8_t{1} : std::int8_t{-1};
        }
    }
    return out;
}

}  // namespace primshade::geometry
