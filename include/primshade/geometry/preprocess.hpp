// Mesh preprocessing: normals, tangent frames and curvature (SPEC §5).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry {

// Computes what is missing, in this order:
// - normals, angle-weighted, where the mesh has none or any is unusable (NaN, infinite or
//   zero); otherwise the authored normals and their hard edges are kept (renormalised);
// - curvature, if absent: per-vertex signed mean curvature on the position-welded mesh,
//   smoothed by 2 Jacobi passes, times R (boundingSphere(mesh).radius) so that a sphere
//   of any size gives κ = 1;
// - tangents, if absent: from UVs where present, otherwise a smooth field along the
//   principal curvature directions that blends toward the parallels normalize(Y_object x n)
//   where the principal curvatures nearly agree.
// Precondition: validateMesh passes. Deterministic (fixed partitions, no float atomics).
void prepareMesh(Mesh& mesh);

// Each step alone (prepareMesh calls them); they overwrite their attribute.
void computeNormals(Mesh& mesh);  // angle-weighted, smooth across the welded positions
// Angle-weighted normals with hard edges recovered from the geometry: around each
// position, faces sharing an edge that meet at no more than creaseAngleDeg (between their
// normals) are smoothed together; vertices are split between such groups (indices change,
// other attributes are copied, unused vertices are dropped). 180 or more is computeNormals. importMesh uses it for STL,
// whose facet normals carry no vertex normals.
void computeNormalsWithCreases(Mesh& mesh, double creaseAngleDeg);
void computeCurvature(Mesh& mesh);  // SPEC §5 object curvature
// Unit tangents orthogonal to the normals (computes normals first if absent). Per
// vertex: dP/du from the UVs; where there are none or they are degenerate there, the
// minimum principal curvature direction, blended (smoothstep of (k1 - k2) R over
// [0.1, 0.4]) toward the parallels normalize(Y x n), with x - (x.n) n at the poles of Y.
void computeTangents(Mesh& mesh);

// The surface's second fundamental form per vertex, for view-dependent curvature (the
// suggestive contours of primshade::lines): the shape operator S of the position-welded
// mesh (the fit computeTangents uses), symmetric, object space, stored xx, xy, xz, yy, yz,
// zz, with dn = S e for a tangent step e (so a sphere of radius r has S = I / r in its
// tangent plane: positive where convex), and the welded angle-weighted normal it is
// tangent to. Vertices at one position get the same values.
struct ShapeOperators {
    std::vector<std::array<double, 6>> shape;   // per vertex
    std::vector<std::array<double, 3>> normal;  // per vertex, unit
};
ShapeOperators shapeOperators(const Mesh& mesh);

// Throws Error if the mesh is unusable: no triangles, NaN/inf positions or UVs, indices out
// of range, attribute arrays of the wrong size, more vertices or triangles than the limits
// (docs/LIMITS.md). The message is "<what>: <cause>". Every other function here assumes a
// mesh that passes.
void validateMesh(const Mesh& mesh, const std::string& what);

}  // namespace primshade::geometry
