// Running untrusted parsing work in a child process (internal to primshade::geometry).
//
// Debian's Assimp has faults that a malformed file can reach (docs/KNOWN_ISSUES.md): NULL
// dereferences, assertion aborts, endless loops, huge allocations. importMesh therefore
// runs Assimp in a forked child, so that such a file ends in one primshade::Error instead
// of taking the process down, and in bounded time and memory.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace primshade::geometry::detail {

struct IsolationLimits {
    double seconds = 300;  // wall time; the child is killed beyond it
    // Memory the child may map beyond what the parent has mapped at the fork (RLIMIT_AS);
    // not applied in AddressSanitizer builds, whose shadow memory needs the address space.
    std::size_t memoryBytes = std::size_t{16} << 30;
    std::size_t maxAnswerBytes = std::size_t{1} << 31;  // larger answers are an error
};

// Runs `work` in a child process made with fork() and returns the bytes it returns.
// In the child, standard output and error go to /dev/null, core dumps are off and the
// memory limit applies; it ends with _exit, so no atexit handler or static destructor of
// the parent's state runs there. Throws Error("<what>: <cause>") when `work` throws
// (primshade::Error: its message; std::bad_alloc: the memory limit), when the child dies
// by a signal or exits without an answer, or runs past the time limit.
//
// `work` must only use the calling thread's state: after fork() the child has no other
// threads (no TBB, no GL), and a lock another thread held at the fork stays locked.
std::string runIsolated(const std::function<std::string()>& work, const IsolationLimits& limits,
                        const std::string& what);

}  // namespace primshade::geometry::detail
