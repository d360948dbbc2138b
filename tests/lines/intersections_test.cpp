// Intersection lines (SPEC §6b `intersection`) with known answers: two boxes that
// interpenetrate cross in a rectangle, two spheres in a circle, a mesh that does not
// cross itself nowhere; and the drawn strokes follow the visible part of the rectangle
// within 1 px from a known camera (the depth image ray cast exactly).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include <tbb/global_control.h>

#include "lines_support.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade {
namespace {

using namespace linetest;  // NOLINT(google-build-using-namespace): the test helpers

// Box B pokes out of the cube [-1, 1]^3 through its face x = 1, where the two cross in
// the rectangle y in [kY0, kY1], z in [kZ0, kZ1] (clear of the face's diagonal y = z).
constexpr double kY0 = -0.45, kY1 = 0.55, kZ0 = -0.35, kZ1 = 0.4;

geometry::Mesh twoBoxes() {
    geometry::Mesh m = cube();
    geometry::appendMesh(m, box({0.4, kY0, kZ0}, {1.6, kY1, kZ1}));
    return m;
}

// Distance from (y, z) to the rectangle's outline (its corners are floats).
double offRectangle(double y, double z) {
    const double dy = std::min(std::fabs(y - kY0), std::fabs(y - kY1));
    const double dz = std::min(std::fabs(z - kZ0), std::fabs(z - kZ1));
    const bool inY = y >= kY0 - 1e-6 && y <= kY1 + 1e-6, inZ = z >= kZ0 - 1e-6 && z <= kZ1 + 1e-6;  // float corners
    if (inY && inZ) {
        return std::min(dy, dz);
    }
    return std::numeric_limits<double>::infinity();
}

double segmentLength(const Vec3d& a, const Vec3d& b) { return std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]); }

// Every crossing point is the end of exactly two segments: the segments close into loops.
void expectClosedLoops(const lines::EdgeMesh& e) {
    std::map<std::uint32_t, int> degree;
    for (const auto& s : e.intersections) {
        ++degree[s.p[0]];
        ++degree[s.p[1]];
    }
    for (const auto& [point, n] : degree) {
        EXPECT_EQ(n, 2) << "crossing " << point << " at " << e.crossings[point][0] << "," << e.crossings[point][1]
                        << "," << e.crossings[point][2];
    }
}

TEST(LineIntersections, TwoBoxesCrossInTheirRectangle) {
    lines::EdgeMesh e = lines::buildEdgeMesh(twoBoxes());
    EXPECT_FALSE(e.intersectionsFound);
    lines::findIntersections(e);
    ASSERT_TRUE(e.intersectionsFound);
    ASSERT_FALSE(e.intersections.empty());
    double length = 0;
    for (const auto& s : e.intersections) {
        for (const std::uint32_t p : s.p) {
            const Vec3d& q = e.crossings[p];
            EXPECT_NEAR(q[0], 1.0, 1e-6);
            EXPECT_LE(offRectangle(q[1], q[2]), 1e-6) << q[1] << "," << q[2];
        }
        length += segmentLength(e.crossings[s.p[0]], e.crossings[s.p[1]]);
    }
    EXPECT_NEAR(length, 2 * ((kY1 - kY0) + (kZ1 - kZ0)), 1e-5);  // the perimeter, once
    expectClosedLoops(e);
}

// Two unit spheres, centres 1.03 apart: the circle x = 0.515. With the same tessellation
// they are mirror images, so edges of one meet edges of the other on the circle's plane
// (a crossing named twice, welded); with another, they do not.
TEST(LineIntersections, TwoSpheresMeetInACircle) {
    for (const int segments : {64, 48}) {
        geometry::Mesh m = geometry::makeSphere(1.0, 64, 32);
        geometry::Mesh b = geometry::makeSphere(1.0, segments, segments / 2);
        for (std::size_t i = 0; i < b.positions.size(); i += 3) {
            b.positions[i] += 1.03f;
        }
        geometry::appendMesh(m, b);
        lines::EdgeMesh e = lines::buildEdgeMesh(m);
        lines::findIntersections(e);
        ASSERT_FALSE(e.intersections.empty());
        double length = 0;
        const double cx = 1.03 / 2, r = std::sqrt(1 - cx * cx);
        for (const auto& s : e.intersections) {
            for (const std::uint32_t p : s.p) {
                const Vec3d& q = e.crossings[p];
                EXPECT_NEAR(q[0], cx, 0.01);  // the facets' sag is under 0.005
                EXPECT_NEAR(std::hypot(q[1], q[2]), r, 0.01);
            }
            length += segmentLength(e.crossings[s.p[0]], e.crossings[s.p[1]]);
        }
        EXPECT_NEAR(length, 2 * std::numbers::pi * r, 0.02 * 2 * std::numbers::pi * r) << segments;
        expectClosedLoops(e);
    }
}

// The pairs are tested on all threads: the points and segments, and their order, are those
// one thread finds.
TEST(LineIntersections, AllThreadsFindWhatOneThreadFinds) {
    geometry::Mesh m = geometry::makeSphere(1.0, 96, 48);
    geometry::Mesh b = geometry::makeTorus(0.9, 0.3, 96, 32);
    geometry::appendMesh(m, b);
    const auto find = [&](std::size_t threads) {
        const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        lines::EdgeMesh e = lines::buildEdgeMesh(m);
        lines::findIntersections(e);
        return e;
    };
    const lines::EdgeMesh one = find(1);
    const lines::EdgeMesh all = find(4);
    ASSERT_GT(one.intersections.size(), 100u);
    ASSERT_EQ(all.intersections.size(), one.intersections.size());
    ASSERT_EQ(all.crossings.size(), one.crossings.size());
    for (std::size_t i = 0; i < one.crossings.size(); ++i) {
        EXPECT_EQ(all.crossings[i], one.crossings[i]) << i;
    }
    for (std::size_t i = 0; i < one.intersections.size(); ++i) {
        for (int e = 0; e < 2; ++e) {
            EXPECT_EQ(all.intersections[i].p[e], one.intersections[i].p[e]) << i;
            EXPECT_EQ(all.intersections[i].f[e], one.intersections[i].f[e]) << i;
        }
    }
}

TEST(LineIntersections, NoneOnAMeshThatDoesNotCrossItself) {
    for (const geometry::Mesh& m : {cube(), geometry::makeSphere(1.0, 48, 24), geometry::makeTorus(1.0, 0.3, 48, 16),
                                    geometry::makeTorusKnot(2, 3, 1.0, 0.2, 256, 16)}) {
        lines::EdgeMesh e = lines::buildEdgeMesh(m);
        lines::findIntersections(e);
        EXPECT_TRUE(e.intersectionsFound);
        EXPECT_TRUE(e.intersections.empty()) << e.intersections.size() << " segments";
    }
}

TEST(LineIntersections, PrepareEdgesFindsThemOnlyWhenAskedFor) {
    const geometry::Mesh m = twoBoxes();
    std::optional<lines::EdgeMesh> edges;
    lines::prepareEdges(edges, m, styleWithLines(R"({"kinds": ["silhouette"]})"));
    ASSERT_TRUE(edges.has_value());
    EXPECT_FALSE(edges->intersectionsFound);
    const Style withThem = styleWithLines(R"({"kinds": ["silhouette", "intersection"]})");
    EXPECT_TRUE(lines::needsIntersections(withThem));
    lines::prepareEdges(edges, m, withThem);
    EXPECT_TRUE(edges->intersectionsFound);
    EXPECT_FALSE(edges->intersections.empty());
    EXPECT_TRUE(lines::lineWarnings(withThem, *edges).empty());
}

// From az 30, el 20 the faces +x, +y, +z are seen: of the rectangle, the sides y = kY1 and
// z = kZ1 show (where box B's seen faces meet the cube's face x = 1); the sides y = kY0 and
// z = kZ0 are behind box B.
TEST(Lines, IntersectionStrokesFollowTheVisibleRectangle) {
    const geometry::Mesh m = twoBoxes();
    const Scene s = sceneFor(m, 30, 20, 320, 240);
    const lines::DepthImage depth = rayCastDepth(m, s);
    const Style style = styleWithLines(R"({"kinds": ["intersection"], "width": 2})");
    std::optional<lines::EdgeMesh> edges;
    lines::prepareEdges(edges, m, style);
    const std::vector<Stroke> strokes = lines::extractStrokes(style, *edges, s.view(), depth);
    ASSERT_FALSE(strokes.empty());
    struct Side {
        Vec3d a, b;
        bool visible;
    };
    const std::vector<Side> sides{{{1, kY1, kZ0}, {1, kY1, kZ1}, true},
                                  {{1, kY0, kZ1}, {1, kY1, kZ1}, true},
                                  {{1, kY0, kZ0}, {1, kY0, kZ1}, false},
                                  {{1, kY0, kZ0}, {1, kY1, kZ0}, false}};
    int checkedVisible = 0, checkedHidden = 0;
    for (const Side& side : sides) {
        const auto a = s.project(side.a), b = s.project(side.b);
        const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
        for (double d = 1; d <= length - 1; d += 0.5) {
            const double x = a[0] + d / length * (b[0] - a[0]), y = a[1] + d / length * (b[1] - a[1]);
            if (side.visible) {
                EXPECT_LE(distanceToStrokes(strokes, x, y), 1.0) << "visible side missing at " << x << "," << y;
                ++checkedVisible;
            } else if (distanceToSegment(x, y, s.project(sides[0].a), s.project(sides[0].b)) > 4 &&
                       distanceToSegment(x, y, s.project(sides[1].a), s.project(sides[1].b)) > 4) {
                EXPECT_GT(distanceToStrokes(strokes, x, y), 3.0) << "hidden side drawn at " << x << "," << y;
                ++checkedHidden;
            }
        }
    }
    EXPECT_GT(checkedVisible, 100);
    EXPECT_GT(checkedHidden, 40);
    for (const Stroke& stroke : strokes) {
        for (const auto& p : stroke.points) {
            const double off = std::min(distanceToSegment(p.x, p.y, s.project(sides[0].a), s.project(sides[0].b)),
                                        distanceToSegment(p.x, p.y, s.project(sides[1].a), s.project(sides[1].b)));
            EXPECT_LE(off, 1.0) << "a stroke point off the visible sides: " << p.x << "," << p.y;
        }
    }
    EXPECT_EQ(strokes.size(), 1u) << "the two visible sides chain at their corner";
}

TEST(Lines, NoIntersectionStrokesWhereNothingCrosses) {
    for (const geometry::Mesh& m : {cube(), geometry::makeTorus(1.0, 0.3, 48, 16)}) {
        const Scene s = sceneFor(m, 30, 20, 160, 120);
        const Style style = styleWithLines(R"({"kinds": ["intersection"], "width": 2})");
        std::optional<lines::EdgeMesh> edges;
        lines::prepareEdges(edges, m, style);
        EXPECT_TRUE(lines::extractStrokes(style, *edges, s.view(), rayCastDepth(m, s)).empty());
    }
}

}  // namespace
}  // namespace primshade
