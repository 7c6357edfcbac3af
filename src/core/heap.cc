#include "fwslam/core/heap.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fwslam {
namespace {
// Larger than any frame buffer at 1920x1080 (a CV_32F image is 8 MB).
constexpr int kKeepFreedBytes = 256 << 20;
}  // namespace

void KeepFreedHeapMemory() {
#if defined(__GLIBC__)
  // Large blocks from the heap rather than fresh mmaps, and no trimming of
  // the heap's top while less than this is free.
  mallopt(M_MMAP_THRESHOLD, kKeepFreedBytes);
  mallopt(M_TRIM_THRESHOLD, kKeepFreedBytes);
#endif
}

}  // namespace fwslam
