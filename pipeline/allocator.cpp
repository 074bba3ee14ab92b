#include "allocator.h"

#include <cstdlib>  // defines __GLIBC__ on glibc systems
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bsc {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  // glibc's ceiling for the threshold (32 MB on 64-bit; larger values are refused): blocks
  // up to it come from the heap, which is never trimmed.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace bsc
