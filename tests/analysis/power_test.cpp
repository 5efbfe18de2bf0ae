// Power and sample size (noncentral F), G*Power conventions.
#include <gtest/gtest.h>

#include "analysis/power.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class PowerTest : public testing::HeritageTest {};

TEST_F(PowerTest, IssueCheckFQuarterAlphaFiveHundredthsEightyPercentFourCells) {
  auto r = sample_size_for(BetweenDesign{1.0, 4}, 0.25, 0.05, 0.80);
  ASSERT_TRUE(r.ok()) << r.error().message();
  EXPECT_EQ(r->total_n, 128u);  // G*Power: N = 128, actual power 0.801
  EXPECT_GE(r->power, 0.80);
  EXPECT_NEAR(r->power, 0.8014, 0.0005);
  EXPECT_EQ(r->df2, 124.0);
  EXPECT_DOUBLE_EQ(r->lambda, 8.0);
  // One step (one subject per cell) lower does not reach 80 %.
  auto below = power_at(BetweenDesign{1.0, 4}, 0.25, 0.05, 124);
  ASSERT_TRUE(below.ok());
  EXPECT_LT(below->power, 0.80);
}

TEST_F(PowerTest, PowerAtAlphaWhenTheEffectVanishesAndGrowsWithN) {
  auto tiny = power_at(BetweenDesign{1.0, 2}, 1e-9, 0.05, 50);
  ASSERT_TRUE(tiny.ok());
  EXPECT_NEAR(tiny->power, 0.05, 1e-6);
  double last = 0.0;
  for (size_t n : {20u, 40u, 80u, 160u}) {
    auto r = power_at(BetweenDesign{2.0, 6}, 0.25, 0.05, n);
    ASSERT_TRUE(r.ok());
    EXPECT_GT(r->power, last);
    last = r->power;
  }
}

TEST_F(PowerTest, WithinBetweenInteraction) {
  const WithinBetweenDesign d{2, 4, 0.5, 1.0};
  auto r = power_at(d, 0.25, 0.05, 36);
  ASSERT_TRUE(r.ok());
  // lambda = f^2 N m eps / (1 - rho); df1 = (k-1)(m-1) eps; df2 = (N-k)(m-1) eps.
  EXPECT_DOUBLE_EQ(r->lambda, 0.0625 * 36 * 4 / 0.5);
  EXPECT_DOUBLE_EQ(r->df1, 3.0);
  EXPECT_DOUBLE_EQ(r->df2, 102.0);
  auto n = sample_size_for(d, 0.25, 0.05, 0.95);
  ASSERT_TRUE(n.ok());
  EXPECT_GE(n->power, 0.95);
  auto one_less = power_at(d, 0.25, 0.05, n->total_n - 2);
  ASSERT_TRUE(one_less.ok());
  EXPECT_LT(one_less->power, 0.95);
  // Higher correlation among repeated measures means more power.
  auto hi = power_at(WithinBetweenDesign{2, 4, 0.8, 1.0}, 0.25, 0.05, 36);
  ASSERT_TRUE(hi.ok());
  EXPECT_GT(hi->power, r->power);
}

TEST_F(PowerTest, BadParametersAreBadInput) {
  EXPECT_EQ(power_at(BetweenDesign{1.0, 4}, 0.0, 0.05, 100).error().exit_code(), 2);
  EXPECT_EQ(power_at(BetweenDesign{1.0, 4}, 0.25, 1.5, 100).error().exit_code(), 2);
  EXPECT_EQ(power_at(BetweenDesign{1.0, 4}, 0.25, 0.05, 4).error().exit_code(), 2);
  EXPECT_EQ(sample_size_for(BetweenDesign{1.0, 4}, 0.25, 0.05, 1.0).error().exit_code(), 2);
  EXPECT_EQ(power_at(WithinBetweenDesign{2, 3, 0.5, 0.2}, 0.25, 0.05, 40).error().exit_code(), 2);
}

}  // namespace
}  // namespace heritage::analysis
