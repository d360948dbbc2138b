// primshade::geometry: a prepared Mesh written as binary glTF 2.0 (GLB), so that a host
// without primshade (the web viewer, integrations/web) draws exactly the mesh `primshade
// render` shades: the same vertices, normals, tangents and κ (SPEC §5) as vertex
// attributes, and the same framing.
//
// The file holds one mesh with one triangle primitive: POSITION, NORMAL, TANGENT (glTF's
// VEC4, w = 1: the sign of t is irrelevant to the model, SPEC §1), TEXCOORD_0 when the
// mesh has UVs, and `_CURVATURE` (SCALAR float: κ per vertex, already normalised by R; a
// glTF application-specific attribute, three.js reads it as `_curvature`); uint32
// indices. Its one node carries `objectToWorld` (the up-axis turn of the scene) as its
// matrix, and the scene's `extras.primshade` holds `framing` ({"center": [x, y, z],
// "radius": r}, object space: render's auto-fit sphere), `up` ("y" or "z"), `format` (1)
// and `generator`.
#pragma once

#include <string>

#include "primshade/core/camera.hpp"
#include "primshade/core/math.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry {

struct GltfSceneInfo {
    BoundingSphere framing;                  // object space (SceneSource::framing)
    Mat4d objectToWorld = identityMatrix();  // row vectors (render's upAxisTransform)
    bool zUp = false;                        // the scene's up axis: Z (written "z"), else Y ("y")
    std::string generator = "primshade";     // asset.generator
};

// The GLB file's bytes. Precondition: a prepared mesh (normals, tangents and κ per
// vertex, indices within it); Error when it has no triangles or is too large for glTF's
// 32-bit byte lengths.
std::string encodeGlb(const Mesh& mesh, const GltfSceneInfo& info);

}  // namespace primshade::geometry
