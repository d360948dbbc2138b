// prepareMesh: the preprocessing pipeline (normals, curvature, tangents) of preprocess.hpp.
#include "primshade/geometry/preprocess.hpp"

#include <cmath>

#include "topology.hpp"

namespace primshade::geometry {

namespace {

// True when every normal is finite and of non-zero length (then they are kept).
bool usableNormals(const Mesh& mesh) {
    if (mesh.normals.size() != mesh.positions.size())
        return false;
    for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
        const detail::V3 n = detail::load3(mesh.normals, i);
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) || !(detail::dot(n, n) > 0))
            return false;
    }
    return true;
}

}  // namespace

void prepareMesh(Mesh& mesh) {
    if (!usableNormals(mesh)) {
        computeNormals(mesh);
    } else {
        for (std::size_t i = 0; i < mesh.vertexCount(); ++i)
            detail::store3(mesh.normals, i, detail::normalizeOr(detail::load3(mesh.normals, i), detail::V3{0, 1, 0}));
    }
    if (mesh.curvature.size() != mesh.vertexCount())
        computeCurvature(mesh);
    if (mesh.tangents.size() != mesh.positions.size())
        computeTangents(mesh);
}

}  // namespace primshade::geometry
