// primshade: the command users run. It starts the command-line tool, primshade-cli in the
// same folder, in its place (exec: the same process, arguments and signals), for the
// commands that make frames (render, shade) with glibc's malloc asking the kernel for
// transparent huge pages (GLIBC_TUNABLES glibc.malloc.hugetlb=1, which glibc reads only when
// a process starts). A frame touches about 100 MB of fresh memory, and on a VM one 2 MiB
// page fault costs far less than 512 small ones (docs/PERFORMANCE.md). The tool used to
// start itself a second time for that, loading its 28 libraries twice; this program loads
// only the C library (run directly, the tool has no huge pages). PRIMSHADE_NO_HUGE_PAGES set, or GLIBC_TUNABLES naming
// the tunable already: the environment is left as it is. Only C library calls, so that
// it links no C++ runtime (--as-needed, apps/cli/CMakeLists.txt).
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace {

constexpr std::string_view kTool = "primshade-cli";
constexpr std::string_view kTunable = "glibc.malloc.hugetlb=1";

bool makesFrames(const char* command) {
    return command != nullptr && (std::string_view(command) == "render" || std::string_view(command) == "shade");
}

}  // namespace

int main(int argc, char** argv) {
    std::array<char, 4096> path{};
    const std::size_t room = path.size() - kTool.size() - 1;  // for the tool's name and the NUL
    ssize_t n = ::readlink("/proc/self/exe", path.data(), room);
    if (n <= 0 && argc > 0 && argv[0] != nullptr && std::strchr(argv[0], '/') != nullptr) {
        // No /proc (a bare container): the folder of the path it was started by.
        n = static_cast<ssize_t>(std::snprintf(path.data(), room, "%s", argv[0]));
    }
    const std::string_view self(path.data(), n > 0 ? static_cast<std::size_t>(n) : 0);
    const std::size_t slash = self.rfind('/');
    if (n <= 0 || static_cast<std::size_t>(n) >= room || slash == std::string_view::npos) {
        std::fprintf(stderr, "primshade: cannot find its own folder (/proc/self/exe): %s\n", std::strerror(errno));
        return 1;
    }
    // The folder's path, then the tool's name.
    kTool.copy(path.data() + slash + 1, kTool.size());
    path[slash + 1 + kTool.size()] = '\0';

    const char* given = std::getenv("GLIBC_TUNABLES");
    if (argc > 1 && makesFrames(argv[1]) && std::getenv("PRIMSHADE_NO_HUGE_PAGES") == nullptr &&
        (given == nullptr || std::strstr(given, "glibc.malloc.hugetlb") == nullptr)) {
        std::array<char, 4096> tunables{};
        const bool more = given != nullptr && given[0] != '\0';
        const int len = std::snprintf(tunables.data(), tunables.size(), "%s%s%.*s", more ? given : "", more ? ":" : "",
                                      static_cast<int>(kTunable.size()), kTunable.data());
        if (len > 0 && static_cast<std::size_t>(len) < tunables.size()) {
            ::setenv("GLIBC_TUNABLES", tunables.data(), 1);
        }
    }
    ::execv(path.data(), argv);
    std::fprintf(stderr, "primshade: cannot run %s: %s\n", path.data(), std::strerror(errno));
    return 1;
}
