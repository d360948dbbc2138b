// Allocator policy for frame loops (include/primshade/core/memory.hpp).
#include "primshade/core/memory.hpp"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc
#include <limits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace primshade {

bool retainFreedMemory() {
#if defined(__GLIBC__)
    // glibc caps M_MMAP_THRESHOLD at HEAP_MAX/2: 32 MiB on 64-bit systems.
    constexpr int kMaxMmapThreshold = 32 * 1024 * 1024;
    const bool mmapSet = mallopt(M_MMAP_THRESHOLD, kMaxMmapThreshold) == 1;
    const bool trimSet = mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max()) == 1;
    return mmapSet && trimSet;
#else
    return false;
#endif
}

}  // namespace primshade
