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

// An image a material samples (SPEC §4c): 8-bit RGBA, row 0 at the top of the image, as
// decoded from the file (base colour: sRGB-encoded; normal map: linear, xyz = 2 rgb - 1).
struct MeshTexture {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgba;  // width * height * 4
    std::string source;              // the file (or "embedded #N") it came from, for messages
    bool operator==(const MeshTexture&) const = default;
};

// A material of the file (SPEC §4c): the albedo of a point is baseColor × the base-colour
// texture at its UV (sRGB-decoded) × its vertex colour; a normal map (tangent space, +Y
// up in UV space as glTF) perturbs the normal. Texture indices are into Mesh::textures.
struct MeshMaterial {
    std::string name;
    float baseColor[4] = {1, 1, 1, 1};   // linear RGBA factor
    std::int32_t baseColorTexture = -1;  // -1: none
    std::int32_t normalTexture = -1;     // -1: none
    bool operator==(const MeshMaterial&) const = default;
};

struct Mesh {
    std::vector<float> positions;        // xyz per vertex, object space
    std::vector<float> normals;          // xyz per vertex, unit length
    std::vector<float> tangents;         // xyz per vertex, unit length, orthogonal to the normal
    std::vector<float> uvs;              // uv per vertex, or empty
    std::vector<float> curvature;        // κ per vertex: signed mean curvature × R (SPEC §5)
    std::vector<std::uint32_t> indices;  // 3 per triangle, counter-clockwise front faces
    // SPEC §4c. colors: linear RGBA per vertex, or empty (white). materialIds: an index into
    // materials per vertex, or empty (all 0; the vertices of a triangle share it). materials
    // empty: one unnamed material, factor 1, no texture.
    std::vector<float> colors;
    std::vector<std::uint32_t> materialIds;
    std::vector<MeshMaterial> materials;
    std::vector<MeshTexture> textures;

    std::size_t vertexCount() const { return positions.size() / 3; }
    std::size_t triangleCount() const { return indices.size() / 3; }
    // Whether the albedo differs from 1 anywhere or there are several materials: the
    // G-buffer then carries albedo and material index (SPEC §4c, §7).
    bool hasAppearance() const {
        if (materials.size() > 1 || !colors.empty() || !textures.empty()) {
            return true;
        }
        for (const MeshMaterial& m : materials) {
            for (const float f : m.baseColor) {
                if (f != 1.0f) {
                    return true;
                }
            }
            if (m.baseColorTexture >= 0 || m.normalTexture >= 0) {
                return true;
            }
        }
        return false;
    }
};

// The SPEC §5 normalisation radius R and the framing sphere: centre of the axis-aligned
// bounding box, radius the largest distance from it to a vertex. Precondition: non-empty.
BoundingSphere boundingSphere(const Mesh& mesh);

// Per triangle of (positions, indices), which way its part of the surface faces where that
// part is closed: +1 where the connected part it belongs to (triangles joined by edges whose
// ends have bitwise-equal positions) is closed, every edge of it shared by exactly two of
// its triangles that run it in opposite directions, and encloses a positive volume (its
// counter-clockwise faces look outward); -1 where such a part encloses a negative volume
// (its faces look inward); 0 elsewhere (an open, non-manifold or inconsistently wound part,
// or one of no volume). Triangles whose corners share positions have no area and are
// ignored (0). Seen from outside every closed part, each part's faces turned away from the
// viewer are hidden behind its faces turned toward it (the CPU G-buffer skips them).
std::vector<std::int8_t> closedOrientation(const std::vector<float>& positions,
                                           const std::vector<std::uint32_t>& indices);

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
