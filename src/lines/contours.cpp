// Suggestive contours (SPEC §6b `contour`; DeCarlo et al. 2003): the points of the surface
// where the radial curvature κ_r = II(w, w) / |w|² is 0 (w the projection of the view
// vector on the tangent plane) and its derivative along w is positive, i.e. where n·v has
// a local minimum along w: the places that would become contours from a nearby view.
// κ_r per welded vertex from the shape operator of geometry::shapeOperators, linear over
// each triangle; its zero set there is one segment, kept when D_w κ_r (the gradient of the
// linear κ_r along the unit w of the face) exceeds a small threshold in units of 1/R².
#include "contours.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "primshade/geometry/preprocess.hpp"

namespace primshade::lines {

namespace {

Vec3d minus(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

// The unit view vector at p: toward the eye, or the orthographic direction.
Vec3d viewAt(const Vec3d& p, const Vec3d& eye, bool orthographic) {
    if (orthographic) {
        return eye;
    }
    const Vec3d d = minus(eye, p);
    const double l = std::sqrt(dot(d, d));
    return l > 0 ? Vec3d{d[0] / l, d[1] / l, d[2] / l} : Vec3d{0, 0, 1};
}

// w = v - (n.v) n, the view vector's part in the tangent plane.
Vec3d tangentPart(const Vec3d& v, const Vec3d& n) {
    const double c = dot(n, v);
    return {v[0] - c * n[0], v[1] - c * n[1], v[2] - c * n[2]};
}

double quadratic(const std::array<double, 6>& s, const Vec3d& w) {
    return s[0] * w[0] * w[0] + s[3] * w[1] * w[1] + s[5] * w[2] * w[2] +
           2 * (s[1] * w[0] * w[1] + s[2] * w[0] * w[2] + s[4] * w[1] * w[2]);
}

}  // namespace

void findCurvature(EdgeMesh& edges, const geometry::Mesh& mesh) {
    const geometry::ShapeOperators ops = geometry::shapeOperators(mesh);
    edges.shape.resize(edges.positions.size());
    edges.vertexNormals.resize(edges.positions.size());
    for (std::size_t i = 0; i < edges.positions.size(); ++i) {
        const std::uint32_t v = edges.firstVertex[i];
        edges.shape[i] = ops.shape[v];
        edges.vertexNormals[i] = ops.normal[v];
    }
    edges.radius = mesh.vertexCount() > 0 ? geometry::boundingSphere(mesh).radius : 1.0;
    edges.curvatureFound = true;
}

bool needsCurvature(const Style& style) {
    return std::any_of(style.lines.begin(), style.lines.end(),
                       [](const LineSet& s) { return s.enabled && s.has(LineKind::Contour); });
}

namespace detail {

std::vector<ContourSegment> suggestiveContours(const EdgeMesh& mesh, const Vec3d& eye, bool orthographic,
                                               const std::vector<signed char>& front) {
    std::vector<ContourSegment> out;
    if (!mesh.curvatureFound) {
        return out;
    }
    // κ_r per welded vertex.
    std::vector<double> kr(mesh.positions.size());
    for (std::size_t i = 0; i < kr.size(); ++i) {
        const Vec3d w = tangentPart(viewAt(mesh.positions[i], eye, orthographic), mesh.vertexNormals[i]);
        kr[i] = quadratic(mesh.shape[i], w) / std::max(dot(w, w), 1e-12);
    }
    const double r2 = mesh.radius * mesh.radius;
    std::unordered_map<std::uint64_t, std::uint32_t> idOf;  // edge (u < v) -> id
    const auto edgeId = [&](std::uint32_t u, std::uint32_t v) {
        const std::uint64_t key = static_cast<std::uint64_t>(std::min(u, v)) << 32 | std::max(u, v);
        return idOf.try_emplace(key, static_cast<std::uint32_t>(idOf.size())).first->second;
    };
    const std::size_t tris = mesh.faceNormals.size();
    for (std::size_t t = 0; t < tris; ++t) {
        if (front[t] <= 0) {
            continue;
        }
        const std::uint32_t* c = &mesh.triangles[3 * t];
        const bool pos[3] = {kr[c[0]] >= 0, kr[c[1]] >= 0, kr[c[2]] >= 0};
        if (pos[0] == pos[1] && pos[1] == pos[2]) {
            continue;
        }
        // D_w κ_r: the gradient of the linear κ_r over the face along its unit w.
        const Vec3d& n = mesh.faceNormals[t];
        const Vec3d& p0 = mesh.positions[c[0]];
        const Vec3d& p1 = mesh.positions[c[1]];
        const Vec3d& p2 = mesh.positions[c[2]];
        const Vec3d area = cross(minus(p1, p0), minus(p2, p0));
        const double twiceArea = std::sqrt(dot(area, area));
        if (!(twiceArea > 0)) {
            continue;
        }
        Vec3d grad{0, 0, 0};
        const Vec3d* p[3] = {&p0, &p1, &p2};
        for (int i = 0; i < 3; ++i) {
            const Vec3d g = cross(n, minus(*p[(i + 2) % 3], *p[(i + 1) % 3]));  // toward corner i, |g| = its edge
            for (int k = 0; k < 3; ++k) {
                grad[static_cast<std::size_t>(k)] += kr[c[i]] * g[static_cast<std::size_t>(k)] / twiceArea;
            }
        }
        const Vec3d centre{(p0[0] + p1[0] + p2[0]) / 3, (p0[1] + p1[1] + p2[1]) / 3, (p0[2] + p1[2] + p2[2]) / 3};
        const Vec3d w = tangentPart(viewAt(centre, eye, orthographic), n);
        const double wl = std::sqrt(dot(w, w));
        if (!(wl > 1e-9) || !(dot(grad, w) / wl * r2 > detail::kContourThreshold)) {
            continue;
        }
        ContourSegment seg{};
        int found = 0;
        for (int i = 0; i < 3 && found < 2; ++i) {
            const int j = (i + 1) % 3;
            if (pos[i] == pos[j]) {
                continue;
            }
            // The zero on edge (u, v), computed from its lower id (the same from both faces).
            const std::uint32_t u = std::min(c[i], c[j]), v = std::max(c[i], c[j]);
            const double s = kr[u] / (kr[u] - kr[v]);
            const Vec3d& a = mesh.positions[u];
            const Vec3d& b = mesh.positions[v];
            const Vec3d z{a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])};
            (found == 0 ? seg.a : seg.b) = z;
            seg.id[found] = edgeId(u, v);
            ++found;
        }
        if (found == 2) {
            seg.face = static_cast<std::uint32_t>(t);
            out.push_back(seg);
        }
    }
    return out;
}

}  // namespace detail

}  // namespace primshade::lines
