// Helpers of the lines tests: a cube, a camera framing a mesh, the exact depth image by
// ray casting, distances to strokes.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade::linetest {

using lines::Stroke;

// The box [lo, hi] with a vertex per face corner (flat normals), counter-clockwise outside.
inline geometry::Mesh box(const Vec3d& lo, const Vec3d& hi) {
    geometry::Mesh m;
    const int faces[6][4][3] = {
        {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}, {{-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, -1}},
        {{-1, 1, 1}, {1, 1, 1}, {1, 1, -1}, {-1, 1, -1}}, {{-1, -1, -1}, {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}},
        {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, {{1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}},
    };
    for (const auto& f : faces) {
        const auto base = static_cast<std::uint32_t>(m.positions.size() / 3);
        for (const auto& c : f) {
            for (int i = 0; i < 3; ++i) {
                m.positions.push_back(
                    static_cast<float>(c[i] < 0 ? lo[static_cast<std::size_t>(i)] : hi[static_cast<std::size_t>(i)]));
            }
        }
        for (const std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) {
            m.indices.push_back(base + i);
        }
    }
    geometry::prepareMesh(m);
    return m;
}

// The cube [-1, 1]^3 (a vertex per face corner, as an importer splits it).
inline geometry::Mesh cube() { return box({-1, -1, -1}, {1, 1, 1}); }

struct Scene {
    Camera camera;
    int width = 0, height = 0;
    lines::LineView view() const {
        lines::LineView v;
        v.objectToView = camera.worldToCamera;
        v.camera = camera;
        v.width = width;
        v.height = height;
        v.depthNear = camera.near;
        v.depthFar = camera.far;
        v.distance = camera.distance;
        return v;
    }
    // Image coordinates of an object-space point.
    std::array<double, 2> project(const Vec3d& p) const {
        const Vec3d v = transformPoint(p, camera.worldToCamera);
        const Mat4d m = camera.projectionMatrix();
        double c[4];
        for (int j = 0; j < 4; ++j) {
            c[j] = v[0] * m[0][j] + v[1] * m[1][j] + v[2] * m[2][j] + m[3][j];
        }
        return {(c[0] / c[3] + 1) * 0.5 * width, (1 - c[1] / c[3]) * 0.5 * height};
    }
};

inline Scene sceneFor(const geometry::Mesh& mesh, double az, double el, int w, int h) {
    Scene s;
    s.width = w;
    s.height = h;
    OrbitParams orbit;
    orbit.azimuthDeg = az;
    orbit.elevationDeg = el;
    s.camera = orbitCamera(geometry::boundingSphere(mesh), orbit, static_cast<double>(w) / h);
    return s;
}

// The depth image by ray casting every pixel centre (Möller–Trumbore), perspective.
inline lines::DepthImage rayCastDepth(const geometry::Mesh& mesh, const Scene& s) {
    lines::DepthImage d;
    d.width = s.width;
    d.height = s.height;
    d.depth.assign(static_cast<std::size_t>(s.width) * s.height, std::numeric_limits<float>::infinity());
    std::vector<Vec3d> p(mesh.vertexCount());
    for (std::size_t i = 0; i < p.size(); ++i) {
        p[i] = transformPoint({mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]},
                              s.camera.worldToCamera);
    }
    const double ty = std::tan(s.camera.fovY / 2), tx = ty * s.camera.aspect;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const Vec3d& a = p[mesh.indices[3 * t]];
        const Vec3d& b = p[mesh.indices[3 * t + 1]];
        const Vec3d& c = p[mesh.indices[3 * t + 2]];
        // The pixels of the triangle's projected bounding box (the mesh is in front of the eye).
        double x0 = 1e30, x1 = -1e30, y0 = 1e30, y1 = -1e30;
        for (const Vec3d* v : {&a, &b, &c}) {
            const double px = ((*v)[0] / -(*v)[2] / tx + 1) * 0.5 * s.width;
            const double py = (1 - (*v)[1] / -(*v)[2] / ty) * 0.5 * s.height;
            x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
        }
        const Vec3d e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        for (int y = std::max(0, static_cast<int>(y0) - 1); y <= std::min(s.height - 1, static_cast<int>(y1) + 1);
             ++y) {
            for (int x = std::max(0, static_cast<int>(x0) - 1); x <= std::min(s.width - 1, static_cast<int>(x1) + 1);
                 ++x) {
                // Möller–Trumbore from the eye through the pixel centre.
                const Vec3d dir{((x + 0.5) / s.width * 2 - 1) * tx, (1 - (y + 0.5) / s.height * 2) * ty, -1};
                const Vec3d q = cross(dir, e2);
                const double det = dot(e1, q);
                if (std::fabs(det) < 1e-14) {
                    continue;
                }
                const Vec3d o{-a[0], -a[1], -a[2]};
                const double u = dot(o, q) / det;
                const Vec3d r = cross(o, e1);
                const double v = dot(dir, r) / det;
                const double tt = dot(e2, r) / det;
                float& out = d.depth[static_cast<std::size_t>(y) * s.width + x];
                if (u >= 0 && v >= 0 && u + v <= 1 && tt > 0 && tt < out) {
                    out = static_cast<float>(tt);  // dir.z = -1: t is the view depth
                }
            }
        }
    }
    return d;
}

inline Style styleWithLines(const std::string& lineSet) {
    return parseStyle(R"({"primshade_style": 1, "layers": [], "lines": [)" + lineSet + "]}");
}

inline double distanceToSegment(double px, double py, std::array<double, 2> a, std::array<double, 2> b) {
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((px - a[0]) * dx + (py - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(px - (a[0] + t * dx), py - (a[1] + t * dy));
}

inline double distanceToStrokes(const std::vector<Stroke>& strokes, double x, double y) {
    double best = std::numeric_limits<double>::infinity();
    for (const Stroke& s : strokes) {
        const std::size_t n = s.points.size() + (s.closed ? 1 : 0);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const auto& p = s.points[i];
            const auto& q = s.points[(i + 1) % s.points.size()];
            best = std::min(best, distanceToSegment(x, y, {p.x, p.y}, {q.x, q.y}));
        }
    }
    return best;
}

}  // namespace primshade::linetest
