#include "allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc systems
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bsc {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  // No mmap for large blocks (mmapped blocks go back to the kernel on free, so every
  // allocation of a big vector would fault its pages in again) and no trimming of the heap.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace bsc
