// Procedural shapes and the default scene.
#include <gtest/gtest.h>

#include <cmath>

#include "primshade/geometry/preprocess.hpp"
#include "primshade/geometry/shapes.hpp"
#include "test_util.hpp"

namespace primshade {
namespace {

using test::at;
using test::cross3;
using test::dot3;
using test::len3;
using test::sub3;

// Every triangle's winding agrees with its vertices' normals (counter-clockwise fronts).
void expectOutwardWinding(const geometry::Mesh& m) {
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const std::uint32_t* c = &m.indices[3 * t];
        const auto fn = cross3(sub3(at(m.positions, c[1]), at(m.positions, c[0])),
                               sub3(at(m.positions, c[2]), at(m.positions, c[0])));
        ASSERT_GT(len3(fn), 0.0) << "degenerate triangle " << t;
        for (int k = 0; k < 3; ++k)
            ASSERT_GT(dot3(fn, at(m.normals, c[k])), 0.0) << "triangle " << t;
    }
}

// V - E + F of the position-welded surface (2 for a sphere, 0 for a torus or a knot).
long eulerCharacteristic(const geometry::Mesh& m) {
    std::map<std::array<float, 3>, std::uint32_t> ids;
    std::vector<std::uint32_t> w(m.vertexCount());
    for (std::size_t i = 0; i < m.vertexCount(); ++i)
        w[i] = ids.emplace(std::array<float, 3>{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]},
                           static_cast<std::uint32_t>(ids.size()))
                   .first->second;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        for (int k = 0; k < 3; ++k) {
            std::uint32_t a = w[m.indices[3 * t + k]], b = w[m.indices[3 * t + (k + 1) % 3]];
            edges.emplace(std::min(a, b), std::max(a, b));
        }
    }
    return static_cast<long>(ids.size()) - static_cast<long>(edges.size()) + static_cast<long>(m.triangleCount());
}

TEST(Shapes, AreClosedAndOutward) {
    const geometry::Mesh sphere = geometry::makeSphere(1.5, 24, 12);
    EXPECT_EQ(sphere.triangleCount(), 2u * 24 * 12 - 2 * 24);
    EXPECT_EQ(eulerCharacteristic(sphere), 2);
    expectOutwardWinding(sphere);
    const geometry::Mesh torus = geometry::makeTorus(1, 0.3, 24, 12);
    EXPECT_EQ(torus.triangleCount(), 2u * 24 * 12);
    EXPECT_EQ(eulerCharacteristic(torus), 0);
    expectOutwardWinding(torus);
    const geometry::Mesh knot = geometry::makeTorusKnot(2, 3, 1, 0.2, 128, 12);
    EXPECT_EQ(eulerCharacteristic(knot), 0);
    expectOutwardWinding(knot);
}

TEST(Shapes, SizesAreInSceneUnits) {
    const BoundingSphere s = geometry::boundingSphere(geometry::makeSphere(2.5, 32, 16));
    EXPECT_NEAR(s.radius, 2.5, 1e-5);
    const BoundingSphere t = geometry::boundingSphere(geometry::makeTorus(1.0, 0.25, 64, 16));
    EXPECT_NEAR(t.radius, 1.25, 1e-5);
    for (double c : t.center)
        EXPECT_NEAR(c, 0.0, 1e-6);
    const BoundingSphere k = geometry::boundingSphere(geometry::makeTorusKnot(2, 3, 1.0, 0.2, 256, 16));
    EXPECT_GT(k.radius, 1.0);
    EXPECT_LT(k.radius, 1.35);  // the trefoil's bounding box is not centred on the origin
}

TEST(Shapes, DefaultSceneIsAPreparedCompositionAroundTheOrigin) {
    const geometry::Mesh m = geometry::makeDefaultScene();
    EXPECT_GT(m.triangleCount(), 20000u);
    EXPECT_LT(m.triangleCount(), 100000u);
    EXPECT_NO_THROW(geometry::validateMesh(m, "default scene"));
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    ASSERT_EQ(m.curvature.size(), m.vertexCount());
    ASSERT_EQ(m.uvs.size(), 2 * m.vertexCount());
    const BoundingSphere s = geometry::boundingSphere(m);
    EXPECT_GT(s.radius, 1.0);
    EXPECT_LT(s.radius, 3.0);
    for (double c : s.center)
        EXPECT_LT(std::abs(c), 0.5);
    expectOutwardWinding(m);
    EXPECT_EQ(eulerCharacteristic(m), 2 + 0 + 0);  // sphere + torus + knot, disjoint
    // Three parts, convex and concave regions both present (the knot's inner side).
    float lo = 1e9f, hi = -1e9f;
    for (float k : m.curvature) {
        ASSERT_TRUE(std::isfinite(k));
        lo = std::min(lo, k);
        hi = std::max(hi, k);
    }
    EXPECT_LT(lo, 0.0f);
    EXPECT_GT(hi, 3.0f);
}

TEST(Shapes, AppendMeshOffsetsIndicesAndKeepsSharedAttributes) {
    geometry::Mesh a = geometry::makeSphere(1, 8, 4);
    const geometry::Mesh b = geometry::makeTorus(1, 0.2, 8, 4);
    const std::size_t va = a.vertexCount(), ta = a.triangleCount();
    geometry::appendMesh(a, b);
    EXPECT_EQ(a.vertexCount(), va + b.vertexCount());
    EXPECT_EQ(a.triangleCount(), ta + b.triangleCount());
    EXPECT_EQ(a.indices[3 * ta], b.indices[0] + va);
    EXPECT_EQ(a.uvs.size(), 2 * a.vertexCount());
    geometry::Mesh c = geometry::makeSphere(1, 8, 4);
    geometry::Mesh d = b;
    d.uvs.clear();
    geometry::appendMesh(c, d);
    EXPECT_TRUE(c.uvs.empty());
    EXPECT_EQ(c.normals.size(), c.positions.size());
}

}  // namespace
}  // namespace primshade
