// Frame sequences of `primshade render --frames A:B --fps F`: the frame range, the output
// name pattern (each run of '#' is the zero-padded frame number), the time of a frame and
// the per-frame motions (--turntable, --light-orbit). Pure values: a frame depends only on
// its number, never on the range it is rendered in, so a range can be split across
// processes and give the same bytes.
#pragma once

#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "primshade/core/camera.hpp"

namespace primshade::render {

// Frames first..last inclusive, 0 <= first <= last.
struct FrameRange {
    int first = 0;
    int last = 0;
    int count() const { return last - first + 1; }
};

// "A:B" with integers 0 <= A <= B <= kMaxFrame, or "N" (one frame). Throws Error naming
// the text otherwise.
FrameRange parseFrameRange(std::string_view text);
inline constexpr int kMaxFrame = 9'999'999;

// Shard `index` of `count` (`--shard I/N`, 0 <= I < N): the I-th of N contiguous chunks
// of a range, so that a scheduler's job array (one task per I) renders the whole range
// once. Chunks differ in size by at most one frame (the first ones are the shorter).
struct Shard {
    int index = 0;
    int count = 1;
};

// "I/N" with integers 0 <= I < N <= kMaxFrame + 1. Throws Error naming the text otherwise.
Shard parseShard(std::string_view text);

// The frames of `shard`: first + floor(I * C / N) to first + floor((I + 1) * C / N) - 1
// of the C frames of `range`. Throws Error when N is more than C (a shard would be empty).
FrameRange shardRange(const FrameRange& range, const Shard& shard);

// An output name with runs of '#' in its file name (not in its folders): "out_####.png".
class FramePattern {
public:
    // Throws Error when the file name has no '#' (say how to write one). Every run of '#'
    // is replaced by the frame number, zero-padded to the run's length (longer numbers are
    // written in full).
    explicit FramePattern(const std::filesystem::path& pattern);

    // Whether `path`'s file name holds a '#'.
    static bool isPattern(const std::filesystem::path& path);

    std::filesystem::path name(int frame) const;

private:
    std::filesystem::path folder_;
    std::vector<std::string> literals_;  // literal text around the runs: runs_.size() + 1 pieces
    std::vector<int> runs_;              // widths
};

// Time in seconds of frame `frame` at `fps` frames per second (frame / fps).
double frameTime(int frame, double fps);

// The orbit camera of a turntable: one full turn about the world up axis (+Y) every
// `periodSeconds`, starting from `base` at time 0 (azimuth grows with time).
OrbitParams turntableCamera(const OrbitParams& base, double time, double periodSeconds);

// The angle, degrees, that world-space lights have turned about +Y at `time` with one
// turn every `periodSeconds` (--light-orbit); 0 when periodSeconds is 0.
double lightOrbitDegrees(double time, double periodSeconds);

// The thread that writes a sequence's frames while the next frames render: jobs run one at
// a time in the order submitted, on one long-lived thread (not a thread per frame, so its
// allocations stay in one malloc arena whose pages are reused frame after frame). A caller
// keeps one frame in flight by waiting for the previous job's future before submitting
// (`render --frames`, bench/sequence_bench.cpp). The destructor runs the jobs still queued,
// then joins.
class SequenceWriter {
public:
    SequenceWriter();
    ~SequenceWriter();
    SequenceWriter(const SequenceWriter&) = delete;
    SequenceWriter& operator=(const SequenceWriter&) = delete;
    SequenceWriter(SequenceWriter&&) = delete;
    SequenceWriter& operator=(SequenceWriter&&) = delete;

    // Queues `job`; its future holds the job's result (say, its milliseconds) or its
    // exception.
    std::future<double> submit(std::function<double()> job);

private:
    void loop();

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::packaged_task<double()>> queue_;
    bool quit_ = false;
    std::thread thread_;  // last: started once the members it uses exist
};

}  // namespace primshade::render
