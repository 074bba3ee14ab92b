#include "allocator.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace bsc {

void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  // 1 GB: in practice every block comes from the heap, which is never trimmed.
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace bsc
