// The summary-statistics consistency check on the seed's own tables.
#include <gtest/gtest.h>

#include <fstream>

#include "analysis/consistency.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::analysis {
namespace {

class ConsistencyTest : public testing::HeritageTest {};

const SummaryCheck* find(const std::vector<SummaryCheck>& v, const std::string& where) {
  for (const auto& c : v)
    if (c.where == where) return &c;
  return nullptr;
}

TEST_F(ConsistencyTest, SeedCeramicsTctRowIsFlaggedAndTheOthersAreNot) {
  std::ifstream in(testing::reported_summaries());
  ASSERT_TRUE(in.good());
  const auto doc = nlohmann::json::parse(in);
  auto checks = check_summaries(doc, "reported/paper-replication.json");
  ASSERT_TRUE(checks.ok()) << checks.error().message();
  EXPECT_EQ(checks->size(), 4u);  // TCT and error rate, ceramics and embroidery

  const SummaryCheck* cer = find(*checks, "/tct_s/ceramics");
  ASSERT_NE(cer, nullptr);
  EXPECT_FALSE(cer->consistent);
  EXPECT_NEAR(cer->statistic, 3.36, 0.005);
  EXPECT_NEAR(cer->p, 0.0011, 0.0001);  // FACTS.md (R)
  EXPECT_LT(cer->p_max, 0.12);          // no rounding of 45.2/42.1/5.3/4.8 reaches 0.12
  EXPECT_NE(cer->verdict.find("INCONSISTENT"), std::string::npos);

  const SummaryCheck* emb = find(*checks, "/tct_s/embroidery");
  ASSERT_NE(emb, nullptr);
  EXPECT_TRUE(emb->consistent);  // reported p < 0.001

  const SummaryCheck* err = find(*checks, "/error_rate_percent/ceramics");
  ASSERT_NE(err, nullptr);
  EXPECT_TRUE(err->reported.empty());
  EXPECT_NEAR(err->statistic, 4.65, 0.005);
}

TEST_F(ConsistencyTest, RoundingRangeAcceptsAnHonestReport) {
  // 45.2 vs 42.1 with SD 5.3/4.8, n = 60 gives p = 0.0011: a report of 0.001 is fine.
  const auto doc = nlohmann::json::parse(R"({"row": {"n_per_arm": 60, "reported_p": 0.001,
      "A": {"mean": 45.2, "sd": 5.3}, "B": {"mean": 42.1, "sd": 4.8}}})");
  auto checks = check_summaries(doc, "x.json");
  ASSERT_TRUE(checks.ok());
  ASSERT_EQ(checks->size(), 1u);
  EXPECT_TRUE((*checks)[0].consistent) << (*checks)[0].verdict;
}

TEST_F(ConsistencyTest, GroupsArrayAndThreeGroupsUseF) {
  const auto doc = nlohmann::json::parse(R"({"comparisons": [{"reported_p_below": 0.05, "groups": [
      {"name": "a", "mean": 10.0, "sd": 2.0, "n": 20}, {"name": "b", "mean": 11.0, "sd": 2.0, "n": 20},
      {"name": "c", "mean": 14.0, "sd": 2.0, "n": 20}]}]})");
  auto checks = check_summaries(doc, "x.json");
  ASSERT_TRUE(checks.ok()) << checks.error().message();
  ASSERT_EQ(checks->size(), 1u);
  const auto& c = (*checks)[0];
  EXPECT_EQ(c.test, "F");
  // SSb = 20 (4/3)^2 ... grand 35/3: 20((5/3)^2 + (2/3)^2 + (7/3)^2) = 20 * 78/9; MSw = 4.
  EXPECT_NEAR(c.statistic, (20.0 * 78.0 / 9.0 / 2.0) / 4.0, 1e-10);
  EXPECT_TRUE(c.consistent);
}

TEST_F(ConsistencyTest, MissingNIsBadInputWithThePointer) {
  const auto doc = nlohmann::json::parse(R"({"t": {"A": {"mean": 1.0, "sd": 1.0}, "B": {"mean": 2.0, "sd": 1.0}}})");
  auto checks = check_summaries(doc, "x.json");
  ASSERT_FALSE(checks.ok());
  EXPECT_EQ(checks.error().exit_code(), 2);
  EXPECT_EQ(checks.error().message().rfind("x.json:/t/A/n:", 0), 0u) << checks.error().message();
}

}  // namespace
}  // namespace heritage::analysis
