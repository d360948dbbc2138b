// Internal to primshade::lines: what its files share; suggestive contours (SPEC §6b `contour`; DeCarlo,
// Finkelstein, Rusinkiewicz and Santella 2003, "Suggestive Contours for Conveying Shape").
#pragma once

#include <cstdint>
#include <vector>

#include "primshade/lines/lines.hpp"

namespace primshade::lines::detail {

// Where the radial curvature κ_r is 0 and grows toward the viewer, on a triangle that
// faces the camera: the segment across it between the zero points of two of its edges.
struct ContourSegment {
    Vec3d a, b;           // object space, on the triangle's edges
    std::uint32_t id[2];  // the edge each end lies on, numbered per call (shared by the two faces of an edge)
    std::uint32_t face;
};

// Suggestive contours of `mesh` (its curvature found) seen from `eye` (object space; with
// `orthographic`, `eye` is the unit direction toward the viewer), on the triangles with
// front[t] > 0. Kept where D_w κ_r R² > kContourThreshold (w the unit projection of the
// view vector on the face's plane).
std::vector<ContourSegment> suggestiveContours(const EdgeMesh& mesh, const Vec3d& eye, bool orthographic,
                                               const std::vector<signed char>& front);

inline constexpr double kContourThreshold = 0.05;

// A line set's parameter at a point of depth `depth` (view, scene units) and facing n.v
// (strokes.cpp; image_lines.cpp shares it). Throws Error for a distance curve without a
// distance.
double evaluateParam(const Param& p, const LineView& view, double depth, double facing, std::size_t set);

}  // namespace primshade::lines::detail
