// Replaces the global operator new/delete to count heap allocations, for the
// tests that prove a path allocation-free. Include it in exactly one source
// file of a test binary of its own (a replacement is program-wide), and
// compile that file with -Wno-mismatched-new-delete (GCC 12 at -O1 flags
// free() on operator new's result although the pair is consistent).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace heritage::testing {
inline std::atomic<long> g_allocations{0};  // operator new calls so far
}  // namespace heritage::testing

void* operator new(std::size_t n) {
  heritage::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
