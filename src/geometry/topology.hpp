// Internal to primshade::geometry: small double-precision vectors and the position-welded
// topology every preprocessing step shares (SPEC §5: curvature lives on the welded mesh;
// hard edges and UV seams split only shading attributes).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry::detail {

struct V3 {
    double x = 0, y = 0, z = 0;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3& operator+=(V3& a, V3 b) { return a = a + b; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(V3 a) { return std::sqrt(dot(a, a)); }
// Unit vector, or `fallback` where |a| <= tiny (no division by zero).
inline V3 normalizeOr(V3 a, V3 fallback, double tiny = 1e-300) {
    const double l = length(a);
    return l > tiny ? (1.0 / l) * a : fallback;
}

inline V3 load3(const std::vector<float>& v, std::size_t i) { return {v[3 * i], v[3 * i + 1], v[3 * i + 2]}; }
inline void store3(std::vector<float>& v, std::size_t i, V3 a) {
    v[3 * i] = static_cast<float>(a.x);
    v[3 * i + 1] = static_cast<float>(a.y);
    v[3 * i + 2] = static_cast<float>(a.z);
}

// The mesh with vertices of bitwise-equal positions merged (+0 and -0 equal). Welded ids
// are numbered in order of their first vertex, so the result depends only on the input.
// Triangles whose welded corners are not distinct are degenerate: they stay in
// `triangles` but are left out of the incidence lists.
struct Topology {
    std::vector<std::uint32_t> weldOf;          // vertex -> welded id
    std::vector<std::uint32_t> firstVertex;     // welded id -> its smallest vertex index
    std::vector<std::uint32_t> triangles;       // welded ids, 3 per triangle, mesh order
    std::vector<std::uint32_t> incidentOffset;  // CSR: welded id -> [offset, next offset)
    std::vector<std::uint32_t> incident;        // triangle ids around a welded vertex, ascending

    std::size_t weldedCount() const { return firstVertex.size(); }
    V3 position(const Mesh& mesh, std::uint32_t welded) const { return load3(mesh.positions, firstVertex[welded]); }
};

// Precondition: the mesh passed validateMesh. With `splitAtCreases` (and normals), vertices
// at one position weld only where their normals agree within kCreaseWeldCos, so a hard
// edge (a crease) is a boundary: what curvature and curvature tangents use, so that the
// flat faces of a cube have κ = 0. UV seams (equal normals) stay welded.
Topology buildTopology(const Mesh& mesh, bool splitAtCreases = false);

// Normals closer than about 2.6° count as one in buildTopology(…, true).
constexpr double kCreaseWeldCos = 0.999;

// Angle-weighted geometric normal per welded vertex (Thürmer & Wüthrich 1998), from the
// counter-clockwise winding; (0, 1, 0) where no non-degenerate triangle touches it.
std::vector<V3> weldedNormals(const Mesh& mesh, const Topology& topo);

// A symmetric 3x3 tensor (xx, xy, xz, yy, yz, zz): the shape operator of a vertex in
// object space, acting on tangent vectors (dn = S e), positive where convex.
struct Sym3 {
    double m[6] = {0, 0, 0, 0, 0, 0};
    V3 apply(V3 v) const {
        return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[1] * v.x + m[3] * v.y + m[4] * v.z,
                m[2] * v.x + m[4] * v.y + m[5] * v.z};
    }
};

// Per welded vertex shape operator, fitted to the normal differences along the 1-ring
// edges (least squares, each edge weighted equally) and averaged once with the 1-ring
// (curvature.cpp). Zero where the fit is singular.
std::vector<Sym3> shapeOperators(const Mesh& mesh, const Topology& topo, const std::vector<V3>& normals);

// The interior angle at corner `c` (0..2) of triangle (p0, p1, p2), radians.
double cornerAngle(V3 p0, V3 p1, V3 p2, int c);

// Calls f(begin, end) over [0, n) in fixed chunks on oneTBB's pool. Every output element
// must be written by exactly one index, so the result does not depend on scheduling.
template <class F>
void parallelChunks(std::size_t n, F&& f);

}  // namespace primshade::geometry::detail

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace primshade::geometry::detail {
template <class F>
void parallelChunks(std::size_t n, F&& f) {
    constexpr std::size_t kGrain = 4096;
    if (n <= kGrain) {
        if (n > 0)
            f(std::size_t{0}, n);
        return;
    }
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, kGrain),
        [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); }, tbb::simple_partitioner());
}
}  // namespace primshade::geometry::detail
