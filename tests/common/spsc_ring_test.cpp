#include "common/spsc_ring.hpp"

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "tests/support/fixture.hpp"

namespace heritage::common {
namespace {

class SpscRingTest : public testing::HeritageTest {};

TEST_F(SpscRingTest, HoldsExactlyItsCapacityAndReportsFull) {
  SpscRing<int> ring(5);  // not a power of two: storage is 8, capacity stays 5
  EXPECT_EQ(ring.capacity(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(ring.push(i)) << i;
  EXPECT_FALSE(ring.push(99));
  EXPECT_EQ(ring.size_approx(), 5u);
  int v = -1;
  ASSERT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(ring.push(5));
  EXPECT_FALSE(ring.push(6));
  for (int want = 1; want <= 5; ++want) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, want);
  }
  EXPECT_FALSE(ring.pop(v));
  EXPECT_TRUE(ring.empty_approx());
}

TEST_F(SpscRingTest, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint64_t> ring(3);
  std::uint64_t next_in = 0, next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int n = 1 + round % 3;
    for (int i = 0; i < n; ++i) ASSERT_TRUE(ring.push(next_in++));
    for (int i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      ASSERT_TRUE(ring.pop(v));
      ASSERT_EQ(v, next_out++);
    }
  }
}

struct Event {
  std::uint64_t seq = 0;
  std::uint64_t check = 0;  // seq * constant: detects a torn element
  double payload[6] = {};
};

// Two threads: the producer pushes 2e5 events into a small ring and counts
// drops; the consumer must see every pushed event exactly once, in order,
// never torn, and pushed + dropped must equal attempted.
TEST_F(SpscRingTest, TwoThreadStressKeepsOrderAndCountsDrops) {
  constexpr std::uint64_t kAttempts = 200000;
  constexpr std::uint64_t kMul = 0x9E3779B97F4A7C15ull;
  SpscRing<Event> ring(64);
  std::uint64_t pushed = 0, dropped = 0;  // read by the main thread only after join()
  std::atomic<bool> done{false};
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kAttempts; ++i) {
      Event e;
      e.seq = pushed;
      e.check = pushed * kMul;
      for (double& p : e.payload) p = static_cast<double>(pushed);
      if (ring.push(e)) ++pushed;
      else ++dropped;
      if (i % 4096 == 0) std::this_thread::yield();
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0, bad = 0;
  auto drain = [&] {
    Event e;
    bool any = false;
    while (ring.pop(e)) {
      any = true;
      if (e.seq != received || e.check != e.seq * kMul || e.payload[5] != static_cast<double>(e.seq)) ++bad;
      ++received;
    }
    return any;
  };
  while (!done.load(std::memory_order_acquire)) {
    if (!drain()) std::this_thread::yield();
  }
  drain();  // everything pushed before `done` is visible now
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(pushed + dropped, kAttempts);
  EXPECT_EQ(received, pushed);
  EXPECT_GT(pushed, 64u);
}

}  // namespace
}  // namespace heritage::common
