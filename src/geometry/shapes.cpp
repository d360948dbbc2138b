// Procedural shapes (sphere, torus, torus knot) with exact normals and UVs, and the
// default scene. Seams and poles reuse bit-identical positions so the position-welded
// mesh of SPEC §5 is closed.
#include "primshade/geometry/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "primshade/geometry/preprocess.hpp"
#include "topology.hpp"

namespace primshade::geometry {

using detail::V3;

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;

void addVertex(Mesh& m, V3 p, V3 n, double u, double v) {
    m.positions.insert(m.positions.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
    m.normals.insert(m.normals.end(), {static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
    m.uvs.insert(m.uvs.end(), {static_cast<float>(u), static_cast<float>(v)});
}

// A (cols + 1) x (rows + 1) grid of vertices (column-major: index = i * (rows + 1) + j),
// two triangles per cell, skipping those whose corners coincide (poles). `surface(i, j)`
// returns position and normal; callers wrap i and j so seams are bit-identical.
template <class Surface>
Mesh gridMesh(int cols, int rows, Surface surface) {
    Mesh m;
    for (int i = 0; i <= cols; ++i) {
        for (int j = 0; j <= rows; ++j) {
            const auto [p, n] = surface(i, j);
            addVertex(m, p, n, static_cast<double>(i) / cols, 1.0 - static_cast<double>(j) / rows);
        }
    }
    const auto id = [&](int i, int j) { return static_cast<std::uint32_t>(i * (rows + 1) + j); };
    const auto same = [&](std::uint32_t a, std::uint32_t b) {
        return std::equal(&m.positions[3 * a], &m.positions[3 * a] + 3, &m.positions[3 * b]);
    };
    for (int i = 0; i < cols; ++i) {
        for (int j = 0; j < rows; ++j) {
            // Columns run along dP/di, rows along dP/dj; cross(dP/dj, dP/di) is outward.
            const std::uint32_t a = id(i, j), b = id(i + 1, j), c = id(i, j + 1), d = id(i + 1, j + 1);
            if (!same(a, c) && !same(a, b) && !same(b, c))
                m.indices.insert(m.indices.end(), {a, c, b});
            if (!same(b, c) && !same(c, d) && !same(b, d))
                m.indices.insert(m.indices.end(), {b, c, d});
        }
    }
    return m;
}

Mesh rawSphere(double radius, int segments, int rings) {
    segments = std::max(segments, 3);
    rings = std::max(rings, 2);
    return gridMesh(segments, rings, [&](int i, int j) {
        const double phi = kTwoPi * (i % segments) / segments;
        const double theta = std::numbers::pi * j / rings;
        const double st = (j == 0 || j == rings) ? 0.0 : std::sin(theta);
        const double ct = j == 0 ? 1.0 : (j == rings ? -1.0 : std::cos(theta));
        const V3 n{st * std::cos(phi), ct, -st * std::sin(phi)};
        return std::pair{radius * n, n};
    });
}

Mesh rawTorus(double major, double minor, int majorSegments, int minorSegments) {
    majorSegments = std::max(majorSegments, 3);
    minorSegments = std::max(minorSegments, 3);
    // i runs along u (around the Y axis), j along -v (around the tube), so that
    // cross(dP/dj, dP/di) = cross(dP/du, dP/dv) is outward.
    return gridMesh(majorSegments, minorSegments, [&](int i, int j) {
        const double u = kTwoPi * (i % majorSegments) / majorSegments;
        const double v = -kTwoPi * (j % minorSegments) / minorSegments;
        const V3 n{std::cos(v) * std::cos(u), std::sin(v), -std::cos(v) * std::sin(u)};
        const V3 p{(major + minor * std::cos(v)) * std::cos(u), minor * std::sin(v),
                   -(major + minor * std::cos(v)) * std::sin(u)};
        return std::pair{p, n};
    });
}

Mesh rawTorusKnot(int p, int q, double radius, double tubeRadius, int segments, int tubeSegments) {
    segments = std::max(segments, 8);
    tubeSegments = std::max(tubeSegments, 3);
    // Curve C(φ) = ((a + b cos qφ) cos pφ, (a + b cos qφ) sin pφ, b sin qφ), in the XY plane
    // (facing +Z), a + b = radius.
    const double a = radius * 2.0 / 3.0, b = radius / 3.0;
    const auto curve = [&](double f) {
        const double r = a + b * std::cos(q * f);
        return V3{r * std::cos(p * f), r * std::sin(p * f), b * std::sin(q * f)};
    };
    const auto derivative = [&](double f) {
        const double r = a + b * std::cos(q * f);
        const double dr = -b * q * std::sin(q * f);
        return V3{dr * std::cos(p * f) - r * p * std::sin(p * f), dr * std::sin(p * f) + r * p * std::cos(p * f),
                  b * q * std::cos(q * f)};
    };
    return gridMesh(segments, tubeSegments, [&](int i, int j) {
        const double f = kTwoPi * (i % segments) / segments;
        const double theta = kTwoPi * (j % tubeSegments) / tubeSegments;
        const V3 c = curve(f);
        const V3 t = detail::normalizeOr(derivative(f), V3{1, 0, 0});
        // Frame (T, N, B): B ⟂ T and the radial direction, N = B x T; periodic in φ.
        const V3 bn = detail::normalizeOr(detail::cross(t, c), V3{0, 0, 1});
        const V3 nn = detail::cross(bn, t);
        const V3 n = std::cos(theta) * nn + std::sin(theta) * bn;
        return std::pair{c + tubeRadius * n, n};
    });
}

// Rotation about X by `deg` degrees, then translation.
void transform(Mesh& m, double deg, V3 offset) {
    const double c = std::cos(deg * std::numbers::pi / 180), s = std::sin(deg * std::numbers::pi / 180);
    const auto rot = [&](V3 v) { return V3{v.x, c * v.y - s * v.z, s * v.y + c * v.z}; };
    for (std::size_t i = 0; i < m.vertexCount(); ++i) {
        detail::store3(m.positions, i, rot(detail::load3(m.positions, i)) + offset);
        detail::store3(m.normals, i, rot(detail::load3(m.normals, i)));
    }
}

Mesh prepared(Mesh m) {
    prepareMesh(m);
    return m;
}

}  // namespace

Mesh makeSphere(double radius, int segments, int rings) { return prepared(rawSphere(radius, segments, rings)); }

Mesh makeTorus(double majorRadius, double minorRadius, int majorSegments, int minorSegments) {
    return prepared(rawTorus(majorRadius, minorRadius, majorSegments, minorSegments));
}

Mesh makeTorusKnot(int p, int q, double radius, double tubeRadius, int segments, int tubeSegments) {
    return prepared(rawTorusKnot(p, q, radius, tubeRadius, segments, tubeSegments));
}

Mesh makeDefaultScene() {
    // A compact cluster, so that framing the bounding sphere fills the picture: a trefoil
    // knot in the middle, a sphere behind it to the right and a tilted torus to the lower
    // left; about 2.9 x 2.0 x 1.9 units around the origin, +Y up, facing +Z.
    Mesh scene = rawTorusKnot(2, 3, 0.78, 0.2, 384, 32);
    transform(scene, 0, V3{0.0, 0.1, 0});
    Mesh sphere = rawSphere(0.52, 64, 32);
    transform(sphere, 0, V3{1.0, 0.3, -0.75});
    Mesh torus = rawTorus(0.42, 0.16, 96, 32);
    transform(torus, 55, V3{-1.0, -0.5, 0.35});
    appendMesh(scene, sphere);
    appendMesh(scene, torus);
    prepareMesh(scene);  // curvature normalised by the whole scene's R (SPEC §5)
    return scene;
}

void appendMesh(Mesh& a, const Mesh& b) {
    if (a.positions.empty() && a.indices.empty()) {
        a = b;
        return;
    }
    const std::uint32_t base = static_cast<std::uint32_t>(a.vertexCount());
    const auto join = [&](std::vector<float>& x, const std::vector<float>& y) {
        if (x.empty() || y.empty())
            x.clear();  // present in one only: dropped (recomputed by prepareMesh)
        else
            x.insert(x.end(), y.begin(), y.end());
    };
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    join(a.normals, b.normals);
    join(a.tangents, b.tangents);
    join(a.uvs, b.uvs);
    join(a.curvature, b.curvature);
    // Appearance (SPEC §4c): a part without colours is white, a part without materials has
    // its one default material; material and texture indices of b move past a's.
    if (!a.colors.empty() || !b.colors.empty()) {
        a.colors.resize(4 * static_cast<std::size_t>(base), 1.0f);
        if (b.colors.empty())
            a.colors.resize(4 * a.vertexCount(), 1.0f);
        else
            a.colors.insert(a.colors.end(), b.colors.begin(), b.colors.end());
    }
    if (!a.materials.empty() || !b.materials.empty() || !a.materialIds.empty() || !b.materialIds.empty()) {
        const auto materialsOf = [](const Mesh& m) {
            return m.materials.empty() ? std::vector<MeshMaterial>{MeshMaterial{"default"}} : m.materials;
        };
        std::vector<MeshMaterial> am = materialsOf(a), bm = materialsOf(b);
        const auto firstMaterial = static_cast<std::uint32_t>(am.size());
        const auto firstTexture = static_cast<std::int32_t>(a.textures.size());
        for (MeshMaterial& m : bm) {
            m.baseColorTexture = m.baseColorTexture >= 0 ? m.baseColorTexture + firstTexture : -1;
            m.normalTexture = m.normalTexture >= 0 ? m.normalTexture + firstTexture : -1;
            am.push_back(m);
        }
        a.materials = std::move(am);
        a.textures.insert(a.textures.end(), b.textures.begin(), b.textures.end());
        a.materialIds.resize(base, 0);
        const std::size_t bn = b.vertexCount();
        for (std::size_t v = 0; v < bn; ++v)
            a.materialIds.push_back(firstMaterial + (b.materialIds.empty() ? 0 : b.materialIds[v]));
    }
    for (std::uint32_t i : b.indices)
        a.indices.push_back(base + i);
}

}  // namespace primshade::geometry
