// Process-wide allocator policy for programs that render frame after frame.
#pragma once

namespace primshade {

// Keeps the large buffers a frame frees (G-buffer planes, read-back and colour images, tens
// of megabytes each) in the process heap for the next frame instead of returning them to
// the kernel. With glibc's defaults every such buffer is a fresh mmap whose pages fault in
// again, zero-filled, on every frame; on virtual machines where a page fault is expensive
// that costs more than the shading (docs/PERFORMANCE.md, "Sequences"). Raises malloc's mmap
// threshold to its maximum (32 MiB: larger blocks are still mapped and unmapped) and turns
// off trimming of the heap's top. The price: the process keeps its peak heap until exit.
// Call once, early, from a program's main (primshade, primshade-editor and the benchmarks
// do); a library should not change its host's allocator on its own. A no-op where the C
// library is not glibc. Returns whether the policy was applied.
bool retainFreedMemory();

}  // namespace primshade
