// Embedding primshade: build a style in code, shade the built-in analytic G-buffer on the
// CPU, and write a PNG. Uses only the installed headers and libraries.
//
//   shade_example OUT.png
#include <iostream>

#include <primshade/core/error.hpp>
#include <primshade/core/file_io.hpp>
#include <primshade/core/frame.hpp>
#include <primshade/core/style.hpp>
#include <primshade/core/style_io.hpp>
#include <primshade/cpu/analytic_gbuffer.hpp>
#include <primshade/cpu/shade.hpp>
#include <primshade/image/image.hpp>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: shade_example OUT.png\n";
        return 2;
    }
    try {
        using namespace primshade;
        Style style;
        style.name = "example: two-tone with a highlight";
        style.base = Color{0.20, 0.16, 0.32};
        Layer key;
        key.name = "key";
        key.light.direction = Vec3d{0.5, 0.7, 0.6};
        key.light.space = LightSpace::View;
        key.cutoff = 95;
        key.falloff = 95;  // f >= c: a hard step
        key.ramp = Ramp{{{0, Color{0.98, 0.78, 0.55}, 1}}};
        Layer highlight = key;
        highlight.name = "highlight";
        highlight.specularity = 1;
        highlight.cutoff = 10;
        highlight.falloff = 10;
        highlight.blend = BlendMode::Screen;
        highlight.ramp = Ramp{{{0, Color{1, 1, 1}, 1}}};
        style.layers = {key, highlight};

        // The same style survives a trip through the file format.
        const Style reloaded = parseStyle(serializeStyle(style));
        if (!(reloaded == style)) {
            std::cerr << "round trip changed the style\n";
            return 1;
        }

        const image::GBuffer gbuffer = cpu::analyticGBuffer(480, 270);
        const FrameUniforms frame = resolveFrame(style, cpu::frameContextFor(gbuffer, 0.0));
        const cpu::ShadedImage shaded = cpu::shade(gbuffer, frame);
        OutputSet out;
        image::writePng(out.add(argv[1]), cpu::encodeDisplay(shaded, frame));
        out.commit();
        std::cout << "wrote " << argv[1] << "\n";
        return 0;
    } catch (const primshade::Error& e) {
        std::cerr << "shade_example: " << e.what() << "\n";
        return 1;
    }
}
