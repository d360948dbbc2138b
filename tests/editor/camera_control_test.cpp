// primshade::editor: the view's camera moved by the mouse (camera_control.hpp), without a window.
#include <gtest/gtest.h>

#include <cmath>

#include "primshade/editor/camera_control.hpp"

using namespace primshade;
using namespace primshade::editor;

TEST(EditorCameraControl, OrbitTurnsByADragAndKeepsTheElevationOffThePoles) {
    Document doc;
    doc.changeViewport([&](auto& v) { v.camera.azimuthDeg = 30; });
    doc.changeViewport([&](auto& v) { v.camera.elevationDeg = 20; });
    const auto revision = doc.viewRevision();
    orbit(doc, 10, -5);  // right and up
    EXPECT_DOUBLE_EQ(doc.viewport().camera.azimuthDeg, 26.0);
    EXPECT_DOUBLE_EQ(doc.viewport().camera.elevationDeg, 18.0);
    EXPECT_GT(doc.viewRevision(), revision);
    orbit(doc, 0, 1000);
    EXPECT_DOUBLE_EQ(doc.viewport().camera.elevationDeg, 89.0);
    orbit(doc, 0, -5000);
    EXPECT_DOUBLE_EQ(doc.viewport().camera.elevationDeg, -89.0);
    orbit(doc, 1000, 0);  // the azimuth stays within (-360°, 360°)
    EXPECT_LT(std::abs(doc.viewport().camera.azimuthDeg), 360.0);
}

TEST(EditorCameraControl, PanMovesTheCentreByOnePixelsSizeAlongTheViewAxes) {
    Document doc;
    Camera camera;  // looking down -Z from the identity: the view's x is world x, y is world y
    camera.distance = 4;
    camera.fovY = 2 * std::atan(0.25);  // the view plane at the centre is 2 units high
    pan(doc, camera, 10, 0, 200);       // 10 pixels right of 200: the scene follows, the centre moves left
    EXPECT_NEAR(doc.viewport().pan[0], -0.1, 1e-12);
    EXPECT_NEAR(doc.viewport().pan[1], 0.0, 1e-12);
    pan(doc, camera, 0, 20, 200);  // 20 pixels down: the centre moves up
    EXPECT_NEAR(doc.viewport().pan[1], 0.2, 1e-12);
    EXPECT_NEAR(doc.viewport().pan[2], 0.0, 1e-12);
}

TEST(EditorCameraControl, ZoomScalesTheDistanceWithinItsRangeAndFrameAllResetsIt) {
    Document doc;
    zoom(doc, 1, 3.0);  // from the fitted distance
    ASSERT_TRUE(doc.viewport().camera.distanceRadii.has_value());
    EXPECT_DOUBLE_EQ(*doc.viewport().camera.distanceRadii, 2.7);
    zoom(doc, -2, 3.0);  // from the set one
    EXPECT_NEAR(*doc.viewport().camera.distanceRadii, 2.7 / 0.81, 1e-12);
    zoom(doc, 100, 3.0);
    EXPECT_DOUBLE_EQ(*doc.viewport().camera.distanceRadii, 1.05);
    zoom(doc, -1000, 3.0);
    EXPECT_DOUBLE_EQ(*doc.viewport().camera.distanceRadii, 1000.0);
    doc.changeViewport([&](auto& v) { v.pan = {1, 2, 3}; });
    frameAll(doc);
    EXPECT_FALSE(doc.viewport().camera.distanceRadii.has_value());
    EXPECT_EQ(doc.viewport().pan, (Vec3d{0, 0, 0}));
}
