// "draw opt": each layer's light drawn as a handle in the view, dragged to turn the light.
//
// The gizmo is a light sphere on the screen: a circle around the model's projected
// bounding sphere; a view-space direction l has its handle at centre + radius (l.x, -l.y)
// (pixels, y down), drawn solid when the light is in front (l.z >= 0) and hollow behind.
// Dragging maps the cursor back onto that sphere (a trackball): inside the circle the
// direction keeps the hemisphere it had, outside it lies on the rim (l.z = 0).
#pragma once

#include <array>
#include <string>

#include "primshade/core/camera.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/geometry/mesh.hpp"

namespace primshade::editor {

struct GizmoFrame {
    double cx = 0, cy = 0;  // the circle's centre, pixels from the view's top-left
    double radius = 1;      // pixels
};

// The circle around the bounding sphere `sphere` (object space) seen by `camera` in a
// view of width x height pixels.
GizmoFrame gizmoFrame(const Camera& camera, const Mat4d& objectToWorld, const BoundingSphere& sphere, int width,
                      int height);

// The handle of view-space direction `viewDir` (any length > 0).
std::array<double, 2> gizmoHandle(const GizmoFrame& frame, const Vec3d& viewDir);

// The unit view-space direction under the cursor at (x, y): in front when `front`.
Vec3d gizmoDirection(const GizmoFrame& frame, double x, double y, bool front);

// Sets layer `index`'s light so that it has view-space direction `viewDir` for the camera
// of `ctx` (expressed in the light's own space; an anchor is dropped), as one edit: the
// gizmo's drag is one Document interaction (one undo step, Escape cancels).
void setLightFromView(Document& doc, int index, const Vec3d& viewDir, const FrameContext& ctx);

}  // namespace primshade::editor
