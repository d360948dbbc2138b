// Discrete mean curvature and the shape operator.
//
// Mean curvature: the cotangent Laplace-Beltrami operator with mixed Voronoi areas of
// Meyer, Desbrun, Schröder and Barr 2003, "Discrete Differential-Geometry Operators for
// Triangulated 2-Manifolds": K(x_i) = 1/(2 A_mixed) Σ_j (cot α_ij + cot β_ij)(x_i - x_j)
// = 2 H n, so H = (K · n) / 2, positive where convex (n outward, counter-clockwise faces).
// Shape operator: per vertex least-squares fit of dn = S e over the 1-ring edges, the
// per-vertex variant of the normal-difference fit of Rusinkiewicz 2004, "Estimating
// Curvatures and Their Derivatives on Triangle Meshes".
#include <algorithm>
#include <cmath>

#include "primshade/geometry/preprocess.hpp"
#include "topology.hpp"

namespace primshade::geometry {

using detail::V3;

namespace {

// cot of the angle between a and b; 0 for degenerate corners.
double cotangent(V3 a, V3 b) {
    const double s = detail::length(detail::cross(a, b));
    if (!(s > 1e-300))
        return 0;
    return detail::dot(a, b) / s;
}

// The other welded vertices of the triangles around v, twice each for interior edges
// (one entry per incident triangle corner). Returns false if an edge of v is a boundary
// or non-manifold edge (its neighbour does not appear exactly twice).
bool isInteriorVertex(const detail::Topology& topo, std::uint32_t v, std::vector<std::uint32_t>& scratch) {
    scratch.clear();
    for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
        const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
        for (int k = 0; k < 3; ++k)
            if (c[k] != v)
                scratch.push_back(c[k]);
    }
    if (scratch.empty())
        return false;
    std::sort(scratch.begin(), scratch.end());
    for (std::size_t s = 0; s < scratch.size();) {
        std::size_t e = s;
        while (e < scratch.size() && scratch[e] == scratch[s])
            ++e;
        if (e - s != 2)
            return false;
        s = e;
    }
    return true;
}

// One Jacobi pass of uniform 1-ring smoothing: x'_v = ½ x_v + ½ mean of the incident
// triangles' other corners (each interior neighbour counts twice, so this is the plain
// neighbour mean). Isolated vertices keep their value.
std::vector<double> smoothOnce(const detail::Topology& topo, const std::vector<double>& x) {
    std::vector<double> out(x.size());
    detail::parallelChunks(x.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            double sum = 0;
            std::size_t count = 0;
            for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
                for (int k = 0; k < 3; ++k) {
                    if (c[k] == v)
                        continue;
                    sum += x[c[k]];
                    ++count;
                }
            }
            out[v] = count ? 0.5 * x[v] + 0.5 * (sum / static_cast<double>(count)) : x[v];
        }
    });
    return out;
}

}  // namespace

void computeCurvature(Mesh& mesh) {
    const detail::Topology topo = detail::buildTopology(mesh, true);
    const std::vector<V3> normals = detail::weldedNormals(mesh, topo);
    const std::size_t w = topo.weldedCount();

    std::vector<double> h(w, 0.0);
    std::vector<char> interior(w, 0);
    detail::parallelChunks(w, [&](std::size_t b, std::size_t e) {
        std::vector<std::uint32_t> scratch;
        for (std::size_t v = b; v < e; ++v) {
            interior[v] = isInteriorVertex(topo, static_cast<std::uint32_t>(v), scratch);
            V3 laplace;
            double area = 0;
            for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
                const int k = c[0] == v ? 0 : (c[1] == v ? 1 : 2);
                const V3 pi = topo.position(mesh, c[k]);
                const V3 pj = topo.position(mesh, c[(k + 1) % 3]);
                const V3 pk = topo.position(mesh, c[(k + 2) % 3]);
                const double cotK = cotangent(pi - pk, pj - pk);  // opposite edge ij
                const double cotJ = cotangent(pi - pj, pk - pj);  // opposite edge ik
                laplace += cotK * (pi - pj) + cotJ * (pi - pk);
                const double triArea = 0.5 * detail::length(detail::cross(pj - pi, pk - pi));
                const bool obtuseI = detail::dot(pj - pi, pk - pi) < 0;
                const bool obtuseOther = cotK < 0 || cotJ < 0;
                if (obtuseI) {
                    area += 0.5 * triArea;
                } else if (obtuseOther) {
                    area += 0.25 * triArea;
                } else {
                    const V3 eij = pj - pi, eik = pk - pi;
                    area += 0.125 * (detail::dot(eij, eij) * cotK + detail::dot(eik, eik) * cotJ);
                }
            }
            h[v] = area > 0 ? 0.25 * detail::dot(laplace, normals[v]) / area : 0.0;
        }
    });
    // Boundary and non-manifold vertices: the operator is biased there; take the mean of
    // their interior neighbours instead (0 if none).
    std::vector<double> fixedH = h;
    detail::parallelChunks(w, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            if (interior[v])
                continue;
            double sum = 0;
            std::size_t count = 0;
            for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
                for (int k = 0; k < 3; ++k) {
                    if (c[k] == v || !interior[c[k]])
                        continue;
                    sum += h[c[k]];
                    ++count;
                }
            }
            fixedH[v] = count ? sum / static_cast<double>(count) : 0.0;
        }
    });
    std::vector<double> smooth = smoothOnce(topo, smoothOnce(topo, fixedH));

    const double radius = boundingSphere(mesh).radius;
    mesh.curvature.resize(mesh.vertexCount());
    detail::parallelChunks(mesh.vertexCount(), [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
            mesh.curvature[i] = static_cast<float>(smooth[topo.weldOf[i]] * radius);
    });
}

namespace detail {

std::vector<Sym3> shapeOperators(const Mesh& mesh, const Topology& topo, const std::vector<V3>& normals) {
    const std::size_t w = topo.weldedCount();
    std::vector<Sym3> raw(w);
    parallelChunks(w, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            const V3 n = normals[v];
            const V3 helper = std::abs(n.x) < 0.9 ? V3{1, 0, 0} : V3{0, 1, 0};
            const V3 u = normalizeOr(cross(helper, n), V3{1, 0, 0});
            const V3 t = cross(n, u);
            const V3 p = topo.position(mesh, static_cast<std::uint32_t>(v));
            // Normal equations of  [eu ev 0; 0 eu ev] (a b c)^T = (dnu dnv)^T, summed.
            double m00 = 0, m01 = 0, m02 = 0, m11 = 0, m12 = 0, m22 = 0, r0 = 0, r1 = 0, r2 = 0;
            for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
                for (int k = 0; k < 3; ++k) {
                    if (c[k] == v)
                        continue;
                    const V3 edge = topo.position(mesh, c[k]) - p;
                    const double len2 = dot(edge, edge);
                    if (!(len2 > 0))
                        continue;
                    const double inv = 1.0 / std::sqrt(len2);  // unit-length equations
                    const V3 dn = normals[c[k]] - n;
                    const double eu = dot(edge, u) * inv, ev = dot(edge, t) * inv;
                    const double du = dot(dn, u) * inv, dv = dot(dn, t) * inv;
                    m00 += eu * eu;
                    m01 += eu * ev;
                    m11 += eu * eu + ev * ev;
                    m12 += eu * ev;
                    m22 += ev * ev;
                    r0 += eu * du;
                    r1 += ev * du + eu * dv;
                    r2 += ev * dv;
                }
            }
            // Solve the 3x3 system (Cramer's rule; m02 = 0).
            const double det =
                m00 * (m11 * m22 - m12 * m12) - m01 * (m01 * m22 - m12 * m02) + m02 * (m01 * m12 - m11 * m02);
            const double scale = m00 * m11 * m22;
            if (!(std::abs(det) > 1e-12 * scale) || !(scale > 0))
                continue;
            const double a =
                (r0 * (m11 * m22 - m12 * m12) - m01 * (r1 * m22 - m12 * r2) + m02 * (r1 * m12 - m11 * r2)) / det;
            const double bb =
                (m00 * (r1 * m22 - m12 * r2) - r0 * (m01 * m22 - m12 * m02) + m02 * (m01 * r2 - r1 * m02)) / det;
            const double cc =
                (m00 * (m11 * r2 - r1 * m12) - m01 * (m01 * r2 - r1 * m02) + r0 * (m01 * m12 - m11 * m02)) / det;
            // S = a u u^T + b (u t^T + t u^T) + c t t^T
            Sym3& s = raw[v];
            const double U[3] = {u.x, u.y, u.z}, T[3] = {t.x, t.y, t.z};
            const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
            for (int m = 0; m < 6; ++m) {
                const int i = idx[m][0], j = idx[m][1];
                s.m[m] = a * U[i] * U[j] + bb * (U[i] * T[j] + T[i] * U[j]) + cc * T[i] * T[j];
            }
        }
    });
    // One averaging pass with the 1-ring: steadier principal directions on noisy meshes.
    std::vector<Sym3> out(w);
    parallelChunks(w, [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
            Sym3 sum;
            std::size_t count = 0;
            for (std::uint32_t q = topo.incidentOffset[v]; q < topo.incidentOffset[v + 1]; ++q) {
                const std::uint32_t* c = &topo.triangles[3 * topo.incident[q]];
                for (int k = 0; k < 3; ++k) {
                    if (c[k] == v)
                        continue;
                    for (int m = 0; m < 6; ++m)
                        sum.m[m] += raw[c[k]].m[m];
                    ++count;
                }
            }
            for (int m = 0; m < 6; ++m)
                out[v].m[m] = count ? 0.5 * raw[v].m[m] + 0.5 * sum.m[m] / static_cast<double>(count) : raw[v].m[m];
        }
    });
    return out;
}

}  // namespace detail
ShapeOperators shapeOperators(const Mesh& mesh) {
    const detail::Topology topo = detail::buildTopology(mesh);
    const std::vector<V3> normals = detail::weldedNormals(mesh, topo);
    const std::vector<detail::Sym3> shape = detail::shapeOperators(mesh, topo, normals);
    ShapeOperators out;
    out.shape.resize(mesh.vertexCount());
    out.normal.resize(mesh.vertexCount());
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
        const std::uint32_t w = topo.weldOf[i];
        for (int m = 0; m < 6; ++m) {
            out.shape[i][static_cast<std::size_t>(m)] = shape[w].m[m];
        }
        out.normal[i] = {normals[w].x, normals[w].y, normals[w].z};
    }
    return out;
}

}  // namespace primshade::geometry
