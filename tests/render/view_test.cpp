// The editor's interactive view (include/primshade/render/view.hpp): its pixels are
// `primshade render`'s pixels, and its display bytes are the PNG's bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/gl/context.hpp"
#include "primshade/render/render.hpp"
#include "primshade/render/view.hpp"

namespace primshade {
namespace {

Style preset(const char* name) { return parseStyle(*presetStyleJson(name), name); }

// PNG's quantisation of a display value (SPEC §4): floor(255 x + 0.5), clamped.
unsigned char pngByte(float display) {
    const float x = std::isnan(display) ? 0.0f : std::clamp(display, 0.0f, 1.0f);
    return static_cast<unsigned char>(std::floor(255.0f * x + 0.5f));
}

TEST(DisplayBytes, LinearBytesAreTheCountOfSrgbStepsBelow) {
    // A linear value's byte is the number of steps (the linear values of the sRGB byte
    // midpoints) at or below it: checked on a dense sweep of floats, on every step and
    // on its two float neighbours, and on the edge values.
    std::vector<float> steps;
    for (int i = 1; i <= 255; ++i) {
        steps.push_back(srgbToLinear((static_cast<float>(i) - 0.5f) / 255.0f));
    }
    std::vector<float> values = {0.0f,
                                 -0.0f,
                                 -1.0f,
                                 1.0f,
                                 1.5f,
                                 std::numeric_limits<float>::infinity(),
                                 std::numeric_limits<float>::quiet_NaN(),
                                 std::numeric_limits<float>::denorm_min()};
    for (std::uint32_t bits = 0; bits <= 0x3F800000u; bits += 997) {
        values.push_back(std::bit_cast<float>(bits));
    }
    for (const float t : steps) {
        values.push_back(t);
        values.push_back(std::nextafter(t, 0.0f));
        values.push_back(std::nextafter(t, 2.0f));
    }
    image::ImageF color(static_cast<int>(values.size()), 1, 4);
    for (std::size_t i = 0; i < values.size(); ++i) {
        color.data[4 * i] = color.data[4 * i + 1] = color.data[4 * i + 2] = values[i];
        color.data[4 * i + 3] = 1.0f;
    }
    FrameUniforms frame{};
    frame.blendSpace = static_cast<std::int32_t>(BlendSpace::Linear);
    std::vector<unsigned char> bytes;
    render::displayBytes(color, frame, false, false, bytes);
    ASSERT_EQ(bytes.size(), 4 * values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        const float x = values[i];
        const auto expected =
            static_cast<unsigned char>(x > 0.0f ? std::upper_bound(steps.begin(), steps.end(), x) - steps.begin() : 0);
        ASSERT_EQ(bytes[4 * i], expected) << "x = " << x << " (bits " << std::bit_cast<std::uint32_t>(x) << ")";
        EXPECT_EQ(bytes[4 * i + 3], 255);
        if (x > 0.0f && x < 1.0f) {
            // The same byte as encoding then quantising, up to float rounding at a step.
            EXPECT_LE(std::abs(static_cast<int>(bytes[4 * i]) - pngByte(linearToSrgb(x))), 1) << x;
        }
    }
}

// The view and a SceneRenderer on one headless context, the default scene in both, and
// the settings of a small frame shaded by the C++ engine.
class ViewRenderer : public ::testing::Test {
protected:
    ViewRenderer() {
        const geometry::Mesh mesh = geometry::makeDefaultScene();
        scene.setMesh(mesh);
        view.setMesh(mesh);
        settings.width = 96;
        settings.height = 64;
        settings.shading = render::ShadingBackend::Cpu;
    }
    std::unique_ptr<gl::Context> context = gl::Context::createHeadless();
    render::SceneRenderer scene{*context};
    render::ViewRenderer view{*context};
    render::RenderSettings settings;
};

TEST_F(ViewRenderer, PixelsAreTheRendersPixels) {
    // The view on the default scene, shaded by the C++ engine, against SceneRenderer::render
    // with the same settings and style: the same colour floats, and display bytes equal
    // to the PNG `render` writes (rows bottom first, as GL's texture).
    for (const char* name : {"comic", "wrapped"}) {
        SCOPED_TRACE(name);
        const Style style = preset(name);
        const render::RenderResult render = scene.render(style, settings);
        render::ViewOptions options;
        options.forceCpu = true;
        options.checkerboard = false;
        (void)view.render(style, settings, options);
        ASSERT_EQ(view.width(), 96);
        ASSERT_EQ(view.height(), 64);
        ASSERT_EQ(view.shaded().color.data, render.image.color.data);
        std::vector<unsigned char> bytes;
        render::displayBytes(view.shaded().color, view.frame(), false, true, bytes);
        const image::ImageF display = cpu::encodeDisplay(render.image, render.frame);
        const int channels = display.channels;
        int differing = 0;
        for (int y = 0; y < 64; ++y) {
            for (int x = 0; x < 96; ++x) {
                const float* p = display.row(y) + static_cast<std::ptrdiff_t>(channels * x);
                const unsigned char* q = bytes.data() + 4 * (static_cast<std::size_t>(63 - y) * 96 + x);
                for (int c = 0; c < 3; ++c) {
                    // Opaque pixels (a transparent style's uncovered ones show their colour).
                    const bool opaque = channels == 3 || p[3] >= 1.0f;
                    if (opaque && std::abs(static_cast<int>(q[c]) - pngByte(p[c])) > 1) {
                        ++differing;
                    }
                }
            }
        }
        EXPECT_EQ(differing, 0);
    }
}

TEST_F(ViewRenderer, EditFramesHaveTheRendersPixels) {
    // Frame after frame on one G-buffer (the editor while a slider moves): the changed
    // layer's first pass only (cpu::ShadeCache), the ink lines extracted once and drawn
    // again; each frame the same colour floats as a fresh render of the edited style.
    render::ViewOptions options;
    options.forceCpu = true;
    options.checkerboard = false;
    Style style = preset("comic");  // three layers and a line set
    ASSERT_EQ(style.layers.size(), 3u);
    ASSERT_FALSE(style.lines.empty());
    const auto expectRenders = [&](int layersComputed, const char* what) {
        SCOPED_TRACE(what);
        const render::ViewFrameInfo info = view.render(style, settings, options);
        EXPECT_EQ(info.layersComputed, layersComputed);
        EXPECT_EQ(view.shaded().color.data, scene.render(style, settings).image.color.data);
    };
    expectRenders(3, "first frame");
    style.layers[1].cutoff = Param(60.0);
    expectRenders(1, "layer 1's cut-off");
    style.layers[1].cutoff = Param(64.0);
    expectRenders(1, "layer 1's cut-off again");
    style.lines[0].width = Param(5.0);
    expectRenders(0, "the line set's width (no layer changed)");
    style.layers[0].opacity = Param(0.5);
    expectRenders(1, "layer 0's opacity");
}

}  // namespace
}  // namespace primshade
