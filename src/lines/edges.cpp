// The view-independent edges of a mesh (lines.hpp: EdgeMesh): position welding, face
// normals and the faces of every edge.
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "primshade/lines/lines.hpp"

namespace primshade::lines {

namespace {

std::uint32_t floatBits(float f) {
    if (f == 0.0f) {
        f = 0.0f;  // -0 welds with +0
    }
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    return bits;
}

struct PositionKey {
    std::uint32_t x, y, z;
    bool operator==(const PositionKey&) const = default;
};
struct PositionHash {
    std::size_t operator()(const PositionKey& k) const {
        std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
        h ^= (k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2));
        h ^= (k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
        return static_cast<std::size_t>(h);
    }
};

}  // namespace

EdgeMesh buildEdgeMesh(const geometry::Mesh& mesh) {
    EdgeMesh out;
    const std::size_t n = mesh.vertexCount();
    std::vector<std::uint32_t> weldOf(n);
    std::unordered_map<PositionKey, std::uint32_t, PositionHash> welded;
    welded.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const float* p = &mesh.positions[3 * i];
        const PositionKey key{floatBits(p[0]), floatBits(p[1]), floatBits(p[2])};
        const auto [it, inserted] = welded.try_emplace(key, static_cast<std::uint32_t>(out.positions.size()));
        if (inserted) {
            out.positions.push_back({p[0], p[1], p[2]});
            out.firstVertex.push_back(static_cast<std::uint32_t>(i));
        }
        weldOf[i] = it->second;
    }
    const std::size_t tris = mesh.triangleCount();
    out.triangles.resize(3 * tris);
    out.faceNormals.resize(tris);
    if (mesh.materialIds.size() == n && n > 0) {
        out.faceMaterial.resize(tris);
        for (std::size_t t = 0; t < tris; ++t) {
            out.faceMaterial[t] = static_cast<std::int32_t>(mesh.materialIds[mesh.indices[3 * t]]);
        }
    }
    std::unordered_map<std::uint64_t, std::uint32_t> edgeOf;
    edgeOf.reserve(3 * tris / 2 + 1);
    for (std::size_t t = 0; t < tris; ++t) {
        std::array<std::uint32_t, 3> v{};
        for (int c = 0; c < 3; ++c) {
            v[static_cast<std::size_t>(c)] = weldOf[mesh.indices[3 * t + static_cast<std::size_t>(c)]];
            out.triangles[3 * t + static_cast<std::size_t>(c)] = v[static_cast<std::size_t>(c)];
        }
        const Vec3d& a = out.positions[v[0]];
        const Vec3d& b = out.positions[v[1]];
        const Vec3d& c = out.positions[v[2]];
        const Vec3d nrm = cross({b[0] - a[0], b[1] - a[1], b[2] - a[2]}, {c[0] - a[0], c[1] - a[1], c[2] - a[2]});
        const double len = std::sqrt(dot(nrm, nrm));
        if (!(len > 0) || v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
            out.faceNormals[t] = {0, 0, 0};
            continue;  // degenerate: no edges of its own
        }
        out.faceNormals[t] = {nrm[0] / len, nrm[1] / len, nrm[2] / len};
        for (int e = 0; e < 3; ++e) {
            std::uint32_t p = v[static_cast<std::size_t>(e)], q = v[static_cast<std::size_t>((e + 1) % 3)];
            if (p > q) {
                std::swap(p, q);
            }
            const std::uint64_t key = (static_cast<std::uint64_t>(p) << 32) | q;
            const auto [it, inserted] = edgeOf.try_emplace(key, static_cast<std::uint32_t>(out.edges.size()));
            if (inserted) {
                out.edges.push_back({{p, q}, {static_cast<std::int32_t>(t), -1}, true});
            } else {
                EdgeMesh::Edge& edge = out.edges[it->second];
                if (edge.f[1] < 0) {
                    edge.f[1] = static_cast<std::int32_t>(t);
                } else {
                    edge.manifold = false;
                }
            }
        }
    }
    return out;
}

}  // namespace primshade::lines
