#include "engine/haptics/passivity.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class PassivityTest : public testing::HeritageTest {};

engine::DeviceSample sample(double x, double v) {
  engine::DeviceSample s;
  s.position_m.z = x;
  s.velocity_m_per_s.z = v;
  return s;
}

TEST_F(PassivityTest, ObserverIntegratesTheWorkOfTheHeldForce) {
  PassivityParams p;
  p.enabled = false;
  PassivityController pc(p);
  // A constant 1 N pushing +z while the tip moves -z by 1 mm per tick for 10 ticks: 10 mJ absorbed.
  for (int k = 0; k <= 10; ++k) {
    (void)pc.apply(sample(-1e-3 * k, -1.0), engine::ForceCommand{glm::dvec3(0, 0, 1)});
    pc.sent(engine::ForceCommand{glm::dvec3(0, 0, 1)});
  }
  EXPECT_NEAR(pc.state().energy_J, 10e-3, 1e-15);
  EXPECT_EQ(pc.state().active_ticks, 0u);
}

TEST_F(PassivityTest, AddsBoundedDampingOnlyWhileEnergyIsNegative) {
  PassivityParams p;
  p.max_damping_Ns_per_m = 4.0;
  PassivityController pc(p);
  // The environment pushes +z while the tip moves +z: it generates energy.
  engine::ForceCommand out;
  for (int k = 0; k <= 5; ++k) {
    out = pc.apply(sample(1e-4 * k, 0.1), engine::ForceCommand{glm::dvec3(0, 0, 1)});
    pc.sent(out);
  }
  EXPECT_LT(pc.state().energy_J, 0.0);
  EXPECT_GT(pc.state().active_ticks, 0u);
  EXPECT_LE(pc.state().max_alpha_Ns_per_m, 4.0);
  EXPECT_LT(out.force_N.z, 1.0);  // damping opposes the motion
  // With the tip still, v^2 is floored: alpha stays bounded and finite.
  out = pc.apply(sample(5e-4, 0.0), engine::ForceCommand{glm::dvec3(0, 0, 1)});
  EXPECT_TRUE(std::isfinite(out.force_N.z));
  EXPECT_LE(pc.state().alpha_Ns_per_m, 4.0);
}

TEST_F(PassivityTest, LeavesAPassiveSpringAlone) {
  PassivityController pc(PassivityParams{});
  // Press into and out of a continuous spring slowly: the observer sees the
  // stored energy come back, never a deficit beyond the ZOH's tiny one.
  const double K = 200.0;
  for (int k = 0; k <= 2000; ++k) {
    const double x = -0.005 * std::sin(M_PI * k / 2000.0);
    const double v = -0.005 * M_PI / 2.0 * std::cos(M_PI * k / 2000.0);
    const engine::ForceCommand f{glm::dvec3(0, 0, -K * x)};
    pc.sent(pc.apply(sample(x, v), f));
  }
  EXPECT_GT(pc.state().min_energy_J, -1e-5);
}

TEST_F(PassivityTest, WithTransportDelayTheObserverPairsEachMoveWithTheForceThatActedThroughIt) {
  // The tip moves -1 mm per tick while the force sent at tick k is k N; each
  // sample is one tick old. The energy the environment absorbed through the
  // moves seen so far is 1 mJ * (sum of the forces that acted through them).
  auto run = [](int delay) {
    PassivityParams p;
    p.enabled = false;
    p.transport_delay_ticks = delay;
    PassivityController pc(p);
    for (int k = 0; k <= 10; ++k) {
      const double seen_z = -1e-3 * std::max(0, k - 1);  // the tip's position one tick ago
      (void)pc.apply(sample(seen_z, -1.0), engine::ForceCommand{});
      pc.sent(engine::ForceCommand{glm::dvec3(0, 0, static_cast<double>(k))});
    }
    return pc.state().energy_J;
  };
  // At tick k the newest move seen is the one during [k-2, k-1], driven by
  // F_(k-2): ticks 2..10 see moves under F_0..F_8, 36 N in all.
  EXPECT_NEAR(run(1), 36e-3, 1e-12);
  // A delay-blind observer pairs them with F_(k-1) instead (45 N): wrong by 9 mJ.
  EXPECT_NEAR(run(0), 45e-3, 1e-12);
  // for_device() reads the delay from the limits.
  EXPECT_EQ(PassivityParams::for_device(touch_limits(1e-3), true).transport_delay_ticks, 1);
  EXPECT_EQ(PassivityParams::for_device(touch_limits(), true).transport_delay_ticks, 0);
}

}  // namespace
}  // namespace heritage::engine::haptics
