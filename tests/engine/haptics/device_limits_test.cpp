#include "engine/haptics/device_limits.hpp"

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class DeviceLimitsTest : public testing::HeritageTest {};

TEST_F(DeviceLimitsTest, TouchStockLimitIsTheLargestPassiveStiffness) {
  const DeviceLimits t = touch_limits();
  EXPECT_EQ(t.peak_force_N, 3.3);       // FACTS.md
  EXPECT_EQ(t.continuous_force_N, 0.88);
  const WallCheck c = check_wall(t, 400.0, 0.0);
  EXPECT_NEAR(c.max_passive_stiffness_N_per_m, 400.0, 1e-9);
  EXPECT_NEAR(c.required_damping_Ns_per_m, 0.2, 1e-12);
}

TEST_F(DeviceLimitsTest, SeedStiffnessIsRefusedWithAReason) {
  // The seed's 0.8 N/mm = 800 N/m: KT/2 = 0.4 N*s/m > b = 0.2.
  const WallCheck c = check_wall(touch_limits(), 800.0, 0.0);
  EXPECT_FALSE(c.passive);
  EXPECT_FALSE(c.within_nominal_stiffness);
  EXPECT_FALSE(c.ok());
  EXPECT_NEAR(c.required_damping_Ns_per_m, 0.4, 1e-12);
  EXPECT_NE(c.explanation.find("buzz"), std::string::npos) << c.explanation;
}

TEST_F(DeviceLimitsTest, VirtualDampingOfEitherSignNeedsMoreDeviceDamping) {
  const WallCheck plus = check_wall(touch_limits(), 200.0, 0.05);
  const WallCheck minus = check_wall(touch_limits(), 200.0, -0.05);
  EXPECT_NEAR(plus.required_damping_Ns_per_m, 0.15, 1e-12);
  EXPECT_NEAR(minus.required_damping_Ns_per_m, 0.15, 1e-12);
  EXPECT_NEAR(plus.max_passive_stiffness_N_per_m, 300.0, 1e-9);
  EXPECT_TRUE(plus.ok());
}

TEST_F(DeviceLimitsTest, TransportDelayTightensTheCondition) {
  DeviceLimits d = touch_limits();
  d.transport_delay_s = 1e-3;  // b > K (T/2 + T_d): 0.2 / 1.5 ms = 133 N/m
  EXPECT_NEAR(check_wall(d, 100.0, 0.0).max_passive_stiffness_N_per_m, 0.2 / 1.5e-3, 1e-9);
  EXPECT_FALSE(check_wall(d, 200.0, 0.0).passive);
}

}  // namespace
}  // namespace heritage::engine::haptics
