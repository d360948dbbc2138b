// Built-in procedural shapes for the default scene and tests, prepared (normals, tangents,
// curvature) like imported meshes. Sizes are in scene units, centred at the origin, +Y up.
#pragma once

#include "primshade/geometry/mesh.hpp"

namespace primshade {

Mesh makeSphere(double radius, int segments, int rings);
Mesh makeTorus(double majorRadius, double minorRadius, int majorSegments, int minorSegments);
// A (p, q) torus knot tube: strong convex and concave features.
Mesh makeTorusKnot(int p, int q, double radius, double tubeRadius, int segments, int tubeSegments);

// The default scene of `primshade render` with no mesh: a composition of the shapes above
// merged into one Mesh.
Mesh makeDefaultScene();

// Appends b to a (indices offset), keeping every attribute; both must have the same set of
// attributes.
void appendMesh(Mesh& a, const Mesh& b);

}  // namespace primshade
