// primshade::lines without GL: known answers on meshes whose depth image is ray cast here
// (the G-buffer's depth, exactly): a cube's visible silhouette and creases and nothing of
// its hidden edges, a sphere's silhouette circle, width and taper measured on the drawn
// image, the SVG read back, and the mesh's edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <regex>
#include <string>
#include <vector>

#include "lines_support.hpp"
#include "primshade/core/camera.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade {
namespace {

using lines::Stroke;
using namespace linetest;  // NOLINT(google-build-using-namespace): the test helpers

struct CubeEdge {
    Vec3d a, b;
    bool visible;  // from az 30, el 20: the faces +x, +y, +z are seen
    bool outline;  // on the silhouette
};

std::vector<CubeEdge> cubeEdges() {
    std::vector<CubeEdge> edges;
    for (int axis = 0; axis < 3; ++axis) {
        for (int s1 : {-1, 1}) {
            for (int s2 : {-1, 1}) {
                Vec3d a{}, b{};
                const int o1 = (axis + 1) % 3, o2 = (axis + 2) % 3;
                a[axis] = -1, b[axis] = 1;
                a[o1] = b[o1] = s1;
                a[o2] = b[o2] = s2;
                // An edge is seen when one of its two faces (+o1 side s1, +o2 side s2) is seen.
                const int seen = (s1 > 0 ? 1 : 0) + (s2 > 0 ? 1 : 0);
                edges.push_back({a, b, seen >= 1, seen == 1});
            }
        }
    }
    return edges;
}

TEST(LineEdges, ACubeHasEighteenEdgesAndTwelveCreases) {
    const geometry::Mesh m = cube();
    const lines::EdgeMesh e = lines::buildEdgeMesh(m);
    EXPECT_EQ(e.positions.size(), 8u);  // welded across the faces' split corners
    EXPECT_EQ(e.edges.size(), 18u);     // 12 cube edges + 6 face diagonals
    int creases = 0;
    for (const auto& edge : e.edges) {
        ASSERT_GE(edge.f[1], 0) << "a closed cube has no border";
        const double c =
            dot(e.faceNormals[static_cast<std::size_t>(edge.f[0])], e.faceNormals[static_cast<std::size_t>(edge.f[1])]);
        creases += std::fabs(c) < 1e-9 ? 1 : 0;
        EXPECT_TRUE(std::fabs(c) < 1e-9 || std::fabs(c - 1) < 1e-9);
    }
    EXPECT_EQ(creases, 12);
}

TEST(LineEdges, MaterialIdsMarkTheEdgesBetweenMaterials) {
    geometry::Mesh m = cube();
    m.materialIds.assign(m.vertexCount(), 0);
    for (int i = 0; i < 4; ++i) {
        m.materialIds[static_cast<std::size_t>(i)] = 1;  // the +x face
    }
    const lines::EdgeMesh e = lines::buildEdgeMesh(m);
    ASSERT_EQ(e.faceMaterial.size(), 12u);
    int between = 0;
    for (const auto& edge : e.edges) {
        between +=
            e.faceMaterial[static_cast<std::size_t>(edge.f[0])] != e.faceMaterial[static_cast<std::size_t>(edge.f[1])]
                ? 1
                : 0;
    }
    EXPECT_EQ(between, 4);  // the +x face's rim
    EXPECT_TRUE(lines::buildEdgeMesh(cube()).faceMaterial.empty());
}

// Every visible cube edge is drawn within 1 px of its projection, every stroke point lies
// within 1 px of a visible edge, and the three hidden edges are absent.
void expectCubeLines(const std::string& kinds, bool outlineOnly) {
    const geometry::Mesh m = cube();
    const Scene s = sceneFor(m, 30, 20, 240, 180);
    const lines::DepthImage depth = rayCastDepth(m, s);
    const Style style = styleWithLines(R"({"kinds": )" + kinds + R"(, "width": 2})");
    const std::vector<Stroke> strokes = lines::extractStrokes(style, lines::buildEdgeMesh(m), s.view(), depth);
    ASSERT_FALSE(strokes.empty());
    int checkedVisible = 0, checkedHidden = 0;
    for (const CubeEdge& edge : cubeEdges()) {
        const auto a = s.project(edge.a), b = s.project(edge.b);
        const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
        const bool drawn = edge.visible && (!outlineOnly || edge.outline);
        for (double d = 3; d <= length - 3; d += 1) {
            const double t = d / length;
            const double x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
            if (drawn) {
                EXPECT_LE(distanceToStrokes(strokes, x, y), 1.0) << "visible edge missing at " << x << "," << y;
                ++checkedVisible;
            } else if (!edge.visible) {
                // Away from the drawn edges it crosses in the image, nothing is near it.
                bool nearDrawn = false;
                for (const CubeEdge& other : cubeEdges()) {
                    if (other.visible && (!outlineOnly || other.outline) &&
                        distanceToSegment(x, y, s.project(other.a), s.project(other.b)) < 4) {
                        nearDrawn = true;
                    }
                }
                if (!nearDrawn) {
                    EXPECT_GT(distanceToStrokes(strokes, x, y), 3.0) << "hidden edge drawn at " << x << "," << y;
                    ++checkedHidden;
                }
            }
        }
    }
    EXPECT_GT(checkedVisible, 300);
    EXPECT_GT(checkedHidden, 60);
    for (const Stroke& stroke : strokes) {
        for (const auto& p : stroke.points) {
            double best = std::numeric_limits<double>::infinity();
            for (const CubeEdge& edge : cubeEdges()) {
                if (edge.visible && (!outlineOnly || edge.outline)) {
                    best = std::min(best, distanceToSegment(p.x, p.y, s.project(edge.a), s.project(edge.b)));
                }
            }
            EXPECT_LE(best, 1.0) << "a stroke point off every visible edge: " << p.x << "," << p.y;
        }
    }
}

TEST(Lines, CubeDrawsItsVisibleCreasesAndNoHiddenEdge) { expectCubeLines(R"(["silhouette", "crease"])", false); }

TEST(Lines, CubeSilhouetteIsItsOutline) { expectCubeLines(R"(["silhouette"])", true); }

TEST(Lines, SphereSilhouetteIsACircleOfTheProjectedRadius) {
    geometry::Mesh m = geometry::makeSphere(1.0, 96, 48);
    const Scene s = sceneFor(m, 10, 15, 200, 200);
    const lines::DepthImage depth = rayCastDepth(m, s);
    const Style style = styleWithLines(R"({"kinds": ["silhouette"], "width": 2})");
    const std::vector<Stroke> strokes = lines::extractStrokes(style, lines::buildEdgeMesh(m), s.view(), depth);
    ASSERT_FALSE(strokes.empty());
    // A sphere of radius R seen from distance D: a cone of half-angle asin(R / D).
    const double radius = std::tan(std::asin(1.0 / s.camera.distance)) / std::tan(s.camera.fovY / 2) * 100;
    const auto c = s.project({0, 0, 0});
    std::size_t points = 0;
    for (const Stroke& stroke : strokes) {
        for (const auto& p : stroke.points) {
            EXPECT_NEAR(std::hypot(p.x - c[0], p.y - c[1]), radius, 1.0);
            ++points;
        }
    }
    EXPECT_GT(points, 100u);
    for (int degree = 0; degree < 360; ++degree) {  // drawn all round
        const double a = degree * std::numbers::pi / 180;
        EXPECT_LE(distanceToStrokes(strokes, c[0] + radius * std::cos(a), c[1] + radius * std::sin(a)), 1.0) << degree;
    }
    // It chains into few strokes (one closed loop, ideally).
    EXPECT_LE(strokes.size(), 3u);
}

// A crease seen square on: one straight horizontal stroke.
geometry::Mesh ridge() {
    geometry::Mesh m;
    m.positions = {-1, 0, 0, 1, 0, 0, 0, -0.6f, 1, 0, -0.6f, -1};
    m.indices = {0, 1, 2, 1, 0, 3};
    geometry::prepareMesh(m);
    return m;
}

image::ImageF whiteImage(int w, int h) {
    image::ImageF img(w, h, 4);
    std::fill(img.data.begin(), img.data.end(), 1.0f);
    return img;
}

// The ink across column x: the sum over rows of (1 - red), i.e. the stroke's width there.
double inkAcross(const image::ImageF& img, int x) {
    double sum = 0;
    for (int y = 0; y < img.height; ++y) {
        sum += 1.0 - img.row(y)[4 * x];
    }
    return sum;
}

TEST(Lines, WidthAndTaperMeasuredOnTheImage) {
    const geometry::Mesh m = ridge();
    const Scene s = sceneFor(m, 0, 35, 300, 200);
    const lines::DepthImage depth = rayCastDepth(m, s);
    const lines::EdgeMesh edges = lines::buildEdgeMesh(m);
    FrameUniforms frame;  // sRGB, opaque
    frame.blendSpace = static_cast<std::int32_t>(BlendSpace::Srgb);
    frame.transparent = 0;
    const auto a = s.project({-1, 0, 0}), b = s.project({1, 0, 0});
    ASSERT_NEAR(a[1], b[1], 1e-6) << "the ridge is horizontal in the image";
    const double length = b[0] - a[0];
    const int mid = static_cast<int>((a[0] + b[0]) / 2);
    {
        const Style style = styleWithLines(R"({"kinds": ["crease"], "width": 6, "color": "#000000"})");
        const auto strokes = lines::extractStrokes(style, edges, s.view(), depth);
        ASSERT_EQ(strokes.size(), 1u);
        image::ImageF img = whiteImage(300, 200);
        lines::drawStrokes(strokes, style, frame, img, 0);
        EXPECT_NEAR(inkAcross(img, mid), 6.0, 0.05);
        EXPECT_NEAR(inkAcross(img, static_cast<int>(a[0] + 20)), 6.0, 0.05);
    }
    {
        // taper 0.5: each end narrows over a quarter of the length, linearly.
        const Style style = styleWithLines(R"({"kinds": ["crease"], "width": 8, "taper": 0.5})");
        const auto strokes = lines::extractStrokes(style, edges, s.view(), depth);
        ASSERT_EQ(strokes.size(), 1u);
        image::ImageF img = whiteImage(300, 200);
        lines::drawStrokes(strokes, style, frame, img, 0);
        EXPECT_NEAR(inkAcross(img, mid), 8.0, 0.1);
        const double eighth = a[0] + length / 8;  // half-way up the ramp: width 4
        const double measured = inkAcross(img, static_cast<int>(std::floor(eighth)));
        const double expected = 8.0 * (std::floor(eighth) + 0.5 - a[0]) / (length / 4);
        EXPECT_NEAR(measured, expected, 0.3);
        EXPECT_LT(inkAcross(img, static_cast<int>(a[0]) + 1), 1.0);
    }
    {
        // Opacity and blend: a grey multiply at half opacity darkens white to 1 - 0.5 (1 - k).
        const Style style = styleWithLines(
            R"({"kinds": ["crease"], "width": 10, "color": [0.5, 0.5, 0.5], "opacity": 0.5, "blend": "multiply"})");
        const auto strokes = lines::extractStrokes(style, edges, s.view(), depth);
        image::ImageF img = whiteImage(300, 200);
        lines::drawStrokes(strokes, style, frame, img, 0);
        const int y = static_cast<int>(a[1]);
        EXPECT_NEAR(img.row(y)[4 * mid], 0.75f, 1e-4);
    }
}

// An edge from behind the eye into the distance, beside it: past a near plane of 1e-6 its
// projection runs some 10^8 pixels off the image. Only the part within the image's margin
// is sampled (the whole would take gigabytes and minutes); what is drawn lies there.
TEST(Lines, EdgesNearTheEyeAreCutAtTheImage) {
    geometry::Mesh m;
    m.positions = {1, 0, 1, 1, 0, -5, 1.5f, 0.5f, -2, 1.5f, -0.5f, -2};
    m.indices = {0, 1, 2, 1, 0, 3};
    geometry::prepareMesh(m);
    lines::LineView view;
    view.camera.near = 1e-6;
    view.camera.aspect = 4.0 / 3.0;
    view.width = 320;
    view.height = 240;
    lines::DepthImage depth;  // nothing hides anything
    depth.width = 320;
    depth.height = 240;
    depth.depth.assign(320u * 240u, std::numeric_limits<float>::infinity());
    const Style style = styleWithLines(R"({"kinds": ["crease"], "crease_angle": 10, "width": 2})");
    const auto strokes = lines::extractStrokes(style, lines::buildEdgeMesh(m), view, depth);
    ASSERT_EQ(strokes.size(), 1u);
    for (const auto& p : strokes[0].points) {
        EXPECT_TRUE(p.x >= -17 && p.x <= 337 && p.y >= -17 && p.y <= 257) << p.x << "," << p.y;
    }
    EXPECT_LT(strokes[0].points.size(), 400u);
}

TEST(Lines, DepthCurvesThinDistantStrokes) {
    const geometry::Mesh m = cube();
    const Scene s = sceneFor(m, 30, 20, 240, 180);
    const lines::DepthImage depth = rayCastDepth(m, s);
    const Style style =
        styleWithLines(R"({"kinds": ["crease"], "width": {"driver": "depth", "keys": [[0, 6], [1, 0]]}})");
    auto view = s.view();
    view.depthNear = s.camera.distance - 2;  // the cube's depths span [near, far]
    view.depthFar = s.camera.distance + 2;
    const auto strokes = lines::extractStrokes(style, lines::buildEdgeMesh(m), view, depth);
    // The nearest corner (1, 1, 1) gets wider strokes than the far end of an edge from it.
    const auto near = s.project({1, 1, 1}), far = s.project({-1, 1, 1});
    double wNear = 0, wFar = 0, dNear = 1e9, dFar = 1e9;
    for (const Stroke& st : strokes) {
        for (const auto& p : st.points) {
            const double dn = std::hypot(p.x - near[0], p.y - near[1]), df = std::hypot(p.x - far[0], p.y - far[1]);
            if (dn < dNear) {
                dNear = dn, wNear = p.width;
            }
            if (df < dFar) {
                dFar = df, wFar = p.width;
            }
        }
    }
    EXPECT_GT(wNear, wFar + 0.5);
}

TEST(Lines, SvgHoldsTheStrokesOutlines) {
    const geometry::Mesh m = ridge();
    const Scene s = sceneFor(m, 0, 35, 300, 200);
    const Style style = styleWithLines(R"({"kinds": ["crease"], "width": 6, "color": "#ff0000", "opacity": 0.5})");
    const auto strokes = lines::extractStrokes(style, lines::buildEdgeMesh(m), s.view(), rayCastDepth(m, s));
    ASSERT_EQ(strokes.size(), 1u);
    const std::string svg = lines::strokesSvg(strokes, style, 300, 200);
    EXPECT_NE(svg.find("width=\"300\" height=\"200\""), std::string::npos);
    EXPECT_NE(svg.find("fill=\"#ff0000\""), std::string::npos);
    EXPECT_NE(svg.find("fill-opacity=\"0.5\""), std::string::npos);
    const std::regex pathRe("<path d=\"([^\"]*)\"");
    int paths = 0;
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), pathRe); it != std::sregex_iterator(); ++it) {
        ++paths;
        const std::string d = (*it)[1];
        // Every coordinate pair after M, L (and an arc's end point) lies on the outline:
        // within half the width (plus rounding) of the stroke's centre line.
        const std::regex pairRe("([ML]|A[-0-9.]+ [-0-9.]+ 0 0 1 )(-?[0-9.]+) (-?[0-9.]+)");
        int pairs = 0;
        for (auto p = std::sregex_iterator(d.begin(), d.end(), pairRe); p != std::sregex_iterator(); ++p) {
            const double x = std::stod((*p)[2]), y = std::stod((*p)[3]);
            EXPECT_LE(distanceToStrokes(strokes, x, y), 3.0 + 2e-3);
            EXPECT_GE(distanceToStrokes(strokes, x, y), 0.0);
            ++pairs;
        }
        EXPECT_GE(pairs, 2 * static_cast<int>(strokes[0].points.size()));
    }
    EXPECT_EQ(paths, 1);
}

TEST(Lines, WarnsAboutKindsItCannotDraw) {
    // Every kind is drawn; material lines need material ids.
    const Style style = styleWithLines(R"({"kinds": ["silhouette", "intersection", "contour", "material"]})");
    const auto warnings = lines::lineWarnings(style, lines::buildEdgeMesh(cube()));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("lines[0]: the mesh has no material ids"), std::string::npos) << warnings[0];
}

TEST(Lines, NoLineSetNoStrokes) {
    const geometry::Mesh m = cube();
    const Scene s = sceneFor(m, 30, 20, 64, 48);
    const Style style = parseStyle(R"({"primshade_style": 1, "layers": []})");
    EXPECT_FALSE(lines::hasLines(style));
    EXPECT_TRUE(lines::extractStrokes(style, lines::buildEdgeMesh(m), s.view(), rayCastDepth(m, s)).empty());
}

}  // namespace
}  // namespace primshade
