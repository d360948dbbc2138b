// Writes the benchmark G-buffer: a fully covered random 1920x1080 (or WxH) PFM folder
// with normal, position, tangent, curvature and coverage; OUT ending in .exr: the same as
// an uncompressed scanline OpenEXR file.
//
//   primshade_make_gbuffer OUT_DIR|OUT.exr [WxH]
#include <cstdio>
#include <iostream>
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "tests/support/random_scenes.hpp"

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::cerr << "usage: primshade_make_gbuffer OUT_DIR|OUT.exr [WxH]\n";
        return 2;
    }
    int w = 1920, h = 1080;
    if (argc == 3 && std::sscanf(argv[2], "%dx%d", &w, &h) != 2) {
        std::cerr << "bad size " << argv[2] << "\n";
        return 2;
    }
    primshade::image::GBuffer g = primshade::test::randomGBuffer(w, h, 42);
    std::fill(g.a.begin(), g.a.end(), 1.0f);
    g.projection.reset();
    const std::string out = argv[1];
    if (out.size() > 4 && out.substr(out.size() - 4) == ".exr") {
        primshade::image::writeGBufferExr(out, g);
    } else {
        primshade::image::writeGBufferPfm(out, g);
    }
    return 0;
}
