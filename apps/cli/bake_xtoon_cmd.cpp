// `primshade bake xtoon`: an X-Toon 2D lookup texture of a style (cpu/xtoon.hpp).
#include <iostream>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/color.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/cpu/xtoon.hpp"
#include "primshade/image/image.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxXtoonSide = 4096;

}  // namespace

int runBakeXtoon(const BakeXtoonArgs& args) {
    const fs::path output = args.output;
    const image::ImageFormat format = outputFormat(output);
    if (format != image::ImageFormat::Png && format != image::ImageFormat::Exr) {
        throw UsageError(output.string() + ": an X-Toon LUT is a .png (sRGB 8-bit) or .exr (linear) image");
    }
    if (args.size.width > kMaxXtoonSide || args.size.height > kMaxXtoonSide) {
        throw UsageError("--size " + args.size.text() + ": an X-Toon LUT is at most " + std::to_string(kMaxXtoonSide) +
                         "x" + std::to_string(kMaxXtoonSide));
    }
    checkTime(args.time);
    const Style style = loadStyleArg(args.style);
    const cpu::XtoonAxis axis = args.axis == "facing" ? cpu::XtoonAxis::Facing : cpu::XtoonAxis::Depth;
    OutputSet outputs;
    const fs::path temporary = outputs.add(output);  // an unwritable path fails before the work
    cpu::XtoonBake bake = cpu::bakeXtoon(style, axis, args.size.width, args.size.height, args.time);
    // The composite is in the blend space: PNG holds display values, EXR linear light.
    const bool linearBlend = style.blendSpace == BlendSpace::Linear;
    for (float& x : bake.image.data) {
        if (format == image::ImageFormat::Png) {
            x = linearBlend ? linearToSrgb(x) : x;
        } else {
            x = linearBlend ? x : srgbToLinear(x);
        }
    }
    if (format == image::ImageFormat::Png) {
        image::writePng(temporary, bake.image);
    } else {
        image::writeExr(temporary, bake.image);
    }
    outputs.commit();
    for (const std::string& w : bake.warnings) {
        std::cerr << "primshade: warning: " << w << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (X-Toon LUT " << args.size.text() << ", n.l across, " << args.axis
                  << " up" << (bake.warnings.empty() ? ", exact" : ", approximate: see the warnings") << ")\n";
    }
    return 0;
}

}  // namespace primshade::cli
