#include "engine/haptics/mouse_mapping.hpp"

#include <cmath>
#include <random>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class MouseMappingTest : public testing::HeritageTest {};

TEST_F(MouseMappingTest, StepsArePixelsAndNotchesAndTheVelocityTheirDifference) {
  MouseMapping m;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  glm::dvec3 last{0.0};
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec3 hand{u(rng), u(rng), u(rng)};
    const DeviceSample s = m.sample(hand, 1e-3 * i, static_cast<std::uint64_t>(i), 0, 1e-3);
    EXPECT_NEAR(s.position_m.x, std::round(hand.x / MouseMapping::kPlaneResolution_m) * MouseMapping::kPlaneResolution_m, 1e-15);
    EXPECT_NEAR(s.position_m.y, std::round(hand.y / MouseMapping::kWheelStep_m) * MouseMapping::kWheelStep_m, 1e-15);
    EXPECT_NEAR(s.position_m.z, std::round(hand.z / MouseMapping::kPlaneResolution_m) * MouseMapping::kPlaneResolution_m, 1e-15);
    if (i > 0) EXPECT_NEAR(s.velocity_m_per_s.x, (s.position_m.x - last.x) / 1e-3, 1e-9);
    else EXPECT_EQ(s.velocity_m_per_s, glm::dvec3(0.0));
    last = s.position_m;
  }
}

// A zero period is not hidden behind a cached reciprocal: the velocity of a
// move is as non-finite as dividing by it gives, so Safety's guard sees it.
TEST_F(MouseMappingTest, AZeroPeriodGivesTheNonFiniteVelocityADivisionWould) {
  MouseMapping m;
  (void)m.sample(glm::dvec3(0.0), 0.0, 0, 0, 0.0);
  const DeviceSample s = m.sample(glm::dvec3(0.01, 0.0, 0.0), 0.0, 1, 0, 0.0);
  EXPECT_FALSE(std::isfinite(s.velocity_m_per_s.x));
}

}  // namespace
}  // namespace heritage::engine::haptics
