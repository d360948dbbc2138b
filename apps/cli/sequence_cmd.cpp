// `primshade render --frames A:B`: one SceneRenderer (one GL context, the mesh uploaded
// once, programs compiled once) renders every frame; each frame goes to its own file
// (PNG, JPEG, EXR or PFM named by the '#' pattern) or into one video through ffmpeg. Progress on
// stderr; SIGINT and SIGTERM stop after the frame being written, so only whole frames and
// a finished video carry final names. Each frame's encode and write overlaps the next
// frame's render (one frame in flight). --shard renders one chunk of the range and
// --skip-existing leaves out the frames already there (docs/farm.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <unordered_set>
#include <vector>

#include "apps/cli/common.hpp"
#include "apps/cli/render_outputs.hpp"
#include "apps/cli/sequence_cmd.hpp"
#include "apps/cli/stop_signals.hpp"

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/stopwatch.hpp"
#include "primshade/core/text.hpp"
#include "primshade/cpu/shade.hpp"
#include "primshade/image/format.hpp"
#include "primshade/image/image.hpp"
#include "primshade/image/video.hpp"
#include "primshade/lines/lines.hpp"
#include "primshade/render/sequence.hpp"

namespace primshade::cli {

namespace fs = std::filesystem;

namespace {

std::string clockText(double seconds) {
    const auto s = static_cast<long long>(std::lround(std::max(0.0, seconds)));
    char buf[32];
    if (s >= 3600) {
        std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
    } else {
        std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
    }
    return buf;
}

// Progress on stderr: a bar redrawn in place on a terminal, one line per frame otherwise.
class Progress {
public:
    Progress(int total, bool quiet) : total_(total), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1) {}

    void frameDone(int frame, const std::string& name, double frameMs) {
        ++done_;
        if (quiet_) {
            return;
        }
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        const double eta = elapsed / done_ * (total_ - done_);
        char buf[256];
        if (terminal_) {
            constexpr int kWidth = 30;
            const int filled = kWidth * done_ / total_;
            std::snprintf(buf, sizeof buf, "\r[%s%s] %d/%d %s, %.0f ms/frame, ETA %s ",
                          std::string(static_cast<std::size_t>(filled), '#').c_str(),
                          std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done_, total_,
                          total_ == 1 ? "frame" : "frames", elapsed * 1000 / done_, clockText(eta).c_str());
            std::cerr << buf << (done_ == total_ ? "\n" : "") << std::flush;
        } else {
            std::snprintf(buf, sizeof buf, "frame %d (%d/%d) %.0f ms, ETA %s: ", frame, done_, total_, frameMs,
                          clockText(eta).c_str());
            std::cerr << buf << name << "\n";
        }
    }

    void interrupted() const {
        if (terminal_ && !quiet_ && done_ > 0 && done_ < total_) {
            std::cerr << "\n";
        }
    }

private:
    int total_;
    int done_ = 0;
    bool quiet_;
    bool terminal_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// One frame's image, written as one band through the outputs of a still (atomic; errors
// name the user's file).
void writeFrame(FrameFileSpec spec, const render::RenderResult& result) {
    render::RenderBand band;
    band.rows = result.image.color.height;
    band.frame = &result.frame;
    band.color = &result.image.color;
    const std::filesystem::path svg = spec.linesSvg;
    const std::string svgText = std::move(spec.linesSvgText);
    FrameFiles files(std::move(spec), result.image.color.width, result.image.color.height);
    files.band(band);
    if (!svg.empty()) {
        files.addFile(svg, svgText);
    }
    files.commit();
}

// Whether --skip-existing finds frame `path` done: a file (or a link to one) that is not
// empty. Frames are renamed onto their names whole (OutputSet), so a file there is complete.
bool frameIsThere(const fs::path& path) {
    std::error_code ec;
    return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0 && !ec;
}

// Removes the temporaries that a killed run left of `frames` (hidden, never under a
// frame's name; file_io.hpp's names): --skip-existing renders those frames again.
void removeLeftoverTemporaries(const render::FramePattern& pattern, const std::vector<int>& frames) {
    std::unordered_set<std::string> names;
    for (const int frame : frames) {
        names.insert(pattern.name(frame).filename().string());
    }
    const fs::path folder = pattern.name(frames.front()).parent_path();
    std::error_code ec;
    std::vector<fs::path> leftovers;
    for (fs::directory_iterator it(folder.empty() ? fs::path(".") : folder, ec), end; !ec && it != end;
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const std::string final = finalNameOfTemporary(name);
        if (!final.empty() && names.count(final) != 0) {
            leftovers.push_back(it->path());
        }
    }
    for (const fs::path& p : leftovers) {
        fs::remove(p, ec);
    }
}

}  // namespace

ViewParams fileCamera(const render::SceneSource& input, double time, double aspect, render::UpAxis up) {
    const Mat4d toWorld = render::upAxisTransform(up);
    const ViewParams v = input.cameraAt(time, aspect, toWorld);
    const BoundingSphere object = input.framing();
    const Vec3d centre = transformPoint(object.center, toWorld);
    const auto finite = [](const Vec3d& p) {
        return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    };
    char at[32];
    std::snprintf(at, sizeof at, "%g s", time);
    const std::string where = input.name() + ": --camera-from-file: the file's camera at " + at;
    if (!finite(v.eye) || !finite(v.forward) || !finite(v.up) || !(v.fovY > 0 && v.fovY < std::numbers::pi)) {
        throw Error(where +
                    " is not a usable camera (its position, direction or field of view is not finite); "
                    "use --camera AZ,EL,D instead");
    }
    const Vec3d d{centre[0] - v.eye[0], centre[1] - v.eye[1], centre[2] - v.eye[2]};
    const double dist = std::sqrt(dot(d, d));
    if (dist > object.radius) {
        // The angle from the view direction to the sphere's nearest edge against the
        // half-angle of the image's diagonal.
        const double tanY = std::tan(v.fovY / 2);
        const double halfDiagonal = std::atan(std::sqrt(tanY * tanY * (1 + aspect * aspect)));
        const double toCentre = std::acos(std::clamp(dot(d, v.forward) / dist, -1.0, 1.0));
        if (toCentre - std::asin(object.radius / dist) > halfDiagonal) {
            char away[32];
            std::snprintf(away, sizeof away, "%.0f", toCentre * 180 / std::numbers::pi);
            throw Error(where + " does not see the scene (it looks " + away +
                        " degrees away from it), so the picture would be blank; use --camera AZ,EL,D instead");
        }
    }
    return v;
}

void checkSequenceArgs(const RenderArgs& args) {
    const fs::path output = args.output;
    const bool video = image::videoFormatFor(output).has_value();
    if (args.cameraFromFile && (args.turntable > 0 || args.ortho)) {
        throw UsageError("--camera-from-file looks through the file's camera: no --turntable or --ortho with it");
    }
    if (!args.frames) {
        if (args.shard || args.skipExisting) {
            throw UsageError(std::string(args.shard ? "--shard" : "--skip-existing") +
                             " is for sequences: give --frames FIRST:LAST");
        }
        if (video) {
            throw UsageError(args.output + ": a video needs the frames to render: --frames FIRST:LAST (and --fps)");
        }
        if (render::FramePattern::isPattern(output)) {
            throw UsageError(args.output + ": '#' in the output name is the frame number of a sequence; give " +
                             "--frames FIRST:LAST");
        }
        return;
    }
    if (!(args.fps > 0 && args.fps <= 1000)) {
        throw UsageError("--fps must be in (0, 1000] frames per second");
    }
    if (args.timeGiven) {
        throw UsageError("--time and --frames: the time of a frame is its number / --fps");
    }
    if (!args.aovDir.empty() || !args.gbufferOut.empty()) {
        throw UsageError("--aov-dir and --gbuffer-out write one frame; render them without --frames (at --time T)");
    }
    if (video && (args.shard || args.skipExisting)) {
        throw UsageError(args.output +
                         ": a video is one file, written whole: " + (args.shard ? "--shard" : "--skip-existing") +
                         " needs image frames (out_####.png); primshade submit slurm renders a video's frames on a " +
                         "cluster and encodes them after");
    }
    if (args.shard) {
        try {
            (void)render::shardRange(*args.frames, *args.shard);
        } catch (const Error& e) {
            throw UsageError(e.what());
        }
    }
    if (!video) {
        if (!render::FramePattern::isPattern(output)) {
            throw UsageError(
                args.output + ": a sequence needs '#' in the file name for the frame number, e.g. " +
                (output.parent_path() / (output.stem().string() + "_####" + output.extension().string())).string() +
                ", or a video name (.mp4, .gif)");
        }
        if (args.output.find('#') < args.output.size() - output.filename().string().size()) {
            throw UsageError(args.output + ": '#' may only appear in the file name, not in its folders");
        }
    } else if (render::FramePattern::isPattern(output)) {
        throw UsageError(args.output + ": a video is one file; '#' is for image sequences");
    }
}

int runRenderSequence(const RenderArgs& args, render::RenderSettings settings, const Style& style,
                      const render::SceneSource& input, GlStartup& gl) {
    // The frames of this run: the range or its shard (names are the whole range's, as a
    // frame depends only on its number), less those already there with --skip-existing.
    const render::FrameRange range = args.shard ? render::shardRange(*args.frames, *args.shard) : *args.frames;
    const fs::path output = args.output;
    const std::optional<image::VideoFormat> video = image::videoFormatFor(output);
    std::optional<render::FramePattern> pattern;
    if (!video) {
        pattern.emplace(output);
    }
    std::vector<int> frames;
    frames.reserve(static_cast<std::size_t>(range.count()));
    for (int frame = range.first; frame <= range.last; ++frame) {
        if (!(args.skipExisting && frameIsThere(pattern->name(frame)))) {
            frames.push_back(frame);
        }
    }
    const int skipped = range.count() - static_cast<int>(frames.size());
    const auto rangeText = [&] {
        return pattern->name(range.first).string() + " .. " + pattern->name(range.last).filename().string();
    };
    if (args.skipExisting && !frames.empty()) {
        removeLeftoverTemporaries(*pattern, frames);
    }
    if (frames.empty()) {
        if (!args.quiet) {
            std::cout << "nothing to render: " << rangeText() << " ("
                      << plural(static_cast<std::uint64_t>(skipped), "frame", "frames")
                      << ") already there (--skip-existing)\n";
        }
        return 0;
    }
    const OrbitParams baseCamera = settings.camera;

    StopSignals signals;
    const std::unique_ptr<render::SceneRenderer> started = gl.take();
    render::SceneRenderer& renderer = *started;
    const bool moving = input.animated();
    geometry::Mesh scene = input.meshAt(render::frameTime(frames.front(), args.fps));
    renderer.setMesh(scene, input.framing());
    const double aspect = static_cast<double>(settings.width) / settings.height;
    std::unique_ptr<image::VideoWriter> writer;
    // A file's camera that sees nothing is an error before any frame (not blank frames).
    if (args.cameraFromFile) {
        for (const int frame : frames) {
            (void)fileCamera(input, render::frameTime(frame, args.fps), aspect, settings.up);
        }
    }
    if (video) {
        image::VideoOptions videoOptions;
        if (args.crf) {
            videoOptions.crf = *args.crf;
        }
        writer = std::make_unique<image::VideoWriter>(output, *video, settings.width, settings.height, args.fps,
                                                      videoOptions);
    }
    // Alpha that the output cannot hold: said once, before the frames (as for a still).
    if (style.background.transparent) {
        if (const std::string w = image::noAlphaWarning(output); !w.empty()) {
            std::cerr << "primshade: warning: " << w << "\n";
        }
    }
    if (!args.quiet) {
        for (const std::string& w : renderer.lineWarnings(style)) {
            std::cerr << "primshade: warning: " << w << "\n";
        }
    }
    FrameFileSpec frameSpec;
    if (!video) {
        frameSpec.format = image::formatFor(output);
        frameSpec.options.jpegQuality = args.quality;
        frameSpec.warnNoAlpha = false;
    }

    Progress progress(static_cast<int>(frames.size()), args.quiet);
    const auto start = std::chrono::steady_clock::now();
    int written = 0;
    // Frame n is encoded and written on a second thread while frame n+1 renders. At most
    // one frame is in flight, so files (and video frames) are written in order, memory
    // holds two frames, and a stop (Ctrl+C) waits for the frame being written: only whole
    // frames carry final names. An error while writing ends the run as it would inline.
    struct InFlight {
        int frame = 0;
        std::string name;
        render::RenderTimings timings;
        std::chrono::steady_clock::time_point started;
        std::future<double> encodeMs;
    };
    // On every way out (an exception included) the frame in flight is finished: the
    // writer thread's destructor runs its last job, and it goes before `writer`.
    render::SequenceWriter writerThread;
    std::optional<InFlight> inFlight;
    std::chrono::steady_clock::time_point lastDone{};
    const auto complete = [&] {
        if (!inFlight) {
            return;
        }
        const double encodeMs = inFlight->encodeMs.get();  // rethrows the writer's Error
        ++written;
        // A frame's cost is the time since the previous frame was done (the pipeline's rate).
        const auto now = std::chrono::steady_clock::now();
        const double ms =
            std::chrono::duration<double, std::milli>(now - std::max(lastDone, inFlight->started)).count();
        lastDone = now;
        if (args.timings) {
            const render::RenderTimings& t = inFlight->timings;
            char buf[240];
            std::snprintf(buf, sizeof buf,
                          "timings: frame %d %.1f ms (G-buffer %.1f ms, shading %.1f ms, readback %.1f ms, resolve "
                          "%.1f ms, encode+write %.1f ms, overlapped with the next frame)\n",
                          inFlight->frame, ms, t.gbufferMs, t.shadeMs, t.readbackMs, t.resolveMs, encodeMs);
            std::cerr << buf;
        }
        progress.frameDone(inFlight->frame, inFlight->name, ms);
        inFlight.reset();
    };
    for (std::size_t k = 0; k < frames.size() && !StopSignals::stopped(); ++k) {
        const int frame = frames[k];
        const auto t0 = std::chrono::steady_clock::now();
        const double time = render::frameTime(frame, args.fps);
        settings.time = time;
        if (args.turntable > 0) {
            settings.camera = render::turntableCamera(baseCamera, time, args.turntable);
        }
        settings.lightTurnDeg = render::lightOrbitDegrees(time, args.lightOrbit);
        if (moving && k != 0) {
            scene = input.meshAt(time);
            renderer.updateMesh(scene);
        }
        if (args.cameraFromFile) {
            settings.view = fileCamera(input, time, aspect, settings.up);
        }
        auto result = std::make_shared<render::RenderResult>(renderer.render(style, settings));
        complete();  // the previous frame, written meanwhile
        InFlight next;
        next.frame = frame;
        next.timings = result->timings;
        next.started = t0;
        if (writer) {
            next.name = output.string();
            next.encodeMs = writerThread.submit([&writer, result] {
                const auto t = std::chrono::steady_clock::now();
                writer->addFrame(cpu::encodeDisplay(result->image, result->frame));
                return msSince(t);
            });
        } else {
            const fs::path path = pattern->name(frame);
            next.name = path.string();
            FrameFileSpec spec = frameSpec;
            spec.output = path;
            if (!args.linesSvg.empty()) {
                spec.linesSvg = render::FramePattern(args.linesSvg).name(frame);
                spec.linesSvgText = lines::strokesSvg(result->strokes, style, settings.width, settings.height);
            }
            next.encodeMs = writerThread.submit([spec = std::move(spec), result] {
                const auto t = std::chrono::steady_clock::now();
                writeFrame(spec, *result);
                return msSince(t);
            });
        }
        inFlight = std::move(next);
    }
    complete();
    if (writer && written > 0) {
        writer->finish();  // also when interrupted: the frames so far, playable
    }
    const double totalMs = msSince(start);
    if (StopSignals::stopped()) {
        progress.interrupted();
        std::cerr << "primshade: interrupted after " << written << " of "
                  << plural(static_cast<std::uint64_t>(frames.size()), "frame", "frames")
                  << (writer && written > 0 ? "; " + output.string() + " holds them" : std::string()) << "\n";
        return StopSignals::exitCode();
    }
    if (!args.quiet) {
        std::cout << "wrote " << (video ? output.string() : rangeText()) << " ("
                  << plural(static_cast<std::uint64_t>(written), "frame", "frames") << " at " << args.fps << " fps, "
                  << (skipped > 0 ? std::to_string(skipped) + " already there, " : std::string()) << settings.width
                  << "x" << settings.height << ", " << plural(scene.triangleCount(), "triangle", "triangles") << ", "
                  << renderer.rendererName() << ", " << static_cast<int>(std::lround(totalMs / written))
                  << " ms per frame)\n";
    }
    return 0;
}

}  // namespace primshade::cli
