// The wireframe overlay of the editor's "draw opt" (gl/overlay.hpp): edges drawn on the
// camera, hidden ones removed, transparent elsewhere.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/gl/overlay.hpp"

namespace primshade {
namespace {

constexpr int kSize = 100;

// Quads facing +Z (two triangles each, the diagonal from (lo, lo) to (hi, hi)) at depth z.
void addQuad(geometry::Mesh& m, float lo, float hi, float z) {
    const auto base = static_cast<std::uint32_t>(m.vertexCount());
    for (const float y : {lo, hi}) {
        for (const float x : {lo, hi}) {
            m.positions.insert(m.positions.end(), {x, y, z});
        }
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 3, base, base + 3, base + 2});
}

// Orthographic, 3 units back along +Z, y in [-1, 1]: x = -1 + 2 px / 100.
Camera front() {
    Camera c;
    c.projection = Projection::Orthographic;
    c.orthoHeight = 2;
    c.aspect = 1;
    c.near = 0.1;
    c.far = 10;
    c.worldToCamera[3][2] = -3;
    return c;
}

// The largest value of channel c in columns [x0, x1] of rows [y0, y1] (GL rows: y up).
int maxChannel(const std::vector<unsigned char>& px, std::size_t c, int x0, int x1, int y0, int y1) {
    int a = 0;
    for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) {
            a = std::max(
                a, static_cast<int>(px[4 * (static_cast<std::size_t>(y) * kSize + static_cast<std::size_t>(x)) + c]));
        }
    }
    return a;
}

int maxAlpha(const std::vector<unsigned char>& px, int x0, int x1, int y0, int y1) {
    return maxChannel(px, 3, x0, x1, y0, y1);
}

TEST(GlOverlay, EdgesShowAndHiddenEdgesDoNot) {
    geometry::Mesh back;
    addQuad(back, -0.3f, 0.3f, -0.5f);  // its left edge at x = -0.3: pixel column 35
    geometry::Mesh both = back;
    addQuad(both, -0.6f, 0.6f, 0.5f);  // in front, covering it; its left edge at column 20
    const float colour[4] = {1, 0, 0, 1};
    gl::WireframeOverlay overlay(test::glContext());

    overlay.setMesh(back);
    overlay.render(front(), identityMatrix(), kSize, kSize, colour);
    std::vector<unsigned char> px = overlay.readPixels();
    ASSERT_EQ(px.size(), static_cast<std::size_t>(kSize * kSize * 4));
    EXPECT_EQ(maxAlpha(px, 34, 36, 42, 48), 255);  // the back quad alone: its left edge shows
    EXPECT_EQ(px[4 * (50 * kSize + 36)], 0);       // inside it, off the diagonal: transparent
    EXPECT_EQ(maxAlpha(px, 0, 15, 0, kSize - 1), 0);

    overlay.setMesh(both);
    overlay.render(front(), identityMatrix(), kSize, kSize, colour);
    px = overlay.readPixels();
    EXPECT_EQ(maxAlpha(px, 19, 21, 42, 48), 255);       // the front quad's left edge
    EXPECT_EQ(maxAlpha(px, 34, 36, 42, 48), 0);         // the back quad's, hidden behind it
    EXPECT_EQ(maxChannel(px, 0, 19, 21, 42, 48), 255);  // red where drawn
    EXPECT_EQ(maxChannel(px, 1, 0, kSize - 1, 0, kSize - 1), 0);
    EXPECT_EQ(maxAlpha(px, 0, 15, 0, kSize - 1), 0);
}

}  // namespace
}  // namespace primshade
