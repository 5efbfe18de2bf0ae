// TripleBuffer: the reader only ever sees whole published values, newest
// first, and refresh() says whether anything new arrived.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "study/app/triple_buffer.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::testing {
namespace {

using study::app::TripleBuffer;

class TripleBufferTest : public HeritageTest {};

TEST_F(TripleBufferTest, RefreshReportsNewValuesOnly) {
  TripleBuffer<int> b(7);
  EXPECT_FALSE(b.refresh());
  EXPECT_EQ(b.front(), 7);
  b.back() = 1;
  b.publish();
  b.back() = 2;
  b.publish();
  EXPECT_TRUE(b.refresh());
  EXPECT_EQ(b.front(), 2) << "the newest value, the older one skipped";
  EXPECT_FALSE(b.refresh());
  EXPECT_EQ(b.front(), 2);
}

TEST_F(TripleBufferTest, ConcurrentReaderNeverSeesATornOrOlderValue) {
  struct Big {
    std::array<std::uint64_t, 64> words{};
  };
  TripleBuffer<Big> b(Big{});
  constexpr std::uint64_t kValues = 200000;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (std::uint64_t v = 1; v <= kValues; ++v) {
      Big& slot = b.back();
      for (auto& w : slot.words) w = v;
      b.publish();
    }
    done = true;
  });
  std::uint64_t last = 0, torn = 0, backwards = 0, seen = 0;
  // `done` is read before the refresh: once it reads true, the refresh sees
  // the last value published. (Reading it after would let a reader that first
  // runs when the writer has finished take the last value in the loop's
  // condition and count none.)
  for (;;) {
    const bool finished = done.load();
    if (!b.refresh()) {
      if (finished) break;
      continue;
    }
    const Big& f = b.front();
    for (auto w : f.words) torn += w != f.words[0];
    backwards += f.words[0] < last;
    last = f.words[0];
    ++seen;
  }
  writer.join();
  EXPECT_FALSE(b.refresh()) << "the loop took the last value";
  EXPECT_EQ(torn, 0u);
  EXPECT_EQ(backwards, 0u);
  EXPECT_GT(seen, 0u);
  EXPECT_EQ(b.front().words[0], kValues);
}

}  // namespace
}  // namespace heritage::testing
