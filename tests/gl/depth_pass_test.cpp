// The view-depth pass (Renderer::renderViewDepth) against the G-buffer pass it stands in for
// (SPEC §6b line visibility): the same view depth at every pixel centre, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {
namespace {

constexpr int kW = 173, kH = 111;  // odd sizes: no power-of-two shortcuts

// Two overlapping spheres (depth conflicts along their intersection) and, off to the side,
// a quad whose vertex normals are zero (no usable normal: background for the G-buffer's
// readers, but it still occludes).
geometry::Mesh scene() {
    geometry::Mesh m = test::uvSphere(0.5, {-0.2, 0.05, 0}, 48, 24);
    const geometry::Mesh b = test::uvSphere(0.42, {0.25, -0.05, 0.1}, 40, 20);
    const auto base = static_cast<std::uint32_t>(m.vertexCount());
    m.positions.insert(m.positions.end(), b.positions.begin(), b.positions.end());
    m.normals.insert(m.normals.end(), b.normals.begin(), b.normals.end());
    m.tangents.insert(m.tangents.end(), b.tangents.begin(), b.tangents.end());
    m.curvature.insert(m.curvature.end(), b.curvature.begin(), b.curvature.end());
    for (std::uint32_t i : b.indices) {
        m.indices.push_back(base + i);
    }
    const auto q = static_cast<std::uint32_t>(m.vertexCount());
    for (const auto& p :
         {std::array<float, 3>{0.55f, 0.2f, 0.6f}, {0.95f, 0.2f, 0.6f}, {0.95f, 0.6f, 0.6f}, {0.55f, 0.6f, 0.6f}}) {
        m.positions.insert(m.positions.end(), p.begin(), p.end());
        m.normals.insert(m.normals.end(), {0, 0, 0});
        m.tangents.insert(m.tangents.end(), {0, 0, 0});
        m.curvature.push_back(0);
    }
    m.indices.insert(m.indices.end(), {q, q + 1, q + 2, q, q + 2, q + 3});
    return m;
}

Camera camera(bool orthographic) {
    OrbitParams p;
    p.azimuthDeg = 25;
    p.elevationDeg = 15;
    p.orthographic = orthographic;
    return orbitCamera(BoundingSphere{{0, 0, 0}, 1.0}, p, static_cast<double>(kW) / kH);
}

// What SceneRenderer took from the G-buffer pass before: -P.z where A > 0 and |N| > 0.
// The rows of a band, top row first, into `d` from the band's first row.
void gbufferDepth(gl::Renderer& r, const Camera& cam, gl::Renderer::FrameRows rows, float* d) {
    r.renderGBuffer(cam, identityMatrix(), kW, kH, rows, CurvatureSource::Object, 1);
    const image::GBuffer g = r.readBackGBuffer();
    for (std::size_t i = 0; i < g.pixelCount(); ++i) {
        const bool covered = g.a[i] > 0 && g.nx[i] * g.nx[i] + g.ny[i] * g.ny[i] + g.nz[i] * g.nz[i] > 1e-12f;
        d[i] = covered ? -g.pz[i] : std::numeric_limits<float>::infinity();
    }
}

TEST(GlViewDepth, IsTheGBufferPassesDepthBitForBit) {
    gl::Renderer r(test::glContext());
    r.setMesh(scene());
    for (bool ortho : {false, true}) {
        const Camera cam = camera(ortho);
        std::vector<float> expected(static_cast<std::size_t>(kW) * kH);
        gbufferDepth(r, cam, gl::Renderer::FrameRows{0, kH, 0}, expected.data());
        std::vector<float> whole(expected.size(), -1.0f);
        r.renderViewDepth(cam, identityMatrix(), kW, kH, gl::Renderer::FrameRows{0, kH, 0}, whole.data());
        // In bands of 40 rows in taller targets (the last band shorter), top band first,
        // against the G-buffer pass in the same bands (a moved viewport rounds differently).
        std::vector<float> banded(expected.size(), -1.0f), bandedExpected(expected.size());
        for (int top = kH; top > 0; top -= 40) {
            const int bottom = std::max(0, top - 40);
            const std::size_t firstRow = static_cast<std::size_t>(kH - top);
            const gl::Renderer::FrameRows rows{bottom, top - bottom, 48};
            r.renderViewDepth(cam, identityMatrix(), kW, kH, rows, banded.data() + firstRow * kW);
            gbufferDepth(r, cam, rows, bandedExpected.data() + firstRow * kW);
        }
        int covered = 0, zeroNormal = 0;
        for (std::size_t i = 0; i < expected.size(); ++i) {
            ASSERT_EQ(whole[i], expected[i]) << "pixel " << i << (ortho ? " ortho" : " perspective");
            ASSERT_EQ(banded[i], bandedExpected[i])
                << "pixel " << i << (ortho ? " ortho" : " perspective") << " banded";
            covered += std::isfinite(expected[i]) ? 1 : 0;
        }
        // The zero-normal quad covers pixels that stay +infinity (and hide nothing behind).
        r.renderGBuffer(cam, identityMatrix(), kW, kH, CurvatureSource::Object, 1);
        const image::GBuffer g = r.readBackGBuffer();
        for (std::size_t i = 0; i < g.pixelCount(); ++i) {
            zeroNormal += g.a[i] > 0 && !std::isfinite(expected[i]) ? 1 : 0;
        }
        EXPECT_GT(covered, 2000);
        EXPECT_GT(zeroNormal, 50);
    }
}

TEST(GlViewDepth, LeavesTheGBufferAsItIs) {
    gl::Renderer r(test::glContext());
    r.setMesh(scene());
    const Camera cam = camera(false);
    r.renderGBuffer(cam, identityMatrix(), kW, kH, CurvatureSource::Object, 4);
    const image::GBuffer before = r.readBackGBuffer();
    std::vector<float> depth(static_cast<std::size_t>(kW) * kH);
    r.renderViewDepth(cam, identityMatrix(), kW, kH, gl::Renderer::FrameRows{0, kH, 0}, depth.data());
    const image::GBuffer after = r.readBackGBuffer();
    // Bit for bit (the zero-normal quad's N is NaN, which == would call different).
    const auto same = [](const std::vector<float>& x, const std::vector<float>& y) {
        return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) == 0;
    };
    EXPECT_TRUE(same(before.a, after.a));
    EXPECT_TRUE(same(before.nx, after.nx));
    EXPECT_TRUE(same(before.pz, after.pz));
}

}  // namespace
}  // namespace primshade
