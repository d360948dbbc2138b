// `primshade render` options against the values they name (the camera the G-buffer header
// records, supersampling as a box filter), and a render that fails after writing its AOVs
// and G-buffer leaves nothing behind.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"
#include "tests/cli/cli_harness.hpp"

namespace primshade::clitest {
namespace {

using Vec = std::array<double, 3>;

double rad(double deg) { return deg * std::numbers::pi / 180; }

// The camera's axes in world space from worldToCamera (row vectors: p_view = p M, so
// column j of the upper 3x3 is camera axis j).
Vec column(const Mat4d& m, std::size_t j) { return {m[0][j], m[1][j], m[2][j]}; }

class CliRenderOutputs : public Cli {
protected:
    image::GBuffer renderGBuffer(const std::string& options, const std::string& name) {
        const Result r = run("render --size 64x36 -q " + options + " --gbuffer-out " + path(name + ".exr").string() +
                             " -o " + path(name + ".png").string());
        EXPECT_EQ(r.code, 0) << r.err;
        return image::readGBuffer(path(name + ".exr"));
    }
};

// --camera AZ,EL,D: the camera looks at the scene from azimuth AZ (about +Y, from +Z toward
// +X, as for lights), elevation EL, at D bounding-sphere radii from its centre, no roll.
TEST_F(CliRenderOutputs, CameraOptionSetsTheViewItNames) {
    const image::GBuffer near = renderGBuffer("--camera 120,40,3", "near");
    const image::GBuffer far = renderGBuffer("--camera 120,40,6", "far");
    ASSERT_TRUE(near.worldToCamera && far.worldToCamera && near.depthRange && far.depthRange);
    const Vec toCamera{std::sin(rad(120)) * std::cos(rad(40)), std::sin(rad(40)),
                       std::cos(rad(120)) * std::cos(rad(40))};
    for (const image::GBuffer* g : {&near, &far}) {
        const Vec z = column(*g->worldToCamera, 2), x = column(*g->worldToCamera, 0), y = column(*g->worldToCamera, 1);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(z[i], toCamera[i], 1e-6) << "camera +Z (toward the eye), component " << i;
        }
        EXPECT_NEAR(x[1], 0.0, 1e-6) << "no roll: the camera's x axis is horizontal";
        EXPECT_GT(y[1], 0.0) << "world up is up in the picture";
    }
    // The header holds float matrices (OpenEXR M44f), hence the tolerances.
    // The scene centre c sits at view depth D R: translation_z = -(c.z_axis) - D R, so the
    // two distances give R, and each depth range is the bounding sphere's, [(D-1) R, (D+1) R].
    const double R = ((*near.worldToCamera)[3][2] - (*far.worldToCamera)[3][2]) / 3.0;
    ASSERT_GT(R, 0.0);
    EXPECT_NEAR((*near.depthRange)[0], 2 * R, 1e-5 * R);
    EXPECT_NEAR((*near.depthRange)[1], 4 * R, 1e-5 * R);
    EXPECT_NEAR((*far.depthRange)[0], 5 * R, 1e-5 * R);
    EXPECT_NEAR((*far.depthRange)[1], 7 * R, 1e-5 * R);
}

TEST_F(CliRenderOutputs, OrthoAndUpOptionsSetTheProjectionAndTheObjectTransform) {
    const image::GBuffer persp = renderGBuffer("", "persp");
    const image::GBuffer ortho = renderGBuffer("--ortho", "ortho");
    ASSERT_TRUE(persp.projection && ortho.projection);
    EXPECT_EQ(*persp.projection, Projection::Perspective);
    EXPECT_EQ(*ortho.projection, Projection::Orthographic);

    // --up z: the file's +Z becomes world +Y (a -90 degree turn about X): rows of the
    // row-vector matrix are the images of the object axes.
    const image::GBuffer zUp = renderGBuffer("--up z", "zup");
    ASSERT_TRUE(zUp.objectToWorld && persp.objectToWorld);
    const Mat4d& m = *zUp.objectToWorld;
    const std::array<Vec, 3> images{Vec{1, 0, 0}, Vec{0, 0, -1}, Vec{0, 1, 0}};
    for (std::size_t r = 0; r < 3; ++r) {
        for (std::size_t c = 0; c < 3; ++c) {
            EXPECT_NEAR(m[r][c], images[r][c], 1e-6) << "--up z row " << r << " column " << c;
            EXPECT_NEAR((*persp.objectToWorld)[r][c], r == c ? 1.0 : 0.0, 1e-6) << "--up y is the identity";
        }
    }
}

// --samples 4 is the 2x2 box filter, in linear light, of the frame rendered at twice the size.
TEST_F(CliRenderOutputs, SamplesAreABoxFilterOfTheLargerFrame) {
    ASSERT_EQ(run("render --size 48x32 -q --samples 4 -o " + path("ss.pfm").string()).code, 0);
    ASSERT_EQ(run("render --size 96x64 -q -o " + path("big.pfm").string()).code, 0);
    const image::ImageF ss = image::readPfm(path("ss.pfm")), big = image::readPfm(path("big.pfm"));
    ASSERT_EQ(ss.width, 48);
    ASSERT_EQ(big.width, 96);
    double worst = 0;
    int edges = 0;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 48; ++x) {
            for (int c = 0; c < 3; ++c) {
                double sum = 0, lo = 1e30, hi = -1e30;
                for (int sy = 0; sy < 2; ++sy) {
                    for (int sx = 0; sx < 2; ++sx) {
                        const double v = big.row(2 * y + sy)[3 * (2 * x + sx) + c];
                        sum += v;
                        lo = std::min(lo, v);
                        hi = std::max(hi, v);
                    }
                }
                edges += c == 0 && hi - lo > 0.1 ? 1 : 0;
                worst = std::max(worst, std::abs(ss.row(y)[3 * x + c] - sum / 4) / std::max(1.0, sum / 4));
            }
        }
    }
    EXPECT_LT(worst, 1e-4) << "largest relative difference from the box filter";
    EXPECT_GT(edges, 50) << "pixels whose four samples differ (edges to soften)";
}

// RGBA of an EXR (FLOAT), interleaved, rows top first.
std::vector<float> readExrRgba(const fs::path& p, int& w, int& h) {
    Imf::InputFile in(p.c_str());
    const Imath::Box2i dw = in.header().dataWindow();
    w = dw.max.x - dw.min.x + 1;
    h = dw.max.y - dw.min.y + 1;
    std::vector<float> v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
    Imf::FrameBuffer fb;
    const char* names[] = {"R", "G", "B", "A"};
    for (std::size_t c = 0; c < 4; ++c) {
        fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, v.data() + c, dw, 4 * sizeof(float), 4 * sizeof(float) * w));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    return v;
}

// Over a transparent background the filter averages premultiplied colour: EXR (linear,
// premultiplied) of --samples 4 is the plain 2x2 mean of the twice-size EXR, alpha
// included. Kills a resolve that averages straight colours (dark or bright fringes).
TEST_F(CliRenderOutputs, TransparentSamplesAverageThePremultipliedColour) {
    write("t.json", R"({"primshade_style": 1, "base": "#203040", "background": "transparent", "layers": [
        {"light": {"direction": [0.3, 0.6, 0.7], "space": "view"}, "cutoff": 90, "falloff": 60,
         "ramp": {"stops": [{"pos": 0, "color": "#ffe0a0"}]}}]})");
    const std::string style = " -q -s " + path("t.json").string();
    ASSERT_EQ(run("render --size 48x32 --samples 4" + style + " -o " + path("ss.exr").string()).code, 0);
    ASSERT_EQ(run("render --size 96x64" + style + " -o " + path("big.exr").string()).code, 0);
    int w = 0, h = 0, bw = 0, bh = 0;
    const std::vector<float> ss = readExrRgba(path("ss.exr"), w, h), big = readExrRgba(path("big.exr"), bw, bh);
    ASSERT_EQ(w, 48);
    ASSERT_EQ(bw, 96);
    double worst = 0;
    int partial = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < 4; ++c) {
                double sum = 0;
                for (int sy = 0; sy < 2; ++sy) {
                    for (int sx = 0; sx < 2; ++sx) {
                        sum += big[4 * static_cast<std::size_t>((2 * y + sy) * bw + 2 * x + sx) +
                                   static_cast<std::size_t>(c)];
                    }
                }
                const double got = ss[4 * static_cast<std::size_t>(y * w + x) + static_cast<std::size_t>(c)];
                worst = std::max(worst, std::abs(got - sum / 4));
                partial += c == 3 && got > 0.1 && got < 0.9 ? 1 : 0;
            }
        }
    }
    EXPECT_LT(worst, 1e-4) << "largest difference from the premultiplied box filter";
    EXPECT_GT(partial, 20) << "edge pixels with partial alpha";
}

// The AOVs and the G-buffer are written before the main output; the main output is a
// folder, which fails only then. Nothing is left: no temporary, no AOV, no G-buffer.
TEST_F(CliRenderOutputs, MainOutputFailingAfterTheAovsAndTheGBufferLeavesNoFile) {
    fs::create_directories(path("taken.png"));
    const Result r = run("render --size 48x32 -s builtin:comic --aov-dir " + path("aovs").string() + " --gbuffer-out " +
                         path("g.exr").string() + " -o " + path("taken.png").string());
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << "names a temporary: " << r.err;
    std::string left;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
        if (e.is_regular_file()) {
            left += fs::relative(e.path(), dir_).string() + " ";
        }
    }
    EXPECT_EQ(left, "") << "left behind";
}

}  // namespace
}  // namespace primshade::clitest
