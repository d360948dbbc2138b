// The frame loops' allocator policy (include/primshade/core/memory.hpp).
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "primshade/core/memory.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace {

// ASan's allocator replaces malloc and ignores mallopt: the sanitizer build has no test.
#if !defined(__SANITIZE_ADDRESS__)
TEST(RetainFreedMemory, AFreedFrameBufferStaysInTheHeap) {
#if defined(__GLIBC__)
    ASSERT_TRUE(primshade::retainFreedMemory());
    ASSERT_TRUE(primshade::retainFreedMemory());  // idempotent
    // A 1280x720 RGBA float image (14.7 MB): below the 32 MiB threshold it comes from the
    // heap, not from a mapping of its own, and freeing it keeps it in the process.
    const std::size_t bytes = std::size_t{1280} * 720 * 4 * sizeof(float);
    const struct mallinfo2 before = mallinfo2();
    {
        std::vector<float> frame(bytes / sizeof(float), 1.0f);
        const struct mallinfo2 during = mallinfo2();
        EXPECT_EQ(during.hblkhd, before.hblkhd) << "the frame buffer was mmap'd";
        EXPECT_GE(during.arena, before.arena + bytes);
    }
    const struct mallinfo2 after = mallinfo2();
    EXPECT_GE(after.arena, before.arena + bytes) << "the heap was trimmed: the next frame faults its pages in again";
    EXPECT_GE(after.fordblks, bytes);
#else
    EXPECT_FALSE(primshade::retainFreedMemory());
#endif
}
#endif

}  // namespace
