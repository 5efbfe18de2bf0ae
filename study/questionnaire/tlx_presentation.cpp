#include "study/questionnaire/tlx_presentation.hpp"

#include "common/check.hpp"

namespace heritage::study {

namespace {

std::string name_of(TlxDimension d) {
  const auto i = static_cast<std::size_t>(d);
  return i < kTlxNames.size() ? std::string(kTlxNames[i]) : "dimension " + std::to_string(static_cast<int>(d));
}

bool valid_dimension(TlxDimension d) { return static_cast<int>(d) >= 0 && static_cast<int>(d) < kTlxDimensions; }

}  // namespace

std::array<TlxDimension, kTlxPairs> canonical_choices(const TlxPresentationRecord& record) {
  std::array<TlxDimension, kTlxPairs> out{};
  for (std::size_t k = 0; k < record.pairs.size(); ++k) {
    const int i = record.pairs[k].pair_index;
    CHECK(i >= 0 && i < kTlxPairs);
    out[static_cast<std::size_t>(i)] = record.chosen[k];
  }
  return out;
}

common::Status validate_tlx_presentation(const TlxPresentationRecord& record, const TlxResponse& response,
                                         const std::string& field) {
  if (!response.weights)
    return common::bad_input(field, "presentation", "the raw TLX shows no pairwise comparisons, so there is no order to store");
  const auto pairs = tlx_pairs();
  std::array<bool, kTlxPairs> seen{};
  for (std::size_t k = 0; k < record.pairs.size(); ++k) {
    const TlxPresentedPair& p = record.pairs[k];
    const std::string where = "comparison " + std::to_string(k + 1);
    if (p.pair_index < 0 || p.pair_index >= kTlxPairs)
      return common::bad_input(field, where, "pair index " + std::to_string(p.pair_index) + " is outside 0..14");
    if (seen[static_cast<std::size_t>(p.pair_index)])
      return common::bad_input(field, where, "pair " + std::to_string(p.pair_index) + " is shown twice");
    seen[static_cast<std::size_t>(p.pair_index)] = true;
    const auto& [a, b] = pairs[static_cast<std::size_t>(p.pair_index)];
    if (!valid_dimension(p.left) || !valid_dimension(p.right) ||
        !((p.left == a && p.right == b) || (p.left == b && p.right == a)))
      return common::bad_input(field, where,
                               "sides " + name_of(p.left) + " / " + name_of(p.right) + " are not the pair " + name_of(a) +
                                   " / " + name_of(b));
    if (record.chosen[k] != p.left && record.chosen[k] != p.right)
      return common::bad_input(field, where,
                               "the choice '" + name_of(record.chosen[k]) + "' is not one of the sides shown (" +
                                   name_of(p.left) + " / " + name_of(p.right) + ")");
  }
  // Every index 0..14 is in range and none repeats, so all 15 pairs were shown.
  auto weights = tlx_weights_from_choices(canonical_choices(record));
  HERITAGE_TRY(weights);
  if (*weights != *response.weights)
    return common::bad_input(field, "presentation", "the 15 choices do not give the response's weights");
  return {};
}

}  // namespace heritage::study
