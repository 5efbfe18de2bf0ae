#include "engine/haptics/servo_loop.hpp"

#include <chrono>
#include <thread>

#include <glm/geometric.hpp>

#include "engine/haptics/simulated_touch.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class ServoLoopTest : public ::heritage::testing::HeritageTest {};

struct Spring {
  double stiffness_N_per_m = 300.0;
  std::uint64_t calls = 0;
  engine::ForceCommand operator()(const engine::DeviceSample& s, double) noexcept {
    ++calls;
    engine::ForceCommand f;
    if (s.position_m.z < 0) f.force_N.z = -stiffness_N_per_m * s.position_m.z;
    return f;
  }
};

std::vector<glm::dvec3> simulate(std::uint64_t ticks) {
  SimulatedTouch touch;
  Spring spring;
  ServoCore core(touch, bind_step(spring), SafetyParams::for_device(touch.limits()),
                 PassivityParams::for_device(touch.limits(), true));
  std::vector<glm::dvec3> trace;
  run_virtual(core, ticks, [&](std::uint64_t k, double) {
    touch.set_hand_target(glm::dvec3(0.0, 0.0, 0.01 - 0.02 * std::min(1.0, k / 2500.0)));
    trace.push_back(touch.plant().position_m);
  });
  return trace;
}

TEST_F(ServoLoopTest, VirtualClockIsDeterministic) {
  const auto a = simulate(4000), b = simulate(4000);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  EXPECT_LT(a.back().z, 0.0);  // it did press into the spring
}

TEST_F(ServoLoopTest, PublishesSnapshotsAndTelemetryCountingDrops) {
  SimulatedTouch touch;
  Spring spring;
  common::SpscRing<ServoSnapshot> ring(16);
  common::Seqlock<ServoSnapshot> snapshot;
  ServoCore core(touch, bind_step(spring), SafetyParams::for_device(touch.limits()),
                 PassivityParams::for_device(touch.limits(), false), &ring, &snapshot);
  run_virtual(core, 100);
  EXPECT_EQ(spring.calls, 100u);
  EXPECT_EQ(snapshot.load().ticks, 100u);
  EXPECT_EQ(snapshot.load().telemetry_drops, 84u);
  ServoSnapshot first;
  ASSERT_TRUE(ring.pop(first));
  EXPECT_EQ(first.ticks, 1u);
}

// The core counts a tick whose servo-clock interval exceeds 1.5 periods.
TEST_F(ServoLoopTest, CountsOverrunsOnItsOwnClock) {
  SimulatedTouch touch;
  Spring spring;
  ServoCore core(touch, bind_step(spring), SafetyParams::for_device(touch.limits()),
                 PassivityParams::for_device(touch.limits(), false));
  const double T = core.period_s();
  run_virtual(core, 1000);
  EXPECT_EQ(core.last().overruns, 0u) << "the virtual clock never overruns";
  double now_s = 999 * T;
  for (const double gap : {1.4, 1.6, 1.0, 3.0, 1.2}) {
    now_s += gap * T;
    core.tick(now_s);
  }
  EXPECT_EQ(core.last().overruns, 2u);  // the 1.6 and the 3.0 periods
  EXPECT_EQ(core.last().ticks, 1005u);
}

// Real time, on whatever machine runs CI: only gross properties.
TEST_F(ServoLoopTest, RunsTwoSecondsAtOneKilohertzAndStopsCleanly) {
  SimulatedTouch touch;
  Spring spring;
  common::Seqlock<ServoSnapshot> snapshot;
  ServoCore core(touch, bind_step(spring), SafetyParams::for_device(touch.limits()),
                 PassivityParams::for_device(touch.limits(), true), nullptr, &snapshot);
  ServoLoop loop(core);
  // On most CI machines SCHED_FIFO is not permitted; the loop says so once.
  std::vector<std::string> said;
  common::Log capture([&said](const common::LogRecord& r) { said.push_back(r.text); });
  ASSERT_TRUE(loop.start(capture).ok());
  std::this_thread::sleep_for(std::chrono::seconds(2));
  loop.stop();
  EXPECT_FALSE(loop.running());
  EXPECT_LE(said.size(), 1u);
  if (!loop.realtime()) {
    ASSERT_EQ(said.size(), 1u);
    EXPECT_NE(said[0].find("best effort"), std::string::npos);
  }
  const double expected = loop.elapsed_s() / 1e-3;
  EXPECT_GE(static_cast<double>(loop.ticks()), 0.95 * expected) << "ran " << loop.ticks() << " of " << expected;
  EXPECT_EQ(loop.ticks(), loop.stats().count());
  EXPECT_EQ(snapshot.load().ticks, loop.ticks());
  EXPECT_EQ(spring.calls, loop.ticks());
  const auto ticks_after = loop.ticks();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(loop.ticks(), ticks_after);  // really stopped
}

}  // namespace
}  // namespace heritage::engine::haptics
