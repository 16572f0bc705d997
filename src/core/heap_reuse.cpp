#include "core/heap_reuse.h"

#include <cstdlib>  // defines __GLIBC__ with the C library's headers

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace binsynth {

void keepFreedHeapForReuse() {
#if defined(__GLIBC__)
  // Blocks below 32 MiB (glibc's upper limit for this setting; a 640x480 image's buffers are at
  // most 7.4 MB) come from the heap, and the heap's top is trimmed only beyond 1 GiB free.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace binsynth
