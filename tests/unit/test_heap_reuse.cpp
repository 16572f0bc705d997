#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>
#include <cstring>

#include "core/heap_reuse.h"

namespace binsynth {
namespace {

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// An 8 MB block written through and freed, as an image's sample sums are.
void useAndFree(size_t bytes) {
  void* volatile p = std::malloc(bytes);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, bytes);
  std::free(p);
}

}  // namespace

#if defined(__GLIBC__)
TEST(HeapReuse, ASecondImageSizedBlockTakesNoFreshPages) {
  keepFreedHeapForReuse();
  constexpr size_t kBytes = size_t(8) << 20;  // 2048 pages of 4 KiB
  useAndFree(kBytes);
  const long before = minorFaults();
  useAndFree(kBytes);
  useAndFree(kBytes);
  // With glibc's defaults the block is mmap'd and unmapped each time: 2 x 2048 faults.
  EXPECT_LT(minorFaults() - before, 200);
}
#endif

}  // namespace binsynth
