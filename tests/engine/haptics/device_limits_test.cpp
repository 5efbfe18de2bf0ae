#include "engine/haptics/device_limits.hpp"

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class DeviceLimitsTest : public testing::HeritageTest {};

TEST_F(DeviceLimitsTest, TouchDampingIsCalibratedToTheVendorsBuzzStiffness) {
  const DeviceLimits t = touch_limits();
  EXPECT_EQ(t.peak_force_N, 3.3);       // FACTS.md
  EXPECT_EQ(t.continuous_force_N, 0.88);
  EXPECT_EQ(t.transport_delay_s, 0.0);
  // b = 500 N/m * T/2: the passive boundary is the OpenHaptics "likely buzz" 0.5 N/mm.
  EXPECT_NEAR(t.device_damping_Ns_per_m, 0.25, 1e-12);
  const WallCheck stock = check_wall(t, 400.0, 0.0);
  EXPECT_NEAR(stock.max_passive_stiffness_N_per_m, 500.0, 1e-9);
  EXPECT_NEAR(stock.required_damping_Ns_per_m, 0.2, 1e-12);
  EXPECT_TRUE(stock.ok()) << stock.explanation;  // CHAI3D's stock 400 N/m, with a 25 % margin
}

TEST_F(DeviceLimitsTest, CalibrationFollowsTheAssumedTransportDelay) {
  // Whatever delay is assumed, b is re-derived so the stock stiffness stays
  // passive and the boundary stays at 500 N/m.
  for (double delay_s : {0.0, 1e-3, 2e-3}) {
    const DeviceLimits t = touch_limits(delay_s);
    EXPECT_NEAR(t.device_damping_Ns_per_m, 500.0 * (0.5e-3 + delay_s), 1e-12) << delay_s;
    EXPECT_NEAR(check_wall(t, 400.0, 0.0).max_passive_stiffness_N_per_m, 500.0, 1e-9) << delay_s;
    EXPECT_TRUE(check_wall(t, 400.0, 0.0).ok()) << delay_s;
    EXPECT_FALSE(check_wall(t, 800.0, 0.0).passive) << delay_s;
  }
  EXPECT_NE(check_wall(touch_limits(1e-3), 800.0, 0.0).explanation.find("K(T/2 + T_d) + |B|"), std::string::npos);
}

TEST_F(DeviceLimitsTest, SeedStiffnessIsRefusedWithAReason) {
  // The seed's 0.8 N/mm = 800 N/m: KT/2 = 0.4 N*s/m > b = 0.25.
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
  EXPECT_NEAR(plus.max_passive_stiffness_N_per_m, 400.0, 1e-9);  // 2 (0.25 - 0.05) / T
  EXPECT_TRUE(plus.ok());
}

TEST_F(DeviceLimitsTest, TransportDelayTightensTheCondition) {
  DeviceLimits d = touch_limits();
  d.transport_delay_s = 1e-3;  // same b, a delay: b > K (T/2 + T_d): 0.25 / 1.5 ms = 167 N/m
  EXPECT_NEAR(check_wall(d, 100.0, 0.0).max_passive_stiffness_N_per_m, 0.25 / 1.5e-3, 1e-9);
  EXPECT_FALSE(check_wall(d, 200.0, 0.0).passive);
}

}  // namespace
}  // namespace heritage::engine::haptics
