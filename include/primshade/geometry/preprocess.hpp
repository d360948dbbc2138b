// Mesh preprocessing: normals, tangent frames and curvature (SPEC §5).
#pragma once

#include "primshade/geometry/mesh.hpp"

namespace primshade {

// Computes what is missing, in this order: angle-weighted vertex normals where the mesh
// has none (authored normals and hard edges are kept); tangents (from UVs where present,
// otherwise a smooth field along the principal curvature directions that blends toward
// the parallels normalize(Y_object x n) where the principal curvatures nearly agree);
// per-vertex signed mean curvature on the position-welded mesh, smoothed by 2 Jacobi
// passes, times R (boundingSphere(mesh).radius) so that a sphere of any size gives κ = 1.
void prepareMesh(Mesh& mesh);

// Each step alone (prepareMesh calls them); they overwrite their attribute.
void computeNormals(Mesh& mesh);    // angle-weighted, smooth across the welded positions
void computeCurvature(Mesh& mesh);  // SPEC §5 object curvature
void computeTangents(Mesh& mesh);   // needs normals (and curvature directions if no UVs)

// Throws Error if the mesh is unusable: no triangles, NaN/inf positions, indices out of
// range, more vertices or triangles than the limits (docs/LIMITS.md).
void validateMesh(const Mesh& mesh, const std::string& what);

}  // namespace primshade
