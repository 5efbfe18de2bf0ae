#include "engine/haptics/safety.hpp"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class SafetyTest : public testing::HeritageTest {};

constexpr double kT = 1e-3;

engine::DeviceSample at(std::uint64_t k, glm::dvec3 p = glm::dvec3(0.0)) {
  engine::DeviceSample s;
  s.position_m = p;
  s.tick = k;
  s.time_s = static_cast<double>(k) * kT;
  return s;
}

SafetyParams no_ramp() {
  SafetyParams p = SafetyParams::for_device(touch_limits());
  p.ramp_s = 0.0;
  return p;
}

// Runs the start-up rule's small cycles so that the next tick is engaged.
void engage(Safety& s, std::uint64_t& k) {
  for (int i = 0; i <= s.params().engage_cycles; ++i, ++k) (void)s.apply(at(k), engine::ForceCommand{}, k * kT);
  ASSERT_TRUE(s.engaged());
}

TEST_F(SafetyTest, StartupHoldsUntilSmallForMoreThanThreeCyclesThenRampsOverTwoSeconds) {
  Safety s(SafetyParams::for_device(touch_limits()));
  const engine::ForceCommand big{glm::dvec3(0.0, 0.0, 1.0)};
  std::uint64_t k = 0;
  for (; k < 10; ++k) EXPECT_EQ(s.apply(at(k), big, k * kT).force_N, glm::dvec3(0.0));
  EXPECT_FALSE(s.engaged());
  for (int i = 0; i < 3; ++i, ++k) (void)s.apply(at(k), engine::ForceCommand{}, k * kT);
  EXPECT_FALSE(s.engaged());  // 3 small cycles are not "more than 3"
  (void)s.apply(at(k), engine::ForceCommand{}, k * kT);
  ++k;
  EXPECT_TRUE(s.engaged());
  const double engaged_at = (k - 1) * kT;
  double at_half = 0;
  for (; k < 3000; ++k) {
    const double f = s.apply(at(k), big, k * kT).force_N.z;
    if (std::fabs(k * kT - engaged_at - 1.0) < 0.5 * kT) at_half = f;
  }
  EXPECT_NEAR(at_half, 0.5, 1e-3);  // halfway through the 2 s ramp
  EXPECT_NEAR(s.apply(at(k), big, k * kT).force_N.z, 1.0, 1e-12);
  EXPECT_EQ(s.counters().startup_hold, 13u);
  EXPECT_GT(s.counters().ramp, 1900u);
}

TEST_F(SafetyTest, NonFiniteCommandOrSampleGivesZeroAndIsCounted) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.apply(at(k), engine::ForceCommand{glm::dvec3(nan, 0, 0)}, k * kT).force_N, glm::dvec3(0.0));
  ++k;
  engine::DeviceSample bad = at(k);
  bad.velocity_m_per_s.y = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.apply(bad, engine::ForceCommand{glm::dvec3(0, 0, 0.5)}, k * kT).force_N, glm::dvec3(0.0));
  EXPECT_EQ(s.counters().nonfinite, 2u);
  EXPECT_FALSE(s.engaged());  // a trip re-arms the start-up rule
}

TEST_F(SafetyTest, ClampsMagnitudeKeepingDirection) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  glm::dvec3 f(0.0);
  for (int i = 0; i < 20; ++i, ++k) f = s.apply(at(k), engine::ForceCommand{glm::dvec3(30.0, 40.0, 0.0)}, k * kT).force_N;
  EXPECT_NEAR(glm::length(f), 3.3, 1e-12);
  EXPECT_NEAR(f.x / f.y, 0.75, 1e-12);
  EXPECT_EQ(s.counters().force_clamp, 20u);
}

TEST_F(SafetyTest, ImpulseLimitBoundsEachTicksChange) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  const double budget = s.params().max_force_rate_N_per_s * kT;
  glm::dvec3 prev(0.0);
  for (int i = 0; i < 5; ++i, ++k) {
    const glm::dvec3 f = s.apply(at(k), engine::ForceCommand{glm::dvec3(0.0, 0.0, 3.0)}, k * kT).force_N;
    EXPECT_NEAR(glm::length(f - prev), std::min(budget, 3.0 - prev.z), 1e-12);
    prev = f;
  }
  EXPECT_GT(s.counters().impulse_limit, 0u);
}

TEST_F(SafetyTest, VelocityLimitCatchesATeleport) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  // 10 cm in one 1 ms tick is 100 m/s, though the sample claims to be at rest.
  const auto f = s.apply(at(k, glm::dvec3(0.0, 0.0, 0.05)), engine::ForceCommand{glm::dvec3(0, 0, 0.5)}, k * kT);
  EXPECT_EQ(f.force_N, glm::dvec3(0.0));
  EXPECT_EQ(s.counters().velocity_limit, 1u);
}

TEST_F(SafetyTest, WorkspaceLimitZeroesOutside) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  // Walk out slowly (below the velocity limit) past the 75 mm radius.
  std::uint64_t zeroed = 0;
  for (int i = 0; i < 200; ++i, ++k) {
    const glm::dvec3 p(0.0, 0.0, 0.0005 * i);
    if (s.apply(at(k, p), engine::ForceCommand{glm::dvec3(0, 0, 0.05)}, k * kT).force_N == glm::dvec3(0.0) && p.z > 0.075)
      ++zeroed;
  }
  EXPECT_EQ(s.counters().workspace_limit, zeroed);
  EXPECT_GT(zeroed, 40u);
}

TEST_F(SafetyTest, WatchdogZeroesWithinTwoTicksOfAStaleSampleAndOnATickGap) {
  Safety s(no_ramp());
  std::uint64_t k = 0;
  engage(s, k);
  const engine::ForceCommand f{glm::dvec3(0, 0, 0.05)};
  const engine::DeviceSample frozen = at(k);
  EXPECT_NE(s.apply(frozen, f, k * kT).force_N, glm::dvec3(0.0));
  EXPECT_NE(s.apply(frozen, f, (k + 1) * kT).force_N, glm::dvec3(0.0));  // 1 ms stale: still fine
  EXPECT_EQ(s.apply(frozen, f, (k + 2) * kT).force_N, glm::dvec3(0.0));  // 2 ms: zero
  EXPECT_EQ(s.counters().watchdog_stale_sample, 1u);
  // The servo thread itself stalled for 50 ms.
  k += 3;
  engage(s, k);
  k += 50;
  EXPECT_EQ(s.apply(at(k), f, k * kT).force_N, glm::dvec3(0.0));
  EXPECT_EQ(s.counters().watchdog_tick_gap, 1u);
}

}  // namespace
}  // namespace heritage::engine::haptics
