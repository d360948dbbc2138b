// The view's camera moved by the mouse (include/primshade/editor/camera_control.hpp).
#include "primshade/editor/camera_control.hpp"

#include <algorithm>
#include <cmath>

namespace primshade::editor {

void orbit(Document& doc, double dx, double dy) {
    doc.changeViewport([&](ViewportSettings& v) {
        OrbitParams& c = v.camera;
        c.azimuthDeg = std::fmod(c.azimuthDeg - 0.4 * dx, 360.0);
        c.elevationDeg = std::clamp(c.elevationDeg + 0.4 * dy, -89.0, 89.0);
    });
}

void pan(Document& doc, const Camera& camera, double dx, double dy, double viewHeight) {
    const double pixel = 2.0 * camera.distance * std::tan(camera.fovY / 2) / std::max(viewHeight, 1.0);
    const Mat4d& m = camera.worldToCamera;
    doc.changeViewport([&](ViewportSettings& v) {
        for (std::size_t i = 0; i < 3; ++i) {
            v.pan[i] += -dx * pixel * m[i][0] + dy * pixel * m[i][1];
        }
    });
}

void zoom(Document& doc, double notches, double fittedRadii) {
    doc.changeViewport([&](ViewportSettings& v) {
        const double d = v.camera.distanceRadii.value_or(fittedRadii);
        v.camera.distanceRadii = std::clamp(d * std::pow(0.9, notches), 1.05, 1000.0);
    });
}

void frameAll(Document& doc) {
    doc.changeViewport([](ViewportSettings& v) {
        v.camera.distanceRadii.reset();
        v.pan = {0, 0, 0};
    });
}

}  // namespace primshade::editor
