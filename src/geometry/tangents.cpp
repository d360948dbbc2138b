// Tangent frames. From UVs: the direction of increasing u, dP/du (Lengyel 2001, "Computing
// Tangent Space Basis Vectors for an Arbitrary Mesh"), accumulated over the triangles of
// each vertex weighted by their UV area. Without UVs (or where they are degenerate): the
// direction of minimum principal curvature from the shape operator (curvature.cpp,
// after Rusinkiewicz 2004), blended toward the parallels normalize(Y x n) where the
// principal curvatures nearly agree, so the field stays smooth at umbilics (a sphere gets
// exactly its parallels).
#include <algorithm>
#include <cmath>

#include "primshade/geometry/preprocess.hpp"
#include "topology.hpp"

namespace primshade::geometry {

using detail::V3;

namespace {

// Anisotropy (k1 - k2) x R below kIsotropic gives the parallels, above kAnisotropic the
// principal direction; smoothstep in between. Dimensionless (scene radius R units).
constexpr double kIsotropic = 0.1;
constexpr double kAnisotropic = 0.4;

double smoothstep(double e0, double e1, double x) {
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

// The parallel direction at n: normalize(Y x n); near the poles of Y (where that vector
// vanishes) SPEC §1's x-axis fallback normalize(x - (x.n) n).
V3 parallelAt(V3 n) {
    const V3 p = detail::cross(V3{0, 1, 0}, n);
    if (detail::length(p) > 1e-3)
        return detail::normalizeOr(p, V3{1, 0, 0});
    return detail::normalizeOr(V3{1, 0, 0} - n.x * n, V3{0, 0, 1});
}

V3 curvatureTangent(V3 n, const detail::Sym3& s, double radius) {
    const V3 par = parallelAt(n);
    const V3 u = par;
    const V3 t = detail::cross(n, u);
    const double a = detail::dot(u, s.apply(u));
    const double b = detail::dot(u, s.apply(t));
    const double c = detail::dot(t, s.apply(t));
    const double halfGap = std::sqrt(0.25 * (a - c) * (a - c) + b * b);  // (k1 - k2) / 2
    const double w = smoothstep(kIsotropic, kAnisotropic, 2 * halfGap * radius);
    if (w <= 0)
        return par;
    const double thetaMax = 0.5 * std::atan2(2 * b, a - c);  // direction of k1 from u
    V3 dMin = (-std::sin(thetaMax)) * u + std::cos(thetaMax) * t;
    if (detail::dot(dMin, par) < 0)
        dMin = -1.0 * dMin;
    return detail::normalizeOr(w * dMin + (1 - w) * par, par);
}

}  // namespace

void computeTangents(Mesh& mesh) {
    const std::size_t n = mesh.vertexCount();
    if (mesh.normals.size() != mesh.positions.size())
        computeNormals(mesh);
    const detail::Topology topo = detail::buildTopology(mesh, true);
    mesh.tangents.assign(3 * n, 0.0f);
    std::vector<char> done(n, 0);

    if (mesh.uvs.size() == 2 * n) {
        detail::parallelChunks(n, [&](std::size_t b, std::size_t e) {
            for (std::size_t v = b; v < e; ++v) {
                const std::uint32_t wv = topo.weldOf[v];
                V3 sum;
                for (std::uint32_t q = topo.incidentOffset[wv]; q < topo.incidentOffset[wv + 1]; ++q) {
                    const std::uint32_t tri = topo.incident[q];
                    const std::uint32_t* idx = &mesh.indices[3 * tri];
                    const int k = idx[0] == v ? 0 : (idx[1] == v ? 1 : (idx[2] == v ? 2 : -1));
                    if (k < 0)
                        continue;  // a split twin's triangle (other side of a seam)
                    const std::uint32_t i0 = idx[k], i1 = idx[(k + 1) % 3], i2 = idx[(k + 2) % 3];
                    const V3 e1 = detail::load3(mesh.positions, i1) - detail::load3(mesh.positions, i0);
                    const V3 e2 = detail::load3(mesh.positions, i2) - detail::load3(mesh.positions, i0);
                    const double du1 = double{mesh.uvs[2 * i1]} - mesh.uvs[2 * i0];
                    const double dv1 = double{mesh.uvs[2 * i1 + 1]} - mesh.uvs[2 * i0 + 1];
                    const double du2 = double{mesh.uvs[2 * i2]} - mesh.uvs[2 * i0];
                    const double dv2 = double{mesh.uvs[2 * i2 + 1]} - mesh.uvs[2 * i0 + 1];
                    const double det = du1 * dv2 - du2 * dv1;  // 2 x signed UV area
                    if (det == 0)
                        continue;
                    // dP/du = (dv2 e1 - dv1 e2) / det, weighted by |det|.
                    sum += (det > 0 ? 1.0 : -1.0) * (dv2 * e1 - dv1 * e2);
                }
                const V3 nv = detail::normalizeOr(detail::load3(mesh.normals, v), V3{0, 1, 0});
                const V3 proj = sum - detail::dot(sum, nv) * nv;
                const double len = detail::length(sum);
                if (len > 0 && detail::length(proj) > 1e-4 * len) {
                    detail::store3(mesh.tangents, v, (1.0 / detail::length(proj)) * proj);
                    done[v] = 1;
                }
            }
        });
    }
    if (std::all_of(done.begin(), done.end(), [](char d) { return d != 0; }))
        return;

    const std::vector<V3> normals = detail::weldedNormals(mesh, topo);
    const std::vector<detail::Sym3> shape = detail::shapeOperators(mesh, topo, normals);
    const double radius = boundingSphere(mesh).radius;
    detail::parallelChunks(n, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            if (done[v])
                continue;
            const V3 nv = detail::normalizeOr(detail::load3(mesh.normals, v), V3{0, 1, 0});
            detail::store3(mesh.tangents, v, curvatureTangent(nv, shape[topo.weldOf[v]], radius));
        }
    });
}

}  // namespace primshade::geometry
