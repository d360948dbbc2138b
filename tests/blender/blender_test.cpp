// primshade inside Blender (docs/blender.md): the renders of tests/blender/run_parity.sh
// (CTest fixture blender_parity) compared. `shade` on Blender's passes, through the add-on,
// against `primshade render` of the same meshes and camera; each layer's I on the passes
// against the double-precision oracle of SPEC §2 evaluated on Blender's own normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include "oracle.hpp"
#include "primshade/core/style_io.hpp"
#include "primshade/image/gbuffer.hpp"
#include "primshade/image/image.hpp"

namespace primshade {
namespace {

namespace fs = std::filesystem;

const fs::path kOut = PRIMSHADE_BLENDER_OUT;
const fs::path kStyle = fs::path(PRIMSHADE_SOURCE_DIR) / "tests/blender/parity_style.json";

struct Planes {
    int width = 0;
    int height = 0;
    std::vector<std::vector<float>> planes;
};

// The named FLOAT planes of an EXR file, row 0 top.
Planes readPlanes(const fs::path& path, const std::vector<std::string>& names) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    Planes out;
    out.width = dw.max.x - dw.min.x + 1;
    out.height = dw.max.y - dw.min.y + 1;
    Imf::FrameBuffer fb;
    out.planes.resize(names.size(), std::vector<float>(static_cast<std::size_t>(out.width * out.height)));
    for (std::size_t i = 0; i < names.size(); ++i) {
        EXPECT_NE(file.header().channels().findChannel(names[i]), nullptr) << path << " " << names[i];
        fb.insert(names[i], Imf::Slice::Make(Imf::FLOAT, out.planes[i].data(), dw));
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return out;
}

bool haveRenders() {
    return fs::exists(kOut / "ref.exr") && fs::exists(kOut / "blender/0001_primshade.exr") &&
           fs::exists(kOut / "blender/0001_passes.exr");
}

// Pixels at least `margin` pixels from any pixel of partial coverage (in either G-buffer)
// and from any crease (a neighbour's render normal more than 11.5 degrees away): Blender
// averages normals over its pixel filter (1.5 px wide), primshade samples the pixel centre.
std::vector<unsigned char> interior(const image::GBuffer& ref, const image::GBuffer& blender, int margin) {
    const int W = ref.width, H = ref.height;
    const auto idx = [W](int x, int y) {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
    };
    std::vector<unsigned char> full(ref.pixelCount());
    for (std::size_t i = 0; i < full.size(); ++i) {
        full[i] = image::coverageAt(ref, i) == 1.0f && blender.a[i] == 1.0f ? 1 : 0;
    }
    std::vector<unsigned char> mask(full.size(), 0);
    for (int y = margin; y < H - margin; ++y) {
        for (int x = margin; x < W - margin; ++x) {
            const std::size_t c = idx(x, y);
            bool ok = true;
            for (int dy = -margin; dy <= margin && ok; ++dy) {
                for (int dx = -margin; dx <= margin && ok; ++dx) {
                    const std::size_t j = idx(x + dx, y + dy);
                    const float d = ref.nx[c] * ref.nx[j] + ref.ny[c] * ref.ny[j] + ref.nz[c] * ref.nz[j];
                    const float lc = std::sqrt(ref.nx[c] * ref.nx[c] + ref.ny[c] * ref.ny[c] + ref.nz[c] * ref.nz[c]);
                    const float lj = std::sqrt(ref.nx[j] * ref.nx[j] + ref.ny[j] * ref.ny[j] + ref.nz[j] * ref.nz[j]);
                    ok = full[j] != 0 && d > 0.98f * lc * lj;
                }
            }
            mask[c] = ok ? 1 : 0;
        }
    }
    return mask;
}

TEST(BlenderParity, ShadeOnPassesEqualsRender) {
    ASSERT_TRUE(haveRenders()) << "no renders in " << kOut << ": the fixture test blender.parity_renders failed";
    const image::GBuffer ref = image::readGBuffer(kOut / "ref_gbuffer.exr");
    const image::GBuffer blender = image::readGBuffer(kOut / "blender/0001_passes.exr");
    ASSERT_EQ(ref.width, blender.width);
    ASSERT_EQ(ref.height, blender.height);
    const std::vector<std::string> rgb{"R", "G", "B"};
    const Planes a = readPlanes(kOut / "ref.exr", rgb);
    const Planes b = readPlanes(kOut / "blender/0001_primshade.exr", rgb);
    const std::vector<unsigned char> mask = interior(ref, blender, 2);
    std::vector<float> diffs;
    for (std::size_t i = 0; i < mask.size(); ++i) {
        if (mask[i] != 0) {
            float d = 0;
            for (std::size_t c = 0; c < 3; ++c) {
                d = std::max(d, std::abs(a.planes[c][i] - b.planes[c][i]));
            }
            diffs.push_back(d);
        }
    }
    ASSERT_GT(diffs.size(), 4000U) << "the sphere and the cube's faces cover more interior pixels than that";
    std::sort(diffs.begin(), diffs.end());
    const float p99 = diffs[diffs.size() * 99 / 100];
    const float worst = diffs.back();
    std::printf("parity: %zu interior pixels, linear RGB |render - shade|: median %.2e, 99%% %.2e, max %.2e\n",
                diffs.size(), static_cast<double>(diffs[diffs.size() / 2]), static_cast<double>(p99),
                static_cast<double>(worst));
    // Tolerance (docs/blender.md): the pixel-filtered normals of 16 jittered samples against
    // the pixel centre's: 99% of interior pixels within 0.01, every one within 0.03 (linear).
    EXPECT_LT(p99, 0.01f);
    EXPECT_LT(worst, 0.03f);
}

TEST(BlenderParity, LayerIntensityIsTheModelOnBlendersNormals) {
    ASSERT_TRUE(haveRenders()) << "no renders in " << kOut << ": the fixture test blender.parity_renders failed";
    // Blender's passes as Blender wrote them (world space), read without primshade's reader.
    const Planes raw =
        readPlanes(kOut / "blender/0001_passes.exr",
                   {"ViewLayer.Normal.X", "ViewLayer.Normal.Y", "ViewLayer.Normal.Z", "ViewLayer.Position.X",
                    "ViewLayer.Position.Y", "ViewLayer.Position.Z", "ViewLayer.Combined.A"});
    // The camera Blender rendered with: primshade render's own (object = Blender world).
    const image::GBuffer ref = image::readGBuffer(kOut / "ref_gbuffer.exr");
    ASSERT_TRUE(ref.worldToCamera && ref.objectToWorld);
    const Mat4d objectToView = multiply(*ref.objectToWorld, *ref.worldToCamera);
    const Style style = loadStyle(kStyle);
    std::size_t covered = 0, within = 0;
    double worst = 0;
    for (std::size_t layer = 0; layer < style.layers.size(); ++layer) {
        const Layer& L = style.layers[layer];
        const image::ImageF I = image::readPfm(kOut / ("blender/0001_aov/layer" + std::to_string(layer) + ".I.pfm"));
        ASSERT_EQ(I.width, raw.width);
        oracle::D3 l = oracle::lightDirection(L);
        if (L.light.space == LightSpace::World) {
            const Vec3d lv = transformDirection({l[0], l[1], l[2]}, *ref.worldToCamera);
            l = oracle::norm({lv[0], lv[1], lv[2]});
        }
        for (std::size_t i = 0; i < I.data.size(); ++i) {
            if (raw.planes[6][i] != 1.0f) {
                continue;  // fully covered pixels: their normal is not premultiplied
            }
            const Vec3d n = transformDirection({raw.planes[0][i], raw.planes[1][i], raw.planes[2][i]}, objectToView);
            const Vec3d p = transformPoint({raw.planes[3][i], raw.planes[4][i], raw.planes[5][i]}, objectToView);
            const oracle::D3 v = oracle::norm({-p[0], -p[1], -p[2]});
            const oracle::Sample s = oracle::primitive(L, {n[0], n[1], n[2]}, v, {0, 0, 0}, 0.0, l);
            const double d = std::abs(s.I - static_cast<double>(I.data[i]));
            worst = std::max(worst, d);
            ++covered;
            within += d <= 1e-3 ? 1 : 0;
        }
    }
    ASSERT_GT(covered, 3 * 4000U);
    std::printf("layer I: %zu layer-pixels, %.3f%% within 1e-3 of the oracle, max %.2e\n", covered,
                100.0 * static_cast<double>(within) / static_cast<double>(covered), worst);
    // The engine's bars against the oracle (docs/ARCHITECTURE.md, correctness chain).
    EXPECT_GE(static_cast<double>(within), 0.995 * static_cast<double>(covered));
    EXPECT_LT(worst, 2e-3);
}

}  // namespace
}  // namespace primshade
