// Output formats of `primshade shade` (no GL): JPEG and its --quality, names that are no
// image file (an unknown extension, a folder), AOVs as one multilayer OpenEXR, and the
// messages for a preset given as a file name.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <stb_image.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

using CliFormats = Cli;

struct Decoded {
    int width = 0, height = 0, channels = 0;
    std::vector<unsigned char> bytes;
};

// A PNG or JPEG decoded to 8-bit RGB by stb_image.
Decoded decode8(const fs::path& file) {
    Decoded d;
    unsigned char* p = stbi_load(file.c_str(), &d.width, &d.height, &d.channels, 3);
    if (p != nullptr) {
        d.bytes.assign(p, p + static_cast<std::size_t>(d.width) * d.height * 3);
        stbi_image_free(p);
    }
    return d;
}

// The FLOAT channels of an OpenEXR file by name, each width * height values.
std::vector<std::pair<std::string, std::vector<float>>> exrChannels(const fs::path& file, int& width, int& height) {
    Imf::InputFile in(file.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    width = dw.max.x - dw.min.x + 1;
    height = dw.max.y - dw.min.y + 1;
    std::vector<std::pair<std::string, std::vector<float>>> out;
    for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
        out.emplace_back(it.name(), std::vector<float>(static_cast<std::size_t>(width) * height));
    }
    Imf::FrameBuffer fb;
    for (auto& [name, values] : out) {
        fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.data()), sizeof(float),
                                   sizeof(float) * static_cast<std::size_t>(width)));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return out;
}

// JPEG is a real format: a JFIF file of the image's size whose pixels are the PNG's up to
// JPEG's loss, smaller at a lower --quality.
TEST_F(CliFormats, ShadeWritesJpegWithItsQuality) {
    const std::string shade = "shade builtin:shapes --size 96x64 -q -s builtin:comic";
    ASSERT_EQ(run(shade + " -o " + path("a.png").string()).code, 0);
    const Result jpg = run(shade + " -o " + path("a.jpg").string());
    ASSERT_EQ(jpg.code, 0) << jpg.err;
    ASSERT_EQ(run(shade + " --quality 10 -o " + path("low.JPEG").string()).code, 0);
    const std::string bytes = slurp(path("a.jpg"));
    ASSERT_GE(bytes.size(), 4u);
    EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0xFF);  // SOI
    EXPECT_EQ(static_cast<unsigned char>(bytes[1]), 0xD8);
    const Decoded png = decode8(path("a.png")), jpeg = decode8(path("a.jpg"));
    ASSERT_EQ(jpeg.width, 96);
    ASSERT_EQ(jpeg.height, 64);
    ASSERT_EQ(png.bytes.size(), jpeg.bytes.size());
    double sum = 0;
    for (std::size_t i = 0; i < png.bytes.size(); ++i) {
        sum += std::abs(static_cast<int>(png.bytes[i]) - static_cast<int>(jpeg.bytes[i]));
    }
    EXPECT_LT(sum / static_cast<double>(png.bytes.size()), 4.0) << "mean error of quality 90";
    EXPECT_LT(fs::file_size(path("low.JPEG")), fs::file_size(path("a.jpg")));
    // No temporaries left.
    EXPECT_EQ(listing(), (std::vector<std::string>{"a.jpg", "a.png", "low.JPEG"}));
}

// A name that is no image file is misuse, said in one line before any work: an unknown
// extension lists the known ones, a folder says it is one.
TEST_F(CliFormats, UnknownExtensionsAndFoldersAreUsageErrors) {
    fs::create_directories(path("existing"));
    const std::string shade = "shade builtin:shapes --size 48x32 -o ";
    struct Case {
        std::string output;
        std::string says;
    };
    for (const Case& c :
         {Case{path("a.tif").string(), "unknown image extension \".tif\" (use .png, .jpg, .exr or .pfm)"},
          Case{path("noext").string(), "unknown image extension (none)"},
          Case{path("some/folder/").string(), "is a folder"}, Case{path("existing").string(), "is a folder"}}) {
        const Result r = run(shade + c.output);
        EXPECT_EQ(r.code, 2) << c.output << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
        EXPECT_EQ(r.err.find("unknown output extension \"\""), std::string::npos) << r.err;
    }
    // The options of a format are misuse with another one.
    for (const std::string& args :
         {shade + path("a.png").string() + " --quality 50", shade + path("a.jpg").string() + " --quality 0",
          shade + path("a.png").string() + " --aov-format exr",
          shade + path("a.png").string() + " --aov-dir " + path("d").string() + " --aov-format tiff"}) {
        const Result r = run(args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
    }
    EXPECT_EQ(listing(), std::vector<std::string>{"existing"});
}

// --aov-format exr: one multilayer OpenEXR with the channels layer<i>.u and layer<i>.I,
// holding exactly the values of the PFM AOVs, and no PFM.
TEST_F(CliFormats, AovsAsOneMultilayerExr) {
    const std::string shade = "shade builtin:shapes --size 40x24 -q -s builtin:comic -o ";
    ASSERT_EQ(run(shade + path("p.png").string() + " --aov-dir " + path("pfm").string()).code, 0);
    const Result r = run(shade + path("e.png").string() + " --aov-dir " + path("exr").string() + " --aov-format exr");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(slurp(path("p.png")) == slurp(path("e.png")));
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(path("exr"))) {
        files.push_back(e.path().filename().string());
    }
    ASSERT_EQ(files, std::vector<std::string>{"aovs.exr"});
    int w = 0, h = 0;
    const auto channels = exrChannels(path("exr/aovs.exr"), w, h);
    EXPECT_EQ(w, 40);
    EXPECT_EQ(h, 24);
    std::size_t pfmCount = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(path("pfm"))) {
        ++pfmCount;
    }
    ASSERT_GT(pfmCount, 0u);
    ASSERT_EQ(channels.size(), pfmCount);
    for (const auto& [name, values] : channels) {
        ASSERT_TRUE(fs::exists(path("pfm") / (name + ".pfm"))) << name;
        const image::ImageF pfm = image::readPfm(path("pfm") / (name + ".pfm"));
        ASSERT_EQ(pfm.data.size(), values.size()) << name;
        for (std::size_t i = 0; i < values.size(); ++i) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(pfm.data[i]), std::bit_cast<std::uint32_t>(values[i]))
                << name << " value " << i;
        }
    }
    // The multilayer file is an AOV output: -o may not name it.
    const Result same =
        run(shade + path("exr/aovs.exr").string() + " --aov-dir " + path("exr").string() + " --aov-format exr");
    EXPECT_EQ(same.code, 2) << same.err;
}

// A preset's name given as a style file that does not exist points at builtin:NAME.
TEST_F(CliFormats, PresetNameAsAStyleFileSuggestsBuiltin) {
    const Result r = run("shade builtin:shapes --size 32x24 -s comic -o " + path("a.png").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("builtin:comic"), std::string::npos) << r.err;
    // A missing file that is no preset says so without a suggestion.
    const Result other = run("shade builtin:shapes --size 32x24 -s nosuchstyle -o " + path("a.png").string());
    EXPECT_EQ(other.code, 1);
    EXPECT_EQ(other.err.find("builtin:"), std::string::npos) << other.err;
    EXPECT_FALSE(fs::exists(path("a.png")));
}

}  // namespace
}  // namespace primshade::clitest
