// SPEC §3b cast shadows in gl::Renderer (shadow maps, src/gl/shadow_pass.cpp) against known
// answers: the analytic outline of a sphere's shadow on a plane (within one pixel at 512²),
// a faceted model against an exact ray cast (except within 1.5 pixels of an edge), a fully
// lit faceted cube bit for bit equal to no shadows (no acne), GL against the C++ engine on
// the same G-buffer, a turntable's frame-to-frame change of the shadow mask against the ray
// cast's (flicker), and many casting layers' lookup against their read-back channels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {
namespace {

using geometry::Mesh;

void append(Mesh& a, const Mesh& b) {
    const auto base = static_cast<std::uint32_t>(a.vertexCount());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
    a.tangents.insert(a.tangents.end(), b.tangents.begin(), b.tangents.end());
    a.curvature.insert(a.curvature.end(), b.curvature.begin(), b.curvature.end());
    for (const std::uint32_t i : b.indices) {
        a.indices.push_back(base + i);
    }
}

// Every triangle its own three vertices with the face normal (a faceted mesh: hard edges).
Mesh faceted(const Mesh& m) {
    Mesh out;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        Vec3d p[3];
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t v = m.indices[3 * t + k];
            p[k] = {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
        }
        const Vec3d n = normalized(cross({p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]},
                                         {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]}));
        for (std::size_t k = 0; k < 3; ++k) {
            out.positions.insert(out.positions.end(), {static_cast<float>(p[k][0]), static_cast<float>(p[k][1]),
                                                       static_cast<float>(p[k][2])});
            out.normals.insert(out.normals.end(),
                               {static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2])});
            out.tangents.insert(out.tangents.end(), {0.0f, 0.0f, 0.0f});
            out.curvature.push_back(0.0f);
            out.indices.push_back(static_cast<std::uint32_t>(out.vertexCount() - 1));
        }
    }
    return out;
}

// A square in the plane y = y0 (normal +Y), half-size h, about (cx, cz).
Mesh floorPlane(double y0, double h, double cx = 0, double cz = 0) {
    Mesh m;
    const auto f = [](double x) { return static_cast<float>(x); };
    m.positions = {f(cx - h), f(y0), f(cz - h), f(cx - h), f(y0), f(cz + h),
                   f(cx + h), f(y0), f(cz + h), f(cx + h), f(y0), f(cz - h)};
    m.normals = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
    m.tangents = {1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0};
    m.curvature = {0, 0, 0, 0};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// An axis-aligned cube of half-size h about c, faceted, outward normals.
Mesh cube(Vec3d c, double h) {
    Mesh m;
    const int faces[6][4][3] = {
        {{1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1}}, {{-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, -1}},
        {{-1, 1, -1}, {-1, 1, 1}, {1, 1, 1}, {1, 1, -1}}, {{-1, -1, 1}, {-1, -1, -1}, {1, -1, -1}, {1, -1, 1}},
        {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, {{1, -1, -1}, {-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}}};
    for (const auto& face : faces) {
        const auto base = static_cast<std::uint32_t>(m.vertexCount());
        for (const auto& v : face) {
            for (int k = 0; k < 3; ++k) {
                m.positions.push_back(static_cast<float>(c[static_cast<std::size_t>(k)] + h * v[k]));
            }
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    // Counter-clockwise from outside: the faces above are written so; faceted() recomputes
    // normals from the winding.
    m.normals.assign(m.positions.size(), 0.0f);
    m.tangents.assign(m.positions.size(), 0.0f);
    m.curvature.assign(m.vertexCount(), 0.0f);
    return faceted(m);
}

Style oneLayer(const std::string& light, const std::string& shadows, const char* profile = R"("falloff": 60)") {
    return parseStyle(std::string(R"({"primshade_style": 1, "base": "#102030", "background": "#ffffff", "layers": [
        {"light": {)") +
                      light + (shadows.empty() ? "" : ", \"shadows\": " + shadows) + "}, " + profile +
                      R"(, "ramp": {"stops": [{"pos": 0, "color": "#ffe0b0"}, {"pos": 1, "color": "#503070"}]}}]})");
}

FrameContext contextOf(const Camera& camera) {
    FrameContext ctx;
    ctx.worldToCamera = camera.worldToCamera;
    ctx.objectToWorld = identityMatrix();
    return ctx;
}

// Whether the ray from p (object space) toward l hits a triangle of m (Möller–Trumbore).
bool rayHits(const Mesh& m, const Vec3d& p, const Vec3d& l) {
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        Vec3d v[3];
        for (std::size_t k = 0; k < 3; ++k) {
            const std::size_t i = m.indices[3 * t + k];
            v[k] = {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]};
        }
        const Vec3d e1{v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
        const Vec3d e2{v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
        const Vec3d q = cross(l, e2);
        const double det = dot(e1, q);
        if (std::abs(det) < 1e-12) {
            continue;
        }
        const Vec3d s{p[0] - v[0][0], p[1] - v[0][1], p[2] - v[0][2]};
        const double u = dot(s, q) / det;
        if (u < 0 || u > 1) {
            continue;
        }
        const Vec3d r = cross(s, e1);
        const double w = dot(l, r) / det;
        if (w < 0 || u + w > 1) {
            continue;
        }
        if (dot(e2, r) / det > 1e-5) {
            return true;
        }
    }
    return false;
}

// The exact hard shadow (SPEC §3b, softness 0) of every covered pixel of g: a ray from the
// pixel's point (object space, lifted 1e-4 along n) toward the light.
std::vector<float> rayCast(const Mesh& m, const image::GBuffer& g, const Mat4d& objectToView, const Vec3d& lView) {
    const Mat4d viewToObject = affineInverse(objectToView);
    const Vec3d l = normalized(transformDirection(lView, viewToObject));
    std::vector<float> s(g.pixelCount(), 0.0f);
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (!image::isCovered(g, i)) {
            continue;
        }
        const Vec3d n = normalized(transformDirection({g.nx[i], g.ny[i], g.nz[i]}, viewToObject));
        Vec3d p = transformPoint({g.px[i], g.py[i], g.pz[i]}, viewToObject);
        for (std::size_t k = 0; k < 3; ++k) {
            p[k] += 1e-4 * n[k];
        }
        s[i] = dot(n, l) <= 0 || rayHits(m, p, l) ? 1.0f : 0.0f;
    }
    return s;
}

// Pixels of `mask` (w x h, values 0/1) within `radius` pixels of a pixel of the other value.
std::vector<bool> nearEdge(const std::vector<float>& mask, const image::GBuffer& g, double radius) {
    const int w = g.width, h = g.height, r = static_cast<int>(std::ceil(radius));
    std::vector<bool> out(mask.size(), false);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t i =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
            for (int dy = -r; dy <= r && !out[i]; ++dy) {
                for (int dx = -r; dx <= r && !out[i]; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (dx * dx + dy * dy > radius * radius || xx < 0 || yy < 0 || xx >= w || yy >= h) {
                        continue;
                    }
                    const std::size_t j =
                        static_cast<std::size_t>(yy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(xx);
                    out[i] = (mask[j] > 0.5f) != (mask[i] > 0.5f) || image::isCovered(g, j) != image::isCovered(g, i);
                }
            }
        }
    }
    return out;
}

// A sphere of radius 0.6 resting 0.5 above the floor y = 0, seen from above at an angle,
// lit by a view light: the shadow on the floor is the sphere's projection along l, so a
// floor point is in shadow exactly where the line toward the light passes within 0.6 of the
// sphere's centre.
TEST(GlShadows, SphereOverPlaneGivesTheAnalyticOutline) {
    constexpr int kSize = 512;
    const Vec3d centre{0.2, 1.1, -0.1};
    constexpr double kR = 0.6;
    Mesh scene = floorPlane(0, 2.5);
    append(scene, test::uvSphere(kR, centre, 96, 48));
    gl::Renderer r(test::glContext());
    r.setMesh(scene);
    OrbitParams p;
    p.azimuthDeg = 15, p.elevationDeg = 55, p.orthographic = true;
    const Camera camera = orbitCamera(BoundingSphere{{0, 0.6, 0}, 2.6}, p, 1.0);
    const Style style = oneLayer(R"("direction": [0.5, 0.9, 0.3], "space": "world")", R"({"softness": 0})");
    const FrameUniforms frame = resolveFrame(style, contextOf(camera));
    r.renderGBuffer(camera, identityMatrix(), kSize, kSize, CurvatureSource::Object, 1);
    r.renderShadows(frame);
    const image::GBuffer g = r.readBackGBuffer();
    ASSERT_NE(g.shadow(0), nullptr);
    const std::vector<float>& s = *g.shadow(0);
    const Vec3d l = normalized({0.5, 0.9, 0.3});
    const double pixel = camera.orthoHeight / kSize;  // world units per pixel on the view plane
    const Mat4d viewToWorld = affineInverse(camera.worldToCamera);
    // In shadow: the floor point's line toward the light passes within kR of the centre.
    const auto analytic = [&](const Vec3d& q) {
        const Vec3d d{centre[0] - q[0], centre[1] - q[1], centre[2] - q[2]};
        const double t = dot(d, l);
        const double dist2 = dot(d, d) - t * t;
        return t > 0 && dist2 < kR * kR;
    };
    int floorPixels = 0, shadowed = 0, wrong = 0, wrongFar = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!image::isCovered(g, i)) {
            continue;
        }
        const Vec3d q = transformPoint({g.px[i], g.py[i], g.pz[i]}, viewToWorld);
        if (std::abs(q[1]) > 1e-3) {
            continue;  // the sphere
        }
        ++floorPixels;
        const bool want = analytic(q);
        shadowed += want ? 1 : 0;
        if ((s[i] >= 0.5f) == want) {
            continue;
        }
        ++wrong;
        // Allowed within one pixel of the outline: some floor point within one pixel (in the
        // image) of this one is on the other side. The image's pixel grid seen on the floor:
        // the view's x and y axes projected onto y = 0 along the view direction.
        bool edge = false;
        const Vec3d vx = transformDirection({1, 0, 0}, viewToWorld), vy = transformDirection({0, 1, 0}, viewToWorld);
        const Vec3d vz = transformDirection({0, 0, 1}, viewToWorld);
        for (int k = 0; k < 32 && !edge; ++k) {
            const double a = 2 * std::numbers::pi * k / 32;
            Vec3d o{pixel * (std::cos(a) * vx[0] + std::sin(a) * vy[0]),
                    pixel * (std::cos(a) * vx[1] + std::sin(a) * vy[1]),
                    pixel * (std::cos(a) * vx[2] + std::sin(a) * vy[2])};
            const double back = o[1] / vz[1];  // slide along the view ray back onto the floor
            const Vec3d q2{q[0] + o[0] - back * vz[0], 0.0, q[2] + o[2] - back * vz[2]};
            edge = analytic(q2) != want;
        }
        wrongFar += edge ? 0 : 1;
    }
    std::printf("floor %d pixels, %d in the analytic shadow, %d differ (all within one pixel of the outline: %s)\n",
                floorPixels, shadowed, wrong, wrongFar == 0 ? "yes" : "no");
    EXPECT_GT(shadowed, 3000);
    EXPECT_EQ(wrongFar, 0);
}

// A convex faceted cube: nothing casts on a face that sees the light, so its s is exactly 0
// (no acne, also at grazing light), and the image equals the one without shadows bit for
// bit (faces away from the light are in shadow, but a Lambert layer is 0 there anyway).
TEST(GlShadows, FullyLitFacetedCubeEqualsNoShadowsBitForBit) {
    constexpr int kW = 320, kH = 240;
    gl::Renderer r(test::glContext());
    r.setMesh(cube({0, 0, 0}, 0.8));
    OrbitParams p;
    p.azimuthDeg = 35, p.elevationDeg = 25;
    const Camera camera = orbitCamera(BoundingSphere{{0, 0, 0}, 1.4}, p, static_cast<double>(kW) / kH);
    // Light nearly along the +X face (n.l = 0.1 on it: grazing) and over the top.
    for (const char* light : {R"("direction": [0.1, 0.7, 0.705], "space": "world")",
                              R"("direction": [0.6, 0.5, 0.62], "space": "world")"}) {
        for (const char* shadows : {R"({"softness": 0})", R"({"softness": 6})"}) {
            SCOPED_TRACE(std::string(light) + " " + shadows);
            const FrameUniforms lit = resolveFrame(oneLayer(light, ""), contextOf(camera));
            const FrameUniforms cast = resolveFrame(oneLayer(light, shadows), contextOf(camera));
            r.renderGBuffer(camera, identityMatrix(), kW, kH, CurvatureSource::Object, 4);
            const image::ImageF want = r.shade(lit, true);
            const image::ImageF got = r.shade(cast, true);
            const image::GBuffer g = r.readBackGBuffer();
            ASSERT_NE(g.shadow(0), nullptr);
            const Vec3d l{cast.layers[0].light[0], cast.layers[0].light[1], cast.layers[0].light[2]};
            int litPixels = 0, acne = 0;
            for (std::size_t i = 0; i < g.pixelCount(); ++i) {
                if (image::isCovered(g, i) && g.nx[i] * l[0] + g.ny[i] * l[1] + g.nz[i] * l[2] > 0.05) {
                    ++litPixels;
                    acne += (*g.shadow(0))[i] != 0.0f ? 1 : 0;
                }
            }
            EXPECT_GT(litPixels, 2000);
            EXPECT_EQ(acne, 0);
            ASSERT_EQ(got.data.size(), want.data.size());
            EXPECT_EQ(std::memcmp(got.data.data(), want.data.data(), got.data.size() * sizeof(float)), 0);
        }
    }
}

// The faceted scene of the flicker test: a faceted low sphere and a cube on a floor.
Mesh facetedScene() {
    Mesh scene = floorPlane(0, 2.2);
    append(scene, faceted(test::uvSphere(0.55, {-0.5, 0.56, 0.2}, 10, 6)));
    append(scene, cube({0.7, 0.4, -0.3}, 0.4));
    return scene;
}

// The faceted scene's camera: elevation 40° at `azimuthDeg`, square images.
Camera facetedCamera(double azimuthDeg) {
    OrbitParams p;
    p.azimuthDeg = azimuthDeg, p.elevationDeg = 40;
    return orbitCamera(BoundingSphere{{0, 0.3, 0}, 2.3}, p, 1.0);
}

// The faceted scene in a renderer of its own, seen from azimuth 20°.
struct FacetedView {
    Mesh scene = facetedScene();
    gl::Renderer renderer{test::glContext()};
    Camera camera = facetedCamera(20);
    FacetedView() { renderer.setMesh(scene); }
};

// GL's hard shadows of a faceted scene against the exact ray cast: every covered pixel
// agrees except within 1.5 pixels of an edge of the ray-cast shadow (SPEC §3b).
TEST(GlShadows, FacetedSceneAgreesWithARayCast) {
    constexpr int kSize = 200;
    FacetedView view;
    gl::Renderer& r = view.renderer;
    const Mesh& scene = view.scene;
    const Camera& camera = view.camera;
    const Style style = oneLayer(R"("direction": [-0.6, 0.8, 0.4], "space": "world")", R"({"softness": 0})");
    const FrameUniforms frame = resolveFrame(style, contextOf(camera));
    r.renderGBuffer(camera, identityMatrix(), kSize, kSize, CurvatureSource::Object, 1);
    r.renderShadows(frame);
    const image::GBuffer g = r.readBackGBuffer();
    const Vec3d l{frame.layers[0].light[0], frame.layers[0].light[1], frame.layers[0].light[2]};
    const std::vector<float> exact = rayCast(scene, g, camera.worldToCamera, l);
    const std::vector<bool> edge = nearEdge(exact, g, 1.5);
    int covered = 0, inShadow = 0, wrong = 0;
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        if (!image::isCovered(g, i)) {
            continue;
        }
        ++covered;
        inShadow += exact[i] > 0.5f ? 1 : 0;
        if (((*g.shadow(0))[i] >= 0.5f) != (exact[i] > 0.5f) && !edge[i]) {
            ++wrong;
            if (wrong < 15) {
                std::printf("  pixel (%zu, %zu): GL %.3f, exact %.0f, n.l %.3f, P (%.3f %.3f %.3f)\n", i % kSize,
                            i / kSize, (*g.shadow(0))[i], exact[i], g.nx[i] * l[0] + g.ny[i] * l[1] + g.nz[i] * l[2],
                            g.px[i], g.py[i], g.pz[i]);
            }
        }
    }
    std::printf("covered %d, ray-cast shadow %d, disagree off the edges %d\n", covered, inShadow, wrong);
    EXPECT_GT(inShadow, 1000);
    EXPECT_EQ(wrong, 0);
}

// Flicker on a turntable: the camera orbits the faceted scene 1.5° per frame. The mean
// absolute change of the shadow mask s between frames (over pixels covered in both) is
// compared with the ray cast's on the same G-buffers, for a light fixed in the scene (the
// shadows stay on the model: the maps are the same every frame) and a light turning with
// the camera (the shadows move over the model: maps rendered again every frame). Crawling
// or popping edges would make GL's change larger than the exact one.
TEST(GlShadows, TurntableFlickerStaysAtTheRayCastsChange) {
    constexpr int kSize = 160, kFrames = 12;
    FacetedView view;  // its camera turned per frame below
    gl::Renderer& r = view.renderer;
    const Mesh& scene = view.scene;
    for (const char* light :
         {R"("direction": [-0.6, 0.8, 0.4], "space": "world")", R"("direction": [-0.5, 0.6, 0.6], "space": "view")"}) {
        const Style style = oneLayer(light, R"({"softness": 0})");
        double glChange = 0, exactChange = 0;
        std::vector<float> prevGl, prevExact;
        std::vector<bool> prevCovered;
        for (int f = 0; f < kFrames; ++f) {
            const Camera camera = facetedCamera(20 + 1.5 * f);
            const FrameUniforms frame = resolveFrame(style, contextOf(camera));
            r.renderGBuffer(camera, identityMatrix(), kSize, kSize, CurvatureSource::Object, 1);
            r.renderShadows(frame);
            const image::GBuffer g = r.readBackGBuffer();
            const Vec3d l{frame.layers[0].light[0], frame.layers[0].light[1], frame.layers[0].light[2]};
            const std::vector<float> exact = rayCast(scene, g, camera.worldToCamera, l);
            std::vector<bool> covered(g.pixelCount());
            for (std::size_t i = 0; i < covered.size(); ++i) {
                covered[i] = image::isCovered(g, i);
            }
            if (f > 0) {
                double a = 0, b = 0;
                int n = 0;
                for (std::size_t i = 0; i < covered.size(); ++i) {
                    if (covered[i] && prevCovered[i]) {
                        a += std::abs((*g.shadow(0))[i] - prevGl[i]);
                        b += std::abs(exact[i] - prevExact[i]);
                        ++n;
                    }
                }
                glChange += a / n / (kFrames - 1);
                exactChange += b / n / (kFrames - 1);
            }
            prevGl = *g.shadow(0), prevExact = exact, prevCovered = covered;
        }
        std::printf("%s: mean |change of s| per frame: GL %.5f, ray cast %.5f (ratio %.3f)\n", light, glChange,
                    exactChange, glChange / exactChange);
        EXPECT_GT(exactChange, 0.001);
        EXPECT_LT(glChange, 1.2 * exactChange) << light;
    }
}

// GL's shading pass and the C++ engine on the same G-buffer with its shadow planes: after
// renderGBuffer (the shadow pass's own amounts) and after setGBuffer (the planes uploaded),
// within the parity tolerance of tests/gl/shading_test.cpp.
TEST(GlShadows, GlMatchesCppOnTheSameGBuffer) {
    constexpr int kSize = 200;
    FacetedView view;
    gl::Renderer& r = view.renderer;
    const Camera& camera = view.camera;
    const Style style = parseStyle(R"({"primshade_style": 1, "base": "#203040", "layers": [
        {"light": {"direction": [-0.6, 0.8, 0.4], "space": "world", "shadows": {"softness": 0}},
         "cutoff": 90, "falloff": 90, "ramp": {"stops": [{"pos": 0, "color": "#ffd080"}, {"pos": 0.5, "color": "#c08040"}],
         "interpolation": "constant"}},
        {"blend": "add", "opacity": 0.6, "light": {"direction": [0.7, 0.5, 0.5], "space": "world",
         "shadows": {"softness": 8, "strength": 0.7}}, "ramp": {"stops": [{"pos": 0, "color": "#4060a0"}]}}]})");
    const FrameUniforms frame = resolveFrame(style, contextOf(camera));
    r.renderGBuffer(camera, identityMatrix(), kSize, kSize, CurvatureSource::Object, 4);
    const image::ImageF glRendered = r.shade(frame, true);
    const image::GBuffer g = r.readBackGBuffer();
    ASSERT_EQ(g.shadows.size(), 2u);
    const image::ImageF cpu = cpu::shade(g, frame, {false, 0, true}).color;
    r.setGBuffer(g);
    const image::ImageF glSet = r.shade(frame, true);
    for (const auto* got : {&glRendered, &glSet}) {
        const test::ImageDiff d = test::compareImages(*got, cpu, 8.0 / 255);
        std::printf("GL vs C++: mean %.3g/255, over 8/255 %.3g%%, max %.3g/255\n", d.meanAbs * 255,
                    d.fractionOver * 100, d.maxAbs * 255);
        EXPECT_LE(d.meanAbs, 1.0 / 255);
        EXPECT_LE(d.fractionOver, 0.005);
    }
    // The shadows change the picture (the test would pass without them otherwise).
    const FrameUniforms litFrame = resolveFrame(parseStyle(serializeStyle([&] {
                                                    Style s = style;
                                                    for (Layer& layer : s.layers) {
                                                        layer.light.shadows.reset();
                                                    }
                                                    return s;
                                                }())),
                                                contextOf(camera));
    const test::ImageDiff change = test::compareImages(cpu::shade(g, litFrame, {false, 0, true}).color, cpu, 8.0 / 255);
    EXPECT_GT(change.fractionOver, 0.05);
}

// A style of `count` casting layers over the faceted scene, each its own light (every third
// one soft) but layers 2k and 2k + 1 sharing a direction (one map): the shading pass's own
// lookup (up to 16 casting layers), the amounts resolved first (more), and the S<i> read back
// four to an RGBA target all give the same pixels as shading those S<i> as an external
// G-buffer's.
FrameUniforms manyCastingLayers(int count, const Camera& camera) {
    std::string layers;
    for (int i = 0; i < count; ++i) {
        const double a = 0.6 * (i / 2);
        layers += std::string(i == 0 ? "" : ",") + R"({"blend": "add", "opacity": 0.1, "light": {"direction": [)" +
                  std::to_string(std::cos(a)) + ", 0.8, " + std::to_string(std::sin(a)) +
                  R"(], "space": "world", "shadows": {"softness": )" + (i % 3 == 2 ? "8" : "0") +
                  R"(}}, "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}]}})";
    }
    return resolveFrame(parseStyle(R"({"primshade_style": 1, "base": "#000000", "layers": [)" + layers + "]}"),
                        contextOf(camera));
}

TEST(GlShadows, ManyCastingLayersLookUpAsTheirReadBackChannelsShade) {
    constexpr int kSize = 96;
    FacetedView view;
    gl::Renderer& r = view.renderer;
    for (const int count : {6, 17}) {
        SCOPED_TRACE(count);
        const FrameUniforms frame = manyCastingLayers(count, view.camera);
        r.renderGBuffer(view.camera, identityMatrix(), kSize, kSize, CurvatureSource::Object, 1);
        const image::ImageF looked = r.shade(frame, false);
        const image::GBuffer g = r.readBackGBuffer();
        ASSERT_EQ(g.shadows.size(), static_cast<std::size_t>(count));
        double sum = 0;
        for (const float v : *g.shadow(0)) {
            sum += v;
        }
        EXPECT_GT(sum, 100.0);                  // the scene shadows itself
        EXPECT_EQ(*g.shadow(0), *g.shadow(1));  // one light, one map, the same s
        EXPECT_NE(*g.shadow(0), *g.shadow(2));
        r.setGBuffer(g);
        const image::ImageF read = r.shade(frame, false);
        const test::ImageDiff d = test::compareImages(looked, read, 1.0 / 255);
        EXPECT_LE(d.maxAbs, 1e-5) << "mean " << d.meanAbs;
    }
}

}  // namespace
}  // namespace primshade
