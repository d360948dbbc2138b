// Mesh checks and the bounding sphere (SPEC §5's normalisation radius R).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "primshade/core/error.hpp"
#include "primshade/core/limits.hpp"
#include "primshade/core/text.hpp"
#include "primshade/geometry/mesh.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "topology.hpp"

namespace primshade::geometry {

BoundingSphere boundingSphere(const Mesh& mesh) {
    const std::size_t n = mesh.vertexCount();
    double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[3] = {-lo[0], -lo[1], -lo[2]};
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], double{mesh.positions[3 * i + a]});
            hi[a] = std::max(hi[a], double{mesh.positions[3 * i + a]});
        }
    }
    BoundingSphere s;
    s.center = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const detail::V3 c{s.center[0], s.center[1], s.center[2]};
    double r2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const detail::V3 d = detail::load3(mesh.positions, i) - c;
        r2 = std::max(r2, detail::dot(d, d));
    }
    // A single point (or no vertices) has no extent; keep the radius positive.
    s.radius = r2 > 0 ? std::sqrt(r2) : 1.0;
    return s;
}

namespace {

struct Closest {
    detail::V3 point;
    double u, v, w;  // barycentric weights of a, b, c
};

// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Closest closestOnTriangle(const detail::V3& p, const detail::V3& a, const detail::V3& b, const detail::V3& c) {
    using detail::dot;
    const detail::V3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) {
        return {a, 1, 0, 0};
    }
    const detail::V3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) {
        return {b, 0, 1, 0};
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double t = d1 / (d1 - d3);
        return {a + t * ab, 1 - t, t, 0};
    }
    const detail::V3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) {
        return {c, 0, 0, 1};
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double t = d2 / (d2 - d6);
        return {a + t * ac, 1 - t, 0, t};
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return {b + t * (c - b), 0, 1 - t, t};
    }
    const double sum = va + vb + vc;
    if (!(sum > 0)) {  // degenerate triangle
        return {a, 1, 0, 0};
    }
    const double v = vb / sum, w = vc / sum;
    return {a + v * ab + w * ac, 1 - v - w, v, w};
}

}  // namespace

std::optional<SurfacePoint> closestSurfacePoint(const Mesh& mesh, const Vec3d& point) {
    const detail::V3 p{point[0], point[1], point[2]};
    double best = std::numeric_limits<double>::infinity();
    std::optional<SurfacePoint> out;
    const bool normals = mesh.normals.size() == mesh.positions.size();
    const bool tangents = mesh.tangents.size() == mesh.positions.size();
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const std::size_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
        const Closest c = closestOnTriangle(p, detail::load3(mesh.positions, i0), detail::load3(mesh.positions, i1),
                                            detail::load3(mesh.positions, i2));
        const detail::V3 d = c.point - p;
        const double d2 = detail::dot(d, d);
        if (!(d2 < best)) {
            continue;
        }
        best = d2;
        SurfacePoint sp;
        sp.position = {c.point.x, c.point.y, c.point.z};
        const auto mix = [&](const std::vector<float>& attr) {
            const detail::V3 m =
                c.u * detail::load3(attr, i0) + c.v * detail::load3(attr, i1) + c.w * detail::load3(attr, i2);
            return Vec3d{m.x, m.y, m.z};
        };
        if (normals) {
            sp.normal = mix(mesh.normals);
        }
        if (tangents) {
            sp.tangent = mix(mesh.tangents);
        }
        out = sp;
    }
    return out;
}

void turnZUpToYUp(Mesh& mesh, bool inverse) {
    for (std::vector<float>* a : {&mesh.positions, &mesh.normals, &mesh.tangents}) {
        for (std::size_t i = 0; i + 2 < a->size(); i += 3) {
            const float y = (*a)[i + 1], z = (*a)[i + 2];
            (*a)[i + 1] = inverse ? -z : z;
            (*a)[i + 2] = inverse ? y : -y;
        }
    }
}

void validateMesh(const Mesh& mesh, const std::string& what) {
    const auto fail = [&](const std::string& why) { throw Error(what + ": " + why); };
    if (mesh.positions.size() % 3 != 0 || mesh.indices.size() % 3 != 0)
        fail("malformed mesh arrays (positions or indices not a multiple of 3)");
    const std::size_t n = mesh.vertexCount();
    if (mesh.triangleCount() == 0)
        fail("mesh has no triangles");
    if (n > limits::kMaxMeshVertices)
        fail("mesh has " + std::to_string(n) + " vertices, more than the limit of " +
             std::to_string(limits::kMaxMeshVertices) + " (docs/LIMITS.md)");
    if (mesh.triangleCount() > limits::kMaxMeshTriangles)
        fail("mesh has " + std::to_string(mesh.triangleCount()) + " triangles, more than the limit of " +
             std::to_string(limits::kMaxMeshTriangles) + " (docs/LIMITS.md)");
    const auto checkSize = [&](const std::vector<float>& a, std::size_t per, const char* name) {
        if (!a.empty() && a.size() != per * n)
            fail(std::string(name) + " has " + std::to_string(a.size()) + " values, expected " +
                 std::to_string(per * n));
    };
    checkSize(mesh.normals, 3, "normals");
    checkSize(mesh.tangents, 3, "tangents");
    checkSize(mesh.uvs, 2, "uvs");
    checkSize(mesh.curvature, 1, "curvature");
    for (std::size_t i = 0; i < 3 * n; ++i) {
        if (!std::isfinite(mesh.positions[i]))
            fail("vertex " + std::to_string(i / 3) + " has a non-finite position (NaN or infinity)");
    }
    for (std::size_t k = 0; k < mesh.indices.size(); ++k) {
        if (mesh.indices[k] >= n)
            fail("triangle " + std::to_string(k / 3) + " references vertex " + std::to_string(mesh.indices[k]) +
                 ", but the mesh has " + plural(n, "vertex", "vertices"));
    }
    for (float f : mesh.uvs) {
        if (!std::isfinite(f))
            fail("texture coordinates contain NaN or infinity");
    }
    checkSize(mesh.colors, 4, "colors");
    for (float f : mesh.colors) {
        if (!std::isfinite(f))
            fail("vertex colours contain NaN or infinity");
    }
    if (!mesh.materialIds.empty() && mesh.materialIds.size() != n)
        fail("materialIds has " + std::to_string(mesh.materialIds.size()) + " values, expected " + std::to_string(n));
    const std::size_t materials = std::max<std::size_t>(mesh.materials.size(), 1);
    for (std::uint32_t id : mesh.materialIds) {
        if (id >= materials)
            fail("a vertex names material " + std::to_string(id) + ", but the mesh has " +
                 plural(materials, "material", "materials"));
    }
    const auto textureOk = [&](std::int32_t t) {
        return t >= -1 && t < static_cast<std::int32_t>(mesh.textures.size());
    };
    for (const MeshMaterial& m : mesh.materials) {
        if (!textureOk(m.baseColorTexture) || !textureOk(m.normalTexture))
            fail("material \"" + m.name + "\" names a missing texture");
        for (float f : m.baseColor) {
            if (!std::isfinite(f))
                fail("material \"" + m.name + "\" has a non-finite base colour");
        }
    }
    for (const MeshTexture& t : mesh.textures) {
        if (t.width <= 0 || t.height <= 0 || t.width > limits::kMaxTextureSide || t.height > limits::kMaxTextureSide ||
            t.rgba.size() != std::size_t{4} * static_cast<std::size_t>(t.width) * static_cast<std::size_t>(t.height))
            fail("texture " + t.source + " has an unusable size");
    }
}

}  // namespace primshade::geometry
