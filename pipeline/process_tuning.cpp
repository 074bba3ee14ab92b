#include "process_tuning.h"

#include <dlfcn.h>

#include <cstdlib>  // defines __GLIBC__ on glibc systems
#include <initializer_list>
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

bool limit_blas_to_one_thread() {
  bool found = false;
  // void f(int) setters of the common multithreaded BLAS libraries.
  for (const char* name :
       {"openblas_set_num_threads", "goto_set_num_threads", "bli_thread_set_num_threads"}) {
    if (auto* set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, name))) {
      set(1);
      found = true;
    }
  }
  // MKL takes a pointer.
  if (auto* set =
          reinterpret_cast<void (*)(const int*)>(dlsym(RTLD_DEFAULT, "MKL_Set_Num_Threads"))) {
    const int one = 1;
    set(&one);
    found = true;
  }
  return found;
}

void tune_process_for_batch_work() {
  keep_freed_memory_for_reuse();
  limit_blas_to_one_thread();
}

}  // namespace bsc
