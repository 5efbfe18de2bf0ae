// The Brunner-Munzel test against values from the base-R formula (lawstat's
// brunner.munzel.test), and against R itself on random ordinal data where
// Rscript is installed (skipped otherwise).
#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "analysis/descriptives.hpp"
#include "analysis/rank_tests.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

// Brunner-Munzel in base R: midranks, t approximation with Satterthwaite df.
constexpr const char* kBrunnerMunzelR = R"R(
bm <- function(x, y) {
  n1 <- length(x); n2 <- length(y)
  r1 <- rank(x); r2 <- rank(y); r <- rank(c(x, y))
  m1 <- mean(r[1:n1]); m2 <- mean(r[n1 + 1:n2])
  v1 <- sum((r[1:n1] - r1 - m1 + (n1 + 1)/2)^2)/(n1 - 1)
  v2 <- sum((r[n1 + 1:n2] - r2 - m2 + (n2 + 1)/2)^2)/(n2 - 1)
  st <- n1 * n2 * (m2 - m1)/(n1 + n2)/sqrt(n1 * v1 + n2 * v2)
  df <- (n1 * v1 + n2 * v2)^2/((n1 * v1)^2/(n1 - 1) + (n2 * v2)^2/(n2 - 1))
  c(st, df, 2 * min(pt(st, df), pt(st, df, lower.tail = FALSE)), (m2 - (n2 + 1)/2)/n1)
}
args <- commandArgs(trailingOnly = TRUE)
x <- as.numeric(strsplit(args[1], ",")[[1]]); y <- as.numeric(strsplit(args[2], ",")[[1]])
cat(sprintf("%.17g", bm(x, y)), "\n")
w <- t.test(x, y, var.equal = FALSE)
cat(sprintf("%.17g", c(w$statistic, w$parameter, w$p.value)), "\n")
)R";

TEST(BrunnerMunzelTest, MatchesTheBaseRFormulaWithTies) {
  const std::vector<double> x{1, 2, 2, 3, 4, 5, 5, 6}, y{3, 4, 5, 5, 6, 6, 7, 7, 7};
  const RankTest t = brunner_munzel(x, y);
  // Rscript of kBrunnerMunzelR on these values.
  EXPECT_NEAR(t.statistic, 3.1635594048647335, 1e-12);
  EXPECT_NEAR(t.df, 14.78358964469942, 1e-10);
  EXPECT_NEAR(t.p.p, 0.0065221488211977142, 1e-12);
  EXPECT_NEAR(t.estimate, 0.81944444444444442, 1e-14);
  const RankTest swapped = brunner_munzel(y, x);
  EXPECT_NEAR(swapped.statistic, -t.statistic, 1e-12);
  EXPECT_NEAR(swapped.p.p, t.p.p, 1e-12);
}

TEST(BrunnerMunzelTest, UndefinedWithoutRankVarianceOrWithTooFewValues) {
  const std::vector<double> a{1, 1, 1}, b{7, 7, 7}, one{3};
  const RankTest separated = brunner_munzel(a, b);
  EXPECT_EQ(separated.p.kind, PValue::Kind::undefined);
  EXPECT_TRUE(std::isnan(separated.statistic));
  EXPECT_EQ(brunner_munzel(a, one).p.kind, PValue::Kind::undefined);
}

class RankTestsRCrossCheck : public testing::HeritageTest {};

TEST_F(RankTestsRCrossCheck, BrunnerMunzelAndWelchAgreeWithR) {
  if (testing::run_command("Rscript -e 'invisible(0)'").exit_code != 0) GTEST_SKIP() << "Rscript not found (optional)";
  std::ofstream(scratch() / "bm.R") << kBrunnerMunzelR;
  std::mt19937_64 rng(15);
  std::uniform_int_distribution<int> lo(1, 5), hi(2, 7);
  for (int round = 0; round < 5; ++round) {
    std::vector<double> x(8 + static_cast<size_t>(round)), y(13 - static_cast<size_t>(round));
    for (auto& v : x) v = lo(rng);
    for (auto& v : y) v = hi(rng);
    auto csv = [](const std::vector<double>& v) {
      std::string s;
      for (double d : v) s += (s.empty() ? "" : ",") + std::to_string(static_cast<int>(d));
      return s;
    };
    auto r = testing::run_command("Rscript " + (scratch() / "bm.R").string() + " " + csv(x) + " " + csv(y));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::istringstream in(r.output);
    double st, df, p, est, wt, wdf, wp;
    in >> st >> df >> p >> est >> wt >> wdf >> wp;
    ASSERT_TRUE(in) << r.output;
    const RankTest t = brunner_munzel(x, y);
    EXPECT_NEAR(t.statistic, st, 1e-12 * std::max(1.0, std::fabs(st)));
    EXPECT_NEAR(t.df, df, 1e-10 * df);
    EXPECT_NEAR(t.p.p, p, 1e-12);
    EXPECT_NEAR(t.estimate, est, 1e-14);
    const CellSummary sx = summarize(x), sy = summarize(y);
    const TTest w = welch_t_test(static_cast<double>(sx.n), sx.mean, sx.sd, static_cast<double>(sy.n), sy.mean, sy.sd);
    EXPECT_NEAR(w.t, wt, 1e-12 * std::max(1.0, std::fabs(wt)));
    EXPECT_NEAR(w.df, wdf, 1e-10 * wdf);
    EXPECT_NEAR(w.p.p, wp, 1e-12);
  }
}

}  // namespace
}  // namespace heritage::analysis
