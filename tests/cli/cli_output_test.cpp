// What `primshade shade` writes, end to end, against values derived by hand from SPEC §4
// and the IEC 61966-2-1 sRGB curves (not from primshade's code), and what a command that
// fails after some of its outputs were written leaves behind (nothing).
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <stb_image.h>

#include <array>
#include <cmath>
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

// IEC 61966-2-1 (the standard's piecewise curves, written here from the standard).
double iecEncode(double x) { return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1 / 2.4) - 0.055; }
double iecDecode(double x) { return x <= 0.04045 ? x / 12.92 : std::pow((x + 0.055) / 1.055, 2.4); }
// SPEC §4: 8-bit = floor(255 clamp(x, 0, 1) + 0.5).
int byteOf(double x) { return static_cast<int>(std::floor(255 * std::clamp(x, 0.0, 1.0) + 0.5)); }

using Rgb = std::array<double, 3>;
constexpr Rgb kBase{0x33 / 255.0, 0x66 / 255.0, 0x99 / 255.0};
constexpr Rgb kLayer{0xff / 255.0, 0xcc / 255.0, 0x11 / 255.0};
constexpr Rgb kBackground{0xf0 / 255.0, 0xe0 / 255.0, 0xd0 / 255.0};
constexpr double kOpacity = 0.5;
// Coverage of the four pixels of the G-buffer (every normal faces the camera). The colours
// and coverages keep every expected PNG byte at least 0.07 away from a rounding boundary.
constexpr std::array<double, 4> kCoverage{1.0, 0.4, 0.0, 0.25};

std::string styleJson(const std::string& blendSpace, bool transparent) {
    return R"({"primshade_style": 1, "base": "#336699", "blend_space": ")" + blendSpace + R"(", "background": )" +
           (transparent ? std::string(R"("transparent")") : std::string(R"("#f0e0d0")")) +
           R"(, "layers": [{"light": {"direction": [0, 0, 1], "space": "view"}, "cutoff": 180, "falloff": 180,
              "opacity": 0.5, "ramp": {"stops": [{"pos": 0, "color": "#ffcc11"}]}}]})";
}

// A 4x1 orthographic PFM G-buffer: N = +Z (u = 0 for the view light: I = 1), A as above.
void writeFlatGBuffer(const fs::path& folder) {
    image::GBuffer g;
    g.width = 4;
    g.height = 1;
    g.nx.assign(4, 0.0f);
    g.ny.assign(4, 0.0f);
    g.nz.assign(4, 1.0f);
    for (double a : kCoverage) {
        g.a.push_back(static_cast<float>(a));
    }
    image::writeGBufferPfm(folder, g);
}

// What SPEC §4 says pixel i is: rgb in linear light, straight (before premultiplication),
// alpha, and the display rgb of the PNG.
struct Expected {
    Rgb linear{};   // EXR/PFM rgb before premultiplication
    Rgb display{};  // PNG rgb (straight)
    double alpha = 1;
};

Expected expected(const std::string& blendSpace, bool transparent, std::size_t i) {
    const bool linear = blendSpace == "linear";
    const double A = kCoverage[i];
    Expected e;
    e.alpha = transparent ? A : 1.0;
    for (std::size_t c = 0; c < 3; ++c) {
        // The layer: over, a = I K_a opacity = 0.5, in the blend space.
        const double base = linear ? iecDecode(kBase[c]) : kBase[c];
        const double k = linear ? iecDecode(kLayer[c]) : kLayer[c];
        const double C = base * (1 - kOpacity) + k * kOpacity;
        double out = C;
        if (!transparent) {
            const double bg = linear ? iecDecode(kBackground[c]) : kBackground[c];
            out = bg * (1 - A) + C * A;
        } else if (A == 0) {
            out = 0;
        }
        e.linear[c] = linear ? out : iecDecode(out);
        e.display[c] = linear ? iecEncode(out) : out;
    }
    return e;
}

std::vector<float> readExrChannel(const fs::path& p, const char* name) {
    Imf::InputFile in(p.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    std::vector<float> v(static_cast<std::size_t>(dw.max.x - dw.min.x + 1) *
                         static_cast<std::size_t>(dw.max.y - dw.min.y + 1));
    Imf::FrameBuffer fb;
    fb.insert(name, Imf::Slice::Make(Imf::FLOAT, v.data(), dw));
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return v;
}

class CliOutputs : public Cli {};

TEST_F(CliOutputs, PngExrAndPfmHoldTheIecEncodedComposite) {
    writeFlatGBuffer(path("g"));
    for (const std::string space : {"srgb", "linear"}) {
        for (const bool transparent : {false, true}) {
            const std::string name = space + (transparent ? "_transparent" : "_opaque");
            SCOPED_TRACE(name);
            write(name + ".json", styleJson(space, transparent));
            const std::string common = "shade " + path("g").string() + " -s " + path(name + ".json").string();
            const fs::path png = path(name + ".png"), exr = path(name + ".exr"), pfm = path(name + ".pfm");
            ASSERT_EQ(run(common + " -o " + png.string()).code, 0);
            ASSERT_EQ(run(common + " -o " + exr.string()).code, 0);

            int w = 0, h = 0, n = 0;
            stbi_uc* bytes = stbi_load(png.c_str(), &w, &h, &n, 0);
            ASSERT_NE(bytes, nullptr);
            ASSERT_EQ(w, 4);
            ASSERT_EQ(n, transparent ? 4 : 3);
            const std::vector<float> R = readExrChannel(exr, "R"), G = readExrChannel(exr, "G"),
                                     B = readExrChannel(exr, "B"), A = readExrChannel(exr, "A");
            const std::array<const std::vector<float>*, 3> rgb{&R, &G, &B};
            for (std::size_t i = 0; i < 4; ++i) {
                const Expected e = expected(space, transparent, i);
                const bool empty = transparent && kCoverage[i] == 0;
                for (std::size_t c = 0; c < 3; ++c) {
                    // PNG: straight display values (0 where nothing is shaded, alpha 0).
                    EXPECT_EQ(bytes[static_cast<std::size_t>(n) * i + c], empty ? 0 : byteOf(e.display[c]))
                        << "PNG pixel " << i << " channel " << c;
                    // EXR: linear light, premultiplied by alpha.
                    EXPECT_NEAR((*rgb[c])[i], e.linear[c] * e.alpha, 2e-6) << "EXR pixel " << i << " channel " << c;
                }
                if (transparent) {
                    EXPECT_EQ(bytes[4 * i + 3], byteOf(e.alpha)) << "PNG alpha " << i;
                }
                EXPECT_NEAR(A[i], e.alpha, 1e-7) << "EXR alpha " << i;
            }
            stbi_image_free(bytes);

            if (!transparent) {  // PFM has no alpha: opaque styles only (docs: a transparent one warns)
                ASSERT_EQ(run(common + " -o " + pfm.string()).code, 0);
                const image::ImageF img = image::readPfm(pfm);
                ASSERT_EQ(img.channels, 3);
                for (std::size_t i = 0; i < 4; ++i) {
                    const Expected e = expected(space, false, i);
                    for (std::size_t c = 0; c < 3; ++c) {
                        EXPECT_NEAR(img.data[3 * i + c], e.linear[c], 2e-6) << "PFM pixel " << i << " channel " << c;
                    }
                }
            }
        }
    }
}

// Regular files under the test folder, temporaries included.
std::vector<std::string> regularFiles(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) {
            names.push_back(fs::relative(e.path(), dir).string());
        }
    }
    std::sort(names.begin(), names.end());
    return names;
}

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) {
        s += (s.empty() ? "" : ", ") + n;
    }
    return s;
}

// The AOVs are written (under temporary names) before the main output; here the main
// output is an existing folder, which fails only once its turn comes.
TEST_F(CliOutputs, MainOutputFailingAfterTheAovsLeavesNoFile) {
    fs::create_directories(path("taken.png"));
    const Result r = run("shade builtin:shapes --size 48x32 -s builtin:two-tone --aov-dir " + path("aovs").string() +
                         " -o " + path("taken.png").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("taken.png"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << "names a temporary: " << r.err;
    EXPECT_EQ(joined(regularFiles(dir_)), "") << "left behind";
}

// Writing the main output itself fails (the file size limit, EFBIG) after the AOVs were
// written in full: its temporary and the AOVs' are removed, no final file appears.
TEST_F(CliOutputs, MainOutputWriteErrorAfterTheAovsLeavesNoFile) {
    // 64x48: each AOV PFM is 12 KiB, the RGB PFM 36 KiB; a limit of 30 blocks (15 KiB
    // with /bin/sh's 512-byte blocks, 30 KiB with 1024-byte ones) lets every AOV through
    // and stops the main output. SIGXFSZ is ignored so that write() fails with EFBIG.
    const std::string cmd = "ulimit -f 30; trap '' XFSZ; exec " + std::string(PRIMSHADE_CLI) +
                            " shade builtin:shapes --size 64x48 -s builtin:two-tone --aov-dir " +
                            path("aovs").string() + " -o " + path("out.pfm").string() + " 2>" +
                            path("err.txt").string();
    const int status = std::system(cmd.c_str());
    const std::string err = slurp(path("err.txt"));
    fs::remove(path("err.txt"));
    ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal: " << err;
    EXPECT_EQ(WEXITSTATUS(status), 1) << err;
    EXPECT_EQ(lineCount(err), 1) << err;
    EXPECT_NE(err.find("out.pfm"), std::string::npos) << err;
    EXPECT_EQ(joined(regularFiles(dir_)), "") << "left behind";
}

// A failed command keeps an existing output and existing AOVs byte for byte.
TEST_F(CliOutputs, FailureAfterTheAovsKeepsExistingFilesUnchanged) {
    fs::create_directories(path("aovs"));
    write("aovs/layer0.u.pfm", "old u");
    fs::create_directories(path("taken.png"));
    const Result r = run("shade builtin:shapes --size 48x32 -s builtin:comic --aov-dir " + path("aovs").string() +
                         " -o " + path("taken.png").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(slurp(path("aovs/layer0.u.pfm")), "old u");
    EXPECT_EQ(joined(regularFiles(dir_)), "aovs/layer0.u.pfm");
}

}  // namespace
}  // namespace primshade::clitest
