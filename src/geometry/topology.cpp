// Position welding and vertex-triangle incidence (see topology.hpp).
#include "topology.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>

#include <tbb/parallel_sort.h>

namespace primshade::geometry::detail {
namespace {

std::uint32_t floatKey(float f) {
    if (f == 0.0f)
        f = 0.0f;  // -0 welds with +0
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
}

}  // namespace

Topology buildTopology(const Mesh& mesh, bool splitAtCreases) {
    const bool split = splitAtCreases && mesh.normals.size() == mesh.positions.size();
    Topology topo;
    const std::size_t n = mesh.vertexCount();
    std::vector<std::array<std::uint32_t, 4>> keys(n);  // x, y, z bits, vertex index
    parallelChunks(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            keys[i] = {floatKey(mesh.positions[3 * i]), floatKey(mesh.positions[3 * i + 1]),
                       floatKey(mesh.positions[3 * i + 2]), static_cast<std::uint32_t>(i)};
        }
    });
    // Keys are distinct (the index breaks ties), so any sort gives the same order.
    tbb::parallel_sort(keys.begin(), keys.end());

    // Groups of equal positions; within a group the first key holds the smallest index.
    std::vector<std::uint32_t> groupFirst(n);  // vertex -> smallest vertex of its group
    for (std::size_t s = 0; s < n;) {
        std::size_t e = s + 1;
        while (e < n && keys[e][0] == keys[s][0] && keys[e][1] == keys[s][1] && keys[e][2] == keys[s][2])
            ++e;
        if (!split || e - s == 1) {
            for (std::size_t k = s; k < e; ++k)
                groupFirst[keys[k][3]] = keys[s][3];
        } else {
            // Keys of one position are in index order: each vertex joins the first earlier
            // representative whose normal agrees, else it represents a new group.
            for (std::size_t k = s; k < e; ++k) {
                const std::uint32_t v = keys[k][3];
                const V3 nv = normalizeOr(load3(mesh.normals, v), V3{});
                groupFirst[v] = v;
                for (std::size_t r = s; r < k; ++r) {
                    const std::uint32_t u = keys[r][3];
                    if (groupFirst[u] == u && dot(nv, normalizeOr(load3(mesh.normals, u), V3{})) >= kCreaseWeldCos) {
                        groupFirst[v] = u;
                        break;
                    }
                }
            }
        }
        s = e;
    }
    topo.weldOf.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (groupFirst[i] == i) {
            topo.weldOf[i] = static_cast<std::uint32_t>(topo.firstVertex.size());
            topo.firstVertex.push_back(static_cast<std::uint32_t>(i));
        } else {
            topo.weldOf[i] = topo.weldOf[groupFirst[i]];  // groupFirst[i] < i: already set
        }
    }

    const std::size_t tris = mesh.triangleCount();
    topo.triangles.resize(3 * tris);
    for (std::size_t k = 0; k < 3 * tris; ++k)
        topo.triangles[k] = topo.weldOf[mesh.indices[k]];

    const std::size_t w = topo.weldedCount();
    topo.incidentOffset.assign(w + 1, 0);
    auto proper = [&](std::size_t t) {
        const std::uint32_t* c = &topo.triangles[3 * t];
        return c[0] != c[1] && c[1] != c[2] && c[0] != c[2];
    };
    for (std::size_t t = 0; t < tris; ++t) {
        if (!proper(t))
            continue;
        for (int c = 0; c < 3; ++c)
            ++topo.incidentOffset[topo.triangles[3 * t + c] + 1];
    }
    std::partial_sum(topo.incidentOffset.begin(), topo.incidentOffset.end(), topo.incidentOffset.begin());
    topo.incident.resize(topo.incidentOffset[w]);
    std::vector<std::uint32_t> fill(topo.incidentOffset.begin(), topo.incidentOffset.end() - 1);
    for (std::size_t t = 0; t < tris; ++t) {
        if (!proper(t))
            continue;
        for (int c = 0; c < 3; ++c)
            topo.incident[fill[topo.triangles[3 * t + c]]++] = static_cast<std::uint32_t>(t);
    }
    return topo;
}

double cornerAngle(V3 p0, V3 p1, V3 p2, int c) {
    const V3 p[3] = {p0, p1, p2};
    const V3 a = p[(c + 1) % 3] - p[c];
    const V3 b = p[(c + 2) % 3] - p[c];
    // atan2 of |a x b| and a.b: accurate for tiny and near-straight angles alike.
    return std::atan2(length(cross(a, b)), dot(a, b));
}

std::vector<V3> weldedNormals(const Mesh& mesh, const Topology& topo) {
    std::vector<V3> out(topo.weldedCount());
    parallelChunks(out.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            V3 sum;
            for (std::uint32_t k = topo.incidentOffset[v]; k < topo.incidentOffset[v + 1]; ++k) {
                const std::uint32_t t = topo.incident[k];
                const std::uint32_t* c = &topo.triangles[3 * t];
                const V3 p0 = topo.position(mesh, c[0]), p1 = topo.position(mesh, c[1]), p2 = topo.position(mesh, c[2]);
                const V3 fn = cross(p1 - p0, p2 - p0);
                const double l = length(fn);
                if (!(l > 0))
                    continue;
                const int corner = c[0] == v ? 0 : (c[1] == v ? 1 : 2);
                sum += (cornerAngle(p0, p1, p2, corner) / l) * fn;
            }
            out[v] = normalizeOr(sum, V3{0, 1, 0});
        }
    });
    return out;
}

}  // namespace primshade::geometry::detail
