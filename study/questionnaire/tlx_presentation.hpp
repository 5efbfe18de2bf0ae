// The record of how one participant saw the weighted NASA-TLX's 15 pairwise
// comparisons for one task: the order of the pairs, which dimension was on
// which side, and the one chosen in each. It is stored with the response
// (study::Session::record_tlx, table tlx_presentation) so an analysis can look
// for order or side bias. Validation refuses a record that is not a
// presentation of the 15 pairs, each exactly once, or whose choices do not
// give the response's weights.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "common/result.hpp"
#include "study/questionnaire/nasa_tlx.hpp"

namespace heritage::study {

inline constexpr int kTlxPairs = 15;

struct TlxPresentedPair {
  int pair_index = 0;  // index into tlx_pairs()
  TlxDimension left = TlxDimension::mental;
  TlxDimension right = TlxDimension::physical;
};

using TlxPresentation = std::array<TlxPresentedPair, kTlxPairs>;  // [k] = the k-th comparison shown

struct TlxPresentationRecord {
  std::uint64_t order_seed = 0;              // the seed the order came from (tlx_order_seed)
  TlxPresentation pairs{};                   // in presented order
  std::array<TlxDimension, kTlxPairs> chosen{};  // chosen[k]: the dimension picked in pairs[k]
};

// The choices in tlx_pairs() order (the input of tlx_weights_from_choices).
// A contract: the record passed validate_tlx_presentation's pair checks.
std::array<TlxDimension, kTlxPairs> canonical_choices(const TlxPresentationRecord& record);

// Checks the record against the response it came with. `field` names where
// it came from in errors; the error's part names the comparison position.
common::Status validate_tlx_presentation(const TlxPresentationRecord& record, const TlxResponse& response,
                                         const std::string& field = "nasa_tlx");

}  // namespace heritage::study
