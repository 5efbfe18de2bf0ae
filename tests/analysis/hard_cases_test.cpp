// The hard cases of issue 3: zero variance within every cell, one
// observation per cell, an empty cell, offsets of 1e9, a million rows and an
// extremely small p. Each gives a correct finite answer or a clear error,
// never a NaN in a table.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "analysis/anova.hpp"
#include "analysis/csv.hpp"
#include "analysis/report.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

Dataset from_csv(const std::string& text, std::vector<std::string> between, NumericInput input = NumericInput::exact_decimal) {
  auto t = parse_csv(text, "hard.csv");
  EXPECT_TRUE(t.ok());
  auto ds = dataset_from_csv(*t, DatasetSpec{"y", "id", std::move(between), {}, input});
  EXPECT_TRUE(ds.ok()) << ds.error().message();
  return *ds;
}

std::string render_all(const AnovaTable& t) {
  std::ostringstream os;
  for (Format f : {Format::text, Format::json, Format::csv, Format::markdown, Format::latex}) write_anova(os, t, f);
  return os.str();
}

class HardCaseTest : public testing::HeritageTest {};

TEST_F(HardCaseTest, ZeroVarianceWithinEveryCellGivesInfiniteFAndExactZeroP) {
  for (NumericInput input : {NumericInput::exact_decimal, NumericInput::plain_double}) {
    const Dataset ds = from_csv("id,A,B,y\n1,a,x,0.1\n2,a,x,0.1\n3,a,x,0.1\n4,a,z,0.3\n5,a,z,0.3\n6,b,x,0.7\n7,b,x,0.7\n"
                                "8,b,z,0.2\n9,b,z,0.2\n",
                                {"A", "B"}, input);
    auto t = between_anova(ds, SsType::type3);
    ASSERT_TRUE(t.ok()) << t.error().message();
    EXPECT_EQ(t->strata[0].ss, 0.0);
    for (const auto& e : t->effects) {
      EXPECT_TRUE(std::isinf(e.F)) << e.name;
      EXPECT_EQ(e.p.kind, PValue::Kind::exact_zero);
      EXPECT_EQ(e.p.p, 0.0);
    }
    const std::string out = render_all(*t);
    EXPECT_EQ(out.find("nan"), std::string::npos);
    EXPECT_NE(out.find("F is infinite and p is 0"), std::string::npos);
    EXPECT_NE(out.find("\"F\": \"inf\""), std::string::npos);
  }
}

TEST_F(HardCaseTest, ConstantDataHasUndefinedFNotNaN) {
  const Dataset ds = from_csv("id,A,y\n1,a,5\n2,a,5\n3,b,5\n4,b,5\n", {"A"});
  auto t = between_anova(ds, SsType::type3);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->effects[0].p.kind, PValue::Kind::undefined);
  const std::string out = render_all(*t);
  EXPECT_EQ(out.find("nan"), std::string::npos);
  EXPECT_NE(out.find("n/a"), std::string::npos);
}

TEST_F(HardCaseTest, SingleObservationPerCellIsAClearError) {
  const Dataset ds = from_csv("id,A,B,y\n1,a,x,1\n2,a,z,2\n3,b,x,3\n4,b,z,5\n", {"A", "B"});
  auto t = between_anova(ds, SsType::type3);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_NE(t.error().reason.find("zero residual degrees of freedom"), std::string::npos);
  // The additive (one-way) analysis of the same data is fine.
  auto one = between_anova(from_csv("id,A,y\n1,a,1\n2,a,2\n3,b,3\n4,b,5\n", {"A"}), SsType::type3);
  ASSERT_TRUE(one.ok());
  EXPECT_NEAR(one->effects[0].F, 5.0, 1e-12);  // SSA = 2 * 2 * 1.25^2 = 6.25, MSres = (0.5 + 2) / 2
}

TEST_F(HardCaseTest, EmptyCellIsAnErrorUnderTypeThreeAndLosesAnInteractionDfOtherwise) {
  std::string csv = "id,A,B,y\n";
  int id = 0;
  const char* a_levels[] = {"a", "b"};
  const char* b_levels[] = {"x", "y", "z"};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 3; ++b) {
      if (a == 1 && b == 2) continue;  // empty cell b,z
      for (int i = 0; i < 3; ++i)
        csv += std::to_string(id++) + "," + a_levels[a] + "," + b_levels[b] + "," + std::to_string(a * 2 + b + i * 0.5) + "\n";
    }
  const Dataset ds = from_csv(csv, {"A", "B"});
  auto t3 = between_anova(ds, SsType::type3);
  ASSERT_FALSE(t3.ok());
  EXPECT_EQ(t3.error().exit_code(), 2);
  EXPECT_NE(t3.error().reason.find("A=b, B=z has no observations"), std::string::npos) << t3.error().message();
  auto t2 = between_anova(ds, SsType::type2);
  ASSERT_TRUE(t2.ok()) << t2.error().message();
  EXPECT_EQ(t2->effects[2].df1, 1.0);  // (2-1)(3-1) - 1
  EXPECT_EQ(t2->strata[0].df, 15.0 - 5.0);
  EXPECT_EQ(render_all(*t2).find("nan"), std::string::npos);
}

TEST_F(HardCaseTest, FactorWithOneLevelIsBadInput) {
  auto t = between_anova(from_csv("id,A,y\n1,a,1\n2,a,2\n", {"A"}), SsType::type3);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().exit_code(), 2);
  EXPECT_EQ(t.error().message(), "hard.csv:A: factor 'A' has only one level ('a')");
}

// A million rows, 2 x 2 balanced, y = 1e9 + cell effect + a pattern of
// -0.5, 0, +0.5 that sums to zero in every cell: the exact answer is known.
TEST_F(HardCaseTest, MillionRowsWithBillionOffsetAndUnderflowingP) {
  const size_t per_cell = 250'002;  // a multiple of 3, so 1,000,008 rows
  const double effect[2][2] = {{0.0, 0.25}, {0.5, 1.25}};
  Dataset ds;
  ds.source = "generated";
  ds.dv_name = "y";
  ds.dv_offset = 1e9;
  Factor A{"A", {"a0", "a1"}, {}}, B{"B", {"b0", "b1"}, {}};
  for (std::uint32_t a = 0; a < 2; ++a)
    for (std::uint32_t b = 0; b < 2; ++b)
      for (size_t i = 0; i < per_cell; ++i) {
        // As exact-decimal centring would hand them over: value - 1e9.
        ds.dv.push_back(effect[a][b] + 0.5 * (static_cast<double>(i % 3) - 1.0));
        A.codes.push_back(a);
        B.codes.push_back(b);
        ds.lines.push_back(0);
      }
  ds.between = {A, B};
  auto t = between_anova(ds, SsType::type3);
  ASSERT_TRUE(t.ok()) << t.error().message();
  const double N = 4.0 * per_cell;
  EXPECT_EQ(t->n_subjects, static_cast<size_t>(N));
  // Within-cell SS: each triple contributes 0.5; residual df N - 4.
  EXPECT_NEAR(t->strata[0].ss, N / 3.0 * 0.5, 1e-9 * N);
  // Balanced 2x2 with cell means m: SS_A = N/4 * ((m10+m11-m00-m01)/2)^2 ...
  const double ssA = N * std::pow((0.5 + 1.25 - 0.0 - 0.25) / 2.0, 2) / 4.0;
  const double ssB = N * std::pow((0.25 + 1.25 - 0.0 - 0.5) / 2.0, 2) / 4.0;
  const double ssAB = N * std::pow((1.25 - 0.5 - 0.25 + 0.0) / 2.0, 2) / 4.0;
  EXPECT_NEAR(t->effects[0].ss, ssA, 1e-9 * ssA);
  EXPECT_NEAR(t->effects[1].ss, ssB, 1e-9 * ssB);
  EXPECT_NEAR(t->effects[2].ss, ssAB, 1e-9 * ssAB);
  // F in the hundreds of thousands: p far below 1e-300, reported as underflow.
  EXPECT_GT(t->effects[0].F, 1e5);
  EXPECT_EQ(t->effects[0].p.kind, PValue::Kind::underflow);
  std::ostringstream os;
  write_anova(os, *t, Format::text);
  EXPECT_NE(os.str().find("below 1e-300 (underflow), not 0"), std::string::npos);
  EXPECT_EQ(to_json(*t)["effects"][0]["p_underflow"], true);
}

TEST_F(HardCaseTest, SmallButRepresentablePIsReportedAsItIs) {
  // F(1, 1000) = 1500: p ~ 1e-200, representable, must not be flagged or zero.
  const PValue p = f_upper(1500.0, 1.0, 1000.0);
  EXPECT_EQ(p.kind, PValue::Kind::value);
  EXPECT_GT(p.p, 0.0);
  EXPECT_LT(p.p, 1e-150);
  EXPECT_EQ(f_upper(1e7, 1.0, 1e6).kind, PValue::Kind::underflow);
}

}  // namespace
}  // namespace heritage::analysis
