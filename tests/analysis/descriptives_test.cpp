// Descriptives, Welch t, Hedges' g, Holm, Brown-Forsythe and the seed's
// arm x task table, against values worked out by hand (or from the formula
// written out differently) in each test.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/csv.hpp"
#include "analysis/descriptives.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class DescriptivesTest : public testing::HeritageTest {};

TEST_F(DescriptivesTest, SummaryOfKnownValues) {
  const CellSummary s = summarize({2, 4, 4, 5, 10});
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(36.0 / 4.0), 1e-14);  // deviations -3,-1,-1,0,5
  EXPECT_NEAR(s.se, std::sqrt(36.0 / 4.0) / std::sqrt(5.0), 1e-14);
  // t(0.975, 4) = 2.7764451051977987 (tables).
  EXPECT_NEAR(s.ci_high - s.mean, 2.7764451051977987 * s.se, 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 4.0);
  EXPECT_DOUBLE_EQ(summarize({1, 2, 3, 10}).median, 2.5);
}

TEST_F(DescriptivesTest, SingleValueHasNoSpreadButNoCrash) {
  const CellSummary s = summarize({7.5});
  EXPECT_EQ(s.mean, 7.5);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_EQ(s.median, 7.5);
}

TEST_F(DescriptivesTest, WelchTestOfTheSeedCeramicsRow) {
  // FACTS.md: 45.2 +- 5.3 vs 42.1 +- 4.8, n = 60 each: Welch t = 3.36, df ~ 117, p ~ 0.0011 (R).
  const TTest t = welch_t_test(60, 45.2, 5.3, 60, 42.1, 4.8);
  EXPECT_NEAR(t.t, 3.1 / std::sqrt((5.3 * 5.3 + 4.8 * 4.8) / 60.0), 1e-12);
  EXPECT_NEAR(t.t, 3.36, 0.005);
  EXPECT_NEAR(t.df, 116.9, 0.1);
  EXPECT_NEAR(t.p.p, 0.0011, 0.0001);
  // Table 2 ceramics: t = 4.65, p ~ 1e-5.
  const TTest e = welch_t_test(60, 4.1, 1.2, 60, 3.2, 0.9);
  EXPECT_NEAR(e.t, 4.65, 0.005);
  EXPECT_LT(e.p.p, 2e-5);
  EXPECT_GT(e.p.p, 5e-6);
}

TEST_F(DescriptivesTest, HedgesGAndItsInterval) {
  const HedgesG g = hedges_g(20, 10.0, 2.0, 20, 8.0, 2.0);
  const double d = 1.0, j = 1.0 - 3.0 / (4.0 * 40.0 - 9.0);
  EXPECT_NEAR(g.g, j * d, 1e-14);
  const double se = std::sqrt(40.0 / 400.0 + g.g * g.g / 80.0);
  EXPECT_NEAR(g.ci_high - g.g, 1.959963984540054 * se, 1e-9);
  EXPECT_NEAR(g.g - g.ci_low, 1.959963984540054 * se, 1e-9);
}

TEST_F(DescriptivesTest, HolmStepDown) {
  const std::vector<double> p{0.01, 0.04, 0.03, 0.5};
  const auto adj = holm(p);
  EXPECT_DOUBLE_EQ(adj[0], 0.04);  // 4 * 0.01
  EXPECT_DOUBLE_EQ(adj[2], 0.09);  // 3 * 0.03
  EXPECT_DOUBLE_EQ(adj[1], 0.09);  // max(2 * 0.04, 0.09)
  EXPECT_DOUBLE_EQ(adj[3], 0.5);
}

TEST_F(DescriptivesTest, BrownForsytheByHand) {
  // Group medians 2 and 10; absolute deviations {1,0,1} and {4,0,4}:
  // means 2/3 and 8/3, grand 5/3; SSb = 3(1)^2 + 3(1)^2 = 6; SSw = 2/3 + 32/3.
  const BrownForsythe bf = brown_forsythe({{1, 2, 3}, {6, 10, 14}});
  EXPECT_EQ(bf.df1, 1.0);
  EXPECT_EQ(bf.df2, 4.0);
  EXPECT_NEAR(bf.F, 6.0 / ((2.0 / 3.0 + 32.0 / 3.0) / 4.0), 1e-12);
}

TEST_F(DescriptivesTest, CellsUseSubjectMeansAndTheOffsetIsUndone) {
  auto t = parse_csv("participant,mode,material,y\np1,a,x,1000000000001\np1,a,x,1000000000003\np2,a,x,1000000000004\n"
                     "p1,a,z,1000000000005\np2,a,z,1000000000006\n",
                     "d.csv");
  ASSERT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
  ASSERT_TRUE(ds.ok());
  const Descriptives d = describe(cell_data(*ds));
  ASSERT_EQ(d.cells.size(), 2u);
  EXPECT_EQ(d.cells[0].levels, (std::vector<std::string>{"a", "x"}));
  EXPECT_EQ(d.cells[0].n, 2u);                      // p1 averaged to ...02
  EXPECT_DOUBLE_EQ(d.cells[0].mean, 1000000000003.0);  // (2 + 4) / 2
  EXPECT_DOUBLE_EQ(d.cells[1].mean, 1000000000005.5);
}

TEST_F(DescriptivesTest, SimpleEffectsAndArmTaskTable) {
  std::string csv = "participant,mode,material,y\n";
  const double a_x[] = {10, 12, 11, 13}, b_x[] = {9, 10, 11, 10}, a_z[] = {20, 22, 24, 26}, b_z[] = {10, 11, 12, 13};
  for (int i = 0; i < 4; ++i) {
    csv += "a";  // appends: GCC 12 -O3 flags "x" + std::string&& as -Wrestrict (a false positive)
    csv += std::to_string(i) + ",desk,x," + std::to_string(a_x[i]) + "\n";
    csv += "a";
    csv += std::to_string(i) + ",desk,z," + std::to_string(a_z[i]) + "\n";
    csv += "b";
    csv += std::to_string(i) + ",vr,x," + std::to_string(b_x[i]) + "\n";
    csv += "b";
    csv += std::to_string(i) + ",vr,z," + std::to_string(b_z[i]) + "\n";
  }
  auto t = parse_csv(csv, "s.csv");
  ASSERT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "participant", {"mode"}, {"material"}, NumericInput::exact_decimal});
  ASSERT_TRUE(ds.ok());
  auto se = simple_effects(*ds);
  ASSERT_TRUE(se.ok()) << se.error().message();
  ASSERT_EQ(se->size(), 2u);
  const TTest x = welch_t_test(4, 11.5, summarize({10, 12, 11, 13}).sd, 4, 10.0, summarize({9, 10, 11, 10}).sd);
  EXPECT_NEAR((*se)[0].test.t, x.t, 1e-12);
  const std::vector<double> raw{(*se)[0].test.p.p, (*se)[1].test.p.p};
  const auto adj = holm(raw);
  EXPECT_DOUBLE_EQ((*se)[0].p_holm, adj[0]);
  EXPECT_DOUBLE_EQ((*se)[1].p_holm, adj[1]);
  auto rows = arm_task_table(*ds);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[1].task, "z");
  EXPECT_NEAR((*rows)[1].improvement_percent, (23.0 - 11.5) / 23.0 * 100.0, 1e-12);
}

}  // namespace
}  // namespace heritage::analysis
