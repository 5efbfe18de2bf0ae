// The servo thread's telemetry push (LoggerChannels::offer_sample and
// offer_event, as LiveEngine calls them every tick) allocates nothing:
// counted by replacing the global operator new in this test binary, with the
// rings both filling and overflowing (drops counted, never allocated).
#include <gtest/gtest.h>


#include "study/logger/logger.hpp"
#include "tests/support/counting_new.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

class TelemetryPushAllocationTest : public testing::HeritageTest {};

TEST_F(TelemetryPushAllocationTest, OfferingSamplesAndEventsNeverAllocates) {
  LoggerChannels channels(64, 256);
  TrialSample s;
  s.trial_id = 7;
  TrialEvent e;
  e.trial_id = 7;
  const long before = testing::g_allocations.load();
  for (int k = 0; k < 1000; ++k) {
    s.sample.t_s = 1e-3 * k;
    s.sample.position_m = {1e-4 * k, 0, 0};
    s.sample.force_commanded_N = {0, 0.001 * k, 0};
    s.sample.force_sent_N = {0, 0.0009 * k, 0};
    channels.offer_sample(s);
    if (k % 10 == 0) channels.offer_event(e);
  }
  const long after = testing::g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(channels.samples_dropped(), 1000u - 256u) << "the ring filled and the rest was counted";
  EXPECT_EQ(channels.events_dropped(), 100u - 64u);
}

}  // namespace
}  // namespace heritage::study
