// The editor's inspection mode (false colour, colour bar, values), light gizmos and the
// curvature histogram of shape info: real values on known inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "primshade/core/anchor.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/gizmo.hpp"
#include "primshade/editor/inspect.hpp"
#include "primshade/editor/shape_info.hpp"

using namespace primshade;
using namespace primshade::editor;

namespace {

using Rgb8 = std::array<unsigned char, 3>;

// A 4x1 G-buffer: three covered pixels (κ = -2, 0.5, 2) and one uncovered.
image::GBuffer strip() {
    image::GBuffer g;
    g.width = 4;
    g.height = 1;
    g.nx = {0, 0.6f, 0, 0};
    g.ny = {0, 0, 0, 0};
    g.nz = {1, 0.8f, 2, 0};  // any length: inspect normalises
    g.k = {-2, 0.5f, 2, 0};
    g.a = {1, 1, 1, 0};
    return g;
}

Rgb8 pixel(const Inspection& in, int x) {
    const std::size_t i = 4 * static_cast<std::size_t>(x);
    return {in.rgba[i], in.rgba[i + 1], in.rgba[i + 2]};
}

}  // namespace

TEST(EditorInspect, FalseColourMapsValuesToTheirControlPoints) {
    EXPECT_EQ(falseColour(Colormap::Sequential, 0.0), (Rgb8{68, 1, 84}));
    EXPECT_EQ(falseColour(Colormap::Sequential, 0.5), (Rgb8{33, 145, 140}));
    EXPECT_EQ(falseColour(Colormap::Sequential, 1.0), (Rgb8{253, 231, 37}));
    // Between control points 0 and 1 (t = 0.125 is half way): linear.
    EXPECT_EQ(falseColour(Colormap::Sequential, 0.125), (Rgb8{64, 42, 112}));
    // Clamped, and NaN is the low end.
    EXPECT_EQ(falseColour(Colormap::Sequential, 7.0), (Rgb8{253, 231, 37}));
    EXPECT_EQ(falseColour(Colormap::Sequential, std::nan("")), (Rgb8{68, 1, 84}));
    EXPECT_EQ(falseColour(Colormap::Diverging, 0.0), (Rgb8{59, 76, 192}));
    EXPECT_EQ(falseColour(Colormap::Diverging, 0.5), (Rgb8{221, 221, 221}));
    EXPECT_EQ(falseColour(Colormap::Diverging, 1.0), (Rgb8{180, 4, 38}));
    ColourBar bar{Colormap::Sequential, 0, 180, "u", "°"};
    EXPECT_DOUBLE_EQ(barPosition(bar, 45), 0.25);
    EXPECT_DOUBLE_EQ(barPosition(bar, -10), 0.0);
}

TEST(EditorInspect, CurvatureIsSymmetricAroundZeroWithTheStylesScale) {
    FrameUniforms frame{};
    frame.curvatureScale = 0.5f;  // κ seen by the layers: -1, 0.25, 1
    const Inspection in = inspect(InspectChannel::Curvature, strip(), {}, frame, 0);
    EXPECT_EQ(in.bar.map, Colormap::Diverging);
    EXPECT_DOUBLE_EQ(in.bar.lo, -1.0);  // the 98th percentile of |κ| = 1
    EXPECT_DOUBLE_EQ(in.bar.hi, 1.0);
    EXPECT_EQ(pixel(in, 0), (Rgb8{59, 76, 192}));  // most concave: the blue end
    EXPECT_EQ(pixel(in, 2), (Rgb8{180, 4, 38}));   // most convex: the red end
    EXPECT_EQ(pixel(in, 1), falseColour(Colormap::Diverging, 0.625));
    EXPECT_EQ(pixel(in, 3), kUncovered);
    EXPECT_EQ(valueAt(in, 1, 0), "κ = 0.25");
    EXPECT_EQ(valueAt(in, 3, 0), "");
    EXPECT_EQ(valueAt(in, 9, 0), "");
}

TEST(EditorInspect, NormalsAreRgbAndUAndIComeFromTheSelectedLayersAovs) {
    const image::GBuffer g = strip();
    const Inspection n = inspect(InspectChannel::Normal, g, {}, FrameUniforms{}, 0);
    EXPECT_EQ(pixel(n, 1), (Rgb8{204, 128, 230}));  // (0.6, 0, 0.8) / 2 + 1/2
    EXPECT_EQ(valueAt(n, 2, 0), "n = (0.000, 0.000, 1.000)");

    // Two enabled layers: style layers 0 and 2 (1 is off); the AOVs of layer 2 are the second.
    FrameUniforms frame{};
    frame.layers.resize(2);
    frame.layers[0].sourceIndex = 0;
    frame.layers[1].sourceIndex = 2;
    cpu::ShadedImage shaded;
    for (int j = 0; j < 2; ++j) {
        image::ImageF u(4, 1, 1), I(4, 1, 1);
        u.data = {0.0f, std::numbers::pi_v<float> / 2, std::numbers::pi_v<float>, std::numbers::pi_v<float>};
        if (j == 0) {
            u.data = {1, 1, 1, 1};
        }
        I.data = {1.0f, 0.25f, 0.0f, 0.0f};
        shaded.u.push_back(u);
        shaded.intensity.push_back(I);
    }
    const Inspection u = inspect(InspectChannel::Angle, g, shaded, frame, 2);
    EXPECT_DOUBLE_EQ(u.bar.lo, 0.0);
    EXPECT_DOUBLE_EQ(u.bar.hi, 180.0);
    EXPECT_EQ(pixel(u, 0), falseColour(Colormap::Sequential, 0.0));
    EXPECT_EQ(pixel(u, 1), (Rgb8{33, 145, 140}));  // 90°: the middle of the bar
    EXPECT_EQ(valueAt(u, 1, 0), "u = 90°");
    const Inspection I = inspect(InspectChannel::Intensity, g, shaded, frame, 2);
    EXPECT_EQ(pixel(I, 1), falseColour(Colormap::Sequential, 0.25));
    EXPECT_EQ(valueAt(I, 1, 0), "I = 0.25");
    // The switched-off layer has no AOV: a note, and nothing coloured.
    const Inspection off = inspect(InspectChannel::Angle, g, shaded, frame, 1);
    EXPECT_FALSE(off.note.empty());
    EXPECT_EQ(pixel(off, 1), kUncovered);
}

TEST(EditorGizmo, HandlesSitOnTheCircleAndDraggingMapsBack) {
    const GizmoFrame f{400, 300, 100};
    const auto front = gizmoHandle(f, {0, 0, 1});
    EXPECT_DOUBLE_EQ(front[0], 400);
    EXPECT_DOUBLE_EQ(front[1], 300);
    const auto up = gizmoHandle(f, {0, 2, 0});
    EXPECT_DOUBLE_EQ(up[1], 200);  // screen y goes down
    const Vec3d l = normalized(Vec3d{0.3, -0.4, 0.5});
    const auto h = gizmoHandle(f, l);
    const Vec3d back = gizmoDirection(f, h[0], h[1], true);
    for (std::size_t i = 0; i < 3; ++i) {
        EXPECT_NEAR(back[i], l[i], 1e-12);
    }
    EXPECT_LT(gizmoDirection(f, h[0], h[1], false)[2], 0.0);
    const Vec3d rim = gizmoDirection(f, 700, 300, true);  // outside: on the rim
    EXPECT_NEAR(rim[0], 1.0, 1e-12);
    EXPECT_NEAR(rim[2], 0.0, 1e-12);
}

TEST(EditorGizmo, TheFrameIsTheProjectedBoundingSphere) {
    OrbitParams orbit;  // azimuth 0, elevation 0, fitted distance
    const Camera cam = orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, orbit, 1.0);
    const GizmoFrame f = gizmoFrame(cam, identityMatrix(), BoundingSphere{{0, 0, 0}, 1.0}, 200, 200);
    EXPECT_NEAR(f.cx, 100, 1e-9);
    EXPECT_NEAR(f.cy, 100, 1e-9);
    // One unit at the centre's depth: the fit puts the sphere's silhouette at 1/1.1 of the
    // height; the centre's cross-section is a little smaller than the silhouette.
    EXPECT_NEAR(f.radius, 100.0 / kFitMargin, 6.0);
    EXPECT_LT(f.radius, 100.0 / kFitMargin);
}

TEST(EditorGizmo, ADragIsOneUndoableEditInTheLightsOwnSpace) {
    Document doc;
    Style s;
    Layer a;
    a.light.space = LightSpace::World;
    a.light.direction = Vec3d{0, 0, 1};
    s.layers = {a};
    doc.replaceStyle(s, "test");
    FrameContext ctx;
    Mat4d m = identityMatrix();  // the camera turned 90° about Y: world +X is view +Z
    m[0][0] = 0;
    m[0][2] = 1;
    m[2][0] = -1;
    m[2][2] = 0;
    ctx.worldToCamera = m;
    ctx.objectToWorld = identityMatrix();
    const std::size_t before = doc.history().size();
    doc.beginInteraction("light direction (gizmo)");
    for (int i = 0; i <= 10; ++i) {
        const double t = i / 10.0;
        setLightFromView(doc, 0, {t, 0.0, 1.0}, ctx);
    }
    doc.commit();
    EXPECT_EQ(doc.history().size(), before + 1);
    // The final view direction (1, 0, 1)/√2 is the world direction (1, 0, -1)/√2 ... and the
    // light, as seen by this camera, is that view direction.
    const Vec3d seen = resolveLightDirection(doc.style().layers[0].light, ctx);
    EXPECT_NEAR(seen[0], std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(seen[2], std::sqrt(0.5), 1e-9);
    EXPECT_EQ(doc.style().layers[0].light.space, LightSpace::World);
    ASSERT_TRUE(doc.undo());
    const Vec3d undone = resolveLightDirection(doc.style().layers[0].light, FrameContext{});
    EXPECT_NEAR(undone[2], 1.0, 1e-12);
}

TEST(EditorShapeInfo, ASpheresCurvatureFillsOneBin) {
    Document doc;
    doc.openMeshes({"builtin:sphere"});
    const ShapeInfo info = shapeInfo(*doc.mesh(), 32);
    // The range includes 0 (flat) and reaches κ = 1 (the sphere's, SPEC §5).
    EXPECT_DOUBLE_EQ(info.histogramMin, 0.0);
    EXPECT_NEAR(info.histogramMax, 1.0, 0.02);
    const std::size_t bin = info.binOf(1.0);
    EXPECT_EQ(bin, 31u);
    EXPECT_FLOAT_EQ(info.histogram[bin], static_cast<float>(info.vertices));
}

TEST(EditorShapeInfo, ATorusHalfOutsideHalfInside) {
    Document doc;
    doc.openMeshes({"builtin:torus"});  // R = 1, r = 0.4: κ from 0.58 (inside) to 2.25 (outside)
    const ShapeInfo info = shapeInfo(*doc.mesh(), 40);
    EXPECT_NEAR(info.curvatureMin, 0.583, 0.03);
    EXPECT_NEAR(info.curvatureMax, 2.25, 0.05);
    EXPECT_DOUBLE_EQ(info.histogramMin, 0.0);
    // κ = 1/(2r) x 1.4 = 1.75 on the top and bottom circles (cos v = 0): the vertices of the
    // inner half (cos v < 0) lie below it, uniformly spaced in v, so half of them do.
    double below = 0, total = 0;
    for (std::size_t b = 0; b < info.histogram.size(); ++b) {
        total += info.histogram[b];
        if (b < info.binOf(1.75)) {
            below += info.histogram[b];
        }
    }
    EXPECT_EQ(total, static_cast<double>(info.vertices));
    EXPECT_NEAR(below / total, 0.5, 0.04);
    // No vertex is concave: the bins below κ = 0.5 are empty.
    for (std::size_t b = 0; b < info.binOf(0.5); ++b) {
        EXPECT_EQ(info.histogram[b], 0.0f) << "bin " << b;
    }
}
