// "shape info": what a mesh is made of, so that μ and χ can be chosen.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "primshade/geometry/mesh.hpp"

namespace primshade::editor {

struct ShapeInfo {
    std::size_t vertices = 0, triangles = 0;
    std::array<double, 3> boundsMin{0, 0, 0}, boundsMax{0, 0, 0};  // object space
    double radius = 0;                                             // the bounding sphere's (SPEC §5's R)
    double curvatureMin = 0, curvatureMax = 0;                     // κ per vertex (× R), 0 when absent
    // Vertices per curvature bin: `bins` equal bins over [histogramMin, histogramMax], the
    // range of the 1st to the 99th percentile of κ widened to include 0 (so the flat point
    // shows, and a few extreme vertices do not squeeze the rest into one bar); vertices
    // beyond it count in the end bins.
    std::vector<float> histogram;
    double histogramMin = 0, histogramMax = 0;
    // The bin of value κ (clamped to the end bins).
    std::size_t binOf(double kappa) const;
    std::string tangentSource;  // "UVs" or "the fallback field (principal directions, parallels)"
};

ShapeInfo shapeInfo(const geometry::Mesh& mesh, int bins = 32);

}  // namespace primshade::editor
