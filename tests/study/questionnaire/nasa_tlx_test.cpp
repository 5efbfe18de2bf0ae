// NASA-TLX and the realism Likert item: validation refuses (never coerces)
// and the scores follow FACTS.md (raw = mean; weighted = sum(r w) / 15).
#include <cmath>

#include "study/questionnaire/likert.hpp"
#include "study/questionnaire/nasa_tlx.hpp"
#include "tests/support/fixture.hpp"

namespace heritage::study {
namespace {

class NasaTlxTest : public testing::HeritageTest {};

TlxResponse good() {
  TlxResponse r;
  r.ratings = {70, 20, 45, 30, 55, 65};
  r.weights = std::array<int, 6>{5, 0, 3, 2, 4, 1};
  return r;
}

TEST_F(NasaTlxTest, ScoresRawWeightedAndTheZeroToTenScale) {
  const TlxScores s = score_tlx(good());
  EXPECT_DOUBLE_EQ(s.raw_0_100, (70 + 20 + 45 + 30 + 55 + 65) / 6.0);
  EXPECT_DOUBLE_EQ(*s.weighted_0_100, (70 * 5 + 20 * 0 + 45 * 3 + 30 * 2 + 55 * 4 + 65 * 1) / 15.0);
  EXPECT_DOUBLE_EQ(s.raw_0_10(), s.raw_0_100 / 10);
  EXPECT_DOUBLE_EQ(*s.weighted_0_10(), *s.weighted_0_100 / 10);
  TlxResponse raw = good();
  raw.weights.reset();
  EXPECT_FALSE(score_tlx(raw).weighted_0_100.has_value());
}

TEST_F(NasaTlxTest, AcceptsTheScaleEnds) {
  TlxResponse r = good();
  r.ratings = {0, 100, 5, 95, 50, 0};
  EXPECT_TRUE(validate_tlx(r, true).ok());
}

TEST_F(NasaTlxTest, RefusesOutOfRangeOffStepAndNonFiniteRatings) {
  for (double bad : {-5.0, 105.0, 42.0, 2.5, 99.0, std::nan(""), HUGE_VAL}) {
    TlxResponse r = good();
    r.ratings[3] = bad;
    auto s = validate_tlx(r, true);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_EQ(s.error().exit_code(), 2);
    EXPECT_NE(s.error().message().find("performance"), std::string::npos) << s.error().message();
  }
}

TEST_F(NasaTlxTest, RefusesWeightsThatDoNotSumTo15OrLeaveTheRange) {
  TlxResponse r = good();
  r.weights = std::array<int, 6>{5, 1, 3, 2, 4, 1};  // 16
  auto s = validate_tlx(r, true);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().reason.find("sum to 16, not 15"), std::string::npos) << s.error().message();
  r.weights = std::array<int, 6>{6, 0, 3, 2, 3, 1};  // sums to 15 but 6 > 5
  s = validate_tlx(r, true);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message().find("weight_mental"), std::string::npos) << s.error().message();
  r.weights = std::array<int, 6>{-1, 5, 5, 5, 1, 0};
  EXPECT_FALSE(validate_tlx(r, true).ok());
}

TEST_F(NasaTlxTest, RefusesATallyNoSetOfComparisonsCanGive) {
  // 5+5+5 = 15 but the three zeros must have won one of their three mutual comparisons each way.
  TlxResponse r = good();
  r.weights = std::array<int, 6>{5, 5, 5, 0, 0, 0};
  auto s = validate_tlx(r, true);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().reason.find("pairwise"), std::string::npos) << s.error().message();
  r.weights = std::array<int, 6>{5, 4, 3, 2, 1, 0};  // a transitive tournament: valid
  EXPECT_TRUE(validate_tlx(r, true).ok());
}

TEST_F(NasaTlxTest, MissingWeightsAreRefusedWhenTheProtocolIsWeighted) {
  TlxResponse r = good();
  r.weights.reset();
  EXPECT_FALSE(validate_tlx(r, true).ok());
  EXPECT_TRUE(validate_tlx(r, false).ok());
}

TEST_F(NasaTlxTest, WeightsFromThe15ChoicesAlwaysValidate) {
  const auto pairs = tlx_pairs();
  std::array<TlxDimension, 15> first{}, second{};
  for (size_t k = 0; k < 15; ++k) {
    first[k] = pairs[k].first;
    second[k] = pairs[k].second;
  }
  auto w = tlx_weights_from_choices(first);
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(*w, (std::array<int, 6>{5, 4, 3, 2, 1, 0}));
  auto w2 = tlx_weights_from_choices(second);
  ASSERT_TRUE(w2.ok());
  EXPECT_EQ(*w2, (std::array<int, 6>{0, 1, 2, 3, 4, 5}));
  TlxResponse r = good();
  r.weights = *w2;
  EXPECT_TRUE(validate_tlx(r, true).ok());
  first[0] = TlxDimension::effort;  // pair 0 is mental / physical
  EXPECT_FALSE(tlx_weights_from_choices(first).ok());
}

TEST_F(NasaTlxTest, RealismIsOneToSevenAndNeverClamped) {
  for (int ok : {1, 4, 7}) EXPECT_TRUE(validate_realism(ok).ok());
  for (int bad : {0, 8, -3}) {
    auto s = validate_realism(bad);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().exit_code(), 2);
  }
}

}  // namespace
}  // namespace heritage::study
