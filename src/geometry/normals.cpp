// Vertex normals: angle-weighted averages of face normals (Thürmer & Wüthrich 1998,
// "Computing vertex normals from polygonal facets"), over the position-welded mesh so
// UV seams do not show; optionally split at creases (faces meeting at a larger angle).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <unordered_map>

#include "primshade/geometry/preprocess.hpp"
#include "topology.hpp"

namespace primshade::geometry {

using detail::V3;

void computeNormals(Mesh& mesh) {
    const detail::Topology topo = detail::buildTopology(mesh);
    const std::vector<V3> welded = detail::weldedNormals(mesh, topo);
    mesh.normals.resize(mesh.positions.size());
    detail::parallelChunks(mesh.vertexCount(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
            detail::store3(mesh.normals, i, welded[topo.weldOf[i]]);
    });
}

void computeNormalsWithCreases(Mesh& mesh, double creaseAngleDeg) {
    if (creaseAngleDeg >= 180) {
        computeNormals(mesh);
        return;
    }
    const detail::Topology topo = detail::buildTopology(mesh);
    const std::size_t tris = mesh.triangleCount();
    // Unit face normals (zero for degenerate triangles) and corner angles.
    std::vector<V3> faceNormal(tris);
    std::vector<double> angle(3 * tris);
    detail::parallelChunks(tris, [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e; ++t) {
            const std::uint32_t* c = &topo.triangles[3 * t];
            const V3 p0 = topo.position(mesh, c[0]), p1 = topo.position(mesh, c[1]), p2 = topo.position(mesh, c[2]);
            faceNormal[t] = detail::normalizeOr(detail::cross(p1 - p0, p2 - p0), V3{});
            for (int k = 0; k < 3; ++k)
                angle[3 * t + k] = detail::cornerAngle(p0, p1, p2, k);
        }
    });
    const double cosCrease = std::cos(creaseAngleDeg * std::numbers::pi / 180.0);
    // Corners of degenerate triangles (not in the incidence lists) take the smooth normal.
    const std::vector<V3> smooth = detail::weldedNormals(mesh, topo);
    std::vector<V3> cornerNormal(3 * tris);
    for (std::size_t k = 0; k < 3 * tris; ++k)
        cornerNormal[k] = smooth[topo.triangles[k]];
    // Around each welded vertex, faces that share an edge and meet at no more than the
    // crease angle form smoothing groups (connected components of the fan); each corner
    // gets the angle-weighted normal of its group. Each corner belongs to one vertex.
    detail::parallelChunks(topo.weldedCount(), [&](std::size_t b, std::size_t e) {
        std::vector<std::uint32_t> parent;
        std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // (other corner, local face)
        std::vector<V3> groupSum;
        const auto find = [&](std::uint32_t x) {
            while (parent[x] != x)
                x = parent[x] = parent[parent[x]];
            return x;
        };
        for (std::size_t w = b; w < e; ++w) {
            const std::uint32_t first = topo.incidentOffset[w], count = topo.incidentOffset[w + 1] - first;
            parent.resize(count);
            edges.clear();
            for (std::uint32_t f = 0; f < count; ++f) {
                parent[f] = f;
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[first + f]];
                for (int k = 0; k < 3; ++k)
                    if (c[k] != w)
                        edges.emplace_back(c[k], f);
            }
            std::sort(edges.begin(), edges.end());
            for (std::size_t i = 1; i < edges.size(); ++i) {
                if (edges[i].first != edges[i - 1].first)
                    continue;
                const std::uint32_t f = edges[i - 1].second, g = edges[i].second;
                if (detail::dot(faceNormal[topo.incident[first + f]], faceNormal[topo.incident[first + g]]) < cosCrease)
                    continue;
                const std::uint32_t rf = find(f), rg = find(g);
                parent[std::max(rf, rg)] = std::min(rf, rg);
            }
            groupSum.assign(count, V3{});
            for (std::uint32_t f = 0; f < count; ++f) {
                const std::uint32_t t = topo.incident[first + f];
                const std::uint32_t* c = &topo.triangles[3 * t];
                const int k = c[0] == w ? 0 : (c[1] == w ? 1 : 2);
                groupSum[find(f)] += angle[3 * t + k] * faceNormal[t];
            }
            for (std::uint32_t f = 0; f < count; ++f) {
                const std::uint32_t t = topo.incident[first + f];
                const std::uint32_t* c = &topo.triangles[3 * t];
                const int k = c[0] == w ? 0 : (c[1] == w ? 1 : 2);
                cornerNormal[3 * t + k] = detail::normalizeOr(groupSum[find(f)], smooth[w]);
            }
        }
    });

    // One output vertex per (input vertex, float normal) pair, numbered in corner order.
    struct Key {
        std::uint32_t vertex;
        float n[3];
        // Bitwise equality of the normals (as the hash), not float equality.
        bool operator==(const Key& o) const {
            return vertex == o.vertex && std::bit_cast<std::uint32_t>(n[0]) == std::bit_cast<std::uint32_t>(o.n[0]) &&
                   std::bit_cast<std::uint32_t>(n[1]) == std::bit_cast<std::uint32_t>(o.n[1]) &&
                   std::bit_cast<std::uint32_t>(n[2]) == std::bit_cast<std::uint32_t>(o.n[2]);
        }
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            std::uint32_t b[3];
            std::memcpy(b, k.n, sizeof b);
            std::size_t h = k.vertex;
            for (std::uint32_t x : b)
                h = h * 1000003u ^ x;
            return h;
        }
    };
    std::unordered_map<Key, std::uint32_t, KeyHash> ids;
    ids.reserve(3 * tris);
    Mesh out;
    const bool hasUv = mesh.uvs.size() == 2 * mesh.vertexCount();
    const bool hasCurv = mesh.curvature.size() == mesh.vertexCount();
    const bool hasTan = mesh.tangents.size() == mesh.positions.size();
    const bool hasColor = mesh.colors.size() == 4 * mesh.vertexCount();
    const bool hasMaterial = mesh.materialIds.size() == mesh.vertexCount();
    std::vector<std::uint32_t> indices(3 * tris);
    for (std::size_t k = 0; k < 3 * tris; ++k) {
        const std::uint32_t v = mesh.indices[k];
        Key key{v,
                {static_cast<float>(cornerNormal[k].x), static_cast<float>(cornerNormal[k].y),
                 static_cast<float>(cornerNormal[k].z)}};
        auto [it, inserted] = ids.try_emplace(key, static_cast<std::uint32_t>(out.vertexCount()));
        if (inserted) {
            out.positions.insert(out.positions.end(), &mesh.positions[3 * v], &mesh.positions[3 * v] + 3);
            out.normals.insert(out.normals.end(), key.n, key.n + 3);
            if (hasUv)
                out.uvs.insert(out.uvs.end(), &mesh.uvs[2 * v], &mesh.uvs[2 * v] + 2);
            if (hasCurv)
                out.curvature.push_back(mesh.curvature[v]);
            if (hasTan)
                out.tangents.insert(out.tangents.end(), &mesh.tangents[3 * v], &mesh.tangents[3 * v] + 3);
            if (hasColor)
                out.colors.insert(out.colors.end(), &mesh.colors[4 * v], &mesh.colors[4 * v] + 4);
            if (hasMaterial)
                out.materialIds.push_back(mesh.materialIds[v]);
        }
        indices[k] = it->second;
    }
    out.indices = std::move(indices);
    out.materials = std::move(mesh.materials);
    out.textures = std::move(mesh.textures);
    mesh = std::move(out);
}

}  // namespace primshade::geometry
