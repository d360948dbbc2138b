// `primshade plot`: each layer's intensity profile I(u) drawn on its ramp (a PNG).
#include <iostream>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/profile_plot.hpp"
#include "primshade/core/text.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/plot_raster.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

int runPlot(const PlotArgs& args) {
    const fs::path output = args.output;
    if (outputFormat(output) != image::ImageFormat::Png) {
        throw UsageError(output.string() + ": plot writes a PNG image (.png)");
    }
    checkTime(args.time);
    const int width = args.size.width, height = args.size.height;
    if (width < 64 || height < 48) {
        throw UsageError("--size " + args.size.text() + ": a plot is at least 64x48 pixels");
    }
    const Style style = loadStyleArg(args.style);
    if (style.layers.empty()) {
        throw Error(args.style + ": the style has no layers to plot");
    }
    if (args.layer >= 0 && static_cast<std::size_t>(args.layer) >= style.layers.size()) {
        const std::size_t n = style.layers.size();
        throw Error(args.style + ": --layer " + std::to_string(args.layer) + " does not exist (the style has " +
                    plural(n, "layer", "layers") + (n == 1 ? ": 0" : ", 0 to " + std::to_string(n - 1)) + ")");
    }
    FrameContext ctx;
    ctx.time = args.time;
    std::vector<ProfilePlot> plots;
    for (std::size_t i = 0; i < style.layers.size(); ++i) {
        if (args.layer < 0 || static_cast<std::size_t>(args.layer) == i) {
            plots.push_back(buildProfilePlot(style, i, ctx, width));
        }
    }
    const image::ImageF image = image::rasterizeProfilePlots(plots, width, height);
    OutputSet outputs;
    image::writePng(outputs.add(output), image);
    outputs.commit();
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << plots.size()
                  << (plots.size() == 1 ? " layer, " : " layers, ") << image.width << "x" << image.height << ")\n";
    }
    return 0;
}

}  // namespace primshade::cli
