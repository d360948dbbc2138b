// importMesh's child process (src/geometry/isolate.hpp): whatever the work does there (an
// answer, an Error, a crash, an abort, an endless loop, a huge allocation), the caller
// gets the answer or one Error line, and goes on.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "primshade/core/error.hpp"
#include "primshade/geometry/import.hpp"
#include "src/geometry/isolate.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PRIMSHADE_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PRIMSHADE_TEST_ASAN 1
#endif
#endif
#ifndef PRIMSHADE_TEST_ASAN
#define PRIMSHADE_TEST_ASAN 0
#endif

namespace primshade {
namespace {

constexpr bool kAsan = PRIMSHADE_TEST_ASAN != 0;

using geometry::detail::IsolationLimits;
using geometry::detail::runIsolated;

// The Error message of running `work` in the child, or "" with a failure when none.
std::string isolatedError(const std::function<std::string()>& work, IsolationLimits limits = {}) {
    try {
        runIsolated(work, limits, "file.obj");
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        return what;
    }
    ADD_FAILURE() << "no Error";
    return {};
}

TEST(Isolate, AnswerComesBackWhole) {
    std::string big(3'000'000, '\0');
    for (std::size_t i = 0; i < big.size(); ++i) {
        big[i] = static_cast<char>(i * 7919 % 251);
    }
    EXPECT_EQ(runIsolated([&] { return big; }, {}, "x"), big);
    EXPECT_EQ(runIsolated([] { return std::string(); }, {}, "x"), "");
}

TEST(Isolate, ErrorInTheChildIsTheSameError) {
    EXPECT_EQ(isolatedError([]() -> std::string { throw Error("file.obj: no triangles"); }), "file.obj: no triangles");
}

TEST(Isolate, CrashIsAnError) {
    const std::string what = isolatedError([]() -> std::string {
        std::raise(SIGSEGV);
        return "unreachable";
    });
    // ASan's SEGV handler reports first, then exits or aborts (ASAN_OPTIONS).
    const bool asReported = what.find("file.obj: the importer (Assimp) crashed (signal 11") != std::string::npos ||
                            (kAsan && what.find("file.obj: the importer (Assimp) ") != std::string::npos);
    EXPECT_TRUE(asReported) << what;
}

TEST(Isolate, AbortIsAnError) {
    const std::string what = isolatedError([]() -> std::string { std::abort(); });
    EXPECT_NE(what.find("file.obj: the importer (Assimp) "), std::string::npos) << what;
}

TEST(Isolate, ExitWithoutAnswerIsAnError) {
    const std::string what = isolatedError([]() -> std::string { ::_exit(7); });
    EXPECT_NE(what.find("exit status 7"), std::string::npos) << what;
}

TEST(Isolate, EndlessWorkIsStoppedAtTheTimeLimit) {
    IsolationLimits limits;
    limits.seconds = 0.3;
    const auto start = std::chrono::steady_clock::now();
    const std::string what = isolatedError(
        []() -> std::string {
            for (;;) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
        },
        limits);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(what.find("took longer than 1 s"), std::string::npos) << what;
    EXPECT_LT(s, 5.0);
}

TEST(Isolate, OversizedAnswerIsAnError) {
    IsolationLimits limits;
    limits.maxAnswerBytes = 1000;
    const std::string what = isolatedError([] { return std::string(5000, 'x'); }, limits);
    EXPECT_NE(what.find("larger than 1000 bytes"), std::string::npos) << what;
}

#if !PRIMSHADE_TEST_ASAN
// The address-space limit makes a huge allocation fail in the child (ASan builds do not
// apply it: their shadow memory needs the address space).
TEST(Isolate, MemoryLimitStopsAHugeAllocation) {
    IsolationLimits limits;
    limits.memoryBytes = std::size_t{1} << 30;
    const std::string what = isolatedError(
        [] {
            std::vector<char> v(std::size_t{4} << 30, 1);
            return std::string(v.begin(), v.begin() + 10);
        },
        limits);
    EXPECT_NE(what.find("needs more than 1 GiB of memory"), std::string::npos) << what;
}
#endif

// A Collada file that makes Debian's Assimp dereference NULL (docs/KNOWN_ISSUES.md, found
// by fuzz_mesh): importMesh gives an Error and this process goes on.
TEST(Isolate, AssimpCrashOnAColladaFileIsAnError) {
    const std::filesystem::path file =
        std::filesystem::path(PRIMSHADE_SOURCE_DIR) / "tests/data/meshes/collada_segv.dae";
    try {
        geometry::importMesh(file);
        ADD_FAILURE() << "the file loaded";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find("the importer (Assimp)"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace primshade
