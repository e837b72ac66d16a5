#include "engine/huge_pages.h"

#include <cstdlib>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace shearlab::engine {

void* allocate_on_huge_pages(std::size_t bytes) {
  void* p = nullptr;
  if (posix_memalign(&p, kHugePageBytes, bytes) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Advice only: where it is refused (THP off, or not built in) the pages stay small.
  (void)madvise(p, bytes / kHugePageBytes * kHugePageBytes, MADV_HUGEPAGE);
#endif
  return p;
}

void free_from_huge_pages(void* p) noexcept { std::free(p); }

}  // namespace shearlab::engine
