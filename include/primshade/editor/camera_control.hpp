// primshade::editor: the view's camera moved by the mouse (orbit, pan, zoom) and "frame
// all", on the document's view settings, without window code. Each bumps the document's
// view revision (the view draws again).
#pragma once

#include "primshade/core/camera.hpp"
#include "primshade/editor/document.hpp"

namespace primshade::editor {

// A drag of (dx, dy) pixels turns the camera 0.4° a pixel: azimuth to the left for a drag
// to the right, elevation kept within [-89°, 89°].
void orbit(Document& doc, double dx, double dy);

// A drag of (dx, dy) pixels moves the orbit centre in the view plane of `camera` (the
// view's current camera), one pixel by one pixel's size at the centre of a view
// `viewHeight` pixels high (at least 1).
void pan(Document& doc, const Camera& camera, double dx, double dy, double viewHeight);

// A wheel turn of `notches` (positive: closer) scales the camera's distance by 0.9 a
// notch, within [1.05, 1000] bounding-sphere radii. `fittedRadii`: the distance, in radii,
// of the fitted camera (used while no distance is set).
void zoom(Document& doc, double notches, double fittedRadii);

// Frame all: the distance fits the scene again and the pan is reset.
void frameAll(Document& doc);

}  // namespace primshade::editor
