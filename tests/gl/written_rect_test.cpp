// The G-buffer and shading passes of a renderer reused from frame to frame (a sequence, the
// editor's orbit) against a fresh renderer's: the passes clear, draw, shade and read back
// only the mesh's rectangle of the targets (what earlier frames wrote elsewhere is cleared
// first), so every plane, every shaded value and every displayed byte must be the fresh
// one's, bit for bit.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "gl_test_support.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/gl/renderer.hpp"

namespace primshade {
namespace {

constexpr int kW = 150, kH = 96;

// Camera on +Z; the sphere moved by (x, y) and scaled by `scale` in the frame.
Mat4d placed(double x, double y, double scale) {
    Mat4d m = identityMatrix();
    m[0][0] = m[1][1] = m[2][2] = scale;
    m[3][0] = x, m[3][1] = y;
    return m;
}

Camera frontCamera() {
    OrbitParams p;
    p.azimuthDeg = 0, p.elevationDeg = 0, p.fovYDeg = 40;
    return orbitCamera(BoundingSphere{{0, 0, 0}, 1.5}, p, static_cast<double>(kW) / kH);
}

bool samePlane(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

void expectSameGBuffer(image::GBuffer a, image::GBuffer b, const std::string& what) {
    ASSERT_EQ(a.width, b.width) << what;
    ASSERT_EQ(a.height, b.height) << what;
    const auto pa = a.planes();
    const auto pb = b.planes();
    for (std::size_t p = 0; p < pa.size(); ++p) {
        EXPECT_TRUE(samePlane(*pa[p], *pb[p])) << what << ": plane " << p;
    }
    EXPECT_EQ(a.depthRange, b.depthRange) << what;
}

struct Frame {
    Mat4d objectToWorld;
    bool transparent = false;
    Color background = kWhite;
    int samples = 4;
};

TEST(GlWrittenRect, ReusedRendererGivesTheFreshRenderersBits) {
    const geometry::Mesh sphere = test::uvSphere(0.5, {0, 0, 0}, 48, 24);
    Style style = loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_layers.json");
    // Large and left, small and right (the first frame's rim left behind), off the frame,
    // back with another background, transparent, one coverage sample, large again, moved.
    const std::vector<Frame> frames = {
        {placed(-0.6, 0.1, 1.6), false, kWhite, 4},         {placed(0.9, -0.4, 0.5), false, kWhite, 4},
        {placed(6.0, 0.0, 1.0), false, kWhite, 4},          {placed(0.2, 0.3, 0.8), false, {0.2, 0.4, 0.6}, 4},
        {placed(-0.3, -0.2, 1.1), true, kWhite, 4},         {placed(0.5, 0.5, 0.7), false, {0.2, 0.4, 0.6}, 1},
        {placed(0.0, 0.0, 2.2), false, {0.9, 0.1, 0.1}, 4}, {placed(-0.8, 0.2, 0.9), false, {0.9, 0.1, 0.1}, 4},
    };
    gl::Renderer reused(test::glContext());
    reused.setMesh(sphere);
    const Camera camera = frontCamera();
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const Frame& f = frames[i];
        style.background.transparent = f.transparent;
        style.background.color = f.background;
        const FrameUniforms frame = resolveFrame(style, FrameContext{});
        gl::Renderer fresh(test::glContext());
        fresh.setMesh(sphere);
        for (gl::Renderer* r : {&reused, &fresh}) {
            r->renderGBuffer(camera, f.objectToWorld, kW, kH, CurvatureSource::Object, f.samples);
        }
        const std::string what = "frame " + std::to_string(i);
        const image::GBuffer g = reused.readBackGBuffer();
        expectSameGBuffer(g, fresh.readBackGBuffer(), what);
        const image::ImageF a = reused.shade(frame, true), b = fresh.shade(frame, true);
        ASSERT_EQ(a.data.size(), b.data.size());
        EXPECT_TRUE(samePlane(a.data, b.data)) << what << ": shaded";
        // The display pass (the editor's view): drawn again only where this frame or the
        // last one shaded; sRGB-encoded or not, a checkerboard under the transparent frame.
        std::vector<std::uint8_t> shown[2];
        for (int k = 0; k < 2; ++k) {
            gl::Renderer& r = k == 0 ? reused : fresh;
            r.displayShading(i != 5, f.transparent);
            shown[k].resize(static_cast<std::size_t>(kW) * kH * 4);
            glGetTextureImage(r.displayTexture(), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(shown[k].size()),
                              shown[k].data());
        }
        EXPECT_TRUE(shown[0] == shown[1]) << what << ": displayed";
        // Uncovered pixels (most of them outside the shaded rectangle): the background as
        // the C++ engine writes it.
        const image::ImageF cpu = cpu::shade(g, frame).color;
        int uncovered = 0, different = 0;
        for (std::size_t p = 0; p < g.pixelCount(); ++p) {
            if (g.a[p] == 0.0f) {
                ++uncovered;
                bool same = true;  // bit for bit
                for (std::size_t c = 0; c < 4; ++c) {
                    same = same && std::bit_cast<std::uint32_t>(a.data[4 * p + c]) ==
                                       std::bit_cast<std::uint32_t>(cpu.data[4 * p + c]);
                }
                different += same ? 0 : 1;
            }
        }
        EXPECT_GT(uncovered, kW * kH / 4) << what;
        EXPECT_EQ(different, 0) << what << ": uncovered pixels unlike the background";
    }
}

// Bands of one frame into taller targets, one renderer for every band, against a fresh
// renderer per band.
TEST(GlWrittenRect, BandsOfAFrameGiveTheFreshRenderersBits) {
    const geometry::Mesh sphere = test::uvSphere(0.5, {0, 0, 0}, 48, 24);
    const FrameUniforms frame =
        resolveFrame(loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_layers.json"), FrameContext{});
    const Camera camera = frontCamera();
    const Mat4d objectToWorld = placed(0.3, -0.35, 1.2);
    gl::Renderer reused(test::glContext());
    reused.setMesh(sphere);
    constexpr int kBand = 28;
    for (int top = kH; top > 0; top -= kBand) {
        const int bottom = std::max(0, top - kBand);
        const gl::Renderer::FrameRows rows{bottom, top - bottom, kBand};
        gl::Renderer fresh(test::glContext());
        fresh.setMesh(sphere);
        for (gl::Renderer* r : {&reused, &fresh}) {
            r->renderGBuffer(camera, objectToWorld, kW, kH, rows, CurvatureSource::Object, 4);
        }
        const std::string what = "band from row " + std::to_string(bottom);
        expectSameGBuffer(reused.readBackGBuffer(), fresh.readBackGBuffer(), what);
        const image::ImageF a = reused.shade(frame, false), b = fresh.shade(frame, false);
        EXPECT_TRUE(samePlane(a.data, b.data)) << what << ": shaded";
    }
}

// A read-back of a window of the targets (the editor's view reads the mesh's rectangle
// only): each pixel, the shadow amounts included, is the whole read-back's there, and the
// covered rectangle holds every covered pixel.
TEST(GlWrittenRect, AWindowsReadBackIsTheWholeReadBacksPixels) {
    const geometry::Mesh sphere = test::uvSphere(0.5, {0, 0, 0}, 48, 24);
    Style style = loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_lines_shadows.json");
    style.lines.clear();
    const FrameUniforms frame = resolveFrame(style, FrameContext{});
    ASSERT_FALSE(frame.shadowLayers().empty());
    gl::Renderer r(test::glContext());
    r.setMesh(sphere);
    EXPECT_EQ(r.coveredRect(), (std::array<int, 4>{0, 0, 0, 0}));
    r.renderGBuffer(frontCamera(), placed(0.3, -0.2, 1.1), kW, kH, CurvatureSource::Object, 4);
    r.renderShadows(frame);
    const image::GBuffer whole = r.readBackGBuffer();
    ASSERT_FALSE(whole.shadows.empty());
    const std::array<int, 4> covered = r.coveredRect();
    EXPECT_GT(covered[2], 0);
    EXPECT_LT(covered[2] * covered[3], kW * kH / 2);
    for (const std::array<int, 4>& w : {covered, std::array<int, 4>{3, 5, 70, 40}, std::array<int, 4>{0, 0, kW, kH},
                                        std::array<int, 4>{140, 90, 10, 6}, std::array<int, 4>{20, 20, 0, 0}}) {
        const std::string what = "window " + std::to_string(w[0]) + "," + std::to_string(w[1]) + " " +
                                 std::to_string(w[2]) + "x" + std::to_string(w[3]);
        image::GBuffer part;
        r.readBackGBuffer(part, w);
        ASSERT_EQ(part.width, w[2]) << what;
        ASSERT_EQ(part.height, w[3]) << what;
        EXPECT_EQ(part.shadows.size(), whole.shadows.size()) << what;
        image::GBuffer a = whole;
        const auto pw = a.planes();
        const auto pp = part.planes();
        int different = 0, coveredPixels = 0;
        for (int y = 0; y < w[3]; ++y) {
            for (int x = 0; x < w[2]; ++x) {
                // The window's row 0 is its top: GL row w[1] + w[3] - 1.
                const std::size_t i = static_cast<std::size_t>(kH - w[1] - w[3] + y) * kW + (w[0] + x);
                const std::size_t j = static_cast<std::size_t>(y) * static_cast<std::size_t>(w[2]) + x;
                for (std::size_t p = 0; p < pw.size(); ++p) {
                    if (!pw[p]->empty() &&
                        std::bit_cast<std::uint32_t>((*pw[p])[i]) != std::bit_cast<std::uint32_t>((*pp[p])[j])) {
                        ++different;
                    }
                }
                for (const auto& [layer, plane] : whole.shadows) {
                    if (std::bit_cast<std::uint32_t>(plane[i]) !=
                        std::bit_cast<std::uint32_t>(part.shadows.at(layer)[j])) {
                        ++different;
                    }
                }
                coveredPixels += whole.a[i] > 0.0f ? 1 : 0;
            }
        }
        EXPECT_EQ(different, 0) << what;
        if (w == covered) {
            int all = 0;
            for (const float A : whole.a) {
                all += A > 0.0f ? 1 : 0;
            }
            EXPECT_EQ(coveredPixels, all) << what << ": every covered pixel inside the covered rectangle";
            EXPECT_EQ(part.depthRange, whole.depthRange) << what;
        }
    }
    image::GBuffer part;
    EXPECT_THROW(r.readBackGBuffer(part, {kW - 4, 0, 8, 8}), Error);
}

}  // namespace
}  // namespace primshade
