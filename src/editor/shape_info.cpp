#include "primshade/editor/shape_info.hpp"

#include <algorithm>
#include <cmath>

namespace primshade::editor {

ShapeInfo shapeInfo(const geometry::Mesh& mesh, int bins) {
    ShapeInfo info;
    info.vertices = mesh.vertexCount();
    info.triangles = mesh.triangleCount();
    info.tangentSource = mesh.uvs.empty() ? "the fallback field (principal directions, parallels)" : "UVs";
    if (info.vertices == 0) {
        return info;
    }
    info.boundsMin = {mesh.positions[0], mesh.positions[1], mesh.positions[2]};
    info.boundsMax = info.boundsMin;
    for (std::size_t v = 0; v < info.vertices; ++v) {
        for (std::size_t c = 0; c < 3; ++c) {
            const double x = mesh.positions[3 * v + c];
            info.boundsMin[c] = std::min(info.boundsMin[c], x);
            info.boundsMax[c] = std::max(info.boundsMax[c], x);
        }
    }
    info.radius = geometry::boundingSphere(mesh).radius;
    info.histogram.assign(static_cast<std::size_t>(std::max(bins, 1)), 0.0f);
    if (mesh.curvature.empty()) {
        return info;
    }
    const auto [lo, hi] = std::minmax_element(mesh.curvature.begin(), mesh.curvature.end());
    info.curvatureMin = *lo;
    info.curvatureMax = *hi;
    std::vector<float> sorted = mesh.curvature;
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
        return static_cast<double>(sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))]);
    };
    info.histogramMin = std::min(at(0.01), 0.0);
    info.histogramMax = std::max(at(0.99), 0.0);
    if (!(info.histogramMax > info.histogramMin)) {  // κ = 0 everywhere (a plane)
        info.histogramMin = -1;
        info.histogramMax = 1;
    }
    for (const float k : mesh.curvature) {
        info.histogram[info.binOf(k)] += 1.0f;
    }
    return info;
}

std::size_t ShapeInfo::binOf(double kappa) const {
    if (histogram.empty()) {
        return 0;
    }
    const double t = (kappa - histogramMin) / (histogramMax - histogramMin);
    const double scaled = std::floor(t * static_cast<double>(histogram.size()));
    return static_cast<std::size_t>(std::clamp(scaled, 0.0, static_cast<double>(histogram.size() - 1)));
}

}  // namespace primshade::editor
