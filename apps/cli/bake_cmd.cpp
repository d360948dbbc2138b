// `primshade bake matcap STYLE -o matcap.png|.exr`: the style on a view-space unit sphere,
// the lit-sphere texture MatCap shaders read (primshade::fit's matcap.hpp). What a MatCap
// cannot carry is a warning naming the layer.
#include <iostream>
#include <string>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/fit/matcap.hpp"
#include "primshade/image/format.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

int runBakeMatcap(const BakeMatcapArgs& args) {
    const fs::path output = args.output;
    const image::ImageFormat format = outputFormat(output);
    if (format != image::ImageFormat::Png && format != image::ImageFormat::Exr) {
        throw UsageError(output.string() + ": a MatCap bake writes .png (sRGB 8-bit) or .exr (linear)");
    }
    if (args.size < 8 || args.size > 16384) {
        throw UsageError("--size " + std::to_string(args.size) + ": 8 to 16384");
    }
    checkTime(args.time);
    const Style style = loadStyleArg(args.style);
    for (const std::string& w : fit::bakeWarnings(style)) {
        std::cerr << "primshade: warning: " << args.style << ": " << w << "\n";
    }
    const fit::MatcapBake bake = fit::bakeMatcap(style, args.size, args.time);
    const image::ImageF image = format == image::ImageFormat::Png ? bake.display() : bake.linear();
    OutputSet outputs;
    outputs.write(output, [&](const fs::path& tmp) { image::writeImage(tmp, image, format); });
    outputs.commit();
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << args.size << "x" << args.size << " MatCap)\n";
    }
    return 0;
}

}  // namespace primshade::cli
