// The G-buffer pass on an analytic scene (a UV sphere under an orbit camera) and the
// screen-curvature pass against cpu::screenCurvature.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "gl_test_support.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {
namespace {

constexpr int kW = 160, kH = 120;
constexpr double kRadius = 0.5;
const Vec3d kCenterWorld{0.7, 0.45, 0.0};  // off-centre: up and to the right

struct Scene {
    Camera camera;
    Mat4d objectToWorld = identityMatrix();
};

// Camera on +Z looking at the origin (x right = world +X, y up = world +Y); the sphere
// sits at kCenterWorld, the object space sphere at the origin.
Scene makeScene(bool orthographic = false) {
    Scene s;
    OrbitParams p;
    p.azimuthDeg = 0;
    p.elevationDeg = 0;
    p.fovYDeg = 40;
    p.orthographic = orthographic;
    s.camera = orbitCamera(BoundingSphere{{0, 0, 0}, 1.5}, p, static_cast<double>(kW) / kH);
    s.objectToWorld[3][0] = kCenterWorld[0];
    s.objectToWorld[3][1] = kCenterWorld[1];
    s.objectToWorld[3][2] = kCenterWorld[2];
    return s;
}

// The view ray through the centre of pixel (x, y), row 0 at the top (perspective).
Vec3d pixelRay(const Camera& cam, int x, int y) {
    const double t = std::tan(cam.fovY / 2);
    const double ndcX = 2.0 * (x + 0.5) / kW - 1.0, ndcY = 1.0 - 2.0 * (y + 0.5) / kH;
    return normalized({ndcX * t * cam.aspect, ndcY * t, -1.0});
}

image::GBuffer renderSphere(gl::Renderer& r, const Scene& s, CurvatureSource source) {
    r.setMesh(test::uvSphere(kRadius, {0, 0, 0}, 128, 64));
    r.renderGBuffer(s.camera, s.objectToWorld, kW, kH, source);
    return r.readBackGBuffer();
}

TEST(GlGBuffer, SphereMatchesRaySphereIntersection) {
    gl::Renderer r(test::glContext());
    const Scene s = makeScene();
    const image::GBuffer g = renderSphere(r, s, CurvatureSource::Object);
    ASSERT_EQ(g.width, kW);
    ASSERT_EQ(g.height, kH);
    ASSERT_TRUE(g.worldToCamera && g.objectToWorld && g.projection && g.depthRange);
    EXPECT_EQ(*g.projection, Projection::Perspective);

    const Vec3d c = transformPoint(kCenterWorld, s.camera.worldToCamera);  // view space
    // The mesh is inscribed in the sphere: its radial gap is at most r (1 - cos(π/64)).
    const double gap = kRadius * (1 - std::cos(std::numbers::pi / 64));
    int covered = 0, checked = 0;
    double sumX = 0, sumY = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * kW + static_cast<std::size_t>(x);
            const Vec3d d = pixelRay(s.camera, x, y);
            const double b = dot(d, c);
            const double dist2 = dot(c, c) - b * b;  // squared distance of the ray to the centre
            const bool hitsSphere = dist2 < kRadius * kRadius;
            const bool clearlyInside = dist2 < (kRadius - 4 * gap) * (kRadius - 4 * gap) * 0.98;
            if (!hitsSphere) {
                EXPECT_EQ(g.a[i], 0.0f) << x << "," << y;
                continue;
            }
            if (clearlyInside) {
                EXPECT_EQ(g.a[i], 1.0f) << x << "," << y;
            }
            if (g.a[i] == 0.0f) {
                continue;
            }
            ++covered;
            sumX += x, sumY += y;
            const Vec3d N{g.nx[i], g.ny[i], g.nz[i]};
            const Vec3d P{g.px[i], g.py[i], g.pz[i]};
            EXPECT_NEAR(std::sqrt(dot(N, N)), 1.0, 1e-5);
            const Vec3d v = normalized({-P[0], -P[1], -P[2]});
            EXPECT_GT(dot(N, v), -1e-3) << "normal faces away at " << x << "," << y;
            // P on the view ray.
            const Vec3d pd = normalized(P);
            EXPECT_GT(dot(pd, d), 1.0 - 1e-9) << x << "," << y;
            if (dot(N, v) > 0.2) {
                ++checked;
                const double tHit = b - std::sqrt(kRadius * kRadius - dist2);
                const Vec3d hit{tHit * d[0], tHit * d[1], tHit * d[2]};
                const double err = std::sqrt((P[0] - hit[0]) * (P[0] - hit[0]) + (P[1] - hit[1]) * (P[1] - hit[1]) +
                                             (P[2] - hit[2]) * (P[2] - hit[2]));
                EXPECT_LT(err, 6 * gap) << x << "," << y;  // gap / (n.v) along the ray
                const Vec3d nTrue = normalized({hit[0] - c[0], hit[1] - c[1], hit[2] - c[2]});
                EXPECT_GT(dot(N, nTrue), std::cos(0.02)) << x << "," << y;
                EXPECT_NEAR(g.k[i], 1.0f, 1e-6);
                // Tangent: unit, perpendicular to the normal.
                const Vec3d T{g.tx[i], g.ty[i], g.tz[i]};
                EXPECT_NEAR(std::sqrt(dot(T, T)), 1.0, 1e-5);
                EXPECT_LT(std::abs(dot(T, N)), 0.05);
            }
        }
    }
    // About 960 pixels: the auto-fit margin (the sphere spans 1/1.1 of the frame) took ~17%.
    EXPECT_GT(covered, 900);
    EXPECT_GT(checked, 850);
    // Row 0 is the top: the sphere is up and to the right of the image centre.
    EXPECT_GT(sumX / covered, kW / 2.0 + 10);
    EXPECT_LT(sumY / covered, kH / 2.0 - 10);
    // The depth range holds the covered pixels' view depths.
    const Vec3d cv = c;
    EXPECT_NEAR((*g.depthRange)[0], -cv[2] - kRadius, 0.02);
    EXPECT_NEAR((*g.depthRange)[1], -cv[2], 0.05);  // the silhouette is at about the centre's depth
}

TEST(GlGBuffer, OrthographicGivesParallelView) {
    gl::Renderer r(test::glContext());
    const Scene s = makeScene(true);
    const image::GBuffer g = renderSphere(r, s, CurvatureSource::Object);
    EXPECT_EQ(*g.projection, Projection::Orthographic);
    int covered = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (g.a[i] > 0) {
            ++covered;
            EXPECT_GT(g.nz[i], -1e-3);  // facing v = (0,0,1)
        }
    }
    EXPECT_GT(covered, 1000);
}

TEST(GlGBuffer, BackFacesFlipTheirNormal) {
    gl::Renderer r(test::glContext());
    const Scene s = makeScene();
    // Two quads in the plane z = 0.2 (world), normals (0,0,1): the left one wound
    // counter-clockwise as seen from the camera (front), the right one clockwise (back).
    geometry::Mesh m;
    const auto vertex = [&m](float x, float y) {
        m.positions.insert(m.positions.end(), {x, y, 0.2f});
        m.normals.insert(m.normals.end(), {0, 0, 1});
        m.tangents.insert(m.tangents.end(), {1, 0, 0});
        m.curvature.push_back(0);
    };
    vertex(-1.2f, -0.5f), vertex(-0.2f, -0.5f), vertex(-0.2f, 0.5f), vertex(-1.2f, 0.5f);  // front
    vertex(0.2f, -0.5f), vertex(1.2f, -0.5f), vertex(1.2f, 0.5f), vertex(0.2f, 0.5f);      // back
    m.indices = {0, 1, 2, 0, 2, 3, 4, 6, 5, 4, 7, 6};
    r.setMesh(m);
    r.renderGBuffer(s.camera, identityMatrix(), kW, kH, CurvatureSource::Object);
    const image::GBuffer g = r.readBackGBuffer();
    const std::size_t row = kH / 2;
    const std::size_t left = row * kW + kW / 4, right = row * kW + 3 * kW / 4;
    ASSERT_EQ(g.a[left], 1.0f);
    ASSERT_EQ(g.a[right], 1.0f);
    EXPECT_NEAR(g.nz[left], 1.0f, 1e-5);
    EXPECT_NEAR(g.nz[right], -1.0f, 1e-5);  // back face: the normal is flipped toward -Z

    // Seen from behind (camera on -Z) the roles swap: the left quad is the back face now.
    OrbitParams p;
    p.azimuthDeg = 180;
    p.elevationDeg = 0;
    const Camera behind = orbitCamera(BoundingSphere{{0, 0, 0}, 1.5}, p, static_cast<double>(kW) / kH);
    r.renderGBuffer(behind, identityMatrix(), kW, kH, CurvatureSource::Object);
    const image::GBuffer h = r.readBackGBuffer();
    // From behind, the world-left quad is on the image's right; its view-space normal is
    // world (0,0,1) -> view (0,0,-1), flipped to +1.
    EXPECT_NEAR(h.nz[row * kW + 3 * kW / 4], 1.0f, 1e-5);
    EXPECT_NEAR(h.nz[row * kW + kW / 4], -1.0f, 1e-5);
}

TEST(GlGBuffer, MirroringTransformKeepsOutwardNormals) {
    gl::Renderer r(test::glContext());
    Scene s = makeScene();
    s.objectToWorld[0][0] = -1;  // mirror x: windings flip, normals stay outward
    const image::GBuffer g = renderSphere(r, s, CurvatureSource::Object);
    int covered = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (g.a[i] > 0) {
            ++covered;
            const Vec3d v = normalized({-g.px[i], -g.py[i], -g.pz[i]});
            EXPECT_GT(g.nx[i] * v[0] + g.ny[i] * v[1] + g.nz[i] * v[2], -1e-3);
        }
    }
    EXPECT_GT(covered, 900);  // about 960 with the auto-fit margin
}

// Tolerance: |GL - CPU| <= 1e-3 + 1e-4 |CPU| per pixel. Both read the same normals (the
// read-back N is the decoded octahedral N the GL pass used); they differ only by float
// rounding of the renormalisation and of the slopes.
TEST(GlGBuffer, ScreenCurvatureMatchesCpu) {
    // Both G-buffers from the GL pass (a screen-κ frame always is; the object-κ one would be
    // computed on the CPU on llvmpipe, software_gbuffer.hpp, whose normals differ from the
    // GL pass's in the last digits, which κ_s's differences amplify beyond this bar).
    const test::ScopedEnv glPass("PRIMSHADE_GL_GBUFFER", "gl");
    gl::Renderer r(test::glContext());
    for (bool ortho : {false, true}) {
        const Scene s = makeScene(ortho);
        const image::GBuffer g = renderSphere(r, s, CurvatureSource::Object);
        const std::vector<float> expected = cpu::screenCurvature(g);
        r.renderGBuffer(s.camera, s.objectToWorld, kW, kH, CurvatureSource::Screen);
        const image::GBuffer gs = r.readBackGBuffer();
        int bad = 0, covered = 0;
        double sum = 0;
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            if (!(g.a[i] > 0)) {
                EXPECT_EQ(gs.k[i], 0.0f);
                continue;
            }
            ++covered;
            sum += gs.k[i];
            if (!(std::abs(gs.k[i] - expected[i]) <= 1e-3 + 1e-4 * std::abs(expected[i]))) {
                if (++bad < 10) {
                    ADD_FAILURE() << "pixel " << i % kW << "," << i / kW << ": GL " << gs.k[i] << " CPU "
                                  << expected[i];
                }
            }
        }
        EXPECT_EQ(bad, 0) << (ortho ? "orthographic" : "perspective");
        EXPECT_GT(sum / covered, 0.1);  // a sphere is convex
    }
}

// Anti-aliased coverage (renderGBuffer with 4 coverage samples) on a square whose edges and
// corner fall inside pixels: an orthographic camera with one world unit per pixel, the
// square covering window x, y < 8.4 of a 16 x 16 image (GL rows, row 0 at the bottom).
TEST(GlGBuffer, CoverageSamplesGiveFractionalAAndRimAttributes) {
    gl::Renderer r(test::glContext());
    constexpr int kSize = 16;
    geometry::Mesh square;
    const float lo = -20.0f, hi = 8.4f - kSize / 2.0f, z = -5.0f;  // window = world + 8
    square.positions = {lo, lo, z, hi, lo, z, hi, hi, z, lo, hi, z};
    square.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    square.indices = {0, 1, 2, 0, 2, 3};
    r.setMesh(square);
    Camera cam;
    cam.projection = Projection::Orthographic;
    cam.orthoHeight = kSize;
    cam.aspect = 1;
    for (const int samples : {1, 4}) {
        r.renderGBuffer(cam, identityMatrix(), kSize, kSize, CurvatureSource::Object, samples);
        const image::GBuffer g = r.readBackGBuffer();
        // Window pixel (x, y) (GL rows) in the G-buffer's rows (row 0 at the top).
        const auto at = [&](int x, int y) {
            return static_cast<std::size_t>(kSize - 1 - y) * kSize + static_cast<std::size_t>(x);
        };
        std::printf("%d samples: A edge %.3f, corner %.3f\n", samples, g.a[at(8, 3)], g.a[at(8, 8)]);
        for (int y = 0; y < kSize; ++y) {
            for (int x = 0; x < kSize; ++x) {
                const float a = g.a[at(x, y)];
                SCOPED_TRACE(::testing::Message() << samples << " samples, pixel " << x << "," << y);
                if (x < 8 && y < 8) {
                    EXPECT_EQ(a, 1.0f);  // inside
                    EXPECT_NEAR(g.px[at(x, y)], static_cast<float>(x) + 0.5f - kSize / 2.0f, 1e-4);
                } else if (x > 8 || y > 8 || samples == 1) {
                    EXPECT_EQ(a, 0.0f);  // outside, or the rim with hard edges
                } else if (x == 8 && y == 8) {
                    // The corner: a few samples (the standard pattern's (0.375, 0.125): 1/4),
                    // fewer than on an edge; no edge neighbour is covered: the corner one's.
                    EXPECT_GT(a, 0.0f);
                    EXPECT_LT(a, 0.5f);
                    EXPECT_EQ(g.px[at(x, y)], g.px[at(7, 7)]);
                    EXPECT_EQ(g.py[at(x, y)], g.py[at(7, 7)]);
                } else {
                    // An edge 0.4 pixel into the pixel: 0.5 with the standard pattern; the
                    // attributes of the covered edge neighbour (left or below).
                    EXPECT_GT(a, 0.0f);
                    EXPECT_LT(a, 1.0f);
                    const std::size_t from = x == 8 ? at(7, y) : at(x, 7);
                    EXPECT_EQ(g.px[at(x, y)], g.px[from]);
                    EXPECT_EQ(g.py[at(x, y)], g.py[from]);
                    EXPECT_EQ(g.nz[at(x, y)], 1.0f);
                }
            }
        }
    }
}

}  // namespace
}  // namespace primshade
