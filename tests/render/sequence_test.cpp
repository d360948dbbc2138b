// Frame sequences: ranges, name patterns, frame times and per-frame motions (no GL).
#include "primshade/render/sequence.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "primshade/core/error.hpp"

namespace primshade {
namespace {

TEST(FrameRange, ParsesRangesAndSingleFrames) {
    const render::FrameRange r = render::parseFrameRange("3:47");
    EXPECT_EQ(r.first, 3);
    EXPECT_EQ(r.last, 47);
    EXPECT_EQ(r.count(), 45);
    EXPECT_EQ(render::parseFrameRange("12").count(), 1);
    EXPECT_EQ(render::parseFrameRange("12").first, 12);
    for (const char* bad : {"", ":", "1:", ":2", "a:b", "2:1", "-1:3", "1.5:3", "0:10000000", "1:2:3", " 1:2"}) {
        EXPECT_THROW((void)render::parseFrameRange(bad), Error) << bad;
    }
}

TEST(Shard, ChunksCoverTheRangeOnceInOrder) {
    const render::Shard s = render::parseShard("2/4");
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 4);
    // 24 frames in 4 shards: 6 each, contiguous.
    const render::FrameRange r{10, 33};
    for (int i = 0; i < 4; ++i) {
        const render::FrameRange c = render::shardRange(r, {i, 4});
        EXPECT_EQ(c.first, 10 + 6 * i);
        EXPECT_EQ(c.last, 15 + 6 * i);
    }
    // 10 frames in 4 shards: 2, 3, 2, 3 (sizes differ by one at most), no gap, no overlap.
    int next = 0;
    std::vector<int> sizes;
    for (int i = 0; i < 4; ++i) {
        const render::FrameRange c = render::shardRange({0, 9}, {i, 4});
        EXPECT_EQ(c.first, next);
        next = c.last + 1;
        sizes.push_back(c.count());
    }
    EXPECT_EQ(next, 10);
    EXPECT_EQ(sizes, (std::vector<int>{2, 3, 2, 3}));
    // One shard is the whole range; as many shards as frames, a frame each.
    EXPECT_EQ(render::shardRange({5, 9}, {0, 1}).count(), 5);
    EXPECT_EQ(render::shardRange({5, 9}, {4, 5}).first, 9);
    EXPECT_THROW((void)render::shardRange({5, 9}, {0, 6}), Error);  // an empty shard
    for (const char* bad : {"", "/", "1", "4/4", "-1/4", "1/0", "a/b", "1/2/3", "0/10000001", " 0/1"}) {
        EXPECT_THROW((void)render::parseShard(bad), Error) << bad;
    }
}

TEST(FramePattern, EveryRunOfHashesIsTheZeroPaddedNumber) {
    EXPECT_EQ(render::FramePattern("out/f_####.png").name(7), std::filesystem::path("out/f_0007.png"));
    EXPECT_EQ(render::FramePattern("f#.exr").name(123), std::filesystem::path("f123.exr"));
    EXPECT_EQ(render::FramePattern("a##_b###.png").name(5), std::filesystem::path("a05_b005.png"));
    EXPECT_EQ(render::FramePattern("##.png").name(12345), std::filesystem::path("12345.png"));
    EXPECT_TRUE(render::FramePattern::isPattern("x/a#.png"));
    EXPECT_FALSE(render::FramePattern::isPattern("x#/a.png"));
    EXPECT_THROW(render::FramePattern("plain.png"), Error);
}

TEST(Sequence, FrameTimesAndMotions) {
    EXPECT_DOUBLE_EQ(render::frameTime(36, 24), 1.5);
    OrbitParams base;
    base.azimuthDeg = 30;
    EXPECT_DOUBLE_EQ(render::turntableCamera(base, 0.5, 2).azimuthDeg, 120);
    EXPECT_DOUBLE_EQ(render::turntableCamera(base, 2, 2).azimuthDeg, 30);  // one whole turn
    EXPECT_DOUBLE_EQ(render::turntableCamera(base, 3, 2).azimuthDeg, 210);
    EXPECT_DOUBLE_EQ(render::turntableCamera(base, 3, 2).elevationDeg, base.elevationDeg);
    EXPECT_DOUBLE_EQ(render::lightOrbitDegrees(1, 4), 90);
    EXPECT_DOUBLE_EQ(render::lightOrbitDegrees(5, 4), 90);
    EXPECT_DOUBLE_EQ(render::lightOrbitDegrees(1, 0), 0);
}

TEST(SequenceWriter, RunsJobsInOrderOnOneThreadAndPassesErrorsOn) {
    std::vector<int> order;
    std::vector<std::thread::id> threads;
    std::future<double> last;
    {
        render::SequenceWriter writer;
        std::vector<std::future<double>> results;
        for (int i = 0; i < 5; ++i) {
            results.push_back(writer.submit([&, i] {
                std::this_thread::sleep_for(std::chrono::milliseconds(5 - i));  // later jobs are quicker
                order.push_back(i);
                threads.push_back(std::this_thread::get_id());
                return 10.0 * i;
            }));
        }
        for (int i = 0; i < 5; ++i) {
            EXPECT_EQ(results[static_cast<std::size_t>(i)].get(), 10.0 * i);
        }
        EXPECT_THROW(writer.submit([]() -> double { throw Error("disk full"); }).get(), Error);
        // A job still queued when the writer goes is run, not dropped (a frame in flight).
        last = writer.submit([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            order.push_back(99);
            return 1.0;
        });
    }
    EXPECT_EQ(last.get(), 1.0);
    EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4, 99}));
    ASSERT_EQ(threads.size(), 5U);
    for (const std::thread::id& id : threads) {
        EXPECT_EQ(id, threads.front());
        EXPECT_NE(id, std::this_thread::get_id());
    }
}

}  // namespace
}  // namespace primshade
