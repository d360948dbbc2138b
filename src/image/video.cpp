#include "primshade/image/video.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/core/file_io.hpp"
#include "primshade/core/text.hpp"

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawnp

namespace primshade::image {

namespace fs = std::filesystem;

std::optional<VideoFormat> videoFormatFor(const fs::path& path) {
    const std::string ext = toLower(path.extension().string());
    if (ext == ".mp4") {
        return VideoFormat::Mp4;
    }
    if (ext == ".gif") {
        return VideoFormat::Gif;
    }
    return std::nullopt;
}

struct VideoWriter::Impl {
    Impl() = default;
    Impl(const Impl&) = delete;
    Impl& operator=(const Impl&) = delete;
    Impl(Impl&&) = delete;
    Impl& operator=(Impl&&) = delete;

    fs::path path;
    OutputSet outputs;
    fs::path temporary;
    std::string logPath;  // ffmpeg's standard error
    int width = 0;
    int height = 0;
    pid_t pid = -1;
    int pipe = -1;  // ffmpeg's standard input
    int frames = 0;
    bool finished = false;
    struct sigaction oldPipe {};
    std::vector<unsigned char> bytes;

    // The first line ffmpeg wrote on its standard error, or what the status says.
    std::string ffmpegError(int status) const {
        std::ifstream in(logPath);
        std::string line;
        while (std::getline(in, line)) {
            if (!line.empty()) {
                return line;
            }
        }
        if (WIFSIGNALED(status)) {
            return "ffmpeg was stopped by signal " + std::to_string(WTERMSIG(status));
        }
        return "ffmpeg exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    }

    int wait() {
        int status = 0;
        while (pid > 0 && ::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        pid = -1;
        return status;
    }

    void closePipe() {
        if (pipe >= 0) {
            ::close(pipe);
            pipe = -1;
        }
    }

    ~Impl() {
        if (!finished && pid > 0) {
            ::kill(pid, SIGKILL);
        }
        closePipe();
        wait();
        if (!logPath.empty()) {
            ::unlink(logPath.c_str());
        }
        ::sigaction(SIGPIPE, &oldPipe, nullptr);
        // outputs' destructor removes the temporary unless committed.
    }
};

std::string videoRateText(double fps) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", fps);
    return buf;
}

std::vector<std::string> videoEncoderArgs(VideoFormat format, const VideoOptions& options, bool straightAlpha) {
    // Straight alpha over black is the colour times its alpha (what addFrame composites).
    const std::string over = straightAlpha ? "premultiply=inplace=1," : "";
    if (format == VideoFormat::Mp4) {
        return {"-vf",       over + "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-c:v",      "libx264",
                "-preset",   "medium",
                "-crf",      std::to_string(options.crf),
                "-pix_fmt",  "yuv420p",
                "-movflags", "+faststart",
                "-f",        "mp4"};
    }
    return {"-vf",   over + "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=none",
            "-loop", "0",
            "-f",    "gif"};
}

VideoWriter::VideoWriter(const fs::path& path, VideoFormat format, int width, int height, double fps,
                         const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
    Impl& d = *impl_;
    d.path = path;
    d.width = width;
    d.height = height;
    if (!(fps > 0 && fps <= 1000 && std::isfinite(fps))) {
        throw Error(path.string() + ": the frame rate must be in (0, 1000] frames per second");
    }
    if (options.crf < 0 || options.crf > 51) {
        throw Error(path.string() + ": the CRF must be 0 to 51, not " + std::to_string(options.crf));
    }
    d.temporary = d.outputs.add(path);
    // A broken pipe (ffmpeg gone) is an error from write(), not a signal that ends us.
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    ::sigemptyset(&ignore.sa_mask);
    ::sigaction(SIGPIPE, &ignore, &d.oldPipe);

    char logTemplate[] = "/tmp/primshade-ffmpeg-XXXXXX";
    const int logFd = ::mkstemp(logTemplate);
    if (logFd < 0) {
        throw Error(path.string() + ": cannot create a log file for ffmpeg: " + std::strerror(errno));
    }
    d.logPath = logTemplate;

    const char* program = std::getenv("PRIMSHADE_FFMPEG");
    const std::string ffmpeg = program != nullptr && *program != '\0' ? program : "ffmpeg";
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    std::vector<std::string> args = {ffmpeg,       "-nostdin",         "-hide_banner", "-loglevel", "error", "-y",
                                     "-f",         "rawvideo",         "-pix_fmt",     "rgb24",     "-s",    size,
                                     "-framerate", videoRateText(fps), "-i",           "pipe:0"};
    const std::vector<std::string> encoder = videoEncoderArgs(format, options);
    args.insert(args.end(), encoder.begin(), encoder.end());
    args.push_back(d.temporary.string());

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        ::close(logFd);
        throw Error(path.string() + ": cannot create a pipe for ffmpeg: " + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, logFd, STDERR_FILENO);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t defaults;
    ::sigemptyset(&defaults);
    ::sigaddset(&defaults, SIGPIPE);
    ::sigaddset(&defaults, SIGINT);
    ::sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setpgroup(&attr, 0);  // its own process group: a terminal Ctrl+C reaches only us
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETPGROUP);
    std::vector<char*> argv;
    argv.reserve(args.size() + 1);
    for (std::string& a : args) {
        argv.push_back(a.data());
    }
    argv.push_back(nullptr);
    const int err = ::posix_spawnp(&d.pid, ffmpeg.c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(fds[0]);
    ::close(logFd);
    if (err != 0) {
        d.pid = -1;
        ::close(fds[1]);
        if (err == ENOENT) {
            throw Error(path.string() + ": writing a video needs the ffmpeg program, which is not installed (Debian: " +
                        "apt-get install ffmpeg), or write a frame sequence such as out_####.png");
        }
        throw Error(path.string() + ": cannot start " + ffmpeg + ": " + std::strerror(err));
    }
    d.pipe = fds[1];
    d.bytes.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
}

VideoWriter::~VideoWriter() = default;

int VideoWriter::framesWritten() const { return impl_->frames; }

void VideoWriter::addFrame(const ImageF& display) {
    Impl& d = *impl_;
    if (display.width != d.width || display.height != d.height || (display.channels != 3 && display.channels != 4)) {
        throw Error(d.path.string() + ": a frame of a different size or channel count than the video");
    }
    const auto quantise = [](float x) {
        if (!(x > 0.0f)) {
            return static_cast<unsigned char>(0);  // also NaN
        }
        return static_cast<unsigned char>(std::floor(255.0f * std::min(x, 1.0f) + 0.5f));
    };
    const std::size_t n = static_cast<std::size_t>(d.width) * static_cast<std::size_t>(d.height);
    const auto ch = static_cast<std::size_t>(display.channels);
    for (std::size_t i = 0; i < n; ++i) {
        const float* px = display.data.data() + i * ch;
        const float a = ch == 4 ? px[3] : 1.0f;
        for (std::size_t c = 0; c < 3; ++c) {
            d.bytes[3 * i + c] = quantise(px[c] * a);
        }
    }
    const unsigned char* p = d.bytes.data();
    std::size_t left = d.bytes.size();
    while (left > 0) {
        const ssize_t w = ::write(d.pipe, p, left);
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w <= 0) {
            d.closePipe();
            const int status = d.wait();
            throw Error(d.path.string() + ": ffmpeg stopped: " + d.ffmpegError(status));
        }
        p += w;
        left -= static_cast<std::size_t>(w);
    }
    ++d.frames;
}

void VideoWriter::finish() {
    Impl& d = *impl_;
    d.closePipe();
    const int status = d.wait();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw Error(d.path.string() + ": ffmpeg failed: " + d.ffmpegError(status));
    }
    d.outputs.commit();
    d.finished = true;
}

}  // namespace primshade::image
