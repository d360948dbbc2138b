// The straightforward scalar `shade` that issue 2 measures against: float, libm, -O2,
// one thread, plain stream I/O. Reads a PFM-folder G-buffer, shades it pixel by pixel
// with core's reference (shading.hpp), writes a linear RGB PFM.
//
//   primshade_scalar_baseline GBUFFER_DIR STYLE.json OUT.pfm
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "primshade/core/color.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/shading.hpp"
#include "primshade/core/style_io.hpp"

namespace {

struct Plane {
    int w = 0, h = 0, channels = 0;
    std::vector<float> data;  // row 0 at the top
};

bool readPfm(const std::string& path, Plane& p) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return false;
    }
    std::string magic;
    float scale = 0;
    in >> magic >> p.w >> p.h >> scale;
    in.get();
    p.channels = magic == "PF" ? 3 : 1;
    p.data.resize(static_cast<std::size_t>(p.w) * p.h * p.channels);
    const std::size_t row = static_cast<std::size_t>(p.w) * p.channels;
    for (int y = p.h - 1; y >= 0; --y) {
        in.read(reinterpret_cast<char*>(p.data.data() + static_cast<std::size_t>(y) * row),
                static_cast<std::streamsize>(row * sizeof(float)));
    }
    return static_cast<bool>(in);
}

}  // namespace

int main(int argc, char** argv) {
    using namespace primshade;
    using namespace primshade::shading;
    if (argc != 4) {
        std::cerr << "usage: primshade_scalar_baseline GBUFFER_DIR STYLE.json OUT.pfm\n";
        return 2;
    }
    const std::string dir = argv[1];
    Plane N, P, T, K, A;
    if (!readPfm(dir + "/normal.pfm", N)) {
        std::cerr << "cannot read " << dir << "/normal.pfm\n";
        return 1;
    }
    const bool hasP = readPfm(dir + "/position.pfm", P);
    const bool hasT = readPfm(dir + "/tangent.pfm", T);
    const bool hasK = readPfm(dir + "/curvature.pfm", K);
    const bool hasA = readPfm(dir + "/coverage.pfm", A);
    const FrameUniforms F = resolveFrame(loadStyle(argv[2]), FrameContext{});
    const bool linear = static_cast<BlendSpace>(F.blendSpace) == BlendSpace::Linear;
    const std::size_t count = static_cast<std::size_t>(N.w) * N.h;
    std::vector<float> out(3 * count);
    for (std::size_t i = 0; i < count; ++i) {
        const Vec3f n{N.data[3 * i], N.data[3 * i + 1], N.data[3 * i + 2]};
        const float a = hasA ? A.data[i] : (length(n) > 0.5f ? 1.0f : 0.0f);
        Rgba c = overBackground(F, Rgba{}, 0.0f);
        if (isShaded(n, a)) {
            const Vec3f p = hasP ? Vec3f{P.data[3 * i], P.data[3 * i + 1], P.data[3 * i + 2]} : Vec3f{};
            const Vec3f t = hasT ? Vec3f{T.data[3 * i], T.data[3 * i + 1], T.data[3 * i + 2]} : Vec3f{};
            const float kappa = hasK ? K.data[i] * F.curvatureScale : 0.0f;
            c = overBackground(F, compositeLayers(F, makeSurface(n, viewDirection(hasP, p), t, kappa)), a);
        }
        const float rgb[3] = {c.r, c.g, c.b};
        for (int ch = 0; ch < 3; ++ch) {
            float x = linear ? rgb[ch] : srgbToLinear(rgb[ch]);
            if (F.transparent != 0) {
                x *= c.a;
            }
            out[3 * i + static_cast<std::size_t>(ch)] = x;
        }
    }
    std::ofstream o(argv[3], std::ios::binary);
    o << "PF\n" << N.w << " " << N.h << "\n-1\n";
    const std::size_t row = 3 * static_cast<std::size_t>(N.w);
    for (int y = N.h - 1; y >= 0; --y) {
        o.write(reinterpret_cast<const char*>(out.data() + static_cast<std::size_t>(y) * row),
                static_cast<std::streamsize>(row * sizeof(float)));
    }
    return o ? 0 : 1;
}
