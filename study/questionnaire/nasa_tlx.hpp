// NASA-TLX (Hart & Staveland 1988) as FACTS.md states it: six subscales rated
// 0-100 in steps of 5 (Performance anchored good -> poor), an optional
// weighting by 15 pairwise comparisons whose tallies are weights 0-5 summing
// to 15, the raw score (mean rating) and the weighted score
// (sum of rating x weight / 15), plus the 0-10 scale the seed reports.
// Validation refuses a bad response with a reason; nothing is rounded,
// clamped or otherwise coerced.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>

#include "common/result.hpp"

namespace heritage::study {

inline constexpr int kTlxDimensions = 6;
enum class TlxDimension { mental, physical, temporal, performance, effort, frustration };
inline constexpr std::array<std::string_view, kTlxDimensions> kTlxNames = {"mental", "physical", "temporal",
                                                                          "performance", "effort", "frustration"};

struct TlxResponse {
  std::array<double, kTlxDimensions> ratings{};            // 0..100, multiples of 5
  std::optional<std::array<int, kTlxDimensions>> weights;  // tallies 0..5 summing to 15; empty for raw TLX
};

// The 15 pairs (i < j) in a fixed order, for presenting the comparisons.
std::array<std::pair<TlxDimension, TlxDimension>, 15> tlx_pairs();

// Weights from the 15 choices: choice[k] is the dimension picked in pair k
// of tlx_pairs(). A choice that is not one of its pair's two dimensions is refused.
common::Result<std::array<int, kTlxDimensions>> tlx_weights_from_choices(const std::array<TlxDimension, 15>& choices);

// Checks a response. `field` names where it came from in errors.
// Weights must be integers 0-5 summing to 15 and be a tally that 15 pairwise
// comparisons can produce (Landau's condition on score sequences).
common::Status validate_tlx(const TlxResponse& response, bool weights_required, const std::string& field = "nasa_tlx");

struct TlxScores {
  double raw_0_100 = 0;                     // mean of the six ratings
  std::optional<double> weighted_0_100;     // sum(rating * weight) / 15
  double raw_0_10() const { return raw_0_100 / 10.0; }
  std::optional<double> weighted_0_10() const {
    return weighted_0_100 ? std::optional<double>(*weighted_0_100 / 10.0) : std::nullopt;
  }
};

// Scores a response that validate_tlx accepted (a contract: CHECKs otherwise).
TlxScores score_tlx(const TlxResponse& response);

}  // namespace heritage::study
