// Built-in procedural shapes for the default scene and tests, prepared (normals, tangents,
// curvature) like imported meshes. Sizes are in scene units, centred at the origin, +Y up.
// Normals are the exact ones of the smooth surface; UVs are (around, along) in [0, 1]
// with u along the segments, so UV tangents follow the parallels (sphere, torus) and the
// knot's curve; seams and poles share bit-identical positions (closed welded surfaces).
// Segment counts below the minimum (3; 8 along a knot) are raised to it.
#pragma once

#include "primshade/geometry/mesh.hpp"

namespace primshade::geometry {

// UV sphere: `segments` around Y, `rings` from pole to pole.
Mesh makeSphere(double radius, int segments, int rings);
// Torus around the Y axis (in the XZ plane): centre circle radius `majorRadius`, tube `minorRadius`.
Mesh makeTorus(double majorRadius, double minorRadius, int majorSegments, int minorSegments);
// A (p, q) torus knot tube: strong convex and concave features. The curve lies in the XY
// plane, its farthest point `radius` from the origin; the tube has radius `tubeRadius`.
Mesh makeTorusKnot(int p, int q, double radius, double tubeRadius, int segments, int tubeSegments);

// The default scene of `primshade render` with no mesh: a trefoil knot in front, a sphere
// and a tilted torus behind it, merged into one prepared Mesh (curvature normalised by the
// whole scene's R), about 3.4 units wide around the origin, +Y up, facing +Z; 35k triangles.
Mesh makeDefaultScene();

// Appends b to a (indices offset). An attribute present in both is kept; one present in
// only one of them is cleared (prepareMesh recomputes it). Curvature is kept as is: it was
// normalised by each part's own R, so call computeCurvature on the result for SPEC §5.
void appendMesh(Mesh& a, const Mesh& b);

}  // namespace primshade::geometry
