// Videos (.mp4, .gif) through Debian's `ffmpeg` program: 8-bit display frames go to its
// standard input as raw RGB, and it encodes them into a temporary file next to the final
// name, renamed when the video is complete (the OutputSet contract of file_io.hpp). A video
// that was not finished is removed, so no truncated file ever carries the final name.
//
// The program is `ffmpeg` on PATH, or the one named by the environment variable
// PRIMSHADE_FFMPEG. It runs in its own process group, so a Ctrl+C at the terminal reaches
// only primshade, which can still finish the video with the frames it has.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "primshade/image/image.hpp"

namespace primshade::image {

enum class VideoFormat {
    Mp4,  // H.264 (libx264), yuv420p, CRF 18 by default; odd sizes padded by one black row or column
    Gif,  // one palette for the whole video (palettegen), loops forever
};

// The video format for a file name's extension (.mp4, .gif; any case), or nothing.
std::optional<VideoFormat> videoFormatFor(const std::filesystem::path& path);

struct VideoOptions {
    int crf = 18;  // MP4: libx264's constant rate factor, 0 (lossless) to 51 (smallest); 18 looks lossless
};

// The ffmpeg arguments after the input that encode frames as VideoWriter does: the filter,
// the codec and its options, the container (-f); the output name comes after them.
// `straightAlpha`: the input frames carry straight alpha (RGBA PNG frames), composited
// over black first as addFrame composites them. For encoders of frames already on disk
// (`primshade submit slurm`'s encode job).
std::vector<std::string> videoEncoderArgs(VideoFormat format, const VideoOptions& options, bool straightAlpha = false);

// A frame rate as ffmpeg's -framerate takes it ("24", "29.97").
std::string videoRateText(double fps);

class VideoWriter {
public:
    // Starts ffmpeg writing `path` (through a temporary name) at `fps` frames per second.
    // Throws Error when ffmpeg cannot be started ("ffmpeg is not installed ..."), when the
    // folder does not exist, or for sizes or rates ffmpeg cannot take.
    // Throws Error for a CRF outside 0 to 51.
    VideoWriter(const std::filesystem::path& path, VideoFormat format, int width, int height, double fps,
                const VideoOptions& options = {});
    ~VideoWriter();  // abandons an unfinished video (ffmpeg stopped, temporary removed)
    VideoWriter(const VideoWriter&) = delete;
    VideoWriter& operator=(const VideoWriter&) = delete;

    // Appends one frame: display (sRGB-encoded) values, 3 or 4 channels of the writer's
    // size, quantised as PNG is (SPEC §4); with 4 channels the colour is composited over
    // black (videos have no alpha). Throws Error when ffmpeg stopped (its first error line).
    void addFrame(const ImageF& display);

    // Ends the stream, waits for ffmpeg and renames the video onto its final name. Throws
    // Error (with ffmpeg's first error line) when it failed; the temporary is removed.
    void finish();

    int framesWritten() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace primshade::image
