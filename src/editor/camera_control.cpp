// The view's camera moved by the mouse (include/primshade/editor/camera_control.hpp).
#include "primshade/editor/camera_control.hpp"

#include <algorithm>
#include <cmath>

namespace primshade::editor {

void orbit(Document& doc, double dx, double dy) {
    OrbitParams& c = doc.view.camera;
    c.azimuthDeg = std::fmod(c.azimuthDeg - 0.4 * dx, 360.0);
    c.elevationDeg = std::clamp(c.elevationDeg + 0.4 * dy, -89.0, 89.0);
    doc.touchView();
}

void pan(Document& doc, const Camera& camera, double dx, double dy, double viewHeight) {
    const double pixel = 2.0 * camera.distance * std::tan(camera.fovY / 2) / std::max(viewHeight, 1.0);
    const Mat4d& m = camera.worldToCamera;
    for (std::size_t i = 0; i < 3; ++i) {
        doc.view.pan[i] += -dx * pixel * m[i][0] + dy * pixel * m[i][1];
    }
    doc.touchView();
}

void zoom(Document& doc, double notches, double fittedRadii) {
    const double d = doc.view.camera.distanceRadii.value_or(fittedRadii);
    doc.view.camera.distanceRadii = std::clamp(d * std::pow(0.9, notches), 1.05, 1000.0);
    doc.touchView();
}

void frameAll(Document& doc) {
    doc.view.camera.distanceRadii.reset();
    doc.view.pan = {0, 0, 0};
    doc.touchView();
}

}  // namespace primshade::editor
