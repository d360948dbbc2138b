// primshade::editor's animation half: the timeline, the cursor's driver values and the key
// commands, without a window.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/editor/document.hpp"
#include "primshade/editor/export.hpp"
#include "primshade/editor/keys.hpp"
#include "primshade/render/render.hpp"

using namespace primshade;
using namespace primshade::editor;

namespace {

constexpr double kRad = std::numbers::pi / 180.0;

// A document with one plain layer "a" (cut-off 30°, fall-off 20°).
Document oneLayer() {
    Document doc;
    Style s;
    Layer a;
    a.name = "a";
    a.cutoff = 30.0;
    a.falloff = 20.0;
    s.layers.push_back(a);
    doc.replaceStyle(s, "test");
    doc.select(0);
    return doc;
}

FrameContext at(double time) {
    FrameContext ctx;
    ctx.time = time;
    return ctx;
}

// The parameter's curve (an empty one for a constant: the EXPECTs then fail).
const Curve& curve(const Param& p) {
    static const Curve none;
    const Curve* c = p.curve();
    return c != nullptr ? *c : none;
}

float cutoffAt(const Style& s, double time) { return resolveFrame(s, at(time)).layers.at(0).cutoff; }

// The fields a cut-off changes, compared one by one (no memcmp of a padded struct). The
// per-pixel path recomputes sin(c/2) and 1/c in float from the float c (shading.hpp's
// layerAtPixel), the frame setup in double: there they agree to 4 ulps, not bit for bit.
void expectSameProfile(const LayerUniforms& a, const LayerUniforms& b, bool perPixel = false) {
    EXPECT_EQ(a.cutoff, b.cutoff);
    EXPECT_EQ(a.falloff, b.falloff);
    EXPECT_EQ(a.gamma, b.gamma);
    EXPECT_EQ(a.opacity, b.opacity);
    if (perPixel) {
        EXPECT_FLOAT_EQ(a.sinHalfCutoff, b.sinHalfCutoff);
        EXPECT_FLOAT_EQ(a.rampScale, b.rampScale);
    } else {
        EXPECT_EQ(a.sinHalfCutoff, b.sinHalfCutoff);
        EXPECT_EQ(a.rampScale, b.rampScale);
    }
}

}  // namespace

TEST(EditorTimeline, FramesRangeFpsAndScrubbing) {
    Timeline t;
    t.setRange(10, 20);
    t.setFps(10);
    EXPECT_DOUBLE_EQ(t.startTime(), 1.0);
    EXPECT_DOUBLE_EQ(t.endTime(), 2.0);
    EXPECT_DOUBLE_EQ(t.time(), 1.0);  // clamped into the range
    t.setTime(1.57);
    EXPECT_EQ(t.frame(), 15);
    t.setTime(99);
    EXPECT_DOUBLE_EQ(t.time(), 2.0);
    t.setFrame(3);
    EXPECT_EQ(t.frame(), 10);
    t.setFrame(12);
    t.setFps(20);  // the frame shown stays
    EXPECT_EQ(t.frame(), 12);
    EXPECT_DOUBLE_EQ(t.time(), 0.6);
    t.setRange(30, 5);  // ordered: last >= first
    EXPECT_EQ(t.firstFrame(), 30);
    EXPECT_EQ(t.lastFrame(), 30);
    t.setFps(std::nan(""));
    EXPECT_DOUBLE_EQ(t.fps(), 24.0);
    t.setFps(1e9);
    EXPECT_DOUBLE_EQ(t.fps(), 240.0);
}

TEST(EditorTimeline, PlaybackAdvancesWholeFramesAndWraps) {
    Timeline t;
    t.setFps(10);
    t.setRange(0, 4);               // frames 0..4, 0.5 s with the last frame's own 0.1 s
    EXPECT_FALSE(t.advance(0.25));  // paused: nothing moves
    EXPECT_EQ(t.frame(), 0);
    t.play();
    EXPECT_FALSE(t.advance(0.05));  // still frame 0
    EXPECT_NEAR(t.secondsToNextFrame(), 0.05, 1e-9);
    EXPECT_TRUE(t.advance(0.1));  // clock 0.15: frame 1
    EXPECT_EQ(t.frame(), 1);
    EXPECT_DOUBLE_EQ(t.time(), 0.1);
    EXPECT_TRUE(t.advance(0.3));  // clock 0.45: frame 4, the last
    EXPECT_EQ(t.frame(), 4);
    EXPECT_TRUE(t.advance(0.1));  // clock 0.55: past the end, wraps to frame 0
    EXPECT_EQ(t.frame(), 0);
    t.pause();
    EXPECT_FALSE(t.playing());
    EXPECT_FALSE(t.advance(1.0));
    EXPECT_EQ(t.frame(), 0);
}

TEST(EditorKeys, AKeyAtATimeResolvesToThatValueAndUndoRestoresTheStyle) {
    Document doc = oneLayer();
    const Style original = doc.style();
    EXPECT_FALSE(dependsOnTime(original));
    doc.changeTimeline([&](auto& t) { t.setTime(1.0); });
    addKey(doc, 0, ParamId::Cutoff, doc.timeline().time());
    const Param& c = doc.style().layers[0].cutoff;
    ASSERT_FALSE(c.isConstant());
    EXPECT_EQ(curve(c).driver, Driver::Time);
    ASSERT_EQ(curve(c).keys.size(), 1u);
    EXPECT_EQ(curve(c).keys[0], (CurveKey{1.0, 30.0}));
    EXPECT_FLOAT_EQ(cutoffAt(doc.style(), 1.0), static_cast<float>(30.0 * kRad));
    EXPECT_TRUE(dependsOnTime(doc.style()));

    // A second key at 2 s with 60°: 30° at 1 s, 60° at 2 s, 45° half way (linear).
    setKeyValue(doc, 0, ParamId::Cutoff, 2.0, 60.0, 0.5 / 24);
    EXPECT_FLOAT_EQ(cutoffAt(doc.style(), 1.0), static_cast<float>(30.0 * kRad));
    EXPECT_FLOAT_EQ(cutoffAt(doc.style(), 2.0), static_cast<float>(60.0 * kRad));
    EXPECT_FLOAT_EQ(cutoffAt(doc.style(), 1.5), static_cast<float>(45.0 * kRad));
    // The render settings of the view and the export take the timeline's time.
    doc.changeTimeline([&](auto& t) { t.setTime(2.0); });
    EXPECT_DOUBLE_EQ(renderSettingsFor(doc, 64, 64).time, 2.0);

    // Setting the key that is there changes it (no third key); a value beyond the domain is clamped.
    setKeyValue(doc, 0, ParamId::Cutoff, 2.0 + 0.01, 500.0, 0.5 / 24);
    ASSERT_EQ(curve(doc.style().layers[0].cutoff).keys.size(), 2u);
    EXPECT_DOUBLE_EQ(curve(doc.style().layers[0].cutoff).keys[1].y, 180.0);
    // A key where there is one already: no edit.
    const std::size_t entries = doc.history().size();
    addKey(doc, 0, ParamId::Cutoff, 1.0, Driver::Time, 0.01);
    EXPECT_EQ(doc.history().size(), entries);

    while (doc.history().size() > 1) {  // the replaceStyle of oneLayer() stays
        ASSERT_TRUE(doc.undo());
    }
    EXPECT_EQ(doc.style(), original);
    EXPECT_TRUE(doc.style().layers[0].cutoff.isConstant());
}

TEST(EditorKeys, ATimeDrivenParameterAtAKeyEqualsTheStaticValue) {
    Document doc = oneLayer();
    addKey(doc, 0, ParamId::Cutoff, 0.0);
    setKeyValue(doc, 0, ParamId::Cutoff, 2.0, 60.0, 0.01);
    setKeyValue(doc, 0, ParamId::Opacity, 2.0, 0.25, 0.01);
    addKey(doc, 0, ParamId::Opacity, 0.0);
    setKeyInterpolation(doc, 0, ParamId::Cutoff, Interpolation::Smooth);
    Style fixed = doc.style();
    fixed.layers[0].cutoff = 60.0;
    fixed.layers[0].opacity = 0.25;
    expectSameProfile(resolveFrame(doc.style(), at(2.0)).layers.at(0), resolveFrame(fixed, at(2.0)).layers.at(0));
    fixed.layers[0].cutoff = 30.0;
    fixed.layers[0].opacity = 0.25;  // the opacity key at 0 took the value there (0.25)
    expectSameProfile(resolveFrame(doc.style(), at(0.0)).layers.at(0), resolveFrame(fixed, at(0.0)).layers.at(0));
}

TEST(EditorKeys, ADepthOrFacingDrivenParameterAtAKeyEqualsTheStaticValue) {
    for (const Driver driver : {Driver::Depth, Driver::Facing}) {
        Document doc = oneLayer();
        addKey(doc, 0, ParamId::Cutoff, 0.25, driver);  // 30° at 0.25
        // The second key where the test pixel is: depth 0.75, or facing n.v = 1 (n = v).
        const double keyX = driver == Driver::Facing ? 1.0 : 0.75;
        setKeyValue(doc, 0, ParamId::Cutoff, keyX, 80.0, 0.005);
        ASSERT_EQ(curve(doc.style().layers[0].cutoff).driver, driver);
        FrameContext ctx;
        ctx.depthRange = std::array<double, 2>{1.0, 3.0};
        const FrameUniforms F = resolveFrame(doc.style(), ctx);
        ASSERT_TRUE(F.hasPixelDrivers());
        Style fixed = doc.style();
        fixed.layers[0].cutoff = 80.0;
        const FrameUniforms S = resolveFrame(fixed, ctx);
        ASSERT_FALSE(S.hasPixelDrivers());
        shading::Surface s = shading::makeSurface({0, 0, 1}, {0, 0, 1}, {1, 0, 0}, 0);
        s.depth = 0.75f;
        shading::PixelLayer scratch;
        const LayerUniforms& L = shading::layerAtPixel(F, F.layers.at(0), s, scratch);
        expectSameProfile(L, S.layers.at(0), true);
    }
}

TEST(EditorKeys, MoveDeleteDriverInterpolationAndRemoveAreUndoable) {
    Document doc = oneLayer();
    addKey(doc, 0, ParamId::Cutoff, 0.0);
    setKeyValue(doc, 0, ParamId::Cutoff, 1.0, 50.0, 0.01);
    setKeyValue(doc, 0, ParamId::Cutoff, 2.0, 70.0, 0.01);
    const Style keyed = doc.style();
    const auto keys = [&] { return curve(doc.style().layers[0].cutoff).keys; };

    // A drag: one undo entry; x stays strictly between the neighbours, y in the domain.
    const std::size_t entries = doc.history().size();
    doc.beginInteraction("move key");
    moveKey(doc, 0, ParamId::Cutoff, 1, 1.5, 55.0);
    moveKey(doc, 0, ParamId::Cutoff, 1, 5.0, -20.0);
    doc.commit();
    EXPECT_EQ(doc.history().size(), entries + 1);
    EXPECT_GT(keys()[1].x, 1.99);
    EXPECT_LT(keys()[1].x, 2.0);
    EXPECT_DOUBLE_EQ(keys()[1].y, 0.01);
    ASSERT_TRUE(doc.undo());
    EXPECT_EQ(doc.style(), keyed);

    deleteKey(doc, 0, ParamId::Cutoff, 1);
    ASSERT_EQ(keys().size(), 2u);
    EXPECT_EQ(keys()[1], (CurveKey{2.0, 70.0}));

    // Time over [0, 4] s onto depth [0, 1]: x maps linearly.
    setDriver(doc, 0, ParamId::Cutoff, Driver::Depth, {0.0, 4.0}, {0.0, 1.0});
    EXPECT_EQ(curve(doc.style().layers[0].cutoff).driver, Driver::Depth);
    EXPECT_DOUBLE_EQ(keys()[0].x, 0.0);
    EXPECT_DOUBLE_EQ(keys()[1].x, 0.5);
    setKeyInterpolation(doc, 0, ParamId::Cutoff, Interpolation::Constant);
    EXPECT_EQ(curve(doc.style().layers[0].cutoff).interpolation, Interpolation::Constant);

    // The last key deleted: constant at its value.
    deleteKey(doc, 0, ParamId::Cutoff, 1);
    deleteKey(doc, 0, ParamId::Cutoff, 0);
    ASSERT_TRUE(doc.style().layers[0].cutoff.isConstant());
    EXPECT_DOUBLE_EQ(doc.style().layers[0].cutoff.constant(), 30.0);
    for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(doc.undo());
    }
    EXPECT_EQ(doc.style(), keyed);

    // Remove the animation: constant at the value for that driver value.
    removeAnimation(doc, 0, ParamId::Cutoff, 1.5);
    EXPECT_DOUBLE_EQ(doc.style().layers[0].cutoff.constant(), 60.0);
    // A constant parameter given a driver: one key at the domain's start, the same look.
    setDriver(doc, 0, ParamId::Falloff, Driver::Facing, {0, 1}, {0, 1});
    EXPECT_EQ(curve(doc.style().layers[0].falloff).keys, (std::vector<CurveKey>{{0.0, 20.0}}));
    // Out of range: nothing happens.
    const std::size_t n = doc.history().size();
    addKey(doc, 3, ParamId::Cutoff, 0.0);
    moveKey(doc, 0, ParamId::Falloff, 7, 0, 0);
    deleteKey(doc, 0, ParamId::Cutoff, 0);  // constant: no keys
    EXPECT_EQ(doc.history().size(), n);
}

TEST(EditorKeys, CursorSampleDepthAndFacing) {
    image::GBuffer g;
    g.width = 3;
    g.height = 1;
    const float s = std::sqrt(0.5f);
    g.nx = {0, 0, s};
    g.ny = {0, 0, 0};
    g.nz = {0, 1, s};
    g.px = {0, 0, 0};
    g.py = {0, 0, 0};
    g.pz = {0, -3, -4};
    Style style;
    FrameContext ctx;
    ctx.depthRange = std::array<double, 2>{2.0, 4.0};
    EXPECT_FALSE(sampleCursor(g, 0, 0, style, ctx));  // background
    EXPECT_FALSE(sampleCursor(g, 3, 0, style, ctx));  // outside
    const auto a = sampleCursor(g, 1, 0, style, ctx);
    ASSERT_TRUE(a);
    EXPECT_TRUE(a->hasDepth);
    EXPECT_DOUBLE_EQ(a->depth, 0.5);
    EXPECT_NEAR(a->facing, 1.0, 1e-6);
    const auto b = sampleCursor(g, 2, 0, style, ctx);
    ASSERT_TRUE(b);
    EXPECT_DOUBLE_EQ(b->depth, 1.0);
    EXPECT_NEAR(b->facing, std::sqrt(0.5), 1e-6);
    // The style's depth_range wins over the frame's (SPEC §6).
    style.depthRange = DepthRange{3.0, 5.0};
    EXPECT_DOUBLE_EQ(sampleCursor(g, 2, 0, style, ctx)->depth, 0.5);
    // No range at all: no depth.
    EXPECT_FALSE(sampleCursor(g, 2, 0, Style{}, FrameContext{})->hasDepth);

    // Where the key buttons key.
    Style lit;
    Layer l;
    l.light.space = LightSpace::View;
    l.light.direction = Vec3d{0, 0.6, 0.8};
    lit.layers.push_back(l);
    DriverPositions pos;
    pos.time = 1.25;
    FrameContext view;
    view.distance = 7.0;
    EXPECT_EQ(driverPosition(lit, 0, Driver::Time, pos, view), 1.25);
    EXPECT_FALSE(driverPosition(lit, 0, Driver::Depth, pos, view));  // no cursor sample yet
    pos.cursor = a;
    EXPECT_EQ(driverPosition(lit, 0, Driver::Depth, pos, view), 0.5);
    EXPECT_NEAR(*driverPosition(lit, 0, Driver::Facing, pos, view), 1.0, 1e-6);
    EXPECT_NEAR(*driverPosition(lit, 0, Driver::LightFacing, pos, view), 0.8, 1e-12);
    EXPECT_EQ(driverPosition(lit, 0, Driver::Distance, pos, view), 7.0);
    // The curve editor's domains.
    Timeline t;
    t.setFps(10);
    t.setRange(0, 40);
    EXPECT_EQ(driverDomain(Driver::Time, t, view, nullptr), (std::pair<double, double>{0.0, 4.0}));
    EXPECT_EQ(driverDomain(Driver::Facing, t, view, nullptr), (std::pair<double, double>{0.0, 1.0}));
    EXPECT_EQ(driverDomain(Driver::Distance, t, view, nullptr), (std::pair<double, double>{0.0, 14.0}));
    const Curve late{Driver::Time, {{1.0, 0.0}, {6.0, 1.0}}, Interpolation::Linear};
    EXPECT_EQ(driverDomain(Driver::Time, t, view, &late), (std::pair<double, double>{0.0, 6.0}));
    EXPECT_EQ(keyAt(late, 5.96, keyTolerance(Driver::Time, t, {0, 6})), 1);
    EXPECT_EQ(keyAt(late, 5.9, keyTolerance(Driver::Time, t, {0, 6})), -1);
}

TEST(EditorKeys, KeyedRampsKeepOneStopCountAndUndo) {
    Document doc = oneLayer();
    Ramp plain;
    plain.stops = {RampStop{0.0, Color{1, 0, 0}, 1}, RampStop{1.0, Color{0, 0, 1}, 1}};
    doc.edit("ramp", [&](Style& s) { s.layers[0].ramp = plain; });
    const Style original = doc.style();
    const auto keyed = [&]() -> const RampCurve& { return std::get<RampCurve>(doc.style().layers[0].ramp); };

    addRampKey(doc, 0, 1.0);  // one key: the same look at any time
    ASSERT_TRUE(std::holds_alternative<RampCurve>(doc.style().layers[0].ramp));
    EXPECT_EQ(keyed().keys.size(), 1u);
    EXPECT_EQ(keyed().keys[0].ramp, plain);
    EXPECT_EQ(keyed().driver, Driver::Time);
    const auto stopsAt = [&](double t) { return resolveFrame(doc.style(), at(t)).stops; };
    const auto plainStops = resolveFrame(original, at(0)).stops;
    ASSERT_EQ(stopsAt(5.0).size(), plainStops.size());
    for (std::size_t i = 0; i < plainStops.size(); ++i) {
        EXPECT_EQ(stopsAt(5.0)[i].color[0], plainStops[i].color[0]);
        EXPECT_EQ(stopsAt(5.0)[i].color[2], plainStops[i].color[2]);
    }

    addRampKey(doc, 0, 3.0, Driver::Time, 0.01);  // the ramp as it is at 3 s: key 0's
    ASSERT_EQ(keyed().keys.size(), 2u);
    EXPECT_EQ(keyed().keys[1].ramp, plain);
    // Key 1's first stop turns green: at 3 s the frame has it, at 1 s not, at 2 s half way.
    editRampKey(doc, 0, 1, "stop colour", [](Ramp& r) { r.stops[0].color = Color{0, 1, 0}; });
    EXPECT_EQ(stopsAt(3.0)[0].color[1], 1.0f);
    EXPECT_EQ(stopsAt(1.0)[0].color[1], 0.0f);
    EXPECT_FLOAT_EQ(stopsAt(2.0)[0].color[1], 0.5f);

    // A stop added on key 1 is added on key 0 too, with key 0's colour there (a blend).
    editRampKey(doc, 0, 1, "add ramp stop", [](Ramp& r) {
        r.stops.insert(r.stops.begin() + 1, RampStop{0.25, Color{1, 1, 1}, 1});
    });
    ASSERT_EQ(keyed().keys[0].ramp.stops.size(), 3u);
    ASSERT_EQ(keyed().keys[1].ramp.stops.size(), 3u);
    EXPECT_EQ(keyed().keys[0].ramp.stops[1], (RampStop{0.25, Color{0.75, 0, 0.25}, 1}));
    EXPECT_EQ(keyed().keys[1].ramp.stops[1], (RampStop{0.25, Color{1, 1, 1}, 1}));
    EXPECT_NO_THROW(resolveFrame(doc.style(), at(2.0)));
    // Offset, slope, domain, interpolation: on every key (the first key's are the ones used).
    editRampKey(doc, 0, 1, "ramp offset", [](Ramp& r) { r.offset = 0.5; });
    EXPECT_EQ(keyed().keys[0].ramp.offset, 0.5);
    // A stop deleted on key 0 goes from key 1 too.
    editRampKey(doc, 0, 0, "delete ramp stop", [](Ramp& r) { r.stops.erase(r.stops.begin()); });
    ASSERT_EQ(keyed().keys[1].ramp.stops.size(), 2u);
    EXPECT_EQ(keyed().keys[1].ramp.stops[0].pos, 0.25);
    // Deleting every key leaves the last key's ramp, plain.
    deleteRampKey(doc, 0, 0);
    deleteRampKey(doc, 0, 0);
    ASSERT_TRUE(std::holds_alternative<Ramp>(doc.style().layers[0].ramp));
    EXPECT_EQ(std::get<Ramp>(doc.style().layers[0].ramp).stops.size(), 2u);
    for (int i = 0; i < 8; ++i) {
        ASSERT_TRUE(doc.undo());
    }
    EXPECT_EQ(doc.style(), original);
}

TEST(EditorKeys, DependsOnTimeSeesEveryTimeCurveOfTheEnabledLayers) {
    Style s;
    Layer L;
    s.layers.push_back(L);
    EXPECT_FALSE(dependsOnTime(s));
    s.layers[0].opacity = Curve{Driver::Depth, {{0.0, 1.0}}, Interpolation::Linear};  // per pixel: not time
    EXPECT_FALSE(dependsOnTime(s));
    s.layers[0].light.direction = AzimuthElevation{Curve{Driver::Time, {{0.0, 10.0}}, Interpolation::Linear}, 20.0};
    EXPECT_TRUE(dependsOnTime(s));  // a light angle
    s.layers[0].enabled = false;
    EXPECT_FALSE(dependsOnTime(s));  // a hidden layer draws nothing
    Layer R;
    R.ramp = RampCurve{Driver::Time, {RampKey{0.0, Ramp{}}}, Interpolation::Linear};
    s.layers.push_back(R);
    EXPECT_TRUE(dependsOnTime(s));  // a keyed ramp
    Timeline t;
    FrameContext ctx;
    EXPECT_EQ(driverDomain(Driver::LightFacing, t, ctx, nullptr), (std::pair<double, double>{-1.0, 1.0}));
    EXPECT_DOUBLE_EQ(keyTolerance(Driver::Time, t, {0, 4}), 0.5 / 24);
    EXPECT_DOUBLE_EQ(keyTolerance(Driver::Depth, t, {0, 1}), 0.005);
    EXPECT_STREQ(driverName(Driver::LightFacing), "light_facing");
}

TEST(EditorPins, AnchorsProjectOntoTheViewAndThoseBehindTheModelAreHidden) {
    const BoundingSphere sphere{{0, 0, 0}, 1};
    OrbitParams orbit;
    orbit.azimuthDeg = 0;
    orbit.elevationDeg = 0;
    const Camera cam = orbitCamera(sphere, orbit, 2.0);
    const Mat4d I = identityMatrix();
    const auto centre = projectToView({0, 0, 0}, cam, I, 200, 100);
    ASSERT_TRUE(centre);
    EXPECT_NEAR(centre->x, 100.0, 1e-9);  // the orbit centre is the view's centre
    EXPECT_NEAR(centre->y, 50.0, 1e-9);
    const Vec3d eye = transformPoint({0, 0, 0}, affineInverse(cam.worldToCamera));
    const Vec3d toEye = normalized(eye);
    const auto front = projectToView(toEye, cam, I, 200, 100);  // the sphere's point facing the camera
    ASSERT_TRUE(front);
    EXPECT_NEAR(front->x, 100.0, 1e-9);
    EXPECT_NEAR(front->view[2], centre->view[2] + 1.0, 1e-9);  // one unit nearer
    const auto up = projectToView({0, 0.5, 0}, cam, I, 200, 100);
    ASSERT_TRUE(up);
    EXPECT_LT(up->y, 50.0);  // up in the scene is up in the image (rows top first)
    EXPECT_NEAR(up->x, 100.0, 1e-9);
    // Behind the camera, or far off to the side: no pin.
    EXPECT_FALSE(projectToView({eye[0] * 2, eye[1] * 2, eye[2] * 2}, cam, I, 200, 100));
    EXPECT_FALSE(projectToView({100, 0, 0}, cam, I, 200, 100));
    // An object transform moves the point (a Z-up file turned upright).
    const auto zUp = projectToView({0, 0, 0.5}, cam, render::upAxisTransform(render::UpAxis::Z), 200, 100);
    ASSERT_TRUE(zUp);
    EXPECT_NEAR(zUp->y, up->y, 1e-9);

    // A G-buffer whose surface is the front point everywhere: the centre is hidden, the front
    // point itself is not.
    image::GBuffer g;
    g.width = 200;
    g.height = 100;
    const std::size_t n = g.pixelCount();
    g.nx.assign(n, 0.0f);
    g.ny.assign(n, 0.0f);
    g.nz.assign(n, 1.0f);
    g.px.assign(n, 0.0f);
    g.py.assign(n, 0.0f);
    g.pz.assign(n, static_cast<float>(front->view[2]));
    EXPECT_TRUE(hiddenBySurface(g, *centre));
    EXPECT_FALSE(hiddenBySurface(g, *front));
    g.nz.assign(n, 0.0f);  // background there: nothing hides it
    EXPECT_FALSE(hiddenBySurface(g, *centre));
}
