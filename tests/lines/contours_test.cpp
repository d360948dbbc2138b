// Suggestive contours (SPEC §6b `contour`, DeCarlo et al. 2003) with known answers: a
// Gaussian bump seen from straight above has one, the circle of its profile's inflection
// (r = σ, where the radial curvature changes sign and grows toward the viewer); a sphere,
// convex everywhere, has none.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "lines_support.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/lines/lines.hpp"

namespace primshade {
namespace {

using namespace linetest;  // NOLINT(google-build-using-namespace): the test helpers

constexpr double kSigma = 1.0, kHeight = 1.0, kHalf = 3.0;

// y = h exp(-r² / 2σ²) over [-3, 3]², an n x n grid of quads.
geometry::Mesh bump(int n) {
    geometry::Mesh m;
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            const double x = -kHalf + 2 * kHalf * i / n, z = -kHalf + 2 * kHalf * j / n;
            m.positions.push_back(static_cast<float>(x));
            m.positions.push_back(static_cast<float>(kHeight * std::exp(-(x * x + z * z) / (2 * kSigma * kSigma))));
            m.positions.push_back(static_cast<float>(z));
        }
    }
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto a = static_cast<std::uint32_t>(j * (n + 1) + i), b = a + 1,
                       c = a + static_cast<std::uint32_t>(n) + 1, d = c + 1;
            for (const std::uint32_t k : {a, c, b, b, c, d}) {  // counter-clockwise from +y
                m.indices.push_back(k);
            }
        }
    }
    geometry::prepareMesh(m);
    return m;
}

std::vector<Stroke> contoursOf(const geometry::Mesh& m, const Scene& s) {
    const Style style = styleWithLines(R"({"kinds": ["contour"], "width": 2})");
    std::optional<lines::EdgeMesh> edges;
    lines::prepareEdges(edges, m, style);
    EXPECT_TRUE(edges->curvatureFound);
    return lines::extractStrokes(style, *edges, s.view(), rayCastDepth(m, s));
}

TEST(LineContours, GaussianBumpFromAboveIsItsInflectionCircle) {
    const geometry::Mesh m = bump(120);
    const Scene s = sceneFor(m, 0, 90, 240, 240);
    const std::vector<Stroke> strokes = contoursOf(m, s);
    ASSERT_FALSE(strokes.empty());
    const double y = kHeight * std::exp(-0.5);  // the circle's height
    std::vector<std::array<double, 2>> circle;
    for (int degree = 0; degree < 360; ++degree) {
        const double a = degree * std::numbers::pi / 180;
        circle.push_back(s.project({kSigma * std::cos(a), y, kSigma * std::sin(a)}));
    }
    const auto centre = s.project({0, y, 0});
    const double radius = std::hypot(circle[0][0] - centre[0], circle[0][1] - centre[1]);
    ASSERT_GT(radius, 20.0);
    double worst = 0;
    std::size_t points = 0;
    for (const Stroke& st : strokes) {
        for (const auto& p : st.points) {
            worst = std::max(worst, std::fabs(std::hypot(p.x - centre[0], p.y - centre[1]) - radius));
            ++points;
        }
    }
    EXPECT_LE(worst, 1.0) << "a contour point off the circle of radius " << radius << " px";
    EXPECT_GT(points, 50u);
    for (const auto& c : circle) {  // drawn all round
        EXPECT_LE(distanceToStrokes(strokes, c[0], c[1]), 1.0) << c[0] << "," << c[1];
    }
    EXPECT_LE(strokes.size(), 2u) << "one loop, chained across the triangles";
}

TEST(LineContours, NoneOnASphere) {
    const geometry::Mesh m = geometry::makeSphere(1.0, 64, 32);
    for (const double el : {0.0, 40.0, 90.0}) {
        EXPECT_TRUE(contoursOf(m, sceneFor(m, 20, el, 160, 160)).empty()) << el;
    }
}

}  // namespace
}  // namespace primshade
