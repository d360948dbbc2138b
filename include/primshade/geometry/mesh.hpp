// primshade::geometry: triangle meshes for the renderer (no GL here).
//
// A Mesh is one indexed triangle list holding every mesh of an imported file with its
// node transforms applied ("object space" of SPEC §1: the root node space of the file).
// Vertices may be split where shading attributes differ (hard edges, UV seams); curvature
// is computed on the position-welded mesh and copied to every split vertex.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "primshade/core/camera.hpp"  // BoundingSphere

namespace primshade::geometry {

struct Mesh {
    std::vector<float> positions;        // xyz per vertex, object space
    std::vector<float> normals;          // xyz per vertex, unit length
    std::vector<float> tangents;         // xyz per vertex, unit length, orthogonal to the normal
    std::vector<float> uvs;              // uv per vertex, or empty
    std::vector<float> curvature;        // κ per vertex: signed mean curvature × R (SPEC §5)
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise front faces

    std::size_t vertexCount() const { return positions.size() / 3; }
    std::size_t triangleCount() const { return indices.size() / 3; }
};

// The SPEC §5 normalisation radius R and the framing sphere: centre of the axis-aligned
// bounding box, radius the largest distance from it to a vertex. Precondition: non-empty.
BoundingSphere boundingSphere(const Mesh& mesh);

// The mesh point closest to `point` (object space): its position and the normal and
// tangent interpolated over its triangle (barycentric; not re-normalised, 0 when the mesh
// has none). Anchored lights without a normal use it (SPEC §3). nullopt without triangles.
struct SurfacePoint {
    Vec3d position{0, 0, 0};
    Vec3d normal{0, 0, 0};
    Vec3d tangent{0, 0, 0};
};
std::optional<SurfacePoint> closestSurfacePoint(const Mesh& mesh, const Vec3d& point);

// Turns a mesh made with +Z up to +Y up, (x, y, z) -> (x, z, -y), or back (`inverse`):
// positions, normals and tangents (a rotation: κ and UVs are unchanged).
void turnZUpToYUp(Mesh& mesh, bool inverse = false);

}  // namespace primshade::geometry
