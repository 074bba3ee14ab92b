#pragma once
// Process-wide allocator tuning for the executables (bsc, bsc-bench, the viewer).
//
// glibc's malloc returns large blocks (over ~128 KB-32 MB, adaptive) to the kernel on free
// and maps fresh pages for the next one, which fault in again on first touch. Every geometry stage allocates and frees
// vectors of a few MB per frame, and on the virtual machines this project runs on a page
// fault costs ~20 us: measured on a 10k-vertex frame, assembling L and M took 20 ms with
// the default and 2.4 ms with freed memory kept for reuse. Call once at the start of main.
namespace bsc {

// Keeps freed memory in the process (no mmap for large blocks, no trimming); peak resident
// memory stays what the program needed at its peak. No effect outside glibc.
void keep_freed_memory_for_reuse();

}  // namespace bsc
