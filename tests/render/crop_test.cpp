// A one-band frame shaded by the C++ engine reads back and shades only the mesh's
// rectangle (src/render/crop.hpp): its image is the whole frame's shading, bit for bit.
// The whole-frame path is the one a render keeping its G-buffer takes (keepGBuffer), so the
// two are compared on the same renderer: styles with shadows, a transparent background,
// odd sizes (a last quad of one column or row), the mesh cut by the frame's edges, one and
// four coverage samples.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <optional>
#include <string>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"

namespace primshade {
namespace {

Style withoutLines(Style s) {
    s.lines.clear();  // lines take the whole-frame path (their depth is the read-back's)
    return s;
}

TEST(SceneRendererCrop, AOneBandFrameOnTheMeshsRectangleIsTheWholeFramesShading) {
    render::SceneRenderer r;
    r.setMesh(geometry::makeDefaultScene());
    Style transparent = withoutLines(parseStyle(*presetStyleJson("comic"), "comic"));
    transparent.background.transparent = true;
    const Style styles[] = {withoutLines(parseStyle(*presetStyleJson("default"), "default")),
                            withoutLines(loadStyle(PRIMSHADE_SOURCE_DIR "/bench/styles/eight_lines_shadows.json")),
                            transparent};
    int frames = 0;
    for (const Style& style : styles) {
        for (const int coverage : {1, 4}) {
            for (const auto& [w, h, distance] :
                 {std::tuple{321, 181, 0.0}, std::tuple{320, 180, 1.15}, std::tuple{97, 240, 0.0}}) {
                render::RenderSettings s;
                s.width = w, s.height = h;
                s.shading = render::ShadingBackend::Cpu;
                s.coverageSamples = coverage;
                s.camera.azimuthDeg = 40 + 10 * frames;
                if (distance > 0) {
                    s.camera.distanceRadii = distance;  // the scene runs off the frame
                }
                const render::RenderResult cropped = r.render(style, s);
                render::RenderSettings whole = s;
                whole.keepGBuffer = true;
                const render::RenderResult full = r.render(style, whole);
                const std::string what = style.name + " " + std::to_string(w) + "x" + std::to_string(h) + " at " +
                                         std::to_string(coverage) + " samples";
                ASSERT_EQ(cropped.image.color.data.size(), full.image.color.data.size()) << what;
                int differ = 0;
                for (std::size_t i = 0; i < full.image.color.data.size(); ++i) {
                    differ += std::bit_cast<std::uint32_t>(cropped.image.color.data[i]) !=
                                      std::bit_cast<std::uint32_t>(full.image.color.data[i])
                                  ? 1
                                  : 0;
                }
                EXPECT_EQ(differ, 0) << what;
                ++frames;
            }
        }
    }
}

}  // namespace
}  // namespace primshade
