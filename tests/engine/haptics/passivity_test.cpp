#include "engine/haptics/passivity.hpp"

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

}  // namespace
}  // namespace heritage::engine::haptics
