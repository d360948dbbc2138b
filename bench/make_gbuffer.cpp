// Writes the benchmark G-buffer: a fully covered random 1920x1080 (or WxH) PFM folder
// with normal, position, tangent, curvature and coverage.
//
//   primshade_make_gbuffer OUT_DIR [WxH]
#include <cstdio>
#include <iostream>
#include <string>

#include "primshade/image/gbuffer.hpp"
#include "tests/support/random_scenes.hpp"

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3) {
        std::cerr << "usage: primshade_make_gbuffer OUT_DIR [WxH]\n";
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
    primshade::image::writeGBufferPfm(argv[1], g);
    return 0;
}
