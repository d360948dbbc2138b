// SPEC §3 anchors: the snap solve centres the primitive on the point, and the space
// conversions round-trip through resolveLightDirection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "primshade/core/anchor.hpp"
#include "primshade/core/camera.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/shading.hpp"

namespace primshade {
namespace {

Vec3d randomUnit(std::mt19937& rng) {
    std::normal_distribution<double> g;
    return normalized(Vec3d{g(rng), g(rng), g(rng)});
}

// A random front-facing surface (n.v >= 0.2) with a random tangent.
AnchorSurface randomSurface(std::mt19937& rng) {
    AnchorSurface at;
    at.view = randomUnit(rng);
    do {
        at.normal = randomUnit(rng);
    } while (dot(at.normal, at.view) < 0.2);
    at.tangent = randomUnit(rng);
    return at;
}

// u of the reference (shading.hpp) at the surface for light l, extent 0.
float referenceU(const AnchorSurface& at, double specularity, double anisotropy, const Vec3d& l) {
    LayerUniforms L{};
    L.specularity = static_cast<float>(specularity);
    L.anisotropy = static_cast<float>(anisotropy);
    const auto f = [](const Vec3d& v) {
        return shading::Vec3f{static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
    };
    const auto s = shading::makeSurface(f(at.normal), shading::normalize(f(at.view)), f(at.tangent), 0.0f);
    return shading::angleFromCentre(L, s, f(l));
}

void expectNear(const Vec3d& a, const Vec3d& b, double tol) {
    EXPECT_NEAR(a[0], b[0], tol);
    EXPECT_NEAR(a[1], b[1], tol);
    EXPECT_NEAR(a[2], b[2], tol);
}

TEST(Anchor, DiffuseSnapsToTheNormal) {
    AnchorSurface at;
    at.normal = {0.3, -0.4, 2.0};  // any length
    at.view = normalized(Vec3d{0.1, 0.2, 1});
    const AnchorSolution s = solveAnchorLight(at, 0.0, 0.5);  // λ acts only where α > 0
    EXPECT_TRUE(s.converged);
    EXPECT_EQ(s.steps, 0);
    expectNear(s.light, normalized(at.normal), 1e-6);
    EXPECT_LT(s.angle, kAnchorTolerance);
    EXPECT_LT(referenceU(at, 0.0, 0.5, s.light), 1e-3f);
}

TEST(Anchor, MirrorSnapsToTheReflectedView) {
    AnchorSurface at;
    at.normal = normalized(Vec3d{0.2, 0.5, 0.8});
    at.view = normalized(Vec3d{-0.3, 0.1, 1});
    const AnchorSolution s = solveAnchorLight(at, 1.0, 0.0);
    EXPECT_TRUE(s.converged);
    EXPECT_EQ(s.steps, 0);
    const double nv = dot(at.normal, at.view);
    const Vec3d r{2 * nv * at.normal[0] - at.view[0], 2 * nv * at.normal[1] - at.view[1],
                  2 * nv * at.normal[2] - at.view[2]};
    expectNear(s.light, r, 1e-6);
    EXPECT_LT(referenceU(at, 1.0, 0.0, s.light), 1e-3f);
}

TEST(Anchor, IsotropicSnapIsExactForAnyAlpha) {
    std::mt19937 rng(3);
    for (int i = 0; i < 200; ++i) {
        const AnchorSurface at = randomSurface(rng);
        const double alpha = std::uniform_real_distribution<double>(0, 1)(rng);
        const AnchorSolution s = solveAnchorLight(at, alpha, 0.0);
        EXPECT_TRUE(s.converged);
        EXPECT_EQ(s.steps, 0);
        EXPECT_LT(s.angle, kAnchorTolerance);
    }
}

TEST(Anchor, AnisotropicSnapRefinesWithDampedSteps) {
    AnchorSurface at;
    at.normal = normalized(Vec3d{0.3, 0.2, 1});
    at.view = normalized(Vec3d{-0.4, 0.3, 1});
    at.tangent = {1, 0, 0};
    const double specularity = 0.6, anisotropy = 0.8;
    // l = d with λ = 0 is not the centre once λ acts: the damped steps are needed.
    const AnchorSolution isotropic = solveAnchorLight(at, specularity, 0.0);
    EXPECT_GT(anchorAngle(at, specularity, anisotropy, isotropic.light), 10 * kAnchorTolerance);
    const AnchorSolution s = solveAnchorLight(at, specularity, anisotropy);
    EXPECT_TRUE(s.converged);
    EXPECT_GT(s.steps, 0);
    EXPECT_LE(s.steps, kAnchorMaxSteps);
    EXPECT_LT(s.angle, kAnchorTolerance);
    EXPECT_NEAR(std::sqrt(dot(s.light, s.light)), 1.0, 1e-12);
    // The reference puts the centre there: u = 0 up to float acos near 1 (acos(1 - 2 ulp) = 6e-4).
    EXPECT_LT(referenceU(at, specularity, anisotropy, s.light), 1e-3f);
    // Moving the light away from the solution moves the centre off the point.
    const Vec3d off = normalized(Vec3d{s.light[0] + 0.05, s.light[1], s.light[2]});
    EXPECT_GT(referenceU(at, specularity, anisotropy, off), 0.01f);
}

TEST(Anchor, DampedStepsConvergeOnRandomSurfaces) {
    // The SPEC's damped steps converge within 60 steps for |λ| <= 0.7 (20000 random cases
    // took at most 26); stronger anisotropy can make them cycle (the next test).
    std::mt19937 rng(11);
    for (int i = 0; i < 500; ++i) {
        const AnchorSurface at = randomSurface(rng);
        const double alpha = std::uniform_real_distribution<double>(0.05, 1)(rng);
        const double lambda = std::uniform_real_distribution<double>(-0.7, 0.7)(rng);
        const AnchorSolution s = solveAnchorLight(at, alpha, lambda);
        EXPECT_TRUE(s.converged) << "alpha " << alpha << " lambda " << lambda;
        EXPECT_LE(s.steps, kAnchorMaxSteps);
        EXPECT_NEAR(s.angle, anchorAngle(at, alpha, lambda, s.light), 1e-6);
        EXPECT_LT(referenceU(at, alpha, lambda, s.light), 1e-3f);
    }
}

TEST(Anchor, StrongAnisotropyReturnsTheBestLightSeen) {
    // α 0.46, λ -0.9: the damped steps do not settle within 60 (found by the random test
    // above with |λ| up to 0.9); the solver keeps the best l, better than l = d (λ = 0).
    std::mt19937 rng(11);
    int unconverged = 0;
    for (int i = 0; i < 500; ++i) {
        const AnchorSurface at = randomSurface(rng);
        const double alpha = std::uniform_real_distribution<double>(0.05, 1)(rng);
        const double lambda = std::uniform_real_distribution<double>(-0.9, 0.9)(rng);
        const AnchorSolution s = solveAnchorLight(at, alpha, lambda);
        const double start = anchorAngle(at, alpha, lambda, solveAnchorLight(at, alpha, 0.0).light);
        EXPECT_LE(s.angle, start + 1e-6);
        if (!s.converged) {
            ++unconverged;
            EXPECT_GT(std::abs(lambda), 0.8);
            EXPECT_GE(s.angle, kAnchorTolerance);
        }
    }
    EXPECT_GT(unconverged, 0);
    EXPECT_LT(unconverged, 25);
}

TEST(Anchor, AnglesRoundTripWithDirectionFromAngles) {
    for (double az : {-170.0, -90.0, -10.0, 0.0, 35.0, 90.0, 179.0}) {
        for (double el : {-80.0, -30.0, 0.0, 45.0, 89.0}) {
            const auto angles = anglesFromDirection(directionFromAngles(az, el));
            EXPECT_NEAR(angles[0], az, 1e-9);
            EXPECT_NEAR(angles[1], el, 1e-9);
        }
    }
    EXPECT_NEAR(anglesFromDirection({0, 1, 0})[1], 90.0, 1e-12);
    EXPECT_EQ(anglesFromDirection({0, 1, 0})[0], 0.0);
}

FrameContext cameraFrame() {
    FrameContext ctx;
    const Camera cam = orbitCamera(BoundingSphere{{0.5, 1, -0.2}, 2}, OrbitParams{40, 25, std::nullopt}, 1.5);
    ctx.worldToCamera = cam.worldToCamera;
    Mat4d o = identityMatrix();  // a Z-up file turned to Y up, then moved
    o[1][1] = 0;
    o[1][2] = -1;
    o[2][1] = 1;
    o[2][2] = 0;
    o[3] = {0.3, -0.2, 0.1, 1};
    ctx.objectToWorld = o;
    return ctx;
}

TEST(Anchor, LightSpaceConversionInvertsResolveLightDirection) {
    const FrameContext ctx = cameraFrame();
    const Vec3d view = normalized(Vec3d{0.2, 0.7, 0.5});
    for (LightSpace space : {LightSpace::View, LightSpace::World, LightSpace::Object}) {
        Light light;
        light.space = space;
        setLightDirection(light, viewDirectionToLightSpace(view, space, ctx));
        expectNear(resolveLightDirection(light, ctx), view, 1e-12);
        // A light written as angles keeps that form.
        light.direction = AzimuthElevation{Param{10}, Param{20}};
        setLightDirection(light, viewDirectionToLightSpace(view, space, ctx));
        ASSERT_TRUE(std::holds_alternative<AzimuthElevation>(light.direction));
        expectNear(resolveLightDirection(light, ctx), view, 1e-12);
    }
    // A world light turned by --light-orbit converts back through the turn.
    FrameContext turned = ctx;
    turned.worldLightTurnDeg = 75;
    Light world;
    setLightDirection(world, viewDirectionToLightSpace(view, LightSpace::World, turned));
    expectNear(resolveLightDirection(world, turned), view, 1e-12);
    // Without a camera every space is view.
    expectNear(viewDirectionToLightSpace(view, LightSpace::Object, FrameContext{}), view, 0);
}

TEST(Anchor, ObjectViewConversionsRoundTripAndKeepNormalsPerpendicular) {
    FrameContext ctx = cameraFrame();
    Mat4d stretch = identityMatrix();  // a non-uniform scale: normals need the inverse transpose
    stretch[0][0] = 3;
    stretch[2][2] = 0.5;
    ctx.objectToWorld = multiply(stretch, *ctx.objectToWorld);
    const Vec3d p{0.4, -1.2, 2.5};
    expectNear(viewPointToObject(objectPointToView(p, ctx), ctx), p, 1e-12);
    const Vec3d n = normalized(Vec3d{1, 1, 0});
    const Vec3d t = normalized(Vec3d{1, -1, 0.5});  // ⟂ n
    const Vec3d nv = objectNormalToView(n, ctx);
    const Vec3d tv = objectDirectionToView(t, ctx);
    EXPECT_NEAR(dot(nv, tv), 0.0, 1e-12);
    EXPECT_NEAR(dot(nv, nv), 1.0, 1e-12);
    expectNear(viewNormalToObject(nv, ctx), n, 1e-12);
    expectNear(viewDirectionToObject(tv, ctx), t, 1e-12);
    EXPECT_THROW(objectPointToView(p, FrameContext{}), Error);
}

TEST(Anchor, SnapStoresTheAnchorAndTheLightInItsOwnSpace) {
    const FrameContext ctx = cameraFrame();
    Layer layer;
    layer.specularity = 0.7;
    layer.anisotropy = Param{Curve{Driver::Facing, {{0, 0.2}, {1, 0.6}}, Interpolation::Linear}};
    layer.light.direction = AzimuthElevation{Param{Curve{Driver::Time, {{0, 0}, {1, 90}}}}, Param{30}};
    layer.light.space = LightSpace::Object;
    const Vec3d P{0.3, -0.2, -6};
    const Vec3d N = normalized(Vec3d{0.2, 0.3, 1});
    const Vec3d T{1, 0.2, 0};
    const SnapResult snap = snapLight(layer, ctx, P, N, T);
    EXPECT_TRUE(snap.solution.converged);
    ASSERT_TRUE(layer.light.anchor.has_value());
    EXPECT_EQ(*layer.light.anchor, snap.anchor);
    expectNear(objectPointToView(snap.anchor.point, ctx), P, 1e-12);
    ASSERT_TRUE(snap.anchor.normal.has_value());
    expectNear(objectNormalToView(*snap.anchor.normal, ctx), N, 1e-12);
    ASSERT_TRUE(snap.anchor.tangent.has_value());
    // The light keeps its angle form (constants now) and resolves to the solved direction.
    ASSERT_TRUE(std::holds_alternative<AzimuthElevation>(layer.light.direction));
    EXPECT_TRUE(std::get<AzimuthElevation>(layer.light.direction).azimuth.isConstant());
    expectNear(resolveLightDirection(layer.light, ctx), snap.solution.light, 1e-12);
    // λ at the pixel's facing drove the solve: u at the point is 0 for that λ.
    const AnchorSurface at = anchorSurfaceAt(P, N, T, false);
    const double lambda = 0.2 + 0.4 * dot(N, at.view);
    EXPECT_LT(anchorAngle(at, 0.7, lambda, snap.solution.light), kAnchorTolerance);
    EXPECT_THROW(snapLight(layer, FrameContext{}, P, N, T), Error);
}

}  // namespace
}  // namespace primshade
