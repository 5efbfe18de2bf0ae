#include "analysis/bulk_memory.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>

namespace heritage::analysis {

void advise_huge_pages(const void* data, size_t bytes) {
#ifdef MADV_HUGEPAGE
  if (data == nullptr || bytes == 0) return;
  static_assert(sizeof(std::uintptr_t) >= sizeof(void*));
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto begin = reinterpret_cast<std::uintptr_t>(data) & ~(page - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes + page - 1) & ~(page - 1);
  // A hint: failure (no THP support, a kernel that says no) changes nothing.
  (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace heritage::analysis
