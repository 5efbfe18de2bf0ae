#include "engine/haptics/quantize.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "tests/support/fixture.hpp"

namespace heritage::engine::haptics {
namespace {

class QuantizeTest : public testing::HeritageTest {};

// Bit for bit, so signed zeros and NaN payload classes count.
bool same_bits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST_F(QuantizeTest, RoundsAsStdRoundOnTheHardCases) {
  const double big = 0x1p52, eps = std::numeric_limits<double>::epsilon();
  std::vector<double> xs = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0.49999999999999994, -0.49999999999999994,
                            0.5 + eps / 2, 1.0 - eps / 4, -0.3, 0.3, 1e-310, -1e-310,
                            big - 0.5, -(big - 0.5), big - 1.5, big, -big, big + 1, 0x1p53 + 2, 0x1p63, -0x1p63, 1e300,
                            std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::denorm_min()};
  for (double k = -4; k <= 4; k += 1) {
    xs.push_back(std::nextafter(k + 0.5, 1e9));
    xs.push_back(std::nextafter(k + 0.5, -1e9));
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2e4, 2e4);
  for (int i = 0; i < 100000; ++i) xs.push_back(u(rng));
  for (double x : xs) EXPECT_TRUE(same_bits(round_half_away(x), std::round(x))) << x;
}

}  // namespace
}  // namespace heritage::engine::haptics
