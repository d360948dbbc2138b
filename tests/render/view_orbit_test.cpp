// The editor's view reused from frame to frame (the orbit, a pan, a zoom, edits between
// them) against a fresh view's and `render`'s pixels: a one-sample frame reads back, shades
// and converts only the mesh's rectangle and re-uploads only where this frame or the last
// one differ from the background, so every shaded value and every displayed byte must be
// the fresh one's, bit for bit.
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "primshade/core/style_io.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/view.hpp"

namespace primshade {
namespace {

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

std::vector<std::uint8_t> displayed(const render::ViewRenderer& view) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(view.width()) * static_cast<std::size_t>(view.height()) *
                                    4);
    glGetTextureImage(view.texture(), 0, GL_RGBA, GL_UNSIGNED_BYTE, static_cast<GLsizei>(bytes.size()), bytes.data());
    return bytes;
}

struct Frame {
    const char* what = "";
    double azimuth = 30, elevation = 20;
    std::optional<double> distance{};  // bounding-sphere radii
    Vec3d pan{0, 0, 0};
    int coverageSamples = 1;
    bool transparent = false;
    Color background = kWhite;
    bool checkerboard = true;
    bool aovs = false;     // the inspection mode: the whole frame, with u and I
    bool lines = false;    // a line set: the whole frame, strokes drawn over it
    double cutoff = 0;     // added to layer 0's cut-off (an edit on the same G-buffer)
    bool shadows = false;  // the casting style
};

TEST(ViewOrbit, ReusedViewGivesTheFreshViewsAndTheRendersBits) {
    std::unique_ptr<gl::Context> context = gl::Context::createHeadless();
    const geometry::Mesh mesh = geometry::makeDefaultScene();
    render::ViewRenderer reused(*context);
    reused.setMesh(mesh);
    render::SceneRenderer scene(*context);
    scene.setMesh(mesh);
    const Style eight = loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_layers.json");
    Style casting = loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_lines_shadows.json");
    const std::vector<LineSet> lineSets = casting.lines;
    casting.lines.clear();
    ASSERT_FALSE(lineSets.empty());
    // An orbit, closer (the mesh past the frame's edges), far (a small rectangle: the last
    // frame's pixels left behind), panned half off and wholly off the frame, edits on one
    // G-buffer, other backgrounds, transparent over checkers, anti-aliased edges, the
    // inspection mode and lines (whole frames) between rectangles, shadows.
    const Color blue{0.2, 0.4, 0.6};
    const std::vector<Frame> frames = {
        {.what = "orbit 0"},
        {.what = "orbit 1", .azimuth = 32},
        {.what = "orbit 2", .azimuth = 34, .elevation = 24},
        {.what = "closer", .azimuth = 36, .elevation = 24, .distance = 0.6},
        {.what = "far", .azimuth = 38, .elevation = 24, .distance = 5.0},
        {.what = "panned half off", .azimuth = 38, .elevation = 24, .distance = 2.0, .pan = {1.6, 0.3, 0}},
        {.what = "panned off", .azimuth = 38, .elevation = 24, .distance = 2.0, .pan = {9.0, 0, 0}},
        {.what = "back", .azimuth = 40, .background = blue},
        {.what = "edit", .azimuth = 40, .background = blue, .cutoff = 3.0},
        {.what = "edit again", .azimuth = 40, .background = blue, .cutoff = -2.0},
        {.what = "transparent", .azimuth = 44, .distance = 3.0, .transparent = true},
        {.what = "transparent moved", .azimuth = 46, .distance = 2.5, .pan = {-0.5, 0.2, 0}, .transparent = true},
        {.what = "transparent, no checkers",
         .azimuth = 48,
         .distance = 2.5,
         .pan = {-0.5, 0.2, 0},
         .transparent = true,
         .checkerboard = false},
        {.what = "anti-aliased", .azimuth = 50, .coverageSamples = 4},
        {.what = "inspection", .azimuth = 52, .distance = 3.0, .aovs = true},
        {.what = "after inspection", .azimuth = 54, .distance = 4.0},
        {.what = "lines", .azimuth = 56, .distance = 2.0, .lines = true},
        {.what = "after lines", .azimuth = 58, .distance = 3.0},
        {.what = "shadows", .azimuth = 60, .elevation = 25, .distance = 2.5, .shadows = true},
        {.what = "shadows moved", .azimuth = 62, .elevation = 25, .distance = 2.0, .pan = {0.3, 0, 0}, .shadows = true},
        {.what = "shadows, an edit",
         .azimuth = 62,
         .elevation = 25,
         .distance = 2.0,
         .pan = {0.3, 0, 0},
         .cutoff = 4.0,
         .shadows = true},
        {.what = "last", .azimuth = 64, .elevation = 25},
    };
    render::RenderSettings settings;
    settings.width = 151;  // odd: the engine's quads end in a single column and row
    settings.height = 97;
    settings.shading = render::ShadingBackend::Cpu;
    int cropped = 0;
    for (const Frame& f : frames) {
        SCOPED_TRACE(f.what);
        Style style = f.shadows ? casting : eight;
        style.background.transparent = f.transparent;
        style.background.color = f.background;
        style.layers[0].cutoff = Param(style.layers[0].cutoff.constant() + f.cutoff);
        if (f.lines) {
            style.lines = lineSets;
        }
        settings.camera.azimuthDeg = f.azimuth;
        settings.camera.elevationDeg = f.elevation;
        settings.camera.distanceRadii = f.distance;
        settings.pan = f.pan;
        settings.coverageSamples = f.coverageSamples;
        render::ViewOptions options;
        options.forceCpu = true;
        options.checkerboard = f.checkerboard;
        options.aovs = f.aovs;
        const render::ViewFrameInfo info = reused.render(style, settings, options);
        render::ViewRenderer fresh(*context);
        fresh.setMesh(mesh);
        (void)fresh.render(style, settings, options);
        const std::vector<std::uint8_t> shown = displayed(reused);
        EXPECT_TRUE(shown == displayed(fresh)) << "displayed bytes";
        const render::RenderResult r = scene.render(style, settings);
        EXPECT_TRUE(sameBits(reused.shaded().color.data, r.image.color.data)) << "shaded colour";
        EXPECT_TRUE(sameBits(fresh.shaded().color.data, r.image.color.data)) << "fresh view's colour";
        std::vector<unsigned char> expected;
        render::displayBytes(r.image.color, reused.frame(), f.checkerboard, true, expected);
        EXPECT_TRUE(shown == expected) << "displayed bytes against render's colour";
        // The G-buffer picking reads: the whole read-back's, as a fresh view's.
        const image::GBuffer* g = reused.gbuffer();
        const image::GBuffer* h = fresh.gbuffer();
        ASSERT_NE(g, nullptr);
        ASSERT_NE(h, nullptr);
        EXPECT_EQ(g->width, settings.width);
        EXPECT_EQ(g->height, settings.height);
        image::GBuffer a = *g, b = *h;
        const auto pg = a.planes();
        const auto ph = b.planes();
        for (std::size_t p = 0; p < pg.size(); ++p) {
            EXPECT_TRUE(sameBits(*pg[p], *ph[p])) << "G-buffer plane " << p;
        }
        if (f.aovs) {
            EXPECT_EQ(reused.shaded().u.size(), style.layers.size());
        }
        cropped += !f.aovs && !f.lines ? 1 : 0;
        EXPECT_FALSE(info.path.empty());
    }
    EXPECT_GT(cropped, 16);
}

}  // namespace
}  // namespace primshade
