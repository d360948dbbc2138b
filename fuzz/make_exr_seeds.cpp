// Writes the OpenEXR seed corpus of fuzz_exr: tiny G-buffers with every plane or only N,
// each compression, with and without header attributes.
//
//   primshade_make_exr_seeds OUT_DIR      (fuzz/corpus/exr)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "primshade/image/gbuffer.hpp"

namespace {

primshade::image::GBuffer tiny(int w, int h, bool allPlanes) {
    primshade::image::GBuffer g;
    g.width = w;
    g.height = h;
    const std::size_t n = g.pixelCount();
    g.nx.assign(n, 0.0f);
    g.ny.assign(n, 0.0f);
    g.nz.assign(n, 1.0f);
    if (allPlanes) {
        g.px.assign(n, 0.0f);
        g.py.assign(n, 0.0f);
        g.pz.assign(n, -3.0f);
        g.tx.assign(n, 1.0f);
        g.ty.assign(n, 0.0f);
        g.tz.assign(n, 0.0f);
        g.k.assign(n, 0.5f);
        g.a.assign(n, 1.0f);
        g.a[0] = 0.0f;
        g.nx[0] = std::nanf("");  // garbage in an uncovered pixel is allowed
    }
    return g;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: primshade_make_exr_seeds OUT_DIR\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    using primshade::image::ExrCompression;
    primshade::image::writeGBufferExr(dir / "n_only_2x2.exr", tiny(2, 2, false));
    primshade::image::GBuffer all = tiny(3, 2, true);
    primshade::image::writeGBufferExr(dir / "all_3x2.exr", all);
    all.worldToCamera = primshade::identityMatrix();
    all.projection = primshade::Projection::Perspective;
    all.depthRange = std::array<double, 2>{0.1, 100.0};
    primshade::image::writeGBufferExr(dir / "all_header_3x2.exr", all);
    primshade::image::writeGBufferExr(dir / "zips_2x3.exr", tiny(2, 3, true), {image::ExrCompression::Zips});
    primshade::image::writeGBufferExr(dir / "zip_4x4.exr", tiny(4, 4, false), {image::ExrCompression::Zip});
    primshade::image::writeGBufferExr(dir / "piz_4x2.exr", tiny(4, 2, true), {image::ExrCompression::Piz});
    return 0;
}
