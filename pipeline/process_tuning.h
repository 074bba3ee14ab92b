#pragma once
// Process-wide settings for the executables (bsc, bsc-bench, the viewer): call
// tune_process_for_batch_work() once at the start of main.
namespace bsc {

// glibc's malloc returns large blocks (over ~128 KB-32 MB, adaptive) to the kernel on free
// and maps fresh pages for the next one, which fault in again on first touch. Every
// geometry stage allocates and frees vectors of a few MB per frame, and on the virtual
// machines this project runs on a page fault costs ~20 us: measured on a 10k-vertex frame,
// assembling L and M took 20 ms with the default and 2.4 ms with freed memory kept for
// reuse. Keeps freed memory in the process (no mmap for large blocks, no trimming); peak
// resident memory stays what the program needed at its peak. No effect outside glibc.
void keep_freed_memory_for_reuse();

// The pipeline runs frames in parallel on every core, so a multithreaded BLAS under
// CHOLMOD would oversubscribe them. Asks OpenBLAS (or BLIS, MKL) to use one thread if such
// a library is loaded; the reference BLAS is single-threaded anyway. Returns true if one
// was found and told.
bool limit_blas_to_one_thread();

// Both of the above.
void tune_process_for_batch_work();

}  // namespace bsc
