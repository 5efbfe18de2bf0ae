#include "study/questionnaire/nasa_tlx.hpp"

#include <algorithm>
#include <cmath>

namespace heritage::study {

std::array<std::pair<TlxDimension, TlxDimension>, 15> tlx_pairs() {
  std::array<std::pair<TlxDimension, TlxDimension>, 15> out{};
  size_t k = 0;
  for (int i = 0; i < kTlxDimensions; ++i)
    for (int j = i + 1; j < kTlxDimensions; ++j) out[k++] = {static_cast<TlxDimension>(i), static_cast<TlxDimension>(j)};
  return out;
}

common::Result<std::array<int, kTlxDimensions>> tlx_weights_from_choices(const std::array<TlxDimension, 15>& choices) {
  std::array<int, kTlxDimensions> w{};
  const auto pairs = tlx_pairs();
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (choices[k] != pairs[k].first && choices[k] != pairs[k].second)
      return common::bad_input("nasa_tlx", "comparison " + std::to_string(k + 1),
                               "the choice '" + std::string(kTlxNames[static_cast<size_t>(choices[k])]) + "' is not one of the pair " +
                                   std::string(kTlxNames[static_cast<size_t>(pairs[k].first)]) + " / " +
                                   std::string(kTlxNames[static_cast<size_t>(pairs[k].second)]));
    ++w[static_cast<size_t>(choices[k])];
  }
  return w;
}

common::Status validate_tlx(const TlxResponse& r, bool weights_required, const std::string& field) {
  for (size_t i = 0; i < r.ratings.size(); ++i) {
    const double v = r.ratings[i];
    const std::string where = std::string(kTlxNames[i]);
    if (!std::isfinite(v)) return common::bad_input(field, where, "rating is not a finite number");
    if (v < 0 || v > 100) return common::bad_input(field, where, "rating " + std::to_string(v) + " is outside 0..100");
    if (std::fmod(v, 5.0) != 0.0)
      return common::bad_input(field, where, "rating " + std::to_string(v) + " is not on the scale's steps of 5");
  }
  if (!r.weights) {
    if (weights_required) return common::bad_input(field, "weights", "the protocol asks for weighted TLX; the 15 pairwise comparisons are missing");
    return {};
  }
  int sum = 0;
  for (size_t i = 0; i < r.weights->size(); ++i) {
    const int w = (*r.weights)[i];
    if (w < 0 || w > 5)
      return common::bad_input(field, "weight_" + std::string(kTlxNames[i]), "weight " + std::to_string(w) + " is outside 0..5");
    sum += w;
  }
  if (sum != 15) return common::bad_input(field, "weights", "weights sum to " + std::to_string(sum) + ", not 15");
  // Landau (1953): a tally is a tournament's score sequence iff, sorted
  // ascending, every prefix of k sums to at least k(k-1)/2.
  auto sorted = *r.weights;
  std::sort(sorted.begin(), sorted.end());
  int prefix = 0;
  for (int k = 1; k <= kTlxDimensions; ++k) {
    prefix += sorted[static_cast<size_t>(k - 1)];
    if (prefix < k * (k - 1) / 2)
      return common::bad_input(field, "weights",
                               "no set of 15 pairwise comparisons gives these weights (the " + std::to_string(k) +
                                   " least-chosen dimensions won " + std::to_string(prefix) + " of the " +
                                   std::to_string(k * (k - 1) / 2) + " comparisons among themselves)");
  }
  return {};
}

TlxScores score_tlx(const TlxResponse& r) {
  CHECK(validate_tlx(r, false).ok());
  TlxScores s;
  double sum = 0;
  for (double v : r.ratings) sum += v;
  s.raw_0_100 = sum / kTlxDimensions;
  if (r.weights) {
    double wsum = 0;
    for (size_t i = 0; i < r.ratings.size(); ++i) wsum += r.ratings[i] * (*r.weights)[i];
    s.weighted_0_100 = wsum / 15.0;
  }
  return s;
}

}  // namespace heritage::study
