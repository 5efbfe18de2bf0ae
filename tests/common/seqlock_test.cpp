#include "common/seqlock.hpp"

#include <atomic>
#include <cstdint>
#include <thread>

#include "tests/support/fixture.hpp"

namespace heritage::common {
namespace {

class SeqlockTest : public testing::HeritageTest {};

struct Snapshot {
  std::uint64_t version = 0;
  double values[37] = {};  // odd size: the last word is partly padding
  std::uint32_t tail = 0;
};

TEST_F(SeqlockTest, LoadReturnsTheLastStore) {
  Seqlock<Snapshot> lock;
  EXPECT_EQ(lock.version(), 0u);
  EXPECT_EQ(lock.load().version, 0u);
  Snapshot s;
  s.version = 7;
  s.values[36] = 2.5;
  s.tail = 0xABCDu;
  lock.store(s);
  EXPECT_EQ(lock.version(), 1u);
  const Snapshot got = lock.load();
  EXPECT_EQ(got.version, 7u);
  EXPECT_EQ(got.values[36], 2.5);
  EXPECT_EQ(got.tail, 0xABCDu);
}

TEST_F(SeqlockTest, WorksForSmallTypes) {
  Seqlock<float> lock(1.5f);
  EXPECT_EQ(lock.load(), 1.5f);
  lock.store(-3.0f);
  EXPECT_EQ(lock.load(), -3.0f);
}

// One writer stores consistent snapshots (every field derived from one
// counter) as fast as it can; two readers check every snapshot they see is
// whole and that versions never go backwards.
TEST_F(SeqlockTest, TwoThreadStressNeverTears) {
  constexpr std::uint64_t kStores = 200000;
  Seqlock<Snapshot> lock;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Snapshot s;
    for (std::uint64_t i = 1; i <= kStores; ++i) {
      s.version = i;
      for (int k = 0; k < 37; ++k) s.values[k] = static_cast<double>(i) + k;
      s.tail = static_cast<std::uint32_t>(i * 3u);
      lock.store(s);
    }
    done.store(true, std::memory_order_release);
  });
  std::atomic<std::uint64_t> torn{0}, backwards{0}, seen{0};
  auto reader = [&] {
    std::uint64_t last = 0, local_seen = 0;
    while (!done.load(std::memory_order_acquire)) {
      const Snapshot s = lock.load();
      bool ok = s.tail == static_cast<std::uint32_t>(s.version * 3u);
      for (int k = 0; k < 37 && ok; ++k) ok = s.values[k] == static_cast<double>(s.version) + k;
      if (s.version == 0) ok = s.tail == 0;
      if (!ok) torn.fetch_add(1);
      if (s.version < last) backwards.fetch_add(1);
      if (s.version != last) ++local_seen;
      last = s.version;
    }
    seen.fetch_add(local_seen);
  };
  std::thread r1(reader), r2(reader);
  writer.join();
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_EQ(backwards.load(), 0u);
  EXPECT_GT(seen.load(), 0u);
  EXPECT_EQ(lock.load().version, kStores);
  EXPECT_EQ(lock.version(), kStores);
}

}  // namespace
}  // namespace heritage::common
