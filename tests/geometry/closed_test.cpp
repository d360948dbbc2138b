// geometry::closedOrientation: which closed parts of a mesh face outward, on meshes whose
// answer is known by construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "primshade/geometry/mesh.hpp"
#include "primshade/geometry/shapes.hpp"

namespace primshade {
namespace {

// A cube [-1, 1]^3 (8 shared corners, 12 triangles) offset by `dx`, counter-clockwise
// outward unless `inward`.
void appendCube(std::vector<float>& positions, std::vector<std::uint32_t>& indices, float dx, bool inward = false) {
    const auto base = static_cast<std::uint32_t>(positions.size() / 3);
    for (int i = 0; i < 8; ++i) {
        positions.insert(positions.end(), {(i & 1 ? 1.0f : -1.0f) + dx, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f});
    }
    // Faces as corner quads, counter-clockwise seen from outside.
    const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        std::uint32_t t[6] = {q[0], q[1], q[2], q[0], q[2], q[3]};
        if (inward) {
            std::swap(t[1], t[2]), std::swap(t[4], t[5]);
        }
        for (const std::uint32_t v : t) {
            indices.push_back(base + v);
        }
    }
}

std::vector<std::int8_t> all(std::size_t n, std::int8_t v) { return std::vector<std::int8_t>(n, v); }

TEST(ClosedOrientation, ACubeFacesOutwardAndItsMirrorInward) {
    std::vector<float> p;
    std::vector<std::uint32_t> i;
    appendCube(p, i, 0.0f);
    EXPECT_EQ(geometry::closedOrientation(p, i), all(12, 1));
    std::vector<std::uint32_t> flipped = i;
    for (std::size_t t = 0; t < flipped.size(); t += 3) {
        std::swap(flipped[t + 1], flipped[t + 2]);
    }
    EXPECT_EQ(geometry::closedOrientation(p, flipped), all(12, -1));
}

TEST(ClosedOrientation, EachPartOnItsOwn) {
    // An outward cube, an inward one, and an open box (a face missing): +1, -1 and 0.
    std::vector<float> p;
    std::vector<std::uint32_t> i;
    appendCube(p, i, 0.0f);
    appendCube(p, i, 5.0f, true);
    appendCube(p, i, 10.0f);
    i.resize(i.size() - 6);
    std::vector<std::int8_t> expected = all(12, 1);
    const std::vector<std::int8_t> inward = all(12, -1), open = all(10, 0);
    expected.insert(expected.end(), inward.begin(), inward.end());
    expected.insert(expected.end(), open.begin(), open.end());
    EXPECT_EQ(geometry::closedOrientation(p, i), expected);
}

TEST(ClosedOrientation, WeldsEqualPositionsAcrossSplitVertices) {
    // Every triangle with vertices of its own (UV seams, hard edges): still one closed cube.
    std::vector<float> shared;
    std::vector<std::uint32_t> i;
    appendCube(shared, i, 0.0f);
    std::vector<float> p;
    std::vector<std::uint32_t> split;
    for (const std::uint32_t v : i) {
        split.push_back(static_cast<std::uint32_t>(p.size() / 3));
        p.insert(p.end(), shared.begin() + 3 * v, shared.begin() + 3 * v + 3);
    }
    EXPECT_EQ(geometry::closedOrientation(p, split), all(12, 1));
    // The procedural shapes are closed and outward, seams and poles included.
    for (const geometry::Mesh& m : {geometry::makeSphere(1.0, 32, 16), geometry::makeTorus(1.0, 0.3, 32, 16)}) {
        const std::vector<std::int8_t> o = geometry::closedOrientation(m.positions, m.indices);
        EXPECT_EQ(std::count(o.begin(), o.end(), std::int8_t{-1}), 0);
        EXPECT_GT(std::count(o.begin(), o.end(), std::int8_t{1}), static_cast<std::ptrdiff_t>(o.size() * 9 / 10));
    }
}

TEST(ClosedOrientation, NothingWhereTheSurfaceIsNotAClosedOrientedOne) {
    std::vector<float> p;
    std::vector<std::uint32_t> i;
    appendCube(p, i, 0.0f);
    // One triangle wound the other way: inconsistent.
    std::vector<std::uint32_t> wrong = i;
    std::swap(wrong[1], wrong[2]);
    EXPECT_EQ(geometry::closedOrientation(p, wrong), all(12, 0));
    // A fin on an edge: three triangles at one edge (non-manifold).
    std::vector<float> finned = p;
    std::vector<std::uint32_t> fin = i;
    finned.insert(finned.end(), {0.0f, 3.0f, 3.0f});
    fin.insert(fin.end(), {2, 3, 8});
    EXPECT_EQ(geometry::closedOrientation(finned, fin), all(13, 0));
    // A triangle drawn on both sides: closed, of no volume.
    const std::vector<float> sheet{0.1f, 0.2f, 0.3f, 1.7f, 0.2f, 0.9f, 1.1f, 1.3f, 0.3f};
    EXPECT_EQ(geometry::closedOrientation(sheet, {0, 1, 2, 0, 2, 1}), all(2, 0));
    // A quad drawn on both sides: four triangles at its diagonal (non-manifold).
    const std::vector<float> quad{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    EXPECT_EQ(geometry::closedOrientation(quad, {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2}), all(4, 0));
    // An index past the vertices: nothing.
    std::vector<std::uint32_t> bad = i;
    bad[0] = 99;
    EXPECT_EQ(geometry::closedOrientation(p, bad), all(12, 0));
    EXPECT_TRUE(geometry::closedOrientation({}, {}).empty());
}

TEST(ClosedOrientation, IgnoresTrianglesOfNoAreaByWelding) {
    // A triangle with two corners at one position (a pole's sliver): 0 itself, the rest closed.
    std::vector<float> p;
    std::vector<std::uint32_t> i;
    appendCube(p, i, 0.0f);
    p.insert(p.end(), {-1.0f, -1.0f, -1.0f});  // vertex 8 = corner 0
    i.insert(i.end(), {0, 8, 1});
    std::vector<std::int8_t> expected = all(12, 1);
    expected.push_back(0);
    EXPECT_EQ(geometry::closedOrientation(p, i), expected);
}

}  // namespace
}  // namespace primshade
