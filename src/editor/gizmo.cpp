// Light gizmos (include/primshade/editor/gizmo.hpp).
#include "primshade/editor/gizmo.hpp"

#include <algorithm>
#include <cmath>

#include "primshade/core/anchor.hpp"

namespace primshade::editor {

GizmoFrame gizmoFrame(const Camera& camera, const Mat4d& objectToWorld, const BoundingSphere& sphere, int width,
                      int height) {
    const Vec3d c = transformPoint(transformPoint(sphere.center, objectToWorld), camera.worldToCamera);
    const Mat4d p = camera.projectionMatrix();
    // Clip coordinates of the centre (row vectors: clip = (c, 1) P).
    double clip[4];
    for (std::size_t j = 0; j < 4; ++j) {
        clip[j] = c[0] * p[0][j] + c[1] * p[1][j] + c[2] * p[2][j] + p[3][j];
    }
    const double w = std::abs(clip[3]) > 1e-12 ? clip[3] : 1.0;
    GizmoFrame f;
    f.cx = (0.5 + 0.5 * clip[0] / w) * width;
    f.cy = (0.5 - 0.5 * clip[1] / w) * height;
    // The sphere's radius in pixels: one view-space unit at the centre's depth is
    // height / 2 * p[1][1] / w pixels (p[1][1] = 1 / tan(fov / 2), or 2 / ortho height).
    const double pixelsPerUnit = 0.5 * height * p[1][1] / w;
    f.radius = std::max(sphere.radius * pixelsPerUnit, 8.0);
    return f;
}

std::array<double, 2> gizmoHandle(const GizmoFrame& frame, const Vec3d& viewDir) {
    const Vec3d l = normalized(viewDir);
    return {frame.cx + frame.radius * l[0], frame.cy - frame.radius * l[1]};
}

Vec3d gizmoDirection(const GizmoFrame& frame, double x, double y, bool front) {
    double dx = (x - frame.cx) / frame.radius;
    double dy = -(y - frame.cy) / frame.radius;
    const double r2 = dx * dx + dy * dy;
    if (r2 >= 1.0) {
        const double r = std::sqrt(r2);
        return {dx / r, dy / r, 0.0};
    }
    const double z = std::sqrt(1.0 - r2);
    return {dx, dy, front ? z : -z};
}

void setLightFromView(Document& doc, int index, const Vec3d& viewDir, const FrameContext& ctx) {
    if (index < 0 || index >= static_cast<int>(doc.layerStyle().layers.size())) {
        return;
    }
    const Vec3d l = normalized(viewDir);
    doc.edit("light direction (gizmo)", [&](Style& s) {
        Light& light = s.layers[static_cast<std::size_t>(index)].light;
        setLightDirection(light, viewDirectionToLightSpace(l, light.space, ctx));
        light.anchor.reset();
    });
}

}  // namespace primshade::editor
