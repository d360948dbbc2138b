// `primshade shade`: a G-buffer (a file or builtin:shapes) shaded with a style by the C++
// engine, written with its AOVs through FrameFiles (one band).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <future>
#include <iostream>
#include <iterator>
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
#include "primshade/lines/lines.hpp"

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

// The whole image as one band (render writes many).
render::RenderBand wholeBand(const cpu::ShadedImage& shaded, const FrameUniforms& frame, int rows) {
    render::RenderBand band;
    band.rows = rows;
    band.frame = &frame;
    band.color = &shaded.color;
    band.u = &shaded.u;
    band.intensity = &shaded.intensity;
    return band;
}

// The style's image-space lines (SPEC §6b, no mesh), drawn over each band as it is shaded,
// and their AOV.
struct ShadeLines {
    const Style* style = nullptr;
    std::vector<lines::Stroke> strokes;
    bool aov = false;
    image::ImageF coverage[2];  // per shaded buffer

    // Draws the strokes over `shaded` (output rows [top, top + rows)) and points `band` at the AOV.
    void draw(cpu::ShadedImage& shaded, const FrameUniforms& frame, int top, int index, render::RenderBand& band) {
        if (strokes.empty() && !aov) {
            return;
        }
        lines::drawStrokes(strokes, *style, frame, shaded.color, top);
        if (aov) {
            image::ImageF& c = coverage[index % 2];
            lines::lineCoverage(strokes, *style, shaded.color.width, shaded.color.height, top, c);
            band.lines = &c;
        }
    }
};

// Rows [top, top + rows) of every plane of `g` into `band` (whose buffers are reused).
void sliceRows(const image::GBuffer& g, int top, int rows, image::GBuffer& band) {
    band.width = g.width;
    band.height = rows;
    band.worldToCamera = g.worldToCamera;
    band.objectToWorld = g.objectToWorld;
    band.projection = g.projection;
    band.depthRange = g.depthRange;
    band.materials = g.materials;
    const std::array<const std::vector<float>*, 15> src = {&g.nx, &g.ny, &g.nz, &g.px, &g.py, &g.pz, &g.tx, &g.ty,
                                                           &g.tz, &g.k,  &g.a,  &g.cr, &g.cg, &g.cb, &g.m};
    const auto dst = band.planes();
    const auto begin = static_cast<std::ptrdiff_t>(top) * g.width;
    const auto count = static_cast<std::ptrdiff_t>(rows) * g.width;
    for (std::size_t i = 0; i < src.size(); ++i) {
        if (src[i]->empty()) {
            dst[i]->clear();
        } else {
            dst[i]->assign(src[i]->begin() + begin, src[i]->begin() + begin + count);
        }
    }
    for (auto it = band.shadows.begin(); it != band.shadows.end();) {  // SPEC §3b S<i>
        it = g.shadows.contains(it->first) ? std::next(it) : band.shadows.erase(it);
    }
    for (const auto& [layer, plane] : g.shadows) {
        band.shadows[layer].assign(plane.begin() + begin, plane.begin() + begin + count);
    }
}

// Shades `g` in bands of rows, top first, each band written while the next one shades (one
// band in flight, two shaded buffers in turn). The pixels are the whole image's: every band
// but the first has an even number of rows and the first one the parity of the height, so
// the quad bands of SPEC §4b smoothing (pairs counted from the bottom) are the whole image's;
// the frames were resolved on the whole G-buffer (depth range, anchors). The screen-space
// curvature estimate reads neighbouring rows: a frame that uses it is shaded in one band.
// Returns the time spent shading.
double shadeAndWriteInBands(const image::GBuffer& g, const FrameSet& frames, const cpu::ShadeOptions& options,
                            FrameFiles& files, ShadeLines& lineSets) {
    const bool screenKappa = std::any_of(frames.styles.begin(), frames.styles.end(), [](const FrameUniforms& f) {
        return static_cast<CurvatureSource>(f.curvatureSource) == CurvatureSource::Screen;
    });
    constexpr int kBands = 8;
    int rows = std::max(2, (g.height / kBands + 1) / 2 * 2);  // even
    if (screenKappa || rows >= g.height) {
        rows = g.height;
    }
    if (g.height == 0) {  // an empty image still opens (and commits) its files
        cpu::ShadedImage empty;
        cpu::shade(g, frames, options, empty);
        files.band(wholeBand(empty, frames.styles.front(), 0));
        return 0;
    }
    image::GBuffer slice;
    cpu::ShadedImage shaded[2];
    std::future<void> writing;
    double shadeMs = 0;
    for (int top = 0, index = 0; top < g.height; ++index) {
        int count = std::min(rows, g.height - top);
        if (top == 0 && count < g.height && g.height % 2 == 1) {
            ++count;  // an odd height: the lone top row (a quad band of its own) and pairs after it
        }
        const auto start = SteadyClock::now();
        cpu::ShadedImage& out = shaded[index % 2];
        if (count == g.height) {
            cpu::shade(g, frames, options, out);
        } else {
            sliceRows(g, top, count, slice);
            cpu::shade(slice, frames, options, out);
        }
        shadeMs += msSince(start);
        if (writing.valid()) {
            writing.get();  // the band before (the other buffer) is written
        }
        render::RenderBand band = wholeBand(out, frames.styles.front(), count);
        lineSets.draw(out, frames.styles.front(), top, index, band);
        writing = std::async(std::launch::async, [&files, band] { files.band(band); });
        top += count;
    }
    if (writing.valid()) {
        writing.get();
    }
    return shadeMs;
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
    // Warnings only once the inputs are good: a bad G-buffer is one error line.
    if (const std::string w = lines::imageLineWarning(style, gbuffer); !w.empty()) {
        std::cerr << "primshade: warning: " << w << "\n";
    }
    // SPEC §4c: each material's style (by the G-buffer's names) and the albedo.
    const FrameContext context = cpu::frameContextFor(gbuffer, args.time);
    const FrameSet frames = resolveFrames(style, gbuffer.materials, context);
    // SPEC §6b: image-space lines from the G-buffer's discontinuities.
    ShadeLines lineSets;
    lineSets.style = &style;
    lineSets.aov = !args.aovDir.empty() && lines::hasLines(style);
    spec.lineAov = lineSets.aov;
    if (lines::hasLines(style)) {
        lineSets.strokes = lines::imageStrokes(style, gbuffer, lines::imageLineView(style, gbuffer, context));
        clock.mark("lines");
    }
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
    FrameFiles files(spec, gbuffer.width, gbuffer.height);
    double shadeMs = 0;
    if (args.reference) {
        cpu::ShadedImage shaded = cpu::shadeReference(gbuffer, frames, options);
        clock.mark("shade");
        render::RenderBand band = wholeBand(shaded, frame, gbuffer.height);
        lineSets.draw(shaded, frame, 0, 0, band);
        files.band(band);
    } else {
        shadeMs = shadeAndWriteInBands(gbuffer, frames, options, files, lineSets);
        clock.mark("shade + encode + write, overlapped");
    }
    files.commit();
    clock.mark(args.reference ? "encode+write" : "commit");

    if (args.timings) {
        std::cerr << "timings: " << clock.report();
        if (!args.reference) {
            char split[96];
            std::snprintf(split, sizeof split, " (shading %.1f ms, encode+write %.1f ms)", shadeMs, files.writeMs());
            std::cerr << split;
        }
        std::cerr << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << gbuffer.width << "x" << gbuffer.height << ", "
                  << plural(frame.layers.size(), "layer", "layers") << ", "
                  << static_cast<int>(std::lround(clock.totalMs())) << " ms)\n";
    }
    return 0;
}

}  // namespace primshade::cli
