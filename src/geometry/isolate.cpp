#include "isolate.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

#include "primshade/core/error.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PRIMSHADE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PRIMSHADE_ASAN 1
#endif
#endif

namespace primshade::geometry::detail {

namespace {

constexpr char kAnswer = 'A';
constexpr char kError = 'E';

// Bytes this process has mapped (its virtual size), or 0 when unknown.
std::size_t mappedBytes() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) {
        return 0;
    }
    unsigned long pages = 0;
    const int n = std::fscanf(f, "%lu", &pages);
    std::fclose(f);
    return n == 1 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

bool writeAll(int fd, const char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            return false;
        }
        data += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

[[noreturn]] void childMain(int fd, const std::function<std::string()>& work, const IsolationLimits& limits,
                            std::size_t parentMapped, const std::string& what) {
    const int devNull = ::open("/dev/null", O_WRONLY);
    if (devNull >= 0) {
        ::dup2(devNull, STDOUT_FILENO);
        ::dup2(devNull, STDERR_FILENO);
        ::close(devNull);
    }
    const rlimit noCore{0, 0};
    ::setrlimit(RLIMIT_CORE, &noCore);
#ifndef PRIMSHADE_ASAN
    if (parentMapped > 0) {
        const rlimit as{parentMapped + limits.memoryBytes, parentMapped + limits.memoryBytes};
        ::setrlimit(RLIMIT_AS, &as);
    }
#else
    (void)limits;
    (void)parentMapped;
#endif
    char tag = kAnswer;
    std::string out;
    try {
        out = work();
    } catch (const Error& e) {
        tag = kError;
        out = e.what();
    } catch (const std::bad_alloc&) {
        tag = kError;
        out = what + ": reading it needs more than " + std::to_string(limits.memoryBytes >> 30) +
              " GiB of memory (docs/LIMITS.md)";
    } catch (const std::exception& e) {
        tag = kError;
        out = what + ": cannot import: " + e.what();
    } catch (...) {
        tag = kError;
        out = what + ": cannot import: unknown exception";
    }
    const bool ok = writeAll(fd, &tag, 1) && writeAll(fd, out.data(), out.size());
    ::close(fd);
    ::_exit(ok ? 0 : 3);
}

std::string describeStatus(int status) {
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        const char* name = ::strsignal(sig);
        return "crashed (signal " + std::to_string(sig) + (name ? std::string(", ") + name : std::string()) + ")";
    }
    if (WIFEXITED(status)) {
        return "stopped with exit status " + std::to_string(WEXITSTATUS(status)) + " and no answer";
    }
    return "stopped";
}

}  // namespace

std::string runIsolated(const std::function<std::string()>& work, const IsolationLimits& limits,
                        const std::string& what) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
        throw Error(what + ": cannot create a pipe for the importer: " + std::strerror(errno));
    }
    ::fcntl(fds[1], F_SETPIPE_SZ, 1 << 20);  // fewer round trips for large meshes (best effort)
    const std::size_t parentMapped = mappedBytes();
    std::fflush(nullptr);  // nothing buffered is written twice
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        throw Error(what + ": cannot start the importer process: " + std::strerror(err));
    }
    if (pid == 0) {
        ::close(fds[0]);
        childMain(fds[1], work, limits, parentMapped, what);
    }
    ::close(fds[1]);

    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration<double>(limits.seconds);
    std::string answer;
    std::string failure;
    std::vector<char> buf(std::size_t{1} << 20);
    for (;;) {
        const double left = std::chrono::duration<double, std::milli>(deadline - Clock::now()).count();
        if (left <= 0) {
            failure = "reading it took longer than " +
                      std::to_string(static_cast<long long>(std::ceil(limits.seconds))) +
                      " s; stopped (docs/LIMITS.md)";
            break;
        }
        pollfd p{fds[0], POLLIN, 0};
        const int r = ::poll(&p, 1, static_cast<int>(std::min(left + 1, 1000.0)));
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r < 0) {
            failure = std::string("cannot wait for the importer: ") + std::strerror(errno);
            break;
        }
        if (r == 0) {
            continue;
        }
        const ssize_t n = ::read(fds[0], buf.data(), buf.size());
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            break;  // end of the answer (or the child is gone)
        }
        if (answer.size() + static_cast<std::size_t>(n) > limits.maxAnswerBytes) {
            failure = "the importer's answer is larger than " + std::to_string(limits.maxAnswerBytes) + " bytes";
            break;
        }
        answer.append(buf.data(), static_cast<std::size_t>(n));
    }
    ::close(fds[0]);
    if (!failure.empty()) {
        ::kill(pid, SIGKILL);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!failure.empty()) {
        throw Error(what + ": " + failure);
    }
    const bool exitedCleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!exitedCleanly || answer.empty()) {
        throw Error(what + ": the importer (Assimp) " + describeStatus(status) +
                    " reading this file; it is probably malformed (docs/KNOWN_ISSUES.md)");
    }
    if (answer[0] == kError) {
        throw Error(answer.substr(1));
    }
    answer.erase(0, 1);
    return answer;
}

}  // namespace primshade::geometry::detail
