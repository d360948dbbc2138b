// Helpers shared by the libFuzzer targets: a per-process scratch file that each iteration
// overwrites with the input, for readers that take a path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace primshade::fuzz {

// A folder of our own under $TMPDIR (default /tmp), removed at exit.
inline const std::filesystem::path& scratchFolder() {
    static const std::filesystem::path folder = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::filesystem::path base = (tmp != nullptr && *tmp != '\0') ? tmp : "/tmp";
        std::filesystem::path f = base / ("primshade-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(f);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(scratchFolder(), ec);
        });
        return f;
    }();
    return folder;
}

// Writes `size` bytes to `path` (replacing it); aborts when the disk refuses, since a
// fuzzer that cannot write its input tests nothing.
inline void writeInput(const std::filesystem::path& path, const std::uint8_t* data, std::size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
        std::perror(path.c_str());
        std::abort();
    }
}

}  // namespace primshade::fuzz
