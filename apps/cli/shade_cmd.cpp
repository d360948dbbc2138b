// `primshade shade`: a G-buffer (a file or builtin:shapes) shaded with a style by the C++
// engine, written with its AOVs through FrameFiles (one band).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "apps/cli/commands.hpp"
#include "apps/cli/common.hpp"
#include "apps/cli/render_outputs.hpp"
#include "primshade/core/error.hpp"
#include "primshade/core/frame.hpp"
#include "primshade/core/math.hpp"
#include "primshade/core/text.hpp"
#include "primshade/cpu/analytic_gbuffer.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/gbuffer.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

// --channel KEY=NAME and --world-to-camera m00,...,m33 (docs/blender.md).
image::GBufferReadOptions gbufferReadOptions(const ShadeArgs& args) {
    image::GBufferReadOptions options;
    for (const std::string& c : args.channels) {
        const auto eq = c.find('=');
        const std::string key = c.substr(0, eq);
        if (eq == std::string::npos || eq + 1 == c.size() ||
            std::find(image::kGBufferChannelKeys.begin(), image::kGBufferChannelKeys.end(), key) ==
                image::kGBufferChannelKeys.end()) {
            throw UsageError("--channel \"" + c +
                             "\": expected KEY=NAME with KEY layer, normal, position, tangent, coverage, curvature, "
                             "albedo or material");
        }
        if (!options.channels.emplace(key, c.substr(eq + 1)).second) {
            throw UsageError("--channel " + key + " is given twice");
        }
    }
    if (!args.worldToCamera.empty()) {
        Mat4d m{};
        std::size_t count = 0, pos = 0;
        const std::string& t = args.worldToCamera;
        while (pos <= t.size() && count < 17) {
            const std::size_t end = std::min(t.find(',', pos), t.size());
            double v = 0;
            const auto [p, ec] = std::from_chars(t.data() + pos, t.data() + end, v);
            if (ec != std::errc() || p != t.data() + end || !std::isfinite(v)) {
                count = 0;
                break;
            }
            if (count < 16) {
                m[count / 4][count % 4] = v;
            }
            ++count;
            pos = end + 1;
        }
        if (count != 16) {
            throw UsageError("--world-to-camera \"" + t.substr(0, 200) +
                             "\": expected 16 comma-separated numbers, row by row (OpenEXR's worldToCamera)");
        }
        options.worldToCamera = m;
    }
    return options;
}

image::GBuffer loadGBufferArg(const ShadeArgs& args) {
    const image::GBufferReadOptions options = gbufferReadOptions(args);
    if (args.gbuffer.starts_with(kBuiltin)) {
        if (!options.empty()) {
            throw UsageError("--channel and --world-to-camera apply to a G-buffer file, not " + args.gbuffer);
        }
        const std::string name = args.gbuffer.substr(kBuiltin.size());
        if (name != "shapes") {
            throw UsageError("unknown built-in G-buffer \"" + name + "\" (available: shapes)");
        }
        return cpu::analyticGBuffer(args.size.width, args.size.height);
    }
    if (args.sizeGiven) {
        throw UsageError("--size " + args.size.text() +
                         ": a G-buffer file has its own size; --size is for builtin:shapes");
    }
    return image::readGBuffer(args.gbuffer, options);
}

}  // namespace

int runShade(const ShadeArgs& args) {
    StageClock clock;
    const fs::path output = args.output;
    FrameFileSpec spec;
    spec.output = output;
    spec.format = outputFormat(output);
    checkQuality(args.qualityGiven, spec.format);
    spec.options.jpegQuality = args.quality;
    spec.aovDir = args.aovDir;
    spec.aovFormat = aovFormatArg(args.aovDir, args.aovFormat);
    checkTime(args.time);
    checkDistinctOutputs(output, "", args.aovDir, spec.aovFormat);
    const Style style = loadStyleArg(args.style.empty() ? "builtin:default" : args.style);
    clock.mark("style");
    const image::GBuffer gbuffer = loadGBufferArg(args);
    clock.mark("read G-buffer");
    // SPEC §4c: each material's style (by the G-buffer's names) and the albedo.
    const FrameSet frames = resolveFrames(style, gbuffer.materials, cpu::frameContextFor(gbuffer, args.time));
    const FrameUniforms& frame = frames.styles.front();
    if (!gbuffer.hasAlbedo() &&
        std::any_of(frames.styles.begin(), frames.styles.end(), [](const FrameUniforms& f) { return f.needsAlbedo; })) {
        std::cerr << "primshade: warning: " << args.gbuffer
                  << " has no albedo (C.R C.G C.B): \"base\": \"material\" and tints use an albedo of 1\n";
    }
    // SPEC §3b: a casting layer without its shadow channel is fully lit, with one warning line.
    std::vector<int> unlit;
    for (const FrameUniforms& f : frames.styles) {
        for (const std::size_t l : f.shadowLayers()) {
            const int i = f.layers[l].sourceIndex;
            if (gbuffer.shadow(i) == nullptr && std::find(unlit.begin(), unlit.end(), i) == unlit.end()) {
                unlit.push_back(i);
            }
        }
    }
    if (!unlit.empty()) {
        std::string names;
        for (const int i : unlit) {
            names += (names.empty() ? "S" : ", S") + std::to_string(i);
        }
        std::cerr << "primshade: warning: " << args.gbuffer << " has no shadow channel " << names
                  << ": those casting layers are shaded fully lit (s = 0)\n";
    }

    cpu::ShadeOptions options;
    options.aovs = !args.aovDir.empty();
    options.threads = args.threads;
    options.smooth = !args.noSmooth;
    const cpu::ShadedImage shaded =
        args.reference ? cpu::shadeReference(gbuffer, frames, options) : cpu::shade(gbuffer, frames, options);
    clock.mark("shade");
    // The whole image as one band (render writes many).
    render::RenderBand band;
    band.rows = gbuffer.height;
    band.frame = &frame;
    band.color = &shaded.color;
    band.u = &shaded.u;
    band.intensity = &shaded.intensity;
    FrameFiles files(spec, gbuffer.width, gbuffer.height);
    files.band(band);
    files.commit();
    clock.mark("encode+write");

    if (args.timings) {
        std::cerr << "timings: " << clock.report() << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << gbuffer.width << "x" << gbuffer.height << ", "
                  << plural(frame.layers.size(), "layer", "layers") << ", "
                  << static_cast<int>(std::lround(clock.totalMs())) << " ms)\n";
    }
    return 0;
}

}  // namespace primshade::cli
