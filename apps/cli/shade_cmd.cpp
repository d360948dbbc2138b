// `primshade shade`: a G-buffer (a file or builtin:shapes) shaded with a style by the C++
// engine in bands of rows, each written with its AOVs through FrameFiles while the next one
// shades; with PRIMSHADE_SHADE_READ=bands a file's bands are also read while earlier ones shade.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <future>
#include <iostream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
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

// Where a G-buffer's rows are: the size, attributes and material names, and each plane's
// first value (nullptr: the plane is absent).
struct PlaneRows {
    const image::GBuffer* header = nullptr;
    std::array<const float*, 15> planes{};              // GBuffer::planes() order
    std::vector<std::pair<int, const float*>> shadows;  // SPEC §3b S<i>: i, the plane
};

// The planes of `g`; `reserved`: g was GBufferRows::reserve()d (its planes, empty still, are
// there where they have room).
PlaneRows planeRows(const image::GBuffer& g, bool reserved) {
    PlaneRows rows;
    rows.header = &g;
    const std::array<const std::vector<float>*, 15> all = {&g.nx, &g.ny, &g.nz, &g.px, &g.py, &g.pz, &g.tx, &g.ty,
                                                           &g.tz, &g.k,  &g.a,  &g.cr, &g.cg, &g.cb, &g.m};
    for (std::size_t i = 0; i < all.size(); ++i) {
        rows.planes[i] = reserved || !all[i]->empty() ? all[i]->data() : nullptr;
    }
    for (const auto& [layer, plane] : g.shadows) {
        rows.shadows.emplace_back(layer, plane.data());
    }
    return rows;
}

// Rows [top, top + rows) of every plane of `g` into `band` (whose buffers are reused).
void sliceRows(const PlaneRows& g, int top, int rows, image::GBuffer& band) {
    const image::GBuffer& h = *g.header;
    band.width = h.width;
    band.height = rows;
    image::copyHeader(h, band);
    const auto dst = band.planes();
    const auto begin = static_cast<std::ptrdiff_t>(top) * h.width;
    const auto count = static_cast<std::ptrdiff_t>(rows) * h.width;
    for (std::size_t i = 0; i < g.planes.size(); ++i) {
        if (g.planes[i] == nullptr) {
            dst[i]->clear();
        } else {
            dst[i]->assign(g.planes[i] + begin, g.planes[i] + begin + count);
        }
    }
    const auto has = [&](int layer) {
        return std::any_of(g.shadows.begin(), g.shadows.end(), [&](const auto& s) { return s.first == layer; });
    };
    for (auto it = band.shadows.begin(); it != band.shadows.end();) {  // SPEC §3b S<i>
        it = has(it->first) ? std::next(it) : band.shadows.erase(it);
    }
    for (const auto& [layer, plane] : g.shadows) {
        band.shadows[layer].assign(plane + begin, plane + begin + count);
    }
}

// Rows [top, top + count) of the image: one band.
struct Band {
    int top = 0;
    int count = 0;
};

// The bands `shade` shades and writes, top first: 8 of them, every one but the first of an
// even number of rows and the first one of the parity of the height, so that the quad
// bands of SPEC §4b smoothing (pairs counted from the bottom; an odd height has a lone row
// at the top) are the whole image's and no band reads a row of another. `whole`: one band
// (the screen-space curvature estimate reads neighbouring rows).
std::vector<Band> cutBands(int height, bool whole) {
    constexpr int kBands = 8;
    int rows = std::max(2, (height / kBands + 1) / 2 * 2);  // even
    if (whole || rows >= height) {
        rows = height;
    }
    std::vector<Band> bands;
    for (int top = 0; top < height;) {
        int count = std::min(rows, height - top);
        if (top == 0 && count < height && height % 2 == 1) {
            ++count;  // an odd height: the lone top row (a quad band of its own) and pairs after it
        }
        bands.push_back(Band{top, count});
        top += count;
    }
    return bands;
}

bool usesScreenCurvature(const FrameSet& frames) {
    return std::any_of(frames.styles.begin(), frames.styles.end(), [](const FrameUniforms& f) {
        return static_cast<CurvatureSource>(f.curvatureSource) == CurvatureSource::Screen;
    });
}

struct BandTimes {
    double shadeMs = 0;  // cpu::shade of every band
    double waitMs = 0;   // waiting for a band's G-buffer rows
};

// Shades `bands` in order, each written on another thread while the next ones shade (the
// writes in order, one at a time; `buffers` shaded buffers in turn, at most 2 with lines:
// ShadeLines keeps two). rowsOf(k): band k's G-buffer rows (it may wait for them);
// beforeWrite: run on the writer thread before the first band is written (it may wait, or
// throw to write nothing). The frames were resolved on the whole G-buffer (depth range,
// anchors): the pixels are the whole image's, bit for bit.
BandTimes shadeAndWriteInBands(const std::vector<Band>& bands,
                               const std::function<const image::GBuffer&(std::size_t)>& rowsOf,
                               const std::function<void()>& beforeWrite, std::size_t buffers, const FrameSet& frames,
                               const cpu::ShadeOptions& options, FrameFiles& files, ShadeLines& lineSets) {
    BandTimes times;
    std::vector<cpu::ShadedImage> shaded(std::max<std::size_t>(buffers, 1));
    std::vector<std::shared_future<void>> written(bands.size());  // each waits for the one before
    for (std::size_t k = 0; k < bands.size(); ++k) {
        const auto wait = SteadyClock::now();
        const image::GBuffer& rows = rowsOf(k);
        times.waitMs += msSince(wait);
        if (k >= shaded.size()) {
            written[k - shaded.size()].get();  // the buffer's band before is written
        }
        const auto start = SteadyClock::now();
        cpu::ShadedImage& out = shaded[k % shaded.size()];
        cpu::shade(rows, frames, options, out);
        times.shadeMs += msSince(start);
        render::RenderBand band = wholeBand(out, frames.styles.front(), bands[k].count);
        lineSets.draw(out, frames.styles.front(), bands[k].top, static_cast<int>(k), band);
        const std::shared_future<void> before = k > 0 ? written[k - 1] : std::shared_future<void>();
        written[k] = std::async(std::launch::async, [&files, &beforeWrite, band, before, first = k == 0] {
                         if (before.valid()) {
                             before.get();  // in order; the first failure stops every later band
                         }
                         if (first && beforeWrite) {
                             beforeWrite();
                         }
                         files.band(band);
                     }).share();
    }
    if (!written.empty()) {
        written.back().get();
    }
    return times;
}

// A whole G-buffer in memory, in bands (sliceRows).
BandTimes shadeWholeInBands(const image::GBuffer& g, const FrameSet& frames, const cpu::ShadeOptions& options,
                            FrameFiles& files, ShadeLines& lineSets) {
    if (g.height == 0) {  // an empty image still opens (and commits) its files
        cpu::ShadedImage empty;
        cpu::shade(g, frames, options, empty);
        files.band(wholeBand(empty, frames.styles.front(), 0));
        return {};
    }
    const std::vector<Band> bands = cutBands(g.height, usesScreenCurvature(frames));
    const PlaneRows planes = planeRows(g, false);
    image::GBuffer slice;
    return shadeAndWriteInBands(
        bands,
        [&](std::size_t k) -> const image::GBuffer& {
            if (bands[k].count == g.height) {
                return g;
            }
            sliceRows(planes, bands[k].top, bands[k].count, slice);
            return slice;
        },
        {}, 2, frames, options, files, lineSets);
}

// How many shaded bands shadeWhileReading keeps: as many as shade while the read is still
// going (4), where a band is at most 4 MiB of colour (with AOVs, 2: the memory of shading
// without the read overlapped).
std::size_t shadedBuffers(const cpu::ShadeOptions& options, int width, int rows) {
    const double bytes = 16.0 * width * rows;
    return !options.aovs && bytes <= 4.5 * (1 << 20) ? 4 : 2;
}

// Reads a file's bands on its own thread, top first, into one G-buffer of the whole image
// whose planes' room is reserved first (GBufferRows::reserve; each band's rows are given
// their memory as they are read, so that the first band is in without the whole image's
// page faults), while earlier bands shade; each band's values are checked as it is read.
// The shading thread reads the rows through planes() (pointers into that room).
class BandReader {
public:
    BandReader(image::GBufferRows& rows, std::vector<Band> bands) : rows_(rows), bands_(std::move(bands)) {
        rows_.reserve(gbuffer_, rows_.height());
        planes_ = planeRows(gbuffer_, true);
        planes_.header = &rows_.header();
        thread_ = std::thread([this] { run(); });
    }
    ~BandReader() { thread_.join(); }
    BandReader(const BandReader&) = delete;
    BandReader& operator=(const BandReader&) = delete;

    // The planes, once band k's rows are in (read no rows of later bands); the read's error
    // if it failed before.
    const PlaneRows& band(std::size_t k) {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return done_ > k || error_; });
        if (done_ <= k) {
            std::rethrow_exception(error_);
        }
        return planes_;
    }
    // Waits until every band is read; throws the read's error.
    void finish() {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return done_ == bands_.size() || error_; });
        if (error_) {
            std::rethrow_exception(error_);
        }
    }
    // The time the reading thread spent.
    double readMs() {
        std::lock_guard lock(mutex_);
        return readMs_;
    }

private:
    void run() {
        const auto start = SteadyClock::now();
        try {
            for (std::size_t k = 0; k < bands_.size(); ++k) {
                rows_.read(bands_[k].top, bands_[k].count, gbuffer_, bands_[k].top);
                std::lock_guard lock(mutex_);
                readMs_ = msSince(start);
                ++done_;
                changed_.notify_all();
            }
        } catch (...) {
            std::lock_guard lock(mutex_);
            readMs_ = msSince(start);
            error_ = std::current_exception();
            changed_.notify_all();
        }
    }

    image::GBufferRows& rows_;
    const std::vector<Band> bands_;
    image::GBuffer gbuffer_;  // the reading thread's only, but for the rows its planes point at
    PlaneRows planes_;
    std::mutex mutex_;
    std::condition_variable changed_;
    std::size_t done_ = 0;  // bands read
    std::exception_ptr error_;
    double readMs_ = 0;
    std::thread thread_;  // last: started once the rest is built
};

// The frames of `style` resolved on an opened G-buffer file before its pixels are read:
// the context from its header and its first row (frameContextFor: camera, object transform,
// projection), resolved twice with two stand-in depth ranges and an anchor surface that only
// notes that it was asked. Where the frames depend on neither (no "depth" driver without the
// style's or the header's range, no anchor without a normal) they are the frames of the
// whole G-buffer; else, or where resolving fails (its error comes after the G-buffer's), or
// with the screen-space curvature, nullopt: shade reads the whole G-buffer first. `first`:
// the first row (which planes the G-buffer has).
std::optional<FrameSet> framesBeforePixels(const Style& style, image::GBufferRows& rows, double time,
                                           image::GBuffer& first) {
    rows.allocate(first, 1);
    rows.read(0, 1, first, 0);
    FrameContext context = cpu::frameContextFor(first, time);
    bool askedSurface = false;
    if (context.anchorSurface) {
        context.anchorSurface = [&askedSurface](const Vec3d&, const Vec3d&) -> std::optional<AnchorSample> {
            askedSurface = true;
            return AnchorSample{};
        };
    }
    try {
        if (rows.header().depthRange) {
            FrameSet frames = resolveFrames(style, rows.header().materials, context);
            return askedSurface || usesScreenCurvature(frames) ? std::nullopt : std::optional(std::move(frames));
        }
        context.depthRange = std::array<double, 2>{1, 2};
        FrameSet frames = resolveFrames(style, rows.header().materials, context);
        context.depthRange = std::array<double, 2>{3, 7};
        const FrameSet other = resolveFrames(style, rows.header().materials, context);
        const bool same = frames.styles == other.styles && frames.styleOfMaterial == other.styleOfMaterial;
        return !same || askedSurface || usesScreenCurvature(frames) ? std::nullopt : std::optional(std::move(frames));
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

// The warnings a G-buffer's planes give with its frames ("primshade: warning: ..." lines):
// no albedo where a style reads it; no shadow plane for a casting layer (SPEC §3b: fully
// lit). `g` may be any band of the G-buffer (only which planes it has counts).
std::string gbufferWarnings(const image::GBuffer& g, const FrameSet& frames, const std::string& name) {
    std::string out;
    if (!g.hasAlbedo() &&
        std::any_of(frames.styles.begin(), frames.styles.end(), [](const FrameUniforms& f) { return f.needsAlbedo; })) {
        out += "primshade: warning: " + name +
               " has no albedo (C.R C.G C.B): \"base\": \"material\" and tints use an albedo of 1\n";
    }
    std::vector<int> unlit;
    for (const FrameUniforms& f : frames.styles) {
        for (const std::size_t l : f.shadowLayers()) {
            const int i = f.layers[l].sourceIndex;
            if (g.shadow(i) == nullptr && std::find(unlit.begin(), unlit.end(), i) == unlit.end()) {
                unlit.push_back(i);
            }
        }
    }
    if (!unlit.empty()) {
        std::string names;
        for (const int i : unlit) {
            names += (names.empty() ? "S" : ", S") + std::to_string(i);
        }
        out += "primshade: warning: " + name + " has no shadow channel " + names +
               ": those casting layers are shaded fully lit (s = 0)\n";
    }
    return out;
}

struct ShadeRun {
    int width = 0, height = 0;
    std::size_t layers = 0;
    BandTimes times;
    std::optional<double> readMs;  // the overlapped read's own time
    double writeMs = 0;            // encode + write (FrameFiles)
};

// shade with the G-buffer read whole first (builtin:shapes, --reference, lines, a tiled or
// layered EXR, frames that need the whole G-buffer).
ShadeRun shadeWhole(const ShadeArgs& args, const Style& style, FrameFileSpec& spec, const cpu::ShadeOptions& options,
                    StageClock& clock) {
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
    std::cerr << gbufferWarnings(gbuffer, frames, args.gbuffer);

    ShadeRun run{gbuffer.width, gbuffer.height, frames.styles.front().layers.size(), {}, std::nullopt};
    FrameFiles files(spec, gbuffer.width, gbuffer.height);
    if (args.reference) {
        const FrameUniforms& frame = frames.styles.front();
        cpu::ShadedImage shaded = cpu::shadeReference(gbuffer, frames, options);
        clock.mark("shade");
        render::RenderBand band = wholeBand(shaded, frame, gbuffer.height);
        lineSets.draw(shaded, frame, 0, 0, band);
        files.band(band);
    } else {
        run.times = shadeWholeInBands(gbuffer, frames, options, files, lineSets);
        clock.mark("shade + encode + write, overlapped");
    }
    files.commit();
    clock.mark(args.reference ? "encode+write" : "commit");
    run.writeMs = files.writeMs();
    return run;
}

// shade with the read of the G-buffer's bands overlapped with shading: band k shades as
// soon as its rows are in. Nothing is written until every row is read and checked (the
// writer's first band waits for the read), so a bad G-buffer is still one error line and no
// file, and the warnings come after the read, as they did when it came first.
ShadeRun shadeWhileReading(const ShadeArgs& args, image::GBufferRows& rows, const FrameSet& frames,
                           const image::GBuffer& firstRow, const FrameFileSpec& spec, const cpu::ShadeOptions& options,
                           StageClock& clock) {
    clock.mark("open G-buffer");
    ShadeRun run{rows.width(), rows.height(), frames.styles.front().layers.size(), {}, std::nullopt};
    FrameFiles files(spec, rows.width(), rows.height());
    ShadeLines noLines;
    const std::vector<Band> bands = cutBands(rows.height(), false);
    BandReader reader(rows, bands);
    image::GBuffer slice;
    try {
        run.times = shadeAndWriteInBands(
            bands,
            [&](std::size_t k) -> const image::GBuffer& {
                sliceRows(reader.band(k), bands[k].top, bands[k].count, slice);
                return slice;
            },
            [&] {
                reader.finish();
                std::cerr << gbufferWarnings(firstRow, frames, args.gbuffer);
            },
            shadedBuffers(options, rows.width(), rows.height() / static_cast<int>(bands.size()) + 2), frames, options,
            files, noLines);
        reader.finish();
    } catch (...) {
        reader.finish();  // the read's error comes first, as it did when the read came first
        throw;
    }
    run.readMs = reader.readMs();
    clock.mark("read + shade + encode + write, overlapped");
    files.commit();
    clock.mark("commit");
    run.writeMs = files.writeMs();
    return run;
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

    cpu::ShadeOptions options;
    options.aovs = !args.aovDir.empty();
    options.threads = args.threads;
    options.smooth = !args.noSmooth;
    // PRIMSHADE_SHADE_READ=bands: a file's bands are read while earlier ones shade, where
    // nothing needs the whole G-buffer first (framesBeforePixels; lines and the reference read
    // it whole). Not the default: on the 2-core machine the overlapped read was 20-30 ms
    // slower, with the files in the page cache or not (docs/PERFORMANCE.md).
    const char* readMode = std::getenv("PRIMSHADE_SHADE_READ");
    std::unique_ptr<image::GBufferRows> rows;
    std::optional<FrameSet> frames;
    image::GBuffer firstRow;
    if (readMode != nullptr && std::string_view(readMode) == "bands" && !args.reference && !args.sizeGiven &&
        !args.gbuffer.starts_with(kBuiltin) && !lines::hasLines(style)) {
        rows = image::openGBufferRows(args.gbuffer, gbufferReadOptions(args));
        if (rows) {
            frames = framesBeforePixels(style, *rows, args.time, firstRow);
        }
    }
    const ShadeRun run = frames ? shadeWhileReading(args, *rows, *frames, firstRow, spec, options, clock)
                                : shadeWhole(args, style, spec, options, clock);

    if (args.timings) {
        std::cerr << "timings: " << clock.report();
        if (!args.reference) {
            char split[160];
            if (run.readMs) {
                std::snprintf(split, sizeof split,
                              " (reading %.1f ms on its own thread, waiting for rows %.1f ms, shading %.1f ms, "
                              "encode+write %.1f ms)",
                              *run.readMs, run.times.waitMs, run.times.shadeMs, run.writeMs);
            } else {
                std::snprintf(split, sizeof split, " (shading %.1f ms, encode+write %.1f ms)", run.times.shadeMs,
                              run.writeMs);
            }
            std::cerr << split;
        }
        std::cerr << "\n";
    }
    if (!args.quiet) {
        std::cout << "wrote " << output.string() << " (" << run.width << "x" << run.height << ", "
                  << plural(run.layers, "layer", "layers") << ", " << static_cast<int>(std::lround(clock.totalMs()))
                  << " ms)\n";
    }
    return 0;
}

}  // namespace primshade::cli
