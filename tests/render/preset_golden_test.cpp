// Every preset of styles/ renders the built-in scene as its small golden image says
// (tests/data/golden/presets/NAME.png, 160x120, CPU shading, time 0), and carries a
// name and a description. Run with PRIMSHADE_UPDATE_GOLDEN=1 to rewrite the goldens.
//
// Tolerance: a pixel differs when one channel is off by more than 5/255; at most 0.5% of
// the pixels may differ (the rasteriser's and libm's last bits move silhouette pixels and
// band edges), as for the default scene's golden in render_test.cpp.
//
// Re-made for anti-aliased silhouettes (the default 4 coverage samples; issue 9): against
// the hard-edged goldens 1.1% to 1.7% of the pixels moved by more than 5/255, all on the
// silhouettes, which the tolerance above catches. Looked at, before and after side by side
// and 8x crops: the same pictures with smooth outer edges, no dark or bright fringe.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <stb_image.h>
#include <stb_image_write.h>

#include "primshade/core/presets.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/geometry/shapes.hpp"
#include "primshade/render/render.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxChannelDiff = 5;
constexpr double kMaxDifferingFraction = 0.005;

std::vector<unsigned char> toBytes(const image::ImageF& img) {
    std::vector<unsigned char> bytes(img.data.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        bytes[i] = static_cast<unsigned char>(std::floor(255.0f * std::clamp(img.data[i], 0.0f, 1.0f) + 0.5f));
    }
    return bytes;
}

TEST(PresetGolden, EveryPresetMatchesItsGolden) {
    render::SceneRenderer renderer;
    renderer.setMesh(geometry::makeDefaultScene());
    render::RenderSettings settings;
    settings.width = 160;
    settings.height = 120;
    settings.shading = render::ShadingBackend::Cpu;
    const fs::path dir = fs::path(PRIMSHADE_SOURCE_DIR) / "tests/data/golden/presets";
    const bool update = std::getenv("PRIMSHADE_UPDATE_GOLDEN") != nullptr;
    const std::vector<std::string> names = presetStyleNames();
    EXPECT_GE(names.size(), 12u);
    for (const std::string& name : names) {
        SCOPED_TRACE(name);
        const Style style = parseStyle(*presetStyleJson(name), name);
        EXPECT_EQ(style.name, name);  // the file name is the style's name
        EXPECT_GT(style.description.size(), 20u) << "a one-line description";
        EXPECT_EQ(style.description.find('\n'), std::string::npos);

        const render::RenderResult r = renderer.render(style, settings);
        const image::ImageF display = cpu::encodeDisplay(r.image, r.frame);
        const int channels = display.channels;
        const std::vector<unsigned char> got = toBytes(display);
        const fs::path golden = dir / (name + ".png");
        if (update) {
            fs::create_directories(dir);
            stbi_write_png(golden.c_str(), display.width, display.height, channels, got.data(),
                           display.width * channels);
            continue;
        }
        int w = 0, h = 0, n = 0;
        unsigned char* ref = stbi_load(golden.c_str(), &w, &h, &n, channels);
        ASSERT_NE(ref, nullptr) << golden << " missing (PRIMSHADE_UPDATE_GOLDEN=1 writes it)";
        ASSERT_EQ(w, display.width);
        ASSERT_EQ(h, display.height);
        std::size_t over = 0;
        const std::size_t pixels = got.size() / static_cast<std::size_t>(channels);
        for (std::size_t i = 0; i < pixels; ++i) {
            int worst = 0;
            for (int c = 0; c < channels; ++c) {
                const std::size_t k = i * static_cast<std::size_t>(channels) + static_cast<std::size_t>(c);
                worst = std::max(worst, std::abs(static_cast<int>(got[k]) - static_cast<int>(ref[k])));
            }
            over += worst > kMaxChannelDiff ? 1 : 0;
        }
        stbi_image_free(ref);
        const double fraction = static_cast<double>(over) / static_cast<double>(pixels);
        if (fraction > kMaxDifferingFraction) {
            const std::string actual = name + ".actual.png";
            stbi_write_png(actual.c_str(), display.width, display.height, channels, got.data(),
                           display.width * channels);
        }
        EXPECT_LE(fraction, kMaxDifferingFraction) << "see " << name << ".actual.png in " << fs::current_path();
    }
    if (update) {
        GTEST_SKIP() << "goldens updated in " << dir;
    }
}

}  // namespace
}  // namespace primshade
