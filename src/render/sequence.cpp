#include "primshade/render/sequence.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>

#include "primshade/core/error.hpp"

namespace primshade::render {

namespace {

bool parseInt(std::string_view s, int& v) {
    if (s.empty()) {
        return false;
    }
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

FrameRange parseFrameRange(std::string_view text) {
    const auto colon = text.find(':');
    FrameRange r;
    const bool ok = colon == std::string_view::npos
                        ? parseInt(text, r.first) && ((r.last = r.first), true)
                        : parseInt(text.substr(0, colon), r.first) && parseInt(text.substr(colon + 1), r.last);
    const std::string shown(text);
    if (!ok) {
        throw Error("--frames \"" + shown + "\": expected FIRST:LAST, two whole frame numbers, e.g. 0:47");
    }
    if (r.first < 0 || r.last > kMaxFrame || r.first > r.last) {
        throw Error("--frames " + shown + ": need 0 <= FIRST <= LAST <= " + std::to_string(kMaxFrame));
    }
    return r;
}

Shard parseShard(std::string_view text) {
    const auto slash = text.find('/');
    Shard s;
    const std::string shown(text);
    if (slash == std::string_view::npos || !parseInt(text.substr(0, slash), s.index) ||
        !parseInt(text.substr(slash + 1), s.count)) {
        throw Error("--shard \"" + shown + "\": expected I/N, the index (from 0) and the number of shards, e.g. 0/4");
    }
    if (s.count < 1 || s.count > kMaxFrame + 1 || s.index < 0 || s.index >= s.count) {
        throw Error("--shard " + shown + ": need 0 <= I < N (I counts from 0, as $SLURM_ARRAY_TASK_ID does)");
    }
    return s;
}

FrameRange shardRange(const FrameRange& range, const Shard& shard) {
    const std::int64_t c = range.count();
    if (shard.count > c) {
        throw Error("--shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) + ": " +
                    std::to_string(shard.count) + " shards of " + std::to_string(c) + (c == 1 ? " frame" : " frames") +
                    " would leave some empty; use at most " + std::to_string(c));
    }
    FrameRange r;
    r.first = range.first + static_cast<int>(shard.index * c / shard.count);
    r.last = range.first + static_cast<int>((shard.index + 1) * c / shard.count) - 1;
    return r;
}

bool FramePattern::isPattern(const std::filesystem::path& path) {
    return path.filename().string().find('#') != std::string::npos;
}

FramePattern::FramePattern(const std::filesystem::path& pattern) : folder_(pattern.parent_path()) {
    const std::string name = pattern.filename().string();
    if (name.find('#') == std::string::npos) {
        throw Error(pattern.string() + ": a frame sequence needs '#' in the file name for the frame number, e.g. " +
                    (folder_ / (pattern.stem().string() + "_####" + pattern.extension().string())).string());
    }
    std::string literal;
    for (std::size_t i = 0; i < name.size();) {
        if (name[i] != '#') {
            literal += name[i++];
            continue;
        }
        std::size_t j = i;
        while (j < name.size() && name[j] == '#') {
            ++j;
        }
        literals_.push_back(literal);
        literal.clear();
        runs_.push_back(static_cast<int>(j - i));
        i = j;
    }
    literals_.push_back(literal);
}

std::filesystem::path FramePattern::name(int frame) const {
    const std::string number = std::to_string(frame);
    std::string out = literals_[0];
    for (std::size_t r = 0; r < runs_.size(); ++r) {
        const auto width = static_cast<std::size_t>(runs_[r]);
        if (number.size() < width) {
            out.append(width - number.size(), '0');
        }
        out += number;
        out += literals_[r + 1];
    }
    return folder_ / out;
}

double frameTime(int frame, double fps) { return static_cast<double>(frame) / fps; }

OrbitParams turntableCamera(const OrbitParams& base, double time, double periodSeconds) {
    OrbitParams p = base;
    // fmod keeps the angle small (and exact at whole turns) however long the sequence.
    p.azimuthDeg = base.azimuthDeg + 360.0 * std::fmod(time / periodSeconds, 1.0);
    return p;
}

double lightOrbitDegrees(double time, double periodSeconds) {
    return periodSeconds > 0 ? 360.0 * std::fmod(time / periodSeconds, 1.0) : 0.0;
}

SequenceWriter::SequenceWriter() : thread_([this] { loop(); }) {}

SequenceWriter::~SequenceWriter() {
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

std::future<double> SequenceWriter::submit(std::function<double()> job) {
    std::packaged_task<double()> task(std::move(job));
    std::future<double> result = task.get_future();
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back(std::move(task));
    }
    wake_.notify_all();
    return result;
}

void SequenceWriter::loop() {
    for (;;) {
        std::packaged_task<double()> task;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [this] { return quit_ || !queue_.empty(); });
            if (queue_.empty()) {
                return;  // asked to quit, nothing left to write
            }
            task = std::move(queue_.front());
            queue_.pop_front();
        }
        task();
    }
}

}  // namespace primshade::render
