// `primshade shade` shades in bands of rows and writes each band while the next one shades
// (apps/cli/shade_cmd.cpp): the file holds the pixels of the whole image shaded at once,
// bit for bit, with and without SPEC §4b smoothing (whose quad bands pair rows from the
// bottom: an odd height puts a lone row at the top), and on the worst-case style.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <tuple>

#include "primshade/core/frame.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"
#include "tests/support/random_scenes.hpp"

namespace primshade::clitest {
namespace {

TEST_F(Cli, ShadeInBandsWritesTheWholeImagesPixels) {
    const std::string styles[] = {PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_layers.json",
                                  PRIMSHADE_SOURCE_DIR "/bench/styles/sixteen_anisotropic.json"};
    std::size_t compared = 0;
    for (const auto& [w, h, seed] : {std::tuple{97, 61, 3u}, std::tuple{64, 48, 4u}, std::tuple{33, 5, 5u}}) {
        const fs::path gb = path("gb" + std::to_string(seed));
        image::writeGBufferPfm(gb, test::randomGBuffer(w, h, seed));
        const image::GBuffer g = image::readGBuffer(gb, {});
        for (const std::string& style : styles) {
            for (const bool smooth : {true, false}) {
                SCOPED_TRACE(::testing::Message() << w << "x" << h << " " << style << " smooth " << smooth);
                const fs::path out = path("out.pfm");
                const Result r = run("shade " + gb.string() + " -s " + style + " -o " + out.string() + " -q" +
                                     (smooth ? "" : " --no-smooth"));
                ASSERT_EQ(r.code, 0) << r.err;
                const image::ImageF file = image::readPfm(out);
                const FrameSet frames = resolveFrames(loadStyle(style), g.materials, cpu::frameContextFor(g, 0));
                cpu::ShadeOptions options;
                options.smooth = smooth;
                const image::ImageF whole = cpu::encodeLinear(cpu::shade(g, frames, options), frames.styles.front(), 3);
                ASSERT_EQ(file.data.size(), whole.data.size());
                std::size_t differ = 0;
                for (std::size_t i = 0; i < whole.data.size(); ++i) {
                    differ += std::bit_cast<std::uint32_t>(file.data[i]) != std::bit_cast<std::uint32_t>(whole.data[i]);
                }
                EXPECT_EQ(differ, 0u);
                compared += whole.data.size();
            }
        }
    }
    EXPECT_GT(compared, 100000u);
}

}  // namespace
}  // namespace primshade::clitest
