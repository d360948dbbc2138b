// `primshade render`'s output names and camera options (issue 17): sequences with an
// unknown extension are misuse before any frame, JPEG stills and frames, --crf, AOVs as one
// multilayer EXR, --camera AZ,EL, --size WXH, close-ups inside the bounding sphere, --pan,
// and a file camera that cannot be used.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

using CliRenderFormats = Cli;

bool isJpeg(const std::string& bytes) {
    return bytes.size() > 3 && static_cast<unsigned char>(bytes[0]) == 0xFF &&
           static_cast<unsigned char>(bytes[1]) == 0xD8 && static_cast<unsigned char>(bytes[2]) == 0xFF;
}

// Before: `--frames 0:3 -o out_#.jpg` wrote PFM files called .jpg with exit 0. An unknown
// extension (or none) is a usage error for a sequence as for a still, before anything is
// rendered, and the hint for a name without '#' never suggests an unknown extension.
TEST_F(CliRenderFormats, SequencesWithAnUnknownExtensionAreMisuse) {
    for (const std::string& name : {"out_#.tif", "out_#.jpgx", "out_#", "frames/"}) {
        const Result r = run("render --size 32x24 --frames 0:3 -o " + path(name).string());
        EXPECT_EQ(r.code, 2) << name << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(name == std::string("frames/") ? "is a folder" : "unknown image extension"),
                  std::string::npos)
            << r.err;
    }
    const Result hint = run("render --size 32x24 --frames 0:3 -o " + path("out.tif").string());
    EXPECT_EQ(hint.code, 2);
    EXPECT_EQ(hint.err.find("####.tif"), std::string::npos) << "suggests an unknown extension: " << hint.err;
    EXPECT_EQ(listing(), std::vector<std::string>{});
}

// JPEG stills and frames are JPEG files; --quality changes them.
TEST_F(CliRenderFormats, JpegStillsAndSequences) {
    ASSERT_EQ(run("render --size 64x48 -q -o " + path("a.jpg").string()).code, 0);
    ASSERT_EQ(run("render --size 64x48 -q --quality 20 -o " + path("b.jpg").string()).code, 0);
    EXPECT_TRUE(isJpeg(slurp(path("a.jpg"))));
    EXPECT_LT(fs::file_size(path("b.jpg")), fs::file_size(path("a.jpg")));
    const Result seq = run("render --size 64x48 -q --frames 0:1 --turntable 4 -o " + path("f_#.jpg").string());
    ASSERT_EQ(seq.code, 0) << seq.err;
    EXPECT_TRUE(isJpeg(slurp(path("f_0.jpg"))));
    EXPECT_TRUE(isJpeg(slurp(path("f_1.jpg"))));
    EXPECT_TRUE(slurp(path("f_0.jpg")) == slurp(path("a.jpg")));  // frame 0 is the still
    // A transparent style warns once: JPEG has no alpha.
    write("t.json", R"({"primshade_style": 1, "background": "transparent", "layers": []})");
    const Result t = run("render --size 32x24 -q -s " + path("t.json").string() + " -o " + path("t.jpg").string());
    EXPECT_EQ(t.code, 0) << t.err;
    EXPECT_EQ(lineCount(t.err), 1) << t.err;
    EXPECT_NE(t.err.find("JPEG has no alpha channel"), std::string::npos) << t.err;
    EXPECT_TRUE(isJpeg(slurp(path("t.jpg"))));
    EXPECT_EQ(run("render --size 64x48 -q --quality 50 -o " + path("a.png").string()).code, 2);
    EXPECT_EQ(run("render --size 64x48 -q --crf 20 -o " + path("a.png").string()).code, 2);
    EXPECT_EQ(run("render --size 64x48 -q --frames 0:1 --crf 20 -o " + path("g.gif").string()).code, 2);
    EXPECT_EQ(run("render --size 64x48 -q --frames 0:1 --crf 52 -o " + path("v.mp4").string()).code, 2);
}

// --crf is libx264's: a lower CRF gives a larger video.
TEST_F(CliRenderFormats, CrfSetsTheVideoQuality) {
    if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0 && std::getenv("PRIMSHADE_FFMPEG") == nullptr) {
        GTEST_SKIP() << "no ffmpeg";
    }
    const std::string base = "render --size 96x64 -q --frames 0:5 --turntable 1 ";
    const Result fine = run(base + "--crf 2 -o " + path("fine.mp4").string());
    ASSERT_EQ(fine.code, 0) << fine.err;
    ASSERT_EQ(run(base + "--crf 45 -o " + path("coarse.mp4").string()).code, 0);
    EXPECT_GT(fs::file_size(path("fine.mp4")), fs::file_size(path("coarse.mp4")));
}

// render --aov-dir D --aov-format exr: one aovs.exr whose channels layer<i>.u and
// layer<i>.I (and comic's line AOV, "lines") hold exactly the values of the PFM AOVs, the
// image unchanged.
TEST_F(CliRenderFormats, RenderAovsAsOneMultilayerExr) {
    const std::string base = "render --size 48x32 -q -s builtin:comic --max-band-pixels 700 ";
    const Result r = run(base + "--aov-dir " + path("aov").string() + " --aov-format exr -o " + path("a.png").string());
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(run(base + "--aov-dir " + path("pfm").string() + " -o " + path("b.png").string()).code, 0);
    EXPECT_TRUE(slurp(path("a.png")) == slurp(path("b.png")));
    std::vector<std::string> aovFiles;
    for (const auto& e : fs::directory_iterator(path("aov"))) {
        aovFiles.push_back(e.path().filename().string());
    }
    EXPECT_EQ(aovFiles, std::vector<std::string>{"aovs.exr"});
    Imf::InputFile in(path("aov/aovs.exr").c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    ASSERT_EQ(w, 48);
    ASSERT_EQ(h, 32);
    std::vector<std::pair<std::string, std::vector<float>>> channels;
    for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it) {
        channels.emplace_back(it.name(), std::vector<float>(static_cast<std::size_t>(w) * h));
    }
    ASSERT_EQ(channels.size(), 7u);  // comic: 3 layers' u and I, and its lines
    Imf::FrameBuffer fb;
    for (auto& [name, values] : channels) {
        fb.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(values.data()), sizeof(float),
                                   sizeof(float) * static_cast<std::size_t>(w)));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    for (const auto& [name, values] : channels) {
        const fs::path pfm = path("pfm") / (name + ".pfm");
        ASSERT_TRUE(fs::exists(pfm)) << name;
        const image::ImageF expected = image::readPfm(pfm);
        ASSERT_EQ(expected.data.size(), values.size());
        for (std::size_t i = 0; i < values.size(); ++i) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(expected.data[i]), std::bit_cast<std::uint32_t>(values[i]))
                << name << " value " << i;
        }
    }
}

// --camera AZ,EL is AZ,EL,auto; --size 96X54 is 96x54; a camera inside the bounding
// sphere renders a close-up; --pan X,Y,Z moves the orbit centre (0,0,0: no change).
TEST_F(CliRenderFormats, CameraSizeAndPanConveniences) {
    const std::string base = "render --size 96x54 -q ";
    ASSERT_EQ(run(base + "--camera 40,15,auto -o " + path("auto.png").string()).code, 0);
    ASSERT_EQ(run(base + "--camera 40,15 -o " + path("two.png").string()).code, 0);
    EXPECT_TRUE(slurp(path("auto.png")) == slurp(path("two.png")));
    ASSERT_EQ(run("render --size 96X54 -q --camera 40,15 -o " + path("capital.png").string()).code, 0);
    EXPECT_TRUE(slurp(path("auto.png")) == slurp(path("capital.png")));
    const Result close = run(base + "--camera 40,15,0.6 -o " + path("close.png").string());
    ASSERT_EQ(close.code, 0) << close.err;
    EXPECT_TRUE(slurp(path("auto.png")) != slurp(path("close.png")));
    ASSERT_EQ(run(base + "--camera 40,15 --pan 0,0,0 -o " + path("pan0.png").string()).code, 0);
    EXPECT_TRUE(slurp(path("auto.png")) == slurp(path("pan0.png")));
    ASSERT_EQ(run(base + "--camera 40,15 --pan 0.4,-0.2,0.1 -o " + path("pan.png").string()).code, 0);
    EXPECT_TRUE(slurp(path("auto.png")) != slurp(path("pan.png")));
    // The editor's line: --camera AZ,EL,D --pan X,Y,Z.
    ASSERT_EQ(run(base + "--camera 40,15,3 --pan 0.4,-0.2,0.1 -o " + path("editor.png").string()).code, 0);
    // An orthographic camera inside the sphere says how to get a close-up.
    const Result ortho = run(base + "--ortho --camera 40,15,0.6 -o " + path("o.png").string());
    EXPECT_EQ(ortho.code, 2);
    EXPECT_NE(ortho.err.find("close-up"), std::string::npos) << ortho.err;
}

// A glTF with one triangle at the origin and a camera at z = cz looking down -Z.
std::string gltfWithCamera(double cz) {
    return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
 "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0, 0, )" +
           std::to_string(cz) + R"(]}],
 "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "aspectRatio": 1.5}}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
 "buffers": [{"byteLength": 36,
   "uri": "data:application/octet-stream;base64,AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAA"}],
 "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
   "min": [-1, -1, 0], "max": [1, 1, 0]}]})";
}

// Before: a file camera looking away from the scene wrote blank frames with exit 0.
TEST_F(CliRenderFormats, FileCameraThatSeesNothingIsAnError) {
    write("front.gltf", gltfWithCamera(5));
    write("behind.gltf", gltfWithCamera(-5));
    const Result ok = run("render " + path("front.gltf").string() + " --size 60x40 -q --camera-from-file -o " +
                          path("f.png").string());
    ASSERT_EQ(ok.code, 0) << ok.err;
    for (const std::string& extra :
         {std::string(" -o ") + path("b.png").string(), std::string(" --frames 0:2 -o ") + path("b_#.png").string()}) {
        const Result r = run("render " + path("behind.gltf").string() + " --size 60x40 -q --camera-from-file" + extra);
        EXPECT_EQ(r.code, 1) << extra << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("does not see the scene"), std::string::npos) << r.err;
    }
    EXPECT_EQ(listing(), (std::vector<std::string>{"behind.gltf", "f.png", "front.gltf"}));
    EXPECT_EQ(
        run("render " + path("front.gltf").string() + " --camera-from-file --pan 1,0,0 -o " + path("p.png").string())
            .code,
        2);
}

// Empty or garbage meshes say what is wrong in the user's words, not the importer's.
TEST_F(CliRenderFormats, GarbageMeshesSayWhatIsWrong) {
    write("garbage.obj", "\x01\x02\x03 not a mesh at all\n\x7f\x7f\n");
    write("garbage.fbx", "; FBX 7.4.0 project file\n,,, this is not FBX\n");
    write("text.stl", "hello world\n");
    struct Case {
        std::string file, says;
    };
    for (const Case& c : {Case{"garbage.obj", "no triangles"}, Case{"garbage.fbx", "not a readable .fbx file"},
                          Case{"text.stl", ".stl"}}) {
        const Result r = run("render " + path(c.file).string() + " --size 32x24 -o " + path("m.png").string());
        EXPECT_EQ(r.code, 1) << c.file << ": " << r.err;
        EXPECT_EQ(lineCount(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
        for (const char* internal : {"aiScene", "mNumMeshes", "TOK_", "Validation failed", "FBX-Parser"}) {
            EXPECT_EQ(r.err.find(internal), std::string::npos) << r.err;
        }
    }
    EXPECT_FALSE(fs::exists(path("m.png")));
}

}  // namespace
}  // namespace primshade::clitest
