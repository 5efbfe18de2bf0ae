// Reserving the large working buffers of an analysis (a column of a million
// rows, the text of a CSV file) so that the kernel may back them with
// transparent huge pages. On the project's virtual machines a 4 KiB page
// fault costs about 25 us, so touching 100 MB of fresh memory page by page
// takes longer than all of the arithmetic of a million-row ANOVA; with 2 MiB
// pages the same memory is mapped about 30 times faster. This is only a hint
// (madvise): where the kernel offers no huge pages nothing changes.
#pragma once

#include <cstddef>

namespace heritage::analysis {

// Buffers smaller than this gain nothing from the hint.
inline constexpr size_t kBulkBytes = size_t{4} << 20;

// Asks for huge pages on [data, data + bytes). Call it before the memory is
// first written: pages already touched keep their size.
void advise_huge_pages(const void* data, size_t bytes);

// c.reserve(n), then the hint on the new (still untouched) storage. For
// std::vector and std::string; a container that already holds elements gets
// the hint only for the pages it has not touched yet.
template <typename Container>
void reserve_bulk(Container& c, size_t n) {
  c.reserve(n);
  const size_t bytes = c.capacity() * sizeof(typename Container::value_type);
  if (bytes >= kBulkBytes) advise_huge_pages(c.data(), bytes);
}

}  // namespace heritage::analysis
